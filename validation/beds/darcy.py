"""Darcy's law fitted to (superficial velocity, pressure gradient) pairs (seed eq. 1)."""

from __future__ import annotations

import numpy as np

__all__ = ["darcy_fit"]


def darcy_fit(superficial_velocity, pressure_gradient, viscosity: float) -> dict[str, float]:
    """Least-squares line dP/L = s U through the origin; permeability k = mu / s (seed eq. 1).

    s = sum(U G) / sum(U^2). R^2 = 1 - sum (G - s U)^2 / sum (G - mean G)^2 (the centred
    total sum of squares, the stricter of the two conventions for a fit through the
    origin). Returns slope [Pa s/m^2], permeability [m^2], r2.

    >>> fit = darcy_fit([1.0, 2.0], [2.0, 4.0], 1e-3)
    >>> fit["slope"], fit["permeability"], fit["r2"]
    (2.0, 0.0005, 1.0)
    """
    u = np.asarray(superficial_velocity, dtype=float)
    g = np.asarray(pressure_gradient, dtype=float)
    if u.shape != g.shape or u.size < 2:
        raise ValueError("need at least two (velocity, pressure gradient) pairs of the same length")
    if not (np.all(np.isfinite(u)) and np.all(np.isfinite(g))):
        raise ValueError("velocities and pressure gradients must be finite")
    slope = float(np.dot(u, g) / np.dot(u, u))
    residual = float(np.sum((g - slope * u) ** 2))
    total = float(np.sum((g - g.mean()) ** 2))
    r2 = 1.0 - residual / total if total > 0 else (1.0 if residual == 0 else 0.0)
    return {"slope": slope, "permeability": viscosity / slope, "r2": r2}
