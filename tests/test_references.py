"""Reference provider: unit bookkeeping, integrals of analytic profiles, missing modules."""

from __future__ import annotations

import math
import sys

import numpy as np
import pytest

from validation.cases import CASES, CylinderArray, PackedBed, Pipe, PlanePoiseuille, RectangularDuct, SphereArray
from validation.references import drag_coefficient_from_K, reference_profile, reference_values


def test_every_case_has_a_reference_provider():
    for cls in CASES.values():
        values = reference_values(cls())
        assert "missing" not in values, (cls.cli_name, values)
        assert values


def test_plane_poiseuille_flow_rate_tends_to_the_steady_value():
    # Steady plane Poiseuille: Q = F H^3 / (12 nu) per unit depth (integral of F y (H - y) / (2 nu)).
    case = PlanePoiseuille(time=50.0)  # 50 diffusion times H^2/nu: the transient is exp(-50 pi^2) ~ 0
    steady = case.body_force * case.channel_height**3 / (12 * case.kinematic_viscosity)
    assert reference_values(case)["flow_rate"] == pytest.approx(steady, rel=1e-12)
    early = reference_values(PlanePoiseuille(time=0.01))["flow_rate"]
    assert 0 < early < 0.5 * steady


def test_duct_reference_scales_whites_dimensionless_values():
    # docs/reference-facts.md: a = 0.5, b = 1, G = mu = 1 gives Q = 0.1143408, u(0, 0) = 0.1138718; Q scales as
    # G L^4 / mu and u as G L^2 / mu. Our 200 um x 100 um duct is that one scaled by L = 1e-4 m.
    case = RectangularDuct(width=200e-6, height=100e-6, pressure_gradient=1000.0, viscosity=1e-3)
    length, g_over_mu = 1e-4, 1000.0 / 1e-3
    values = reference_values(case)
    assert values["flow_rate"] == pytest.approx(0.1143408 * length**4 * g_over_mu, rel=1e-6)
    assert values["max_velocity"] == pytest.approx(0.1138718 * length**2 * g_over_mu, rel=1e-6)
    # Across the width at mid-height: zero at the side walls, the maximum on the axis.
    profile = reference_profile(case, np.array([-100e-6, 0.0, 100e-6]))
    assert profile == pytest.approx([0.0, values["max_velocity"], 0.0], abs=1e-12 * values["max_velocity"])


def test_pipe_reference_is_hagen_poiseuille():
    case = Pipe()
    radius = case.diameter / 2
    values = reference_values(case)
    assert values["flow_rate"] == pytest.approx(math.pi * case.pressure_gradient * radius**4 / (8 * case.viscosity))
    # Mean velocity is half the centreline velocity.
    assert values["flow_rate"] / (math.pi * radius**2) == pytest.approx(values["max_velocity"] / 2)
    profile = reference_profile(case, np.array([-radius, 0.0, radius]))
    assert profile == pytest.approx([0.0, values["max_velocity"], 0.0])


def test_sphere_array_references_are_named_apart_and_consistent():
    values = reference_values(SphereArray(solid_fraction=math.pi / 48, re=0.01))
    # docs/reference-facts.md: K = 2.8419 at d/L = 0.5 (Zick & Homsy / series); a 0.1 % band covers the table interpolation.
    assert values["K_periodic"] == pytest.approx(2.8419, rel=1e-3)
    assert values["K_clift"] == pytest.approx(2404.5618 * 0.01 / 24, rel=1e-6)  # Clift(0.01), docs/reference-facts.md
    assert values["drag_coefficient_periodic"] == pytest.approx(24 * values["K_periodic"] / 0.01)
    case = SphereArray()
    k = values["permeability_periodic"]
    # Darcy: mu U / k = G and G L^3 = 6 pi mu a U K, so k = L^3 / (6 pi a K).
    assert k == pytest.approx(case.cell_length**3 / (6 * math.pi * case.sphere_radius * values["K_periodic"]))


def test_drag_coefficient_from_K_is_stokes_for_K_1():
    assert drag_coefficient_from_K(1.0, 0.5) == pytest.approx(48.0)
    with pytest.raises(ValueError, match="re must be > 0"):
        drag_coefficient_from_K(1.0, 0.0)


def test_cylinder_array_reference_agrees_with_the_dilute_series_at_small_c():
    values = reference_values(CylinderArray(solid_fraction=0.05))
    # docs/reference-facts.md: the dilute series and the table agree closely at small c; 1 % is a loose bound.
    assert values["F_over_mu_U"] == pytest.approx(values["F_over_mu_U_series"], rel=1e-2)


def test_packed_bed_gives_the_correlations_at_the_foumeny_porosity():
    values = reference_values(PackedBed(diameter_ratio=10.0))
    assert 0.3 < values["porosity_foumeny"] < 0.5
    assert values["permeability fluids: Ergun"] > 0


def test_missing_reference_module_is_a_note_not_an_error(monkeypatch):
    import reference

    monkeypatch.setitem(sys.modules, "reference.analytic", None)  # import now raises ImportError
    monkeypatch.delattr(reference, "analytic", raising=False)
    values = reference_values(Pipe())
    assert "missing" in values and "reference.analytic" in values["missing"]
    sphere = reference_values(SphereArray())
    assert "drag_coefficient_clift" in sphere and "K_periodic" not in sphere
