"""The periodic slice of a packed bed that a run sees: the case's packing, and the SPH lattice fitted to it.

The packing is a property of the case alone: :func:`case_packing` generates it from the
seed, D/d_p and the slice length L = ``length_in_particle_diameters`` d_p of the case (or
reads the case's CSV file), whatever the backend and the resolution. Every backend then
fits its discretisation to that packing: the FEM meshes it, the lattice Boltzmann
voxelises it, and the SPH (:func:`sph_bed_geometry`) chooses a lattice whose spacing
divides its periodic box (:func:`sph_lattice`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from contextvars import ContextVar
from dataclasses import dataclass
from typing import Any

import numpy as np

from validation.beds.packing import packing_from_csv, random_packing
from validation.cases import PackedBed

__all__ = ["BedGeometry", "SEED_PACKING_RESOLUTION", "SPHLattice", "case_packing", "minimum_periodic_cells",
           "sph_bed_geometry", "sph_lattice"]

#: Particles across the bed diameter of the seed's beds: L0 = 6.25 um in D = 200 um
#: (Navvab Kashani et al., Table 2); the SPH backend's seed resolution for a bed.
SEED_PACKING_RESOLUTION = 32.0

#: Where :func:`case_packing` takes a generated packing from: None, generate it; or a function
#: (generator name, arguments, make) -> Packing that may read it from a store instead
#: (:func:`validation.beds.store.packings_stored_in` sets it).  A hook here rather than an
#: import of the store, so that a run's code version does not take in the store's code.
#: Per context, not per process: a dask worker runs its tasks in threads.
packing_source: ContextVar[Callable[[str, dict, Callable[[], Any]], Any] | None] = ContextVar(
    "packing_source", default=None)


def minimum_periodic_cells(h_over_spacing: float = 1.5) -> int:
    """Fewest particle spacings along the periodic axis for the minimum image convention.

    The neighbour search needs the period to exceed twice the cut-off, 3 h + skin; the
    solver's skin adapts to the particle motion and reached ~0.8 h in bed runs (measured
    at D/dp = 5.2, n = 16, where 11 spacings, the pipe's margin, failed), so one h is
    allowed for it: 2 (3 + 1) h / L0 + 1.

    >>> minimum_periodic_cells()
    13
    """
    return int(math.ceil(2 * (3.0 + 1.0) * h_over_spacing + 1))


def case_packing(case: PackedBed) -> tuple[Any, str]:
    """The case's packing (:class:`validation.beds.packing.Packing`, axis at x = y = 0) and a note.

    A CSV bed as the file gives it; otherwise ``random_packing(D/d_p, d_p, L, seed)`` with
    L = ``length_in_particle_diameters`` d_p exactly: the same spheres for every backend
    and every resolution (taken from :data:`packing_source` where one is set: a run
    through the cache reads it from the store of generated packings,
    :mod:`validation.beds.store`).
    """
    if case.sphere_centres_csv:
        packing = packing_from_csv(case.sphere_centres_csv)
        if not math.isclose(packing.tube_diameter, case.bed_diameter, rel_tol=1e-9):
            raise ValueError(f"sphere_centres_csv tube diameter {packing.tube_diameter:g} m differs from "
                             f"bed_diameter = {case.bed_diameter:g} m")
        return packing, f"CSV bed, length {packing.length / packing.mean_particle_diameter:.3g} dp"
    dp = case.particle_diameter
    arguments = {"d_ratio": float(case.diameter_ratio), "particle_diameter": float(dp),
                 "length": float(case.length_in_particle_diameters * dp), "seed": int(case.packing_seed)}
    source = packing_source.get()
    if source is None:
        packing = random_packing(**arguments)
    else:
        packing = source("random_packing", arguments, lambda: random_packing(**arguments))
    return packing, f"generated bed, length {case.length_in_particle_diameters:.3g} dp (seed {case.packing_seed})"


@dataclass(frozen=True)
class SPHLattice:
    """A cubic SPH lattice fitted to a periodic slice of a tube.

    ``spacing`` L0 [m]; ``periods``: copies of the slice along the axis in the SPH box;
    ``cells_along``: spacings along the box (``periods`` x slice length / L0, an integer);
    ``cells_across``: spacings across the box, whose side ``box_side`` [m] is the smallest
    multiple of L0 that holds the tube.
    """

    spacing: float
    periods: int
    cells_along: int
    cells_across: int

    @property
    def box_side(self) -> float:
        return self.cells_across * self.spacing

    @property
    def box_length(self) -> float:
        return self.cells_along * self.spacing

    def particles_across(self, tube_diameter: float) -> float:
        """D / L0: the resolution the lattice realises (the requested one within half a spacing over the box)."""
        return tube_diameter / self.spacing


def sph_lattice(slice_length: float, tube_diameter: float, particles_across: float) -> SPHLattice:
    """The SPH lattice for a tube slice of period ``slice_length`` [m] near ``particles_across`` D / L0.

    The packing fixes the period L; a cubic lattice needs its box length to be a whole
    number of spacings, and the neighbour search at least :func:`minimum_periodic_cells`
    of them. So the box holds m = ceil(C L0' / L) copies of the slice (a periodic bed
    repeated is the same bed, and steady Stokes flow through it the same flow), with
    L0' = D / ``particles_across`` and C the minimum, and the spacing is adjusted to
    L0 = m L / max(round(m L / L0'), C): within half a spacing over the box of the one
    asked for. Across, the box is the smallest multiple of L0 holding the tube (the tube
    centred in it; outside the tube is solid either way).

    >>> lattice = sph_lattice(2.2 * 200e-6 / 7.5, 200e-6, 32)
    >>> lattice.periods, lattice.cells_along, lattice.cells_across
    (2, 19, 33)
    >>> round(lattice.particles_across(200e-6), 3)
    32.386
    """
    if not (math.isfinite(slice_length) and slice_length > 0):
        raise ValueError(f"slice_length must be a positive length (m), got {slice_length!r}")
    if not (math.isfinite(particles_across) and particles_across > 0):
        raise ValueError(f"particles_across must be positive, got {particles_across!r}")
    wanted = tube_diameter / particles_across
    least = minimum_periodic_cells()
    periods = max(1, math.ceil(least * wanted / slice_length - 1e-9))
    cells_along = max(int(round(periods * slice_length / wanted)), least)
    spacing = periods * slice_length / cells_along
    cells_across = int(math.ceil(tube_diameter / spacing - 1e-9))
    return SPHLattice(spacing, periods, cells_along, cells_across)


@dataclass(frozen=True)
class BedGeometry:
    """A packing ready for SPH: the lattice and the spheres (x, y, z, r) in its box [m].

    ``packing`` is the case's :class:`validation.beds.packing.Packing` (axis at x = y = 0,
    period ``packing.length``); ``spheres`` are its spheres repeated over
    ``lattice.periods`` slices, with the axis at x = y = ``lattice.box_side`` / 2.
    """

    packing: Any
    spheres: np.ndarray
    tube_diameter: float
    lattice: SPHLattice
    note: str

    @property
    def spacing(self) -> float:
        return self.lattice.spacing

    @property
    def length(self) -> float:
        """Length of the SPH box along the axis [m] (``lattice.periods`` slices)."""
        return self.lattice.box_length

    @property
    def axis_xy(self) -> tuple[float, float]:
        half = 0.5 * self.lattice.box_side
        return half, half


def sph_bed_geometry(case: PackedBed, particles_across: float) -> BedGeometry:
    """The case's packing (:func:`case_packing`) on the SPH lattice nearest ``particles_across`` (:func:`sph_lattice`)."""
    packing, note = case_packing(case)
    lattice = sph_lattice(packing.length, case.bed_diameter, particles_across)
    half = 0.5 * lattice.box_side
    copies = [np.column_stack([packing.centres[:, 0] + half, packing.centres[:, 1] + half,
                               packing.centres[:, 2] + k * packing.length, packing.radii])
              for k in range(lattice.periods)]
    if lattice.periods > 1:
        note += f", {lattice.periods} copies along the SPH box"
    return BedGeometry(packing, np.vstack(copies), case.bed_diameter, lattice, note)
