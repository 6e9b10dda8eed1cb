"""Tests of reference.analytic against published numbers and independent solutions."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import dblquad
from scipy.linalg import solve_banded

from reference import analytic


def test_morris_peak_velocity():
    # Morris, Fox & Zhu (1997), sec. 4.1: H = 1e-3 m, nu = 1e-6 m^2/s,
    # F = 2e-4 m/s^2 give a peak velocity of 2.5e-5 m/s
    u = analytic.poiseuille_plane_steady(0.5e-3, 1e-3, 2e-4, 1e-6)
    assert u == pytest.approx(2.5e-5, rel=1e-12)


def test_startup_series_matches_crank_nicolson():
    """The start-up series against an independent finite-difference solution.

    u_t = nu u_yy + F, u = 0 at y = 0, H, u(y, 0) = 0; Crank-Nicolson with 400
    intervals and 4000 steps: second order in both, error ~ (H/400)^2 / H^2 = 6e-6
    relative; tolerance 1e-4 of the peak velocity.
    """
    height, force, nu = 1e-3, 2e-4, 1e-6
    n, steps = 400, 4000
    t_end = 0.1 * height**2 / nu
    dy, dt = height / n, t_end / steps
    y = np.linspace(0.0, height, n + 1)
    r = nu * dt / dy**2
    m = n - 1
    banded = np.zeros((3, m))
    banded[0, 1:] = -r / 2
    banded[1, :] = 1 + r
    banded[2, :-1] = -r / 2
    u = np.zeros(m)
    for _ in range(steps):
        rhs = u * (1 - r) + dt * force
        rhs[1:] += r / 2 * u[:-1]
        rhs[:-1] += r / 2 * u[1:]
        u = solve_banded((1, 1), banded, rhs)
    series = analytic.poiseuille_plane_startup(y[1:-1], t_end, height, force, nu)
    peak = force * height**2 / (8 * nu)
    assert np.max(np.abs(series - u)) < 1e-4 * peak


@settings(max_examples=30, deadline=None)
@given(y=st.floats(0.0, 1.0), t=st.floats(0.0, 5.0))
def test_startup_series_bounded_by_steady_profile(y, t):
    # the flow accelerates monotonically from rest towards the steady profile;
    # tolerance: the series' truncation bound at t = 0, 2.0e-7 F H^2 / nu
    steady = analytic.poiseuille_plane_steady(y, 1.0, 1.0, 1.0)
    u = analytic.poiseuille_plane_startup(y, t, 1.0, 1.0, 1.0)
    assert -2.0e-7 <= u <= steady + 2.0e-7


@pytest.mark.parametrize("aspect, f_re", [(1.0, 14.22708), (0.5, 15.54806)])
def test_duct_friction_factor_shah_london(aspect, f_re):
    # Shah & London (1978), Table 42: Fanning f Re on the hydraulic diameter,
    # given to 7 significant digits; tolerance 1e-6 relative
    a, b = aspect, 1.0
    area = 4 * a * b
    hydraulic_diameter = 4 * area / (4 * (a + b))
    mean_velocity = analytic.duct_flow_rate(a, b, 1.0, 1.0) / area
    assert hydraulic_diameter**2 / (2 * mean_velocity) == pytest.approx(f_re, rel=1e-6)


def test_duct_velocity_integrates_to_flow_rate():
    # eq. 3-47 and eq. 3-48 of White are separate series: their consistency is a
    # check of both.  Tolerance: the truncation bound of the 50-term velocity
    # series, 16 a^2 G / (mu pi^3) / 100^3 = 1.3e-7 m/s, over the mean velocity
    # Q / (4 a b) = 0.057 m/s, is 2.3e-6 relative.
    a, b = 0.5, 1.0
    q, _ = dblquad(lambda z, y: float(analytic.duct_velocity(y, z, a, b, 1.0, 1.0)),
                   -a, a, -b, b, epsabs=1e-11)
    assert q == pytest.approx(analytic.duct_flow_rate(a, b, 1.0, 1.0), rel=2.3e-6)


def test_duct_velocity_square_peak_shah_london():
    # Shah & London (1978): u_max / u_mean = 2.096 for the square duct (4 digits)
    u0 = float(analytic.duct_velocity(0.0, 0.0, 1.0, 1.0, 1.0, 1.0, n_terms=400))
    assert u0 / (analytic.duct_flow_rate(1.0, 1.0, 1.0, 1.0) / 4) == pytest.approx(
        2.096, abs=5e-4)


def test_pipe_darcy_friction_factor_is_64():
    radius = 0.3
    mean_velocity = analytic.pipe_flow_rate(radius, 2.0, 0.7) / (math.pi * radius**2)
    assert 2 * 2.0 * (2 * radius)**2 / (0.7 * mean_velocity) == pytest.approx(64.0)


@pytest.mark.parametrize("c, k", [row for row in analytic.ZICK_HOMSY_SIMPLE_CUBIC
                                  if row[0] <= 0.125])
def test_sphere_series_against_zick_homsy(c, k):
    # the series is stated to hold to 0.1 % for c <= 0.125
    assert analytic.sphere_array_drag_series(c) == pytest.approx(k, rel=1e-3)


def test_sphere_series_at_the_seed_cell():
    # d / L = 0.5: c = pi/48, K = 2.8419 (docs/reference-facts.md), to its 5 digits
    assert analytic.sphere_array_drag_series(math.pi / 48) == pytest.approx(
        2.8419, abs=5e-5)


@pytest.mark.parametrize("c, f", [row for row in
                                  analytic.SANGANI_ACRIVOS_SQUARE_CYLINDERS
                                  if row[0] <= 0.1])
def test_cylinder_series_against_sangani_acrivos(c, f):
    assert analytic.cylinder_array_drag_series(c) == pytest.approx(f, rel=1e-3)


def _channel_gradient_ratio(half_width, slope, curvature):
    """-dp/dx over its leading term 3 mu Q / (2 H^3) for a slowly varying symmetric
    channel, second order in the slope (cylinder_array_drag_lubrication)."""
    return 1.0 + 1.4 * slope**2 - half_width * curvature / 10.0


@pytest.mark.parametrize("alpha", [0.05, 0.1, 0.2])
def test_slowly_varying_channel_against_creeping_wedge_flow(alpha):
    """The 7/5 H'^2 term against the exact Stokes flow from a line source in a wedge
    of half-angle alpha, psi = (Q/2)(sin 2t - 2t cos 2a) / (sin 2a - 2a cos 2a),
    whose centreline gradient is -dp/dr = 4 mu Q / (r^3 (sin 2a - 2a cos 2a))
    (from that stream function).  With H = r tan(alpha) the two agree to
    O(alpha^4) (53/175 alpha^4, derived); an error d in the 7/5 would show as
    d alpha^2.  Bound: alpha^4."""
    exact = 4.0 / (math.sin(2 * alpha) - 2 * alpha * math.cos(2 * alpha))  # r = mu = Q = 1
    half_width = math.tan(alpha)
    model = 1.5 / half_width**3 * _channel_gradient_ratio(half_width, math.tan(alpha), 0.0)
    assert abs(exact / model - 1.0) < alpha**4


def test_cylinder_lubrication_correction_is_the_expansion_of_the_gap_integral():
    """The 11/40 (g/a) of the asymptote is the first-order term of the second-order
    lubrication integral over the exact circular gap, evaluated by quadrature.

    a = 1, g = 1e-3: (F_quadrature / F_leading - 1) / g must be 11/40 up to the
    O(g) remainder (1e-3 relative; measured 1.5e-4) and the part |x| > a/2 left
    out of the integral, O(g^(5/2)) relative; bound 1e-2 relative.
    """
    from scipy.integrate import quad
    gap = 1e-3
    period = 2.0 + gap

    def integrand(x):
        root = math.sqrt(1.0 - x * x)
        half_width = period / 2.0 - root
        return 1.5 / half_width**3 * _channel_gradient_ratio(half_width, x / root,
                                                             1.0 / root**3)

    split = 10.0 * math.sqrt(gap)  # the gap region is |x| ~ sqrt(a g)
    resistance = 2.0 * (quad(integrand, 0.0, split, limit=200, epsrel=1e-13)[0]
                        + quad(integrand, split, 0.5, limit=200, epsrel=1e-13)[0])
    drag = period**2 * resistance  # F / (mu U) = L^2 Delta p / (mu Q)
    leading = 4.5 * math.pi * period**2 * gap**-2.5
    assert (drag / leading - 1.0) / gap == pytest.approx(11.0 / 40.0, rel=1e-2)
    # and the function is that asymptote: (9 pi / 2) (a/L)^(1/2) (g/L)^(-5/2) (...)
    c = math.pi / period**2
    assert analytic.cylinder_array_drag_lubrication(c) == pytest.approx(
        leading * (1.0 + 11.0 / 40.0 * gap), rel=1e-12)


def test_sangani_acrivos_last_entry_is_inconsistent_with_lubrication():
    """The table's c = 0.75 entry against the asymptote's O((g/a)^2) remainder:
    the c = 0.70 entry gives a remainder coefficient of -0.19, the c = 0.75 entry
    -4.6, at a smaller gap where the coefficient should approach a constant.
    Asserted: more than 10 times (the documented reason why 0.75 is not used as
    a reference, see SANGANI_ACRIVOS_SQUARE_CYLINDERS)."""
    def coefficient(c):
        a = math.sqrt(c / math.pi)
        ratio = (analytic.cylinder_array_drag_sangani_acrivos(c)
                 / analytic.cylinder_array_drag_lubrication(c))
        return (ratio - 1.0) / ((1.0 - 2.0 * a) / a) ** 2
    assert coefficient(0.70) == pytest.approx(-0.19, abs=0.01)
    assert abs(coefficient(0.75)) > 10.0 * abs(coefficient(0.70))


def test_tables_are_returned_exactly_and_interpolated_monotonically():
    for table, function in [
            (analytic.ZICK_HOMSY_SIMPLE_CUBIC, analytic.sphere_array_drag_zick_homsy),
            (analytic.SANGANI_ACRIVOS_SQUARE_CYLINDERS,
             analytic.cylinder_array_drag_sangani_acrivos)]:
        for c, value in table:
            assert function(c) == value
        c = np.linspace(table[0][0], table[-1][0], 200)
        assert np.all(np.diff([function(x) for x in c]) > 0)


def test_zick_homsy_interpolant_follows_series_when_dilute():
    # between 0.027 and 0.125 the series is good to 0.1 %, so is the interpolant
    for c in np.linspace(0.03, 0.12, 10):
        assert analytic.sphere_array_drag_zick_homsy(c) == pytest.approx(
            analytic.sphere_array_drag_series(c), rel=1e-3)


def test_permeability_darcy_consistency():
    # k = mu U / G with U from K = G L^3 / (6 pi mu a U)
    c, length, mu, g = math.pi / 48, 200e-6, 1e-3, 1e4
    radius = length * (3 * c / (4 * math.pi)) ** (1 / 3)
    k_drag = 2.8419
    u = g * length**3 / (6 * math.pi * mu * radius * k_drag)
    assert analytic.permeability_from_sphere_drag(k_drag, radius, c) == pytest.approx(
        mu * u / g, rel=1e-12)


@pytest.mark.parametrize("call, name", [
    (lambda: analytic.sphere_array_drag_series(0.6), "solid_fraction"),
    (lambda: analytic.sphere_array_drag_series(0.0), "solid_fraction"),
    (lambda: analytic.sphere_array_drag_zick_homsy(0.01), "solid_fraction"),
    (lambda: analytic.cylinder_array_drag_series(0.8), "solid_fraction"),
    (lambda: analytic.cylinder_array_drag_sangani_acrivos(0.76), "solid_fraction"),
    (lambda: analytic.poiseuille_plane_steady(0.5, 1.0, 1.0, 0.0),
     "kinematic_viscosity"),
    (lambda: analytic.poiseuille_plane_steady(1.5, 1.0, 1.0, 1.0), "y"),
    (lambda: analytic.poiseuille_plane_startup(0.5, -1.0, 1.0, 1.0, 1.0), "t"),
    (lambda: analytic.duct_flow_rate(1.0, 1.0, 1.0, -1.0), "viscosity"),
    (lambda: analytic.duct_flow_rate(1.0, 0.0, 1.0, 1.0), "half_width_z"),
    (lambda: analytic.duct_velocity(2.0, 0.0, 1.0, 1.0, 1.0, 1.0), "(y, z)"),
    (lambda: analytic.pipe_flow_rate(-1.0, 1.0, 1.0), "radius"),
    (lambda: analytic.poiseuille_plane_startup(0.5, 1.0, 1.0, 1.0, 1.0, n_terms=0),
     "n_terms"),
])
def test_bad_input_names_the_parameter(call, name):
    with pytest.raises(ValueError, match=name.replace("(", r"\(").replace(")", r"\)")):
        call()
