"""Tests of validation.drag and validation.beds.correlations: drag, fluids Darcy limits, wall-corrected permeabilities."""

import math

import fluids.packed_bed
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from validation import drag
from validation.beds import correlations as c

POROSITY = 0.4
PARTICLE = 1e-3  # m
TUBE = 1e-2  # m, D/dp = 10


def coefficient(permeability, porosity=POROSITY, particle=PARTICLE):
    """K = eps^3 dp^2 / (k (1-eps)^2), written out here rather than imported."""
    return porosity**3 * particle**2 / (permeability * (1.0 - porosity) ** 2)


# ---------------------------------------------------------------------- drag


def test_clift_published_values():
    # docs/reference-facts.md / fluids: Clift(0.01) = 2404.5618, Clift(1) = 27.156; last digit +-0.5.
    assert drag.clift_drag_coefficient(0.01) == pytest.approx(2404.5618, abs=5e-5)
    assert drag.clift_drag_coefficient(1.0) == pytest.approx(27.156, abs=5e-4)


def test_clift_tends_to_stokes_at_small_re():
    # Below Re = 0.01 Clift is 24/Re + 3/16, so the ratio to Stokes is 1 + Re/128.
    for re in (1e-3, 1e-5):
        assert drag.clift_drag_coefficient(re) / drag.stokes_drag_coefficient(re) == pytest.approx(1.0 + re / 128.0, rel=1e-12)


@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan, math.inf])
def test_drag_rejects_bad_reynolds(bad):
    with pytest.raises(ValueError, match="re must be"):
        drag.stokes_drag_coefficient(bad)
    with pytest.raises(ValueError, match="re must be"):
        drag.clift_drag_coefficient(bad)


def test_clift_rejects_reynolds_above_range():
    with pytest.raises(ValueError, match="1e6"):
        drag.clift_drag_coefficient(2e6)


# --------------------------------------------- published check values (eps 0.4, D/dp 10)

# docs/reference-facts.md, "Drag and packed-bed correlations": K at eps = 0.4, D/dp = 10,
# as published there to four (three for Raichura) significant figures; Reichelt
# has the same Darcy term as Mehta-Hawley (A_w = M, K1 = 150).
CHECK_VALUES = {
    "Mehta & Hawley": (185.2, 0.05),
    "Reichelt": (185.2, 0.05),
    "Eisfeld & Schnitzlein": (190.1, 0.05),
    "Foumeny": (130.0, 0.05),
    "Cheng": (199.0, 0.05),
    "Di Felice & Gibilaro": (124.9, 0.05),
    "Raichura": (531.0, 0.5),
}


@pytest.mark.parametrize("name", sorted(CHECK_VALUES))
def test_wall_correlation_check_value(name):
    expected, half_last_digit = CHECK_VALUES[name]
    k = c.WALL_CORRELATIONS[name](POROSITY, PARTICLE, TUBE)
    assert coefficient(k) == pytest.approx(expected, abs=half_last_digit)


def test_wall_factor_mehta_hawley_value():
    # M = 1 + 2/(3 * 0.6 * 10) = 1 + 1/9
    assert c.wall_factor_mehta_hawley(0.4, 10.0) == pytest.approx(10.0 / 9.0, rel=1e-15)


def test_only_ratio_of_diameters_matters():
    for name, function in c.WALL_CORRELATIONS.items():
        small = function(POROSITY, PARTICLE, TUBE)
        large = function(POROSITY, 1e3 * PARTICLE, 1e3 * TUBE)
        assert large == pytest.approx(1e6 * small, rel=1e-12), name


# ------------------------------------------------------ limits and trends


@pytest.mark.parametrize(
    "name, unbounded_coefficient",
    [
        ("Mehta & Hawley", 150.0),  # Ergun
        ("Reichelt", 150.0),  # K1 for spheres
        ("Eisfeld & Schnitzlein", 154.0),  # K1 for spheres
        ("Foumeny", 130.0),
        ("Di Felice & Gibilaro", 150.0),  # wall annulus vanishes
        ("Cheng", 185.0 + 17.0 * 0.4 / 0.6),  # alpha with D/(D - dp) -> 1
        ("Raichura", 103.0 * (0.4 / 0.6) ** 2 * 6.0 * 0.6),  # 80 dp/D -> 0
    ],
)
def test_unbounded_bed_limit(name, unbounded_coefficient):
    # At D/dp = 1e8 the largest wall term, Raichura's 80 (dp/D) / (6 (1 - eps)),
    # is 2.2e-7 relative.
    k = c.WALL_CORRELATIONS[name](POROSITY, PARTICLE, 1e8 * PARTICLE)
    assert coefficient(k) == pytest.approx(unbounded_coefficient, rel=1e-6)


@pytest.mark.parametrize("name", ["Mehta & Hawley", "Reichelt", "Eisfeld & Schnitzlein", "Raichura", "Cheng"])
def test_wall_friction_lowers_permeability_in_narrow_tubes(name):
    # The seed's D/dp range: these correlations put extra wall friction in.
    ratios = [5.2, 7.5, 10.4, 15.1, 100.0]
    ks = [c.WALL_CORRELATIONS[name](POROSITY, PARTICLE, r * PARTICLE) for r in ratios]
    assert all(a < b for a, b in zip(ks, ks[1:]))


def test_di_felice_gibilaro_raises_permeability_in_narrow_tubes():
    # Two-zone model: the wall annulus is more permeable than the core.
    ratios = [5.2, 7.5, 10.4, 15.1, 100.0]
    ks = [c.permeability_di_felice_gibilaro(POROSITY, PARTICLE, r * PARTICLE) for r in ratios]
    assert all(a > b for a, b in zip(ks, ks[1:]))
    assert ks[-1] > c.permeability_ergun(POROSITY, PARTICLE)


def test_foumeny_permeability_ignores_tube():
    assert c.permeability_foumeny(0.4, PARTICLE, 5 * PARTICLE) == c.permeability_foumeny(0.4, PARTICLE, 50 * PARTICLE)


# ------------------------------- pressure gradients and their Darcy limits


PRESSURE_GRADIENTS = {
    "Mehta & Hawley": c.pressure_gradient_mehta_hawley,
    "Reichelt": c.pressure_gradient_reichelt,
    "Eisfeld & Schnitzlein": c.pressure_gradient_eisfeld_schnitzlein,
    "Foumeny": c.pressure_gradient_foumeny,
}


@pytest.mark.parametrize("name", sorted(PRESSURE_GRADIENTS))
def test_pressure_gradient_darcy_limit_matches_permeability(name):
    viscosity, density = 1e-3, 1e3
    velocity = 1e-6 * viscosity / (density * PARTICLE)  # Re_p = 1e-6
    gradient = PRESSURE_GRADIENTS[name](velocity, POROSITY, PARTICLE, TUBE, viscosity, density)
    k = c.WALL_CORRELATIONS[name](POROSITY, PARTICLE, TUBE)
    # The inertial term is a fraction ~ Re_p * (inertial/viscous constants) ~ 1e-8 of the viscous one.
    assert viscosity * velocity / gradient == pytest.approx(k, rel=1e-7)


def test_reichelt_inertial_term_at_large_reynolds():
    # At Re_p = 1e5 the viscous term is ~0.1 % of the inertial one; psi * eps^3/(1-eps)
    # tends to A_w / B_w with B_w = (1.5 (dp/D)^2 + 0.88)^2.
    viscosity, density = 1e-3, 1e3
    velocity = 1e5 * viscosity / (density * PARTICLE)
    gradient = c.pressure_gradient_reichelt(velocity, POROSITY, PARTICLE, TUBE, viscosity, density)
    psi_modified = gradient * PARTICLE / (density * velocity**2) * POROSITY**3 / (1.0 - POROSITY)
    a_w, b_w = 10.0 / 9.0, (1.5 * 0.01 + 0.88) ** 2
    viscous_share = 150.0 * a_w**2 * (1.0 - POROSITY) / 1e5
    assert psi_modified == pytest.approx(a_w / b_w + viscous_share, rel=1e-12)


# --------------------------------------------------------- through fluids


def test_ergun_through_fluids_is_the_closed_form():
    closed_form = POROSITY**3 * PARTICLE**2 / (150.0 * (1.0 - POROSITY) ** 2)
    # Inertial residue at Re_p = 1e-4: 1.75 Re_p / (150 (1 - eps)) = 1.9e-6.
    assert c.permeability_ergun(POROSITY, PARTICLE) == pytest.approx(closed_form, rel=3e-6)


def test_guo_sun_darcy_coefficient_is_180():
    # fluids docstring: f_v = 180 + (9.5374 dp/Dt - 2.8054) Re_Erg^0.97.
    k = c.permeability_fluids("Guo, Sun, Zhang, Ding & Liu", POROSITY, PARTICLE, TUBE)
    # Residue: |9.5374*0.1 - 2.8054| * (1e-4/0.6)^0.97 / 180 = 2.2e-6.
    assert coefficient(k) == pytest.approx(180.0, rel=5e-6)


def test_harrison_brunner_hecker_darcy_coefficient():
    # fluids docstring: f_p = (119.8 A + 4.63 B (Re/(1-eps))^(5/6)) (1-eps)^2 / (eps^3 Re),
    # so K = 119.8 A + 4.63 B (Re/(1-eps))^(5/6), with the wall factors below.
    a = (1.0 + math.pi * PARTICLE / (6.0 * (1.0 - POROSITY) * TUBE)) ** 2
    b = 1.0 - math.pi**2 * PARTICLE / (24.0 * TUBE) * (1.0 - 0.5 * PARTICLE / TUBE)
    reynolds = 1e-4
    k = c.permeability_fluids("Harrison, Brunner & Hecker", POROSITY, PARTICLE, TUBE, particle_reynolds=reynolds)
    expected = 119.8 * a + 4.63 * b * (reynolds / (1.0 - POROSITY)) ** (5.0 / 6.0)
    assert coefficient(k) == pytest.approx(expected, rel=1e-12)
    # The inertial residue itself is 2.3e-5 of the Darcy coefficient 119.8 A = 141.62.
    assert coefficient(k) / (119.8 * a) - 1.0 == pytest.approx(2.3e-5, abs=1e-6)


# Largest sub-leading term relative to the Darcy term at Re_p = 1e-4, from each
# method's formula in fluids; linearity between Re_p = 1e-4 and 1e-5 is checked
# against twice that.
DARCY_RESIDUE = {
    "Montillet, Akkari & Comiti": 0.06 * 1e-4**0.5,  # (60/Re^0.5) / (1000/Re)
    "Idelchik": 0.1 * (0.45 / 0.4**0.5 * 1e-4 / 0.6) ** 0.3,  # (3/Re_l^0.7) / (30/Re_l)
}
DEFAULT_RESIDUE = 5e-5  # the Re^(5/6), Re^0.87, Re^(1-1/6) ... corrections are below this


@pytest.mark.parametrize("method", c.FLUIDS_DARCY_METHODS)
def test_fluids_pressure_drop_is_linear_in_velocity(method):
    k4 = c.permeability_fluids(method, POROSITY, PARTICLE, TUBE, particle_reynolds=1e-4)
    k5 = c.permeability_fluids(method, POROSITY, PARTICLE, TUBE, particle_reynolds=1e-5)
    residue = DARCY_RESIDUE.get(method, DEFAULT_RESIDUE)
    assert abs(k4 / k5 - 1.0) < 2.0 * residue, method


def test_fluids_permeability_does_not_depend_on_fluid_at_fixed_reynolds():
    water = c.permeability_fluids("Erdim, Akgiray & Demir", POROSITY, PARTICLE, density=1000.0, viscosity=1e-3)
    oil = c.permeability_fluids("Erdim, Akgiray & Demir", POROSITY, PARTICLE, density=850.0, viscosity=0.1)
    assert oil == pytest.approx(water, rel=1e-12)


def test_hicks_has_no_permeability():
    assert "Hicks" in fluids.packed_bed.packed_beds_correlations
    assert "Hicks" not in c.FLUIDS_DARCY_METHODS
    with pytest.raises(ValueError, match="no viscous"):
        c.permeability_fluids("Hicks", POROSITY, PARTICLE)


def test_fluids_unknown_method_and_missing_tube():
    with pytest.raises(ValueError, match="method must be one of"):
        c.permeability_fluids("Kozeny", POROSITY, PARTICLE)
    with pytest.raises(ValueError, match="needs tube_diameter"):
        c.permeability_fluids("Montillet, Akkari & Comiti", POROSITY, PARTICLE)
    with pytest.raises(ValueError, match="particle_reynolds"):
        c.permeability_fluids("Ergun", POROSITY, PARTICLE, particle_reynolds=0.1)


def test_all_permeabilities_has_every_correlation():
    ks = c.all_permeabilities(POROSITY, PARTICLE, TUBE)
    assert set(c.WALL_CORRELATIONS) <= set(ks)
    assert {f"fluids: {m}" for m in c.FLUIDS_DARCY_METHODS} <= set(ks)
    assert len(ks) == len(c.WALL_CORRELATIONS) + len(c.FLUIDS_DARCY_METHODS)
    assert all(k > 0.0 and math.isfinite(k) for k in ks.values())


@settings(max_examples=100, deadline=None)
@given(porosity=st.floats(0.3, 0.9), d_ratio=st.floats(1.5, 100.0))
def test_viscous_coefficient_round_trip(porosity, d_ratio):
    for function in c.WALL_CORRELATIONS.values():
        k = function(porosity, PARTICLE, d_ratio * PARTICLE)
        again = c.permeability_from_viscous_coefficient(porosity, PARTICLE, c.viscous_coefficient(k, porosity, PARTICLE))
        assert again == pytest.approx(k, rel=1e-12)


# --------------------------------------------------------------- bad input


@pytest.mark.parametrize("porosity", [0.0, 1.0, -0.1, 1.5, math.nan])
@pytest.mark.parametrize("name", sorted(c.WALL_CORRELATIONS))
def test_bad_porosity_raises(name, porosity):
    with pytest.raises(ValueError, match="porosity"):
        c.WALL_CORRELATIONS[name](porosity, PARTICLE, TUBE)


@pytest.mark.parametrize("name", sorted(c.WALL_CORRELATIONS))
def test_tube_not_wider_than_particle_raises(name):
    with pytest.raises(ValueError, match="d_ratio"):
        c.WALL_CORRELATIONS[name](POROSITY, PARTICLE, PARTICLE)
    with pytest.raises(ValueError, match="particle_diameter"):
        c.WALL_CORRELATIONS[name](POROSITY, -PARTICLE, TUBE)
    with pytest.raises(ValueError, match="tube_diameter"):
        c.WALL_CORRELATIONS[name](POROSITY, PARTICLE, 0.0)
