"""Radial profiles of a tube: particle fields averaged over coaxial annuli (the seed's Fig. 8)."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["radial_bins"]


def radial_bins(positions, values, volumes, tube_diameter: float, bin_width: float,
                axis_xy=None) -> dict[str, np.ndarray]:
    """Average a particle field over coaxial annuli of the tube (axis along z).

    Annulus k spans wall distances [k w, (k + 1) w) (the last one ends on the axis).
    For each annulus: ``mean`` = sum V_i f_i / sum V_i (volume-weighted mean over the
    fluid, e.g. the interstitial velocity), ``fraction`` = sum V_i / V_annulus (per unit
    length of the slice: pass volumes per unit length, or divide afterwards) and
    ``density`` = sum V_i f_i / V_annulus (e.g. the local superficial velocity).
    ``axis_xy``: the axis position, default (D/2, D/2). Empty annuli give NaN means.
    Returns ``distance`` (annulus centres, m), ``mean``, ``fraction``, ``density``, ``count``.
    """
    x = np.asarray(positions, dtype=float)
    f = np.asarray(values, dtype=float)
    vol = np.broadcast_to(np.asarray(volumes, dtype=float), f.shape)
    radius = 0.5 * tube_diameter
    cx, cy = (radius, radius) if axis_xy is None else axis_xy
    if not 0 < bin_width <= radius:
        raise ValueError(f"bin_width must lie in (0, D/2 = {radius:g}] m, got {bin_width}")
    wall = radius - np.hypot(x[:, 0] - cx, x[:, 1] - cy)
    edges = np.arange(0.0, radius, bin_width)
    if radius - edges[-1] < 1e-9 * radius:
        edges = edges[:-1]
    edges = np.append(edges, radius)
    index = np.clip(np.searchsorted(edges, wall, side="right") - 1, 0, edges.size - 2)
    m = edges.size - 1
    vol_sum = np.bincount(index, weights=vol, minlength=m)
    val_sum = np.bincount(index, weights=vol * f, minlength=m)
    count = np.bincount(index, minlength=m)
    outer, inner = radius - edges[:-1], radius - edges[1:]
    area = math.pi * (outer ** 2 - inner ** 2)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(vol_sum > 0, val_sum / np.where(vol_sum > 0, vol_sum, 1.0), np.nan)
    return {"distance": 0.5 * (edges[:-1] + edges[1:]), "mean": mean, "fraction": vol_sum / area,
            "density": val_sum / area, "count": count}
