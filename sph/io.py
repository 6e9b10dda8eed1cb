"""Output of particle fields for ParaView (VTK through meshio) and for pandas (CSV)."""

from __future__ import annotations

from os import PathLike
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .solver import State


def _points3(positions: np.ndarray) -> np.ndarray:
    if positions.shape[1] == 3:
        return positions
    return np.column_stack([positions, np.zeros(len(positions))])


def write_particles_vtk(path: str | PathLike, state: State) -> None:
    """Write the fluid particles of a :class:`~sph.solver.State` as VTK vertices."""
    import meshio

    x = _points3(state.positions)
    v = _points3(state.velocities)
    cells = [("vertex", np.arange(len(x)).reshape(-1, 1))]
    mesh = meshio.Mesh(x, cells, point_data={"velocity": v, "pressure": state.pressure,
                                             "density": state.density})
    mesh.write(str(path))


def write_particles_csv(path: str | PathLike, state: State) -> None:
    """Write positions, velocities, pressure and density, one particle per row."""
    import pandas as pd

    dim = state.positions.shape[1]
    names = "xyz"[:dim]
    data = {f"{c}": state.positions[:, k] for k, c in enumerate(names)}
    data.update({f"u{c}": state.velocities[:, k] for k, c in enumerate(names)})
    data["pressure"] = state.pressure
    data["density"] = state.density
    pd.DataFrame(data).to_csv(path, index=False)
