"""Start-up plane Poiseuille (Morris, Fox & Zhu 1997) with the ISPH solver, 2D and 3D.

The reference is the series solution of docs/reference-facts.md, written out here rather than
taken from reference.analytic so that sph/ is tested on its own.
"""

import numpy as np

from sph.setups import plane_channel

HEIGHT = 1e-3
FORCE = 1e-4  # body acceleration [m/s^2]
NU = 1e-6
PEAK = FORCE * HEIGHT ** 2 / (8 * NU)


def startup_series(y, t, n_terms=200):
    u = FORCE / (2 * NU) * y * (HEIGHT - y)
    for n in range(n_terms):
        k = 2 * n + 1
        u -= (4 * FORCE * HEIGHT ** 2 / (NU * np.pi ** 3 * k ** 3) * np.sin(k * np.pi * y / HEIGHT)
              * np.exp(-k ** 2 * np.pi ** 2 * NU * t / HEIGHT ** 2))
    return u


def max_errors(n_across, times, dim):
    sim = plane_channel(n_across, HEIGHT, FORCE, dim=dim)
    errors = []
    for t in times:
        sim.run(end_time=t, progress=False)
        s = sim.state
        exact = startup_series(s.positions[:, 1], s.time)
        errors.append(np.abs(s.velocities[:, 0] - exact).max() / PEAK)
    return np.array(errors), sim


def test_series_is_the_steady_parabola_at_long_times():
    y = np.linspace(0, HEIGHT, 11)
    np.testing.assert_allclose(startup_series(y, 1e3), FORCE / (2 * NU) * y * (HEIGHT - y),
                               atol=1e-12)


def test_2d_startup_error_falls_with_resolution():
    times = [0.02, 0.05, 0.1, 0.3]  # the slowest mode decays on H^2/(pi^2 nu) = 0.1 s
    errors = np.array([max_errors(n, times, 2)[0] for n in (10, 20, 40)])
    # at every time the finer run is closer to the series
    assert np.all(errors[1] < errors[0]) and np.all(errors[2] < errors[1]), errors
    # first-order or better between the two coarse runs (measured: about 1.7)
    order = np.log2(errors[0] / errors[1])
    assert np.all(order > 1.0), order
    # measured at n = 40: below 0.6 % of the peak velocity at every time
    assert errors[2].max() < 0.01, errors[2]


def test_3d_startup_error_falls_with_resolution():
    times = [0.02, 0.05, 0.1]
    errors = np.array([max_errors(n, times, 3)[0] for n in (6, 12)])
    assert np.all(errors[1] < errors[0]), errors


def test_particles_stay_in_their_layers():
    _, sim = max_errors(10, [0.1], 2)
    # a plane Poiseuille flow has no transverse motion: drift is a defect of the walls
    assert np.abs(sim.state.velocities[:, 1]).max() < 1e-3 * PEAK
