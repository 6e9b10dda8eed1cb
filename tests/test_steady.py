"""The accelerated steady state of fixed-particle runs (sph.steady) against time stepping."""

import numpy as np
import pytest

import sph.setups
from sph.steady import steady_state

# Each time-stepped run below stops when U changes by less than this per window, with the
# geometric extrapolation of the rest of the approach inside it too (sph.Simulation.run).
TIME_STEPPING_TOLERANCE = 1e-4


def _channel(**params):
    return sph.setups.plane_channel(12, fixed_particles=True, wall_model="dummy", **params)


def test_anderson_reaches_the_time_stepped_steady_state():
    """Same fixed point: the superficial velocities agree to the time stepping's own
    stopping tolerance plus the accelerated solve's (DEFAULT_RTOL = 1e-4 on the step
    residual), in over ten times fewer steps."""
    accelerated = steady_state(_channel(), progress=False)
    stepped = _channel().run(end_time=5.0, steady_tolerance=TIME_STEPPING_TOLERANCE, steady_window=0.05,
                             progress=False)
    assert accelerated.steady and stepped.steady
    u_accelerated, u_stepped = accelerated.superficial_velocity[0], stepped.superficial_velocity[0]
    assert abs(u_accelerated / u_stepped - 1.0) < 2 * TIME_STEPPING_TOLERANCE
    assert accelerated.steps < stepped.steps / 10


def test_an_unconverged_solve_says_so():
    """Three steps cannot reach the channel's profile: the solve must stop at its cap and
    report not steady, with the residual it stopped at."""
    short = steady_state(_channel(), max_steps=3, progress=False)
    assert short.steps == 3
    assert not short.steady
    assert short.fixed_point_residual > 1e-4
    full = steady_state(_channel(), progress=False)
    assert full.steady and full.fixed_point_residual < 1e-4


def test_a_fixed_particle_step_is_affine_in_the_velocity():
    """What the acceleration relies on: step(a v1 + b v2) = a step(v1) + b step(v2) unforced,
    here with a pressure solve that does work (a sphere in a periodic cell), to the PPE's
    relative tolerance (1e-8) times the condition of the map (checked at 1e-6)."""
    sim = sph.setups.sphere_in_periodic_cell(12, fixed_particles=True, wall_model="dummy")
    sim.prepare()
    rng = np.random.default_rng(3)
    shape = sim.state.velocities.shape
    v1, v2 = rng.normal(size=shape) * 1e-5, rng.normal(size=shape) * 1e-5
    before = sim.state.velocities.copy()

    def step(v):
        return sim.step_from(v, np.zeros(sim.dim))[0].velocities

    combined = step(2.0 * v1 - 0.5 * v2)
    separate = 2.0 * step(v1) - 0.5 * step(v2)
    assert np.linalg.norm(combined - separate) < 1e-6 * np.linalg.norm(separate)
    assert np.array_equal(sim.state.velocities, before)  # keep=False leaves the run alone


def test_steady_state_refuses_a_run_that_is_not_linear():
    with pytest.raises(ValueError, match="fixed_particles"):
        steady_state(sph.setups.plane_channel(12), progress=False)
    with pytest.raises(ValueError, match="zero_mean"):
        steady_state(_channel(pressure_gauge="non_negative"), progress=False)
    with pytest.raises(ValueError, match="rtol"):
        steady_state(_channel(), rtol=1.5, progress=False)
    with pytest.raises(ValueError, match="max_steps"):
        steady_state(_channel(), max_steps=1, progress=False)
