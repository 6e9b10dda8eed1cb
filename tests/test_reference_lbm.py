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
from reference.lbm.geometry import count_boundary_links, link_wall_distances, periodic_images, voxelise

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


def test_memory_refusal_counts_the_anderson_history_once_the_fluid_is_known(lbm_available):
    from reference.lbm import anderson_bytes_per_fluid_cell

    # a 20^3 box, all fluid: the lattice (22^3 x 417 B = 4.44 MB) fits under 10 MB, the
    # lattice and eight strides of history (8000 x 1688 B = 13.5 MB more) do not
    assert anderson_bytes_per_fluid_cell(3, 8) == 1688
    # the adapter estimates before lbmpy is imported, with the solver's numbers at the memory
    # a packed tube's mixing keeps
    from reference.lbm import bytes_per_cell
    from reference.lbm.cases import PACKED_TUBE_ANDERSON_MEMORY
    from validation.adapters import lbm as adapter

    assert adapter.ANDERSON_BYTES_PER_FLUID_CELL_3D == anderson_bytes_per_fluid_cell(3, PACKED_TUBE_ANDERSON_MEMORY)
    assert adapter.BYTES_PER_CELL_3D == bytes_per_cell(3)
    with pytest.raises(ValueError, match=r"Anderson history of its 8000 fluid cells.*0\.01794 GB"):
        solve_lbm(Solids(), (0.0,) * 3, (1e-3,) * 3, 5e-5, wall="bounce-back", steady_solver="anderson",
                  max_memory_bytes=1e7)


def test_unavailable_names_what_is_missing(monkeypatch):
    monkeypatch.setattr(shutil, "which", lambda name: None)
    if _has_lbmpy():  # the compiler check comes after the import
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




# ---- the solver (lbmpy).  fixed_loop_sizes=False: one compiled kernel per dimension
# serves every box of this file (two C++ compiles when pystencils' cache is cold).
FREE = dict(fixed_loop_sizes=False)
HEIGHT = 100e-6  # channel height, m
C_SEED = math.pi / 48  # the seed's sphere cell, d / L = 1/2
K_ZICK_HOMSY = 2.8419


def test_plane_channel_half_way_walls_are_exact_at_the_nodes(lbm_available):
    from reference.lbm import lbm_plane_channel

    n = 8
    result = lbm_plane_channel(HEIGHT, n, wall="bounce-back", tolerance=1e-8, **FREE)
    lbm = result.lbm
    dx = lbm.voxel_size
    y = lbm.lower[1] + (np.arange(lbm.shape[1]) + 0.5) * dx
    fluid = (y > 0) & (y < HEIGHT)
    exact = 1.0 / (2 * 1e-3) * y[fluid] * (HEIGHT - y[fluid])  # f / (2 mu) y (H - y)
    u = lbm.velocity[0, fluid, 0]
    # TRT with Lambda = 3/16 puts the bounce-back wall exactly half-way (Ginzburg &
    # d'Humieres 2003): the nodes are exact up to the steady-state tolerance.  (Before
    # the velocity was computed from the PDFs, lbmpy's getter gave +0.5 % here.)
    assert np.abs(u / exact - 1.0).max() < 1e-6
    # the flow rate is a midpoint sum of the exact nodal parabola: Q_h / Q - 1 = 1/(2 n^2)
    assert result.flow_rate_error == pytest.approx(1.0 / (2 * n * n), rel=1e-5)
    assert lbm.velocity[0, ~fluid].max() == 0.0
    assert abs(lbm.mass_drift) < 1e-12  # bounce-back conserves mass exactly
    assert lbm.max_lattice_velocity < 0.1 and lbm.reynolds_number < 0.06


def test_plane_channel_interpolated_wall_is_second_order(lbm_available):
    from reference.lbm import lbm_plane_channel

    # walls 0.3 cells off the half-way position, linear Bouzidi: flow-rate errors
    # measured 9.31e-2, 2.12e-2, 5.03e-3, 1.22e-3 at n = 4, 8, 16, 32 (observed orders
    # 2.14, 2.07, 2.04).  A wrong q (e.g. 1 - q) moves the wall by O(h): order ~1.
    errors = [lbm_plane_channel(HEIGHT, n, wall="bouzidi", wall_offset=0.3, **FREE)
              .flow_rate_error for n in (8, 16)]
    order = math.log2(errors[0] / errors[1])
    assert 1.8 < order < 2.3, (errors, order)


def test_sphere_array_drag(lbm_available):
    from reference.lbm import lbm_sphere_array

    result = lbm_sphere_array(C_SEED, 8, **FREE)
    error = result.drag / K_ZICK_HOMSY - 1.0
    # Bouzidi (the default), measured -1.72 / -1.12 / -0.53 / -0.32 % at d = 8 / 12 /
    # 16 / 24 (monotone from below, order ~1.7-1.8).  At d = 8: the measured value to
    # 1e-4 (the steady tolerance is 1e-6 per check) and, physically, below Zick & Homsy
    # by less than 2.5 %.  (Half-way bounce-back is +4.08 % here; the velocity getter
    # bug and Re ~ 1 each moved K by a few tenths of a per cent.)
    assert error == pytest.approx(-0.01724, abs=1e-4)
    assert -0.025 < error < 0.0, error
    assert result.voxels_per_diameter == pytest.approx(8.0)
    lbm = result.lbm
    # interpolated walls do not conserve mass exactly: measured -7.4e-9 over the run
    assert abs(lbm.mass_drift) < 1e-6
    # Darcy: k = mu U / f, U the mean axial velocity over the whole cell
    assert lbm.velocity[..., 0].mean() == pytest.approx(lbm.superficial_velocity, rel=1e-12)
    assert lbm.permeability == pytest.approx(1e-3 * lbm.superficial_velocity / 1.0, rel=1e-12)



def test_lattice_offsets_are_reproducible_and_refuse_a_count_below_one():
    from reference.lbm import lattice_offsets

    assert (lattice_offsets(5, 3, seed=2) == lattice_offsets(5, 3, seed=2)).all()
    assert not (lattice_offsets(5, 3, seed=2) == lattice_offsets(5, 3, seed=3)).all()
    with pytest.raises(ValueError, match="positions"):
        lattice_offsets(0, 3)


def test_array_drag_averaged_over_lattice_positions(lbm_available):
    from reference.lbm import lattice_offsets, lbm_cylinder_array

    centred = lbm_cylinder_array(0.2, 8, **FREE)
    assert centred.drag_positions == (centred.drag,) and centred.drag_standard_error == 0.0
    shifted = lbm_cylinder_array(0.2, 8, positions=3, position_seed=4, **FREE)
    drags = np.array(shifted.drag_positions)
    assert (shifted.offsets == lattice_offsets(3, 2, seed=4)).all()
    assert shifted.drag == pytest.approx(drags.mean(), rel=1e-14)
    assert shifted.drag_standard_error == pytest.approx(drags.std(ddof=1) / math.sqrt(3), rel=1e-12)
    # the mean's permeability and superficial velocity are the mean drag's (F / (mu U) = L^2 / k)
    assert shifted.cell_length**2 / shifted.permeability == pytest.approx(shifted.drag, rel=1e-12)
    assert shifted.superficial_velocity == pytest.approx(shifted.permeability / 1e-3, rel=1e-12)
    # the place of the solid on the lattice moves the drag: the scatter the mean removes
    assert drags.max() - drags.min() > 1e-4 * drags.mean()


def test_relaxation_rate_independence(lbm_available):
    from reference.lbm import lbm_sphere_array

    def k(wall, omega):
        return lbm_sphere_array(C_SEED, 8, wall=wall, omega_even=omega, tolerance=1e-7,
                                **FREE).permeability

    # TRT with Lambda = 3/16 and half-way bounce-back: the steady solution depends on
    # Lambda only; measured 1.6e-9 between omega = 1 and 0.7 (and 1.3e-8 at 1.4)
    assert k("bounce-back", 0.7) / k("bounce-back", 1.0) - 1.0 == pytest.approx(0, abs=1e-6)
    # the interpolated wall is not: K changed by -1.28 % (0.7 vs 1.0) at d = 8 and by
    # -0.80 % at d = 12, so k by +1.30 % and +0.80 %.  Pinned loosely so that a wall
    # that silently fell back to bounce-back (q ignored) fails here.
    change = k("bouzidi", 0.7) / k("bouzidi", 1.0) - 1.0
    assert 0.005 < change < 0.02, change


def test_not_steady_and_vtk(lbm_available, tmp_path):
    import meshio

    from reference.lbm import LBMNotSteady, lbm_plane_channel

    # the box and wall of the half-way test above: its kernels are compiled already
    with pytest.raises(LBMNotSteady, match="raise max_steps"):
        lbm_plane_channel(HEIGHT, 8, wall="bounce-back", max_steps=100, **FREE)
    result = lbm_plane_channel(HEIGHT, 8, wall="bounce-back", **FREE)
    path = tmp_path / "channel.vtu"
    result.lbm.write_vtk(str(path))
    mesh = meshio.read(path)
    velocity = mesh.cell_data["velocity"][0]
    assert velocity.shape == (np.prod(result.lbm.shape), 3)
    assert velocity[:, 0].max() == pytest.approx(result.lbm.velocity[..., 0].max())
    assert mesh.cell_data["solid"][0].sum() == result.lbm.solid.sum()


def test_pipe_and_duct_flow_rates(lbm_available):
    from reference.lbm import lbm_duct, lbm_pipe

    # Bouzidi walls from exact ray-cylinder / ray-plane distances; measured flow-rate
    # errors: pipe +0.82 % (10 voxels across) and +0.14 % (20), square duct +0.92 % (10)
    # and +0.24 % (20; a = b / 2: +0.96 % at 8 across the short side, +0.24 % at 16).
    # Checked at the coarse ends, to the measured value (steady tolerance 1e-6, so
    # 1e-4 is generous) and so within 1 %.  Both boxes are 2 x 12 x 12, so they share
    # one compiled boundary kernel.
    pipe = lbm_pipe(50e-6, 10, **FREE)
    assert pipe.flow_rate_error == pytest.approx(0.008219, abs=1e-4)
    duct = lbm_duct(25e-6, 25e-6, 10, **FREE)
    assert duct.flow_rate_error == pytest.approx(0.009233, abs=1e-4)
    assert pipe.lbm.shape == duct.lbm.shape == (2, 12, 12)


def test_packed_tube_axis_and_porosity(lbm_available):
    from reference.lbm import lbm_packed_tube

    # one sphere of radius R/2 on the axis (z, at x = y = 0, as reference.bed) of a
    # periodic tube slice L = 2R, 6 voxels per sphere diameter
    radius, length = 50e-6, 100e-6
    result = lbm_packed_tube(radius, length, [[0.0, 0.0, 0.5 * length]], [0.5 * radius],
                             6, **FREE)
    exact_porosity = 1.0 - (4.0 / 3.0 * math.pi * (0.5 * radius) ** 3) / (math.pi * radius**2 * length)
    # voxel porosity of the tube cells: measured 0.8988 against 0.9167 exact (the
    # staircases of the sphere, 3 cells in radius, and of the tube, 6); a sphere off
    # the axis (wrong convention) would lie partly or wholly outside the tube, raising
    # the porosity of the tube cells towards 1
    assert result.voxel_porosity == pytest.approx(exact_porosity, abs=0.03)
    assert result.lbm.flow_axis == 2
    # a sphere in the tube can only lower the permeability below Hagen-Poiseuille's
    # R^2 / 8 (whose voxel error at 12 voxels across is ~1 %, the pipe test above);
    # measured 0.245 R^2 / 8
    assert 0.0 < result.permeability < 0.5 * radius**2 / 8.0
    assert abs(result.lbm.velocity[..., :2]).max() > 0  # flow goes around the sphere


def test_packed_tube_mean_over_lattice_positions(lbm_available):
    from reference.lbm import lattice_offsets, lbm_packed_tube

    # the tube of the test above, off-axis sphere so that no shift is a symmetry of it
    radius, length = 50e-6, 100e-6
    centre, sphere = [[0.2 * radius, -0.1 * radius, 0.5 * length]], [0.5 * radius]
    one = lbm_packed_tube(radius, length, centre, sphere, 6, **FREE)
    three = lbm_packed_tube(radius, length, centre, sphere, 6, positions=3, position_seed=2, **FREE)
    # one position is the box centred on the axis, as before positions existed
    assert one.lbm.lower[2] == 0.0 and one.lbm.lower[0] == one.lbm.lower[1] < -radius
    assert one.permeability_positions == (one.permeability,) and one.permeability_standard_error == 0.0
    k = np.array(three.permeability_positions)
    assert k.size == 3 and np.allclose(three.offsets, lattice_offsets(3, 3, seed=2))
    assert three.permeability == pytest.approx(k.mean(), rel=1e-15)
    assert three.permeability_standard_error == pytest.approx(k.std(ddof=1) / math.sqrt(3), rel=1e-12)
    assert three.voxel_porosity == pytest.approx(np.mean(three.voxel_porosity_positions), rel=1e-15)
    # the last run is the last position's: its lattice moved by that offset (d_p = R = L / 2,
    # so dx = L / 12)
    dx = length / 12
    assert three.lbm.lower[2] == pytest.approx(-three.offsets[-1][2] * dx, rel=1e-12)
    # the places give different voxelisations, hence different k; each within the scatter
    # the voxelisation allows at 6 voxels per d_p (the staircases of the test above: 2 %
    # of voxel porosity, k to a few times that)
    assert k.std() > 0 and len(set(three.voxel_porosity_positions)) == 3
    assert np.all(np.abs(k / one.permeability - 1.0) < 0.2)


def test_an_lbm_run_leaves_the_process_floating_point_alone():
    # pystencils' default -Ofast links crtfastmath.o, which sets flush-to-zero for the whole
    # process (reference.lbm.kernels.compile_without_fast_math); a subnormal must survive
    pytest.importorskip("lbmpy")
    from reference.lbm import lbm_plane_channel

    lbm_plane_channel(1e-3, 4)
    tiny = np.array([1e-310])
    assert (tiny * 1.0)[0] == 1e-310 and np.nextafter(0.0, 1.0) > 0.0


@pytest.mark.slow
def test_packed_bed_permeability_barely_depends_on_the_relaxation_rate(lbm_available):
    from pathlib import Path

    from reference.lbm import lbm_packed_tube
    from reference.lbm.cases import packed_tube_relaxation_rate
    from validation.beds.packing import packing_from_csv

    # the example bed's spheres (D/dp = 5.2), 8 voxels per d_p, half-way walls: at omega = 1
    # and at the beds' default (~1.5).  A bed carries a period-2 mode; the k of one step
    # moved by 0.19-0.58 % between omega 1 and 1.5, the mean of two successive steps (what
    # solve_lbm measures) by 6e-7 at steady state (docs/2026-12-17-lbm.md, "A period-2
    # mode": 2.146706 / 2.146707e-12 m^2).  Bound: twice the steady tolerance (1e-6) of each
    # run plus that 6e-7, rounded up to 5e-6; the one-step value fails it by 400 times.
    packing = packing_from_csv(Path(__file__).parent.parent / "examples" / "bed-dp5.2.csv")

    def run(omega):
        # time-stepped: the rule is about the steps of time stepping, and the period-2 mode
        # (which Anderson mixing removes) is what this test reads
        return lbm_packed_tube(0.5 * packing.tube_diameter, packing.length, packing.centres, packing.radii, 8,
                               wall="bounce-back", omega_even=omega, steady_solver="time-stepping", **FREE).lbm

    dp = packing.mean_particle_diameter
    voxels = dp / (packing.length / round(8 * packing.length / dp))  # 18 cells along the slice: 7.91
    fast, plain = run(None), run(1.0)
    default = packed_tube_relaxation_rate(packing.d_ratio, voxels)
    assert fast.omega_even == pytest.approx(default, rel=1e-12) and fast.omega_even > 1.4
    change = fast.permeability / plain.permeability - 1.0
    assert abs(change) < 5e-6, change
    # and the point of the rule: fewer steps
    assert fast.steps < 0.5 * plain.steps, (fast.steps, plain.steps)


def test_a_given_lattice_force_sets_the_lattice_velocity(lbm_available):
    from reference.lbm import lbm_plane_channel

    # plane Poiseuille flow is exact for the lattice at any Re (the u^2 terms vanish in a
    # parallel flow): k is the same at the chosen force and at 20 times it, and the
    # lattice speed is the parabola g y (H - y) / (2 nu) at the nodes next to the middle,
    # y = H/2 -+ 1/2: g (H^2 - 1) / (8 nu) in lattice units (H = 8 cells)
    chosen = lbm_plane_channel(HEIGHT, 8, wall="bounce-back", **FREE).lbm
    force = 20.0 * chosen.lattice_force
    given = lbm_plane_channel(HEIGHT, 8, wall="bounce-back", lattice_force=force, **FREE).lbm
    assert given.lattice_force == force
    assert given.permeability == pytest.approx(chosen.permeability, rel=1e-5)
    assert given.max_lattice_velocity == pytest.approx(force * (8**2 - 1) / (8 * given.lattice_viscosity), rel=1e-5)
    with pytest.raises(ValueError, match="lattice_force"):
        lbm_plane_channel(HEIGHT, 8, lattice_force=0.0, **FREE)
