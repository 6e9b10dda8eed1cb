"""Tests of validation.beds.porosity: mean porosity and radial porosity profiles."""

import math

import numpy as np
import pytest
import scipy.optimize
from hypothesis import given, settings
from hypothesis import strategies as st

from validation.beds import porosity as p

SEED_RATIOS = (5.2, 5.8, 6.6, 7.5, 10.4, 11.6, 13.1, 15.1)  # D/dp studied by the seed


# ------------------------------------------------------------ mean porosity


def test_benyahia_oneil_fluids_published_example():
    # fluids docstring: voidage_Benyahia_Oneil_spherical(Dp=.001, Dt=.05) = 0.3906653157443224
    assert p.mean_porosity_benyahia_oneil(50.0) == pytest.approx(0.3906653157443224, rel=1e-15)


def test_mean_porosity_unbounded_limits():
    # Constants of the three correlations: 0.383 (Foumeny), 0.390 (Benyahia-O'Neill),
    # 0.4 (Dixon); at D/dp = 1e6 the wall terms are below 1e-5.
    assert p.mean_porosity_foumeny(1e6) == pytest.approx(0.383, abs=1e-5)
    assert p.mean_porosity_benyahia_oneil(1e6) == pytest.approx(0.390, abs=1e-5)
    assert p.mean_porosity_dixon(1e6) == pytest.approx(0.4, abs=1e-5)


def test_dixon_pieces_join():
    # y = dp/D = 0.5 joins exactly (0.4 + 0.025 + 0.103 = 0.528).  At 0.536 the
    # published coefficients join only to their rounding: half a unit in 0.528 (5e-4),
    # in 0.667 (5e-4 * 0.536^3 / sqrt(0.072) = 2.9e-4) and in 2.464 (5e-4 * 0.036)
    # add up to 8.1e-4.
    below = p.mean_porosity_dixon(1.0 / (0.5 - 1e-12))
    above = p.mean_porosity_dixon(1.0 / (0.5 + 1e-12))
    assert below == pytest.approx(0.528, abs=1e-9) and above == pytest.approx(0.528, abs=1e-9)
    below = p.mean_porosity_dixon(1.0 / (0.536 - 1e-12))
    above = p.mean_porosity_dixon(1.0 / (0.536 + 1e-12))
    assert abs(below - above) < 8.1e-4


def test_dixon_single_sphere_column_limit():
    # dp -> D: one sphere per tube length dp, porosity 1 - (pi/6 dp^3)/(pi/4 D^2 dp) = 1/3;
    # Dixon's third piece gives 1 - 0.667 = 0.333 at y = 1.
    assert p.mean_porosity_dixon(1.0 + 1e-12) == pytest.approx(1.0 / 3.0, abs=5e-4)


@pytest.mark.parametrize("function", [p.mean_porosity_foumeny, p.mean_porosity_benyahia_oneil, p.mean_porosity_dixon])
def test_mean_porosity_rises_in_narrow_tubes_over_the_seed_range(function):
    values = [function(r) for r in SEED_RATIOS]
    assert all(a > b for a, b in zip(values, values[1:]))
    # and stays in the range of random packings of spheres, 0.36 to 0.45
    assert all(0.36 < v < 0.45 for v in values)


@pytest.mark.parametrize("bad", [1.0, 0.5, -3.0, math.nan])
def test_mean_porosity_bad_ratio(bad):
    for function in (p.mean_porosity_benyahia_oneil, p.mean_porosity_dixon, p.mean_porosity_foumeny):
        with pytest.raises(ValueError, match="d_ratio"):
            function(bad)


def test_foumeny_domain():
    with pytest.raises(ValueError, match="1.383"):
        p.mean_porosity_foumeny(1.3)


# ---------------------------------------------------------- radial profiles


@settings(max_examples=50, deadline=None)
@given(d_ratio=st.floats(2.02, 60.0))
def test_mueller_is_one_at_the_wall(d_ratio):
    assert p.radial_porosity_mueller(0.0, 1.0, d_ratio) == pytest.approx(1.0, abs=1e-15)


def test_mueller_first_minimum_half_a_diameter_from_wall():
    # Measured profiles (Benenati & Brosilow 1962, AIChE J. 8, 359; the seed's Fig 8)
    # have their deepest minimum, about 0.2-0.25, near 0.5 dp from the wall.
    for d_ratio in SEED_RATIOS:
        result = scipy.optimize.minimize_scalar(
            lambda x: p.radial_porosity_mueller(x, 1.0, d_ratio), bounds=(0.2, 0.9), method="bounded"
        )
        assert 0.4 < result.x < 0.6, d_ratio
        assert 0.15 < result.fun < 0.3, d_ratio


def test_mueller_decays_to_bulk_over_a_few_diameters():
    # The seed: bulk value reached some three particle diameters from the wall. With
    # b = 0.315 - 0.725/N the envelope (1 - eps_b) exp(-b x) is 0.05-0.09 at x = 5 dp.
    d_ratio = 100.0
    bulk = 0.365 + 0.220 / d_ratio
    x = np.linspace(5.0, 50.0, 400)
    deviation = np.abs(p.radial_porosity_mueller(x, 1.0, d_ratio) - bulk)
    envelope = (1.0 - bulk) * np.exp(-(0.315 - 0.725 / d_ratio) * x)
    assert np.all(deviation <= envelope + 1e-15)
    assert deviation[-1] < 1e-6


def test_mueller_user_bulk_porosity_and_array_shape():
    x = np.linspace(0.0, 5.0, 11).reshape(11, 1)
    profile = p.radial_porosity_mueller(x, 1.0, 12.0, bulk_porosity=0.42)
    assert profile.shape == (11, 1)
    default = p.radial_porosity_mueller(x, 1.0, 12.0)
    # same oscillation about a different bulk value: eps - eps_b scales with (1 - eps_b)
    bulk_default = 0.365 + 0.220 / 12.0
    np.testing.assert_allclose((profile - 0.42) / 0.58, (default - bulk_default) / (1 - bulk_default), rtol=1e-12, atol=1e-15)


def test_mueller_bad_input():
    with pytest.raises(ValueError, match="2.02"):
        p.radial_porosity_mueller(0.0, 1.0, 2.0)
    with pytest.raises(ValueError, match="tube radius"):
        p.radial_porosity_mueller(6.0, 1.0, 10.0)
    with pytest.raises(ValueError, match="distance_from_wall"):
        p.radial_porosity_mueller(-0.1, 1.0, 10.0)
    with pytest.raises(ValueError, match="bulk_porosity"):
        p.radial_porosity_mueller(0.1, 1.0, 10.0, bulk_porosity=1.2)


def test_de_klerk_near_wall_parabola():
    # eps = 2.14 z^2 - 2.53 z + 1: 1 at the wall, minimum 1 - 2.53^2/(4*2.14) = 0.2522
    # at z = 2.53 / (2*2.14) = 0.5911.
    assert p.radial_porosity_de_klerk(0.0, 1.0, 0.4) == 1.0
    z_min = 2.53 / (2 * 2.14)
    assert p.radial_porosity_de_klerk(z_min, 1.0, 0.4) == pytest.approx(1.0 - 2.53**2 / (4 * 2.14), rel=1e-12)
    z = np.linspace(0.0, 0.637, 200)
    assert np.all(p.radial_porosity_de_klerk(z, 1.0, 0.4) >= 1.0 - 2.53**2 / (4 * 2.14) - 1e-15)


def test_de_klerk_joins_continuously_only_near_bulk_0361():
    # The two published pieces meet at z = 0.637 only for eps_b ~ 0.361; for 0.4 they
    # jump by ~0.039 (documented). Hand value of the core piece at z = 0.637 minus eps_b:
    # 0.29 exp(-0.3822) cos(2.3 pi 0.477) + 0.15 exp(-0.5733) = -0.1041.
    core_offset = 0.29 * math.exp(-0.6 * 0.637) * math.cos(2.3 * math.pi * (0.637 - 0.16)) + 0.15 * math.exp(-0.9 * 0.637)
    parabola = 2.14 * 0.637**2 - 2.53 * 0.637 + 1.0
    matching_bulk = parabola - core_offset
    assert matching_bulk == pytest.approx(0.361, abs=1e-3)
    below = p.radial_porosity_de_klerk(0.637, 1.0, matching_bulk)
    above = p.radial_porosity_de_klerk(0.637 + 1e-9, 1.0, matching_bulk)
    assert above == pytest.approx(below, abs=1e-8)
    jump = p.radial_porosity_de_klerk(0.637 + 1e-9, 1.0, 0.4) - p.radial_porosity_de_klerk(0.637, 1.0, 0.4)
    assert jump == pytest.approx(0.4 - matching_bulk, abs=1e-8)


def test_de_klerk_decays_to_bulk():
    z = np.array([10.0, 20.0])
    # envelope 0.29 e^{-0.6 z} + 0.15 e^{-0.9 z}: 7e-4 at z = 10
    deviation = np.abs(p.radial_porosity_de_klerk(z, 1.0, 0.38) - 0.38)
    assert np.all(deviation <= 0.29 * np.exp(-0.6 * z) + 0.15 * np.exp(-0.9 * z))


def test_profiles_scale_with_particle_diameter():
    x = np.linspace(0.0, 3.0, 7)
    np.testing.assert_allclose(
        p.radial_porosity_mueller(1e-4 * x, 1e-4, 1e-3), p.radial_porosity_mueller(x, 1.0, 10.0), rtol=1e-12
    )
    np.testing.assert_allclose(
        p.radial_porosity_de_klerk(1e-4 * x, 1e-4, 0.39), p.radial_porosity_de_klerk(x, 1.0, 0.39), rtol=1e-12
    )


def test_de_klerk_bad_input():
    with pytest.raises(ValueError, match="bulk_porosity"):
        p.radial_porosity_de_klerk(0.1, 1.0, 0.0)
    with pytest.raises(ValueError, match="particle_diameter"):
        p.radial_porosity_de_klerk(0.1, 0.0, 0.4)
    with pytest.raises(ValueError, match="distance_from_wall"):
        p.radial_porosity_de_klerk([0.1, math.nan], 1.0, 0.4)
