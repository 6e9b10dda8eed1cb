"""The wall models that sph.solver.Simulation composes (sph.wall_models)."""

import numpy as np
import pytest

from sph.geometry import Domain, Plane
from sph.setups import plane_channel, taylor_green
from sph.wall_models import DummyWalls, MirrorWalls


def test_the_simulation_runs_the_wall_model_of_its_parameters():
    mirror = plane_channel(8)
    dummy = plane_channel(8, wall_model="dummy", dummy_velocity="interpolated")
    assert isinstance(mirror.walls, MirrorWalls) and not mirror.dummy_walls
    assert isinstance(dummy.walls, DummyWalls) and dummy.dummy_walls
    assert dummy.walls.velocity == "interpolated"


def _sorted_wall_particles(sim):
    sim.update_neighbour_lists()
    x_all = sim.walls.extend_positions(sim.state.positions)
    x_wall = x_all[sim.n_fluid:]
    order = np.lexsort(np.round(x_wall / sim.params.particle_spacing, 6).T[::-1])
    return x_wall[order], sim.walls.parent[order], sim._masses()[sim.n_fluid:][order]


def test_mirrors_and_dummies_coincide_on_a_plane_wall_aligned_with_the_lattice():
    # the first layer lies L0/2 off each wall: every dummy is the mirror of its parent,
    # carrying the same mass, and there are as many of either
    mirror = plane_channel(8)
    dummy = plane_channel(8, wall_model="dummy")
    np.testing.assert_array_equal(mirror.state.positions, dummy.state.positions)
    xm, pm, mm = _sorted_wall_particles(mirror)
    xd, pd, md = _sorted_wall_particles(dummy)
    assert xm.shape == xd.shape and xm.shape[0] > 0
    np.testing.assert_allclose(xm, xd, rtol=0, atol=1e-12 * mirror.params.particle_spacing)
    np.testing.assert_array_equal(pm, pd)
    np.testing.assert_allclose(mm, md, rtol=1e-12)


@pytest.mark.parametrize("params", [{}, {"wall_model": "dummy"},
                                    {"wall_model": "dummy", "dummy_velocity": "interpolated"}])
def test_every_wall_model_reverses_a_uniform_flow_and_copies_scalars(params):
    sim = plane_channel(8, **params)
    sim.update_neighbour_lists()
    walls = sim.walls
    uniform = np.tile([2e-4, -1e-4], (sim.n_fluid, 1))
    v_wall = walls.extend_velocity(uniform)[sim.n_fluid:]
    np.testing.assert_allclose(v_wall, np.broadcast_to(-uniform[0], v_wall.shape), rtol=1e-12)
    p = np.arange(sim.n_fluid, dtype=float)
    np.testing.assert_array_equal(walls.extend_scalar(p)[sim.n_fluid:], p[walls.parent])
    assert walls.stress(np.zeros((sim.n_fluid, 2, 2))).shape == (walls.count, 2, 2)


def test_without_solids_there_are_no_wall_particles():
    for model in ("mirror", "dummy"):
        sim = taylor_green(16, wall_model=model)
        sim.update_neighbour_lists()
        assert sim.walls.count == 0
        assert sim.walls.extend_positions(sim.state.positions).shape == sim.state.positions.shape


def test_dummy_walls_refuse_an_unknown_velocity_rule():
    domain = Domain((0.0, 0.0), (1.0, 1.0), (True, False),
                    (Plane((0.0, 0.0), (0.0, 1.0)), Plane((0.0, 1.0), (0.0, -1.0))))
    with pytest.raises(ValueError, match="velocity"):
        DummyWalls(domain, 0.1, 0, 0.15, 0.45, velocity="average")
