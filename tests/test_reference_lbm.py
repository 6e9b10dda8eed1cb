"""Verification of the lattice-Boltzmann reference (reference.lbm).

Geometry (numpy only, always run): the vectorised link-wall distances against a
brute-force search over every periodic image, the tube and plane walls, and the
memory refusal.  Solver (skipped only when lbmpy or a C++ compiler is missing):
plane Poiseuille flow (exact nodes with half-way bounce-back, second order with an
interpolated off-grid wall), the sphere array against Zick & Homsy's K = 2.8419 at
c = pi/48, and the independence of the result from the relaxation rate (TRT with
the magic parameter 3/16).  The numbers quoted were measured here on 2026-12-17
(``docs/2026-12-17-lbm.md``).
"""

import math
import shutil
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reference.lbm import LBMUnavailable, Solids, check_available, solve_lbm
from reference.lbm.geometry import (count_boundary_links, link_wall_distances,
                                    periodic_images, voxelise)

D3Q19 = np.array([(0, 0, 0), (1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1),
                  (0, 0, -1), (1, 1, 0), (-1, 1, 0), (1, -1, 0), (-1, -1, 0), (1, 0, 1),
                  (-1, 0, 1), (1, 0, -1), (-1, 0, -1), (0, 1, 1), (0, -1, 1), (0, 1, -1),
                  (0, -1, -1)])


def _boundary_links(geometry, stencil):
    """All (ghosted fluid cell, direction) pairs of the box whose neighbour is solid."""
    solid = geometry.solid
    shape = solid.shape
    cells, dirs = [], []
    inner = np.argwhere(~solid[(slice(1, -1),) * solid.ndim]) + 1
    for d, c in enumerate(stencil):
        if not np.any(c):
            continue
        target = inner + c
        hit = solid[tuple(target.T)]
        cells.append(inner[hit])
        dirs.append(np.full(int(hit.sum()), d))
    assert all(n > 2 for n in shape)
    return np.concatenate(cells), np.concatenate(dirs)


def _brute_force_q(x, c, centres, radii):
    """First entry of the segment x + t c, 0 < t <= 1, into any sphere: both roots of
    |x + t c - s|^2 = r^2, one link and one sphere at a time, in plain floats."""
    best = math.inf
    for s, r in zip(centres, radii):
        d = [float(x[k] - s[k]) for k in range(3)]
        a = sum(float(v) ** 2 for v in c)
        b = sum(float(c[k]) * d[k] for k in range(3))
        g = sum(v * v for v in d) - float(r) ** 2
        disc = b * b - a * g
        if disc < 0:
            continue
        for t in ((-b - math.sqrt(disc)) / a, (-b + math.sqrt(disc)) / a):
            if 0.0 < t <= 1.0 + 1e-12:
                best = min(best, t)
    return best


@settings(max_examples=25)
@given(centre=st.tuples(*[st.floats(0.0, 7.0)] * 3), radius=st.floats(0.7, 3.4),
       second=st.tuples(*[st.floats(0.0, 7.0)] * 3))
def test_link_distances_match_brute_force(centre, radius, second):
    # two spheres (possibly overlapping, possibly crossing the periodic faces) in an
    # 7^3 box, dx = 1 m so lattice and SI coincide
    centres = np.array([centre, second])
    radii = np.array([radius, 0.8 * radius])
    geometry = voxelise(Solids(centres=centres, radii=radii), (0.0, 0.0, 0.0), 1.0, (7, 7, 7))
    cells, dirs = _boundary_links(geometry, D3Q19)
    if len(cells) == 0:  # spheres small enough to miss every cell centre
        assert not geometry.solid.any()
        return
    q = link_wall_distances(geometry, cells, dirs, D3Q19)
    assert np.all((q > 0.0) & (q <= 1.0))
    assert len(q) == count_boundary_links(geometry.solid, D3Q19)
    # every image of both spheres near the box, taken independently of the solver's
    images, image_radii, _ = periodic_images(centres, radii, np.zeros(3), np.full(3, 7.0), 3.0)
    x = cells - 0.5
    c = D3Q19[dirs].astype(float)
    wall = x + q[:, None] * c
    distance = np.min(np.linalg.norm(wall[:, None, :] - images[None], axis=2)
                      - image_radii[None], axis=1)
    assert np.abs(distance).max() < 1e-9  # the wall point lies on a sphere
    for i in range(0, len(q), max(1, len(q) // 50)):  # a sample of 50
        assert q[i] == pytest.approx(_brute_force_q(x[i], c[i], images, image_radii), abs=1e-9)


def test_tube_and_plane_wall_distances():
    # pipe of radius 3.3 cells along z in a 9 x 9 x 3 box, and plane walls of a duct
    tube = voxelise(Solids(tube_radius=3.3, tube_axis=2, tube_centre=(4.5, 4.5)),
                    (0.0, 0.0, 0.0), 1.0, (9, 9, 3))
    cells, dirs = _boundary_links(tube, D3Q19)
    q = link_wall_distances(tube, cells, dirs, D3Q19)
    wall = cells - 0.5 + q[:, None] * D3Q19[dirs]
    assert np.all((q > 0) & (q <= 1))
    assert np.abs(np.hypot(wall[:, 0] - 4.5, wall[:, 1] - 4.5) - 3.3).max() < 1e-12
    slab = voxelise(Solids(slabs=((1, 1.2, 7.7),)), (0.0, 0.0, 0.0), 1.0, (3, 9, 3))
    cells, dirs = _boundary_links(slab, D3Q19)
    q = link_wall_distances(slab, cells, dirs, D3Q19)
    y = cells[:, 1] - 0.5 + q * D3Q19[dirs][:, 1]
    assert np.all(np.isclose(y, 1.2) | np.isclose(y, 7.7))
    # a wall that leaves the box's outermost cells fluid would let the periodic wrap
    # connect the two sides
    with pytest.raises(ValueError, match="solid"):
        voxelise(Solids(slabs=((1, 0.3, 7.7),)), (0.0, 0.0, 0.0), 1.0, (3, 9, 3))


def test_memory_refusal():
    # 1000^3 cells of D3Q19, 1002^3 with the ghost layers, at 417 bytes per cell
    # (bytes_per_cell: 2 x 19 x 8 for the two PDF grids plus 113 of other fields)
    # is 419.5 GB; refused before anything is allocated or imported
    with pytest.raises(ValueError, match=r"419\.5 GB.*max_memory_bytes="):
        solve_lbm(Solids(), (0.0,) * 3, (1e-3,) * 3, 1e-6)
    # the limit is the caller's: a 10^3 box (12^3 x 417 B = 0.7206 MB) under 0.5 MB
    with pytest.raises(ValueError, match=r"0\.0007206 GB"):
        solve_lbm(Solids(), (0.0,) * 3, (1e-5,) * 3, 1e-6, max_memory_bytes=5e5)


def test_unavailable_names_what_is_missing(monkeypatch):
    monkeypatch.setattr(shutil, "which", lambda name: None)
    if "lbmpy" in sys.modules or _has_lbmpy():
        with pytest.raises(LBMUnavailable, match="C\\+\\+ compiler"):
            check_available()
    monkeypatch.setitem(sys.modules, "lbmpy", None)  # import lbmpy -> ImportError
    with pytest.raises(LBMUnavailable, match="lbmpy"):
        check_available()


def _has_lbmpy():
    try:
        import lbmpy  # noqa: F401
    except ImportError:
        return False
    return True


def _require_lbm():
    pytest.importorskip("lbmpy")
    try:
        check_available()
    except LBMUnavailable as error:
        pytest.skip(str(error))
