"""Taylor-Green vortex (2D, periodic, Re = 100): kinetic energy against exp(-16 pi^2 t / Re).

docs/targets.md asks for the energy decay up to t = 2, stable (PySPH 1.0b2's ISPH without shifting
blew up at t = 0.65, nx = 50). Measured (KE over the exact decay at t = 0.5 / 1 / 2, see
SPHParameters.pressure_gradient):

* the seed's symmetric gradient (eq 16) with a non-negative pressure and shifting A = 2:
  nx = 25 0.81/0.78/0.79, nx = 50 0.83/0.76/0.65, an error that grows with resolution; the
  particles clump near the stagnation points (summation-density std 0.6 at t = 1, nx = 50)
  and the energy jumps once near t = 1.3. With the zero-mean pressure it blows up near 1.2.
* the difference gradient with shifting A = 6: nx = 25 0.877/0.849/0.861, nx = 50
  0.919/0.895/0.911, nx = 100 0.983/0.979/0.990, the energy decreasing at every step. The
  background pressure of the symmetric form damps the flow and A = 2 is too weak to keep
  the lattice from clumping; the two together are the growing error. Pairs of particles
  still close to under 0.1 L0 near the stagnation points (1 % of them at nx = 50, t = 0.6).
* the same with Lind et al.'s anti-clumping weight in the shifting, R = 0.2 (what these
  tests run; SPHParameters.shifting_anti_clumping): nx = 25 0.894/0.869/0.885, nx = 50
  0.951/0.945/0.952, nx = 100 0.991/0.990/1.000; the closest 1 % of pairs stay beyond
  0.6 L0 after t = 0.6. What is left at nx = 25-50 depends mostly on dt (R = 0, halving
  dt: nx = 25 0.93/0.92/0.95, nx = 50 0.94/0.93/0.95): the projection removes
  (dt^2/2) |grad P/rho|^2 per step (energy budget measured per stage of the step).
"""

import math

import numpy as np
import pytest

from sph.setups import taylor_green, taylor_green_decay_rate

TIMES = (0.5, 1.0, 2.0)
# the configuration measured above
ACCURATE = dict(shifting=True, shifting_coefficient=6.0, shifting_anti_clumping=0.2,
                pressure_gradient="difference")
# measured KE / exact at TIMES (see the module docstring), and the lower bounds asserted:
# 0.02 below the lowest value, twenty times the spread measured between 1 and 2 numba
# threads (0.001 at nx = 50: the particle motion depends on the summation order)
MEASURED = {25: (0.894, 0.869, 0.885), 50: (0.951, 0.945, 0.952)}
LOWER = {25: 0.849, 50: 0.925}


def test_decay_rate_of_the_reference():
    # exp(-16 pi^2 t / Re) for the kinetic energy: twice the velocity rate
    assert 2 * taylor_green_decay_rate(100.0) == pytest.approx(-16 * math.pi ** 2 / 100)


@pytest.fixture(scope="module")
def runs():
    out = {}
    for nx in MEASURED:
        sim = taylor_green(nx, 100.0, **ACCURATE)
        ke0 = sim.kinetic_energy()
        result = sim.run(end_time=2.0, record_every=1, progress=False)
        assert result.state.time == pytest.approx(2.0, abs=sim.dt)
        t = np.asarray(result.history.time)
        ke = np.asarray(result.history.kinetic_energy) / ke0
        out[nx] = (t, ke, ke / np.exp(2 * taylor_green_decay_rate(100.0) * t))
    return out


@pytest.mark.parametrize("nx", sorted(MEASURED))
def test_energy_follows_the_exact_decay_to_t2(runs, nx):
    t, ke, ratio = runs[nx]
    assert np.all(np.isfinite(ke))
    # stable: the energy falls at every step, no burst
    assert np.all(np.diff(ke) < 0)
    at = np.interp(TIMES, t, ratio)
    # below the exact decay (the scheme is dissipative), and not more than MEASURED allows
    assert np.all(at < 1.0)
    assert np.all(at > LOWER[nx]), at


def test_energy_error_falls_with_resolution(runs):
    err = {nx: 1.0 - np.interp(TIMES, runs[nx][0], runs[nx][2]) for nx in MEASURED}
    # measured err(50) / err(25) = 0.46 / 0.42 / 0.42 at t = 0.5 / 1 / 2 (first order would
    # be 0.5; the bound leaves the thread spread above, 0.001 on each error)
    assert np.all(err[50] < 0.55 * err[25]), (err[25], err[50])
