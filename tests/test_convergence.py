"""Tests of validation.convergence on manufactured sequences and Celik et al. (2008)."""

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from validation.convergence import (
    NotMonotonicError,
    classify_convergence,
    convergence_study,
    fit_order_loglog,
    grid_convergence_index,
    least_squares_uncertainty,
    observed_order,
    richardson_extrapolate,
    spacing_from_counts,
)

# Celik et al. (2008), J. Fluids Eng. 130, 078001, Table 1, first column:
# 2D grids of 18000, 8000 and 4500 cells, phi = reattachment length.
CELIK_COUNTS = (18000, 8000, 4500)
CELIK_VALUES = (6.063, 5.972, 5.863)


def manufactured(h, exact, coefficient, order):
    return [exact + coefficient * x**order for x in h]


# ------------------------------------------------ Celik et al. worked example


def test_celik_table1_refinement_ratios():
    h = spacing_from_counts(CELIK_COUNTS, dimension=2)
    # Table 1 gives r21 = 1.5 and r32 = 1.333 (three decimals).
    assert h[1] / h[0] == pytest.approx(1.5, rel=1e-12)
    assert h[2] / h[1] == pytest.approx(1.333, abs=5e-4)


def test_celik_table1_order_extrapolation_and_gci():
    h = spacing_from_counts(CELIK_COUNTS, dimension=2)
    study = convergence_study(h, CELIK_VALUES)
    # Published: p = 1.53, phi_ext = 6.1685, GCI_fine = 2.2 %; the tolerances are
    # half a unit in the last published digit.
    assert study.convergence_type == "monotonic"
    assert study.observed_order == pytest.approx(1.53, abs=0.005)
    assert study.extrapolated == pytest.approx(6.1685, abs=5e-5)
    assert study.gci_fine == pytest.approx(0.022, abs=5e-4)
    assert observed_order(h, CELIK_VALUES) == study.observed_order
    assert grid_convergence_index(h, CELIK_VALUES) == pytest.approx(study.gci_fine, rel=1e-12)
    # Approximate relative error e_a21 = 1.5 % and extrapolated error e_ext21 = 1.7 %.
    assert abs((CELIK_VALUES[0] - CELIK_VALUES[1]) / CELIK_VALUES[0]) == pytest.approx(0.015, abs=5e-4)
    assert abs((study.extrapolated - CELIK_VALUES[0]) / study.extrapolated) == pytest.approx(0.017, abs=5e-4)


# ------------------------------------------------- manufactured sequences


@settings(max_examples=200, deadline=None)
@given(
    order=st.floats(0.5, 4.0),
    exact=st.floats(-10.0, 10.0),
    coefficient=st.floats(0.1, 10.0),
    sign=st.sampled_from([-1.0, 1.0]),
    h1=st.floats(0.01, 0.2),
    r21=st.floats(1.2, 3.0),
    r32=st.floats(1.2, 3.0),
)
def test_manufactured_sequence_recovers_order_and_limit(order, exact, coefficient, sign, h1, r21, r32):
    h = [h1, h1 * r21, h1 * r21 * r32]
    f = manufactured(h, exact, sign * coefficient, order)
    spread = abs(f[1] - f[0])
    # Keep the differences well above round-off of the values themselves, which
    # bounds what any method can recover: relative error ~ 1e-16 |f| / |f2 - f1|.
    assume(spread > 1e-7 * max(1.0, abs(exact)))
    tolerance = 1e-6 * max(1.0, abs(exact))
    p = observed_order(h, f)
    assert p == pytest.approx(order, rel=1e-6)
    assert richardson_extrapolate(h, f, p) == pytest.approx(exact, abs=tolerance)
    study = convergence_study(h, f, reference=exact)
    assert study.observed_order == pytest.approx(order, rel=1e-6)
    assert study.extrapolated == pytest.approx(exact, abs=tolerance)
    # With F_s = 1.25 > 1 the band around f1 contains the exact value: the true
    # error is |C| h1^p, the band 1.25 |C| h1^p.
    assert study.comparison["within_uncertainty"]
    assert study.uncertainty == pytest.approx(1.25 * coefficient * h1**order, rel=1e-5)


@settings(max_examples=50, deadline=None)
@given(order=st.floats(0.5, 4.0), ratio=st.floats(1.2, 3.0))
def test_constant_ratio_matches_closed_form(order, ratio):
    h = [0.1, 0.1 * ratio, 0.1 * ratio**2]
    f = manufactured(h, 1.0, 0.7, order)
    closed_form = math.log((f[2] - f[1]) / (f[1] - f[0])) / math.log(ratio)
    assert observed_order(h, f) == pytest.approx(closed_form, rel=1e-12)


def test_input_order_does_not_matter():
    h = [0.05, 0.1, 0.17, 0.3]
    f = manufactured(h, 2.0, -1.5, 1.7)
    permutation = [2, 0, 3, 1]
    shuffled = convergence_study([h[i] for i in permutation], [f[i] for i in permutation])
    ordered = convergence_study(h, f)
    assert shuffled == ordered
    assert shuffled.spacings == tuple(h) == shuffled.resolutions


def test_four_grids_triplet_orders_all_equal_for_pure_power_law():
    h = [0.02, 0.04, 0.08, 0.16]
    study = convergence_study(h, manufactured(h, 3.0, 2.0, 2.0))
    assert len(study.triplet_orders) == 2
    assert study.triplet_orders == pytest.approx([2.0, 2.0], rel=1e-9)


def test_triplet_orders_approach_leading_order_with_higher_order_term():
    # f = f0 + h^2 + h^3: the leading order 2 shows only as h -> 0.
    h = [0.01 * 2**i for i in range(5)]
    f = [1.0 + x**2 + x**3 for x in h]
    orders = convergence_study(h, f).triplet_orders
    assert all(np.diff(orders) > 0.0)  # coarser triplets are further from 2
    assert abs(orders[0] - 2.0) < abs(orders[-1] - 2.0)
    # To first order in h1, e32/e21 = r^2 [1 + h1 (r - 1)(r^3 - 1)/(r^2 - 1)],
    # so p - 2 = h1 (r - 1)(r^3 - 1) / ((r^2 - 1) ln r) = 0.0337 for h1 = 0.01, r = 2;
    # the next term in h1 is negative, so this bounds the finest triplet's excess.
    first_order_excess = 0.01 * (2 - 1) * (2**3 - 1) / ((2**2 - 1) * math.log(2))
    assert 0.0 < orders[0] - 2.0 < first_order_excess


def test_asymptotic_ratio_equals_value_ratio_for_exact_power_law():
    h = [0.1, 0.15, 0.3]
    f = manufactured(h, 5.0, 1.0, 2.0)
    study = convergence_study(h, f)
    assert study.asymptotic_ratio == pytest.approx(f[0] / f[1], rel=1e-10)


def test_reference_outside_band_is_reported():
    h = [0.1, 0.2, 0.4]
    f = manufactured(h, 1.0, 1.0, 2.0)  # error on finest grid 0.01, band 0.0125
    comparison = convergence_study(h, f).compare(0.98)
    assert not comparison["within_uncertainty"]
    assert comparison["finest_error"] == pytest.approx(0.03, rel=1e-9)
    assert comparison["extrapolated_error"] == pytest.approx(0.02, rel=1e-9)
    assert convergence_study(h, f).compare(1.0)["extrapolated_within_uncertainty"]
    assert math.isnan(convergence_study(h, f).compare(0.0)["finest_relative_error"])


# ----------------------------------------------- oscillation and divergence


def test_oscillatory_convergence_reports_no_order():
    h = [0.1, 0.2, 0.4]
    f = [1.0 + (-1) ** i * x**2 for i, x in enumerate(h)]  # 1.01, 0.96, 1.16
    kind, ratio = classify_convergence(h, f)
    assert kind == "oscillatory" and -1.0 < ratio < 0.0
    with pytest.raises(NotMonotonicError) as info:
        observed_order(h, f)
    assert info.value.convergence_type == "oscillatory"
    with pytest.raises(NotMonotonicError):
        grid_convergence_index(h, f)
    study = convergence_study(h, f, reference=1.0)
    assert study.convergence_type == "oscillatory"
    assert math.isnan(study.observed_order) and math.isnan(study.extrapolated)
    assert math.isnan(study.gci_fine)
    # Stern et al. (2001): U = half the range of the oscillation.
    assert study.uncertainty == pytest.approx(0.5 * (1.16 - 0.96), rel=1e-12)
    assert study.comparison["within_uncertainty"]
    assert not study.comparison["extrapolated_within_uncertainty"]


@settings(max_examples=100, deadline=None)
@given(order=st.floats(0.5, 4.0), coefficient=st.floats(0.1, 10.0), r21=st.floats(1.2, 3.0), r32=st.floats(1.2, 3.0))
def test_alternating_error_never_yields_an_order(order, coefficient, r21, r32):
    # f = 1 + (-1)^i C h_i^p changes sign of the error on every grid.
    h = [0.1, 0.1 * r21, 0.1 * r21 * r32]
    f = [1.0 + (-1) ** i * coefficient * x**order for i, x in enumerate(h)]
    study = convergence_study(h, f)
    assert study.convergence_type in ("oscillatory", "oscillatory divergence")
    assert math.isnan(study.observed_order) and math.isnan(study.extrapolated)
    with pytest.raises(NotMonotonicError):
        observed_order(h, f)


def test_divergence_is_classified_and_never_within_uncertainty():
    h = [0.1, 0.2, 0.4]
    f = [1.0, 1.5, 1.7]  # differences grow under refinement: R = 2.5
    assert classify_convergence(h, f)[0] == "monotonic divergence"
    assert classify_convergence(h, [1.0, 0.2, 0.7])[0] == "oscillatory divergence"  # R = -1.6
    study = convergence_study(h, f, reference=1.0)
    assert study.convergence_type == "monotonic divergence"
    assert math.isnan(study.observed_order)
    assert study.uncertainty == math.inf
    assert not study.comparison["extrapolated_within_uncertainty"]


def test_grid_independent_values():
    study = convergence_study([0.1, 0.2, 0.4], [2.0, 2.0, 2.0], reference=2.0)
    assert study.convergence_type == "grid independent"
    assert study.extrapolated == 2.0 and study.uncertainty == 0.0
    assert study.comparison["within_uncertainty"]


def test_triplet_with_oscillation_gets_nan_order():
    h = [0.05, 0.1, 0.2, 0.4]
    f = [1.0025, 1.01, 1.04, 1.0]  # finest triplet monotonic, coarsest oscillates
    study = convergence_study(h, f)
    assert study.triplet_orders[0] == pytest.approx(2.0, rel=1e-9)
    assert math.isnan(study.triplet_orders[1])


# ------------------------------------------------------------ two-grid GCI


def test_two_grid_gci_uses_safety_factor_three():
    h, f = [0.1, 0.2], [1.01, 1.04]
    # |(f1 - f2)/f1| / (2^2 - 1) = 0.0099, times 3.
    assert grid_convergence_index(h, f, order=2.0) == pytest.approx(3.0 * 0.03 / 1.01 / 3.0, rel=1e-12)
    assert grid_convergence_index(h, f, order=2.0, safety_factor=1.25) == pytest.approx(
        1.25 * 0.03 / 1.01 / 3.0, rel=1e-12
    )


# -------------------------------------------------------------- log-log fit


@settings(max_examples=50, deadline=None)
@given(order=st.floats(0.3, 5.0), prefactor=st.floats(1e-3, 1e3), n=st.integers(2, 8))
def test_fit_order_loglog_recovers_power_law(order, prefactor, n):
    h = [0.5**i for i in range(n)]
    errors = [-prefactor * x**order for x in h]  # sign is ignored
    p, c = fit_order_loglog(h, errors)
    assert p == pytest.approx(order, rel=1e-9, abs=1e-9)
    assert c == pytest.approx(prefactor, rel=1e-8)


# ---------------------------------------------------------------- bad input


@pytest.mark.parametrize(
    "h, f, message",
    [
        ([0.1, 0.2], [1.0, 2.0], "at least 3"),
        ([0.1, 0.2, 0.4], [1.0, 2.0], "same length"),
        ([0.1, -0.2, 0.4], [1.0, 1.1, 1.3], "spacings must be finite and > 0"),
        ([0.1, 0.1, 0.4], [1.0, 1.1, 1.3], "distinct"),
        ([0.1, 0.2, 0.4], [1.0, math.nan, 1.3], "values must be finite"),
    ],
)
def test_bad_input_raises(h, f, message):
    with pytest.raises(ValueError, match=message):
        convergence_study(h, f)


def test_observed_order_takes_exactly_three_grids():
    with pytest.raises(ValueError, match="exactly 3"):
        observed_order([0.1, 0.2, 0.4, 0.8], [1.0, 1.1, 1.3, 1.9])


def test_spacing_from_counts_rejects_bad_dimension_and_counts():
    with pytest.raises(ValueError, match="dimension"):
        spacing_from_counts([10, 20], 4)
    with pytest.raises(ValueError, match="counts"):
        spacing_from_counts([10, 0], 3)


def test_relative_gci_undefined_for_zero_finest_value():
    with pytest.raises(ValueError, match="finest value is 0"):
        grid_convergence_index([0.1, 0.2, 0.4], [0.0, 0.03, 0.15])
    # the absolute band still exists
    study = convergence_study([0.1, 0.2, 0.4], [0.0, 0.03, 0.15])
    assert math.isnan(study.gci_fine) and study.uncertainty > 0.0


def test_order_outside_bracket_is_an_error_not_a_number():
    # e32 / e21 = 2^60 at refinement ratio 2, i.e. p = 60 > 50.
    f = [0.0, 1e-15, 1e-15 + 1e-15 * 2.0**60]
    with pytest.raises(ValueError, match="outside"):
        observed_order([0.1, 0.2, 0.4], f)
    # the same with unequal ratios goes through the root finder
    with pytest.raises(ValueError, match="outside"):
        observed_order([0.1, 0.2, 0.3], f)  # p near 100


# --- least squares over four or more grids (Eca & Hoekstra 2014) ------------------------


@settings(max_examples=30, deadline=None)
@given(order=st.floats(0.6, 2.0), exact=st.floats(0.5, 5.0), coefficient=st.floats(-3.0, 3.0).filter(
    lambda c: abs(c) > 0.05))
def test_least_squares_recovers_a_power_law_and_bounds_its_error(order, exact, coefficient):
    h = np.array([0.05, 0.06, 0.075, 0.09, 0.11])
    study = least_squares_uncertainty(h, exact + coefficient * h**order)
    assert study.fit == "power"
    assert study.order == pytest.approx(order, rel=1e-4)
    assert study.extrapolated == pytest.approx(exact, rel=1e-6, abs=1e-9)
    # exact data: sigma ~ 0, so U = 1.25 |phi_1 - phi_0|, which holds the true error
    error = abs(coefficient) * 0.05**order
    assert study.uncertainty == pytest.approx(1.25 * error, rel=1e-4)


def test_least_squares_falls_back_to_a_fixed_order_outside_its_range():
    h = np.array([0.1, 0.12, 0.15, 0.2])
    study = least_squares_uncertainty(h, 1.0 + 5.0 * h**3)  # p = 3: the p = 2 fit, F_s = 3
    assert study.fit == "p=2" and study.safety_factor == 3.0
    assert study.uncertainty > 5.0 * 0.1**3  # still holds the error


def test_least_squares_keeps_the_fit_of_smaller_standard_deviation_weighted_or_not():
    # a third-order error over the bed levels (12-32 voxels per d_p): the free fit's p = 3 is
    # outside 0.5-2.1, so p = 1 and p = 2 are fitted, each plainly and with Eca & Hoekstra's
    # weights w_i = (1/h_i) / sum(1/h_j); recomputed here with numpy.polyfit (weights on the
    # residuals: sqrt(w)) and the standard deviation sqrt(sum n w r^2 / (n - 2))
    h = 1.0 / np.array([12.0, 16.0, 24.0, 32.0])
    f = 1.0 + 30.0 * h**3 + 1e-4 * np.array([0.0, 1.0, -1.0, 0.0])
    n = h.size
    candidates = []
    for weighted, w in ((False, np.full(n, 1.0 / n)), (True, (1.0 / h) / np.sum(1.0 / h))):
        for order in (1.0, 2.0):
            slope, intercept = np.polyfit(h**order, f, 1, w=np.sqrt(w))
            residual = f - (intercept + slope * h**order)
            candidates.append((np.sqrt(np.sum(n * w * residual**2) / (n - 2)), weighted, order, intercept))
    sigma, weighted, order, intercept = min(candidates)
    study = least_squares_uncertainty(h, f)
    assert (study.weighted, study.order, study.safety_factor) == (weighted, order, 3.0)
    assert study.sigma == pytest.approx(sigma, rel=1e-9)
    assert study.extrapolated == pytest.approx(intercept, rel=1e-12)
    plain = least_squares_uncertainty(h, f, weighted=False)
    sigma, weighted, order, intercept = min(c for c in candidates if not c[1])
    assert (plain.weighted, plain.order) == (False, order)
    assert plain.extrapolated == pytest.approx(intercept, rel=1e-12)
    # the weights matter here: the weighted fit is the one kept, and it moves phi_0
    assert study.weighted and study.extrapolated != pytest.approx(plain.extrapolated, rel=1e-6)


def test_least_squares_adds_the_h_plus_h2_fit_below_order_one_half():
    # p = 0.3 exactly: the free fit finds it, and below 0.5 Eca & Hoekstra add
    # phi_0 + a1 h + a2 h^2 to the fixed-order fits; recomputed here with numpy.polyfit
    # (weights on the residuals: sqrt(w)) and sigma = sqrt(sum n w r^2 / (n - m))
    h = 1.0 / np.array([12.0, 16.0, 24.0, 32.0, 48.0])
    f = 1.0 + 0.5 * h**0.3
    n = h.size
    candidates = []
    for weighted, w in ((False, np.full(n, 1.0 / n)), (True, (1.0 / h) / np.sum(1.0 / h))):
        for name, degree in (("p=2", None), ("p=1", 1), ("p=1+2", 2)):
            x = h**2 if degree is None else h
            coefficients = np.polyfit(x, f, 1 if degree is None else degree, w=np.sqrt(w))
            residual = f - np.polyval(coefficients, x)
            m = 1 + (2 if name == "p=1+2" else 1)
            candidates.append((np.sqrt(np.sum(n * w * residual**2) / (n - m)), name, weighted, coefficients[-1]))
    sigma, name, weighted, intercept = min(candidates, key=lambda c: c[0])
    study = least_squares_uncertainty(h, f)
    assert name == "p=1+2"  # the curvature of h^0.3 is what the third parameter takes up
    assert (study.fit, study.weighted, study.order, study.safety_factor) == (name, weighted, 1.0, 3.0)
    assert study.sigma == pytest.approx(sigma, rel=1e-9)
    assert study.extrapolated == pytest.approx(intercept, rel=1e-12)
    # above p = 2.1 the mixed fit is not among the candidates (p = 3, as above)
    assert least_squares_uncertainty(h, 1.0 + 5.0 * h**3).fit in ("p=1", "p=2")


def test_least_squares_widens_the_band_when_the_scatter_exceeds_the_trend():
    h = np.array([0.04, 0.045, 0.05, 0.055, 0.06, 0.065])
    trend = 1.0 - 0.5 * h**2
    scattered = trend + 5e-3 * np.array([1, -1, 1, -1, 1, -1])
    smooth, noisy = least_squares_uncertainty(h, trend), least_squares_uncertainty(h, scattered)
    assert noisy.sigma >= noisy.data_range
    assert noisy.uncertainty > 3.0 * noisy.sigma > 10 * smooth.uncertainty
    with pytest.raises(ValueError):
        least_squares_uncertainty(h[:3], trend[:3])
