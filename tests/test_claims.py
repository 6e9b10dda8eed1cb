"""Claims on a campaign table: verdicts, missing runs, and the order estimate."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from validation.cases import CASES, SphereArray
from validation.claims import Claim, case_of_row, evaluate_claims, judge, observed_order, select_runs
from validation.study import claims as claims_module
from validation.study.claims import beds as bed_claims
from validation.study.claims import lbm_study
from validation.study.claims import reference_cases as case_claims
from validation.study.instances import SEED_SPHERE
from validation.tables import read_results, write_results


def _row(case, backend, resolution, status="ok", error=None, **quantities):
    row = {"case": case.cli_name, "backend": backend, "resolution": float(resolution), "status": status,
           "error": error}
    row.update({f"param_{k}": v for k, v in case.parameters().items()})
    row.update(quantities)
    return row


def test_relative_claim_passes_inside_and_fails_outside_its_tolerance():
    inside = judge("c", "s", 1.0009, 1.0, 1e-3, "src")
    outside = judge("c", "s", 1.0011, 1.0, 1e-3, "src")
    assert inside.passed is True and outside.passed is False
    assert outside.relative_error == pytest.approx(1.1e-3)
    assert "relative error 0.0011" in outside.message()


def test_at_least_claim_compares_with_expected_minus_tolerance():
    assert judge("o", "s", 0.95, 1.0, 0.1, "src", "at_least").passed is True
    assert judge("o", "s", 0.85, 1.0, 0.1, "src", "at_least").passed is False


def test_claim_without_reference_is_not_evaluated_and_says_so():
    claim = judge("c", "s", 1.0, None, 1e-3, "src")
    assert claim.passed is None and claim.verdict() == "not evaluated"
    assert "missing" in claim.message()


def test_observed_order_recovers_a_known_power_law():
    n = [8, 16, 32, 64]
    assert observed_order(n, [3.0 - 5.0 * k**-1.5 for k in n], 3.0) == pytest.approx(1.5, abs=1e-12)


def test_select_runs_matches_all_case_parameters():
    a, b = SphereArray(re=0.01), SphereArray(re=0.1)
    table = pd.DataFrame([_row(a, "fem", 8, K=1.0), _row(b, "fem", 8, K=2.0), _row(a, "sph", 8, K=3.0)])
    selected = select_runs(table, a, "fem")
    assert selected["K"].tolist() == [1.0]


def test_every_case_comes_back_from_its_row_of_a_mixed_table_written_without_read_results(tmp_path):
    # One table holding every case: a column that is NaN in other cases' rows is float
    # (packing_seed), and a plain pd.read_csv gives NaN for the empty sphere file.
    cases = [cls() for cls in CASES.values()]
    table = pd.DataFrame([{"case": c.cli_name, "backend": "x", "resolution": 1.0,
                           **{f"param_{k}": v for k, v in c.parameters().items()}} for c in cases])
    main, _, _ = write_results(table, tmp_path / "results.csv")
    read = pd.read_csv(main)
    assert read["param_packing_seed"].dtype == float and read["param_sphere_centres_csv"].isna().any()
    for case, (_, row) in zip(cases, read.iterrows(), strict=True):
        back = case_of_row(row)
        assert back == case
        assert [type(v) for v in back.parameters().values()] == [type(v) for v in case.parameters().values()]
        assert select_runs(read_results(main), back, "x").index.tolist() == [row.name]


def test_fem_sphere_claim_uses_the_finest_successful_run(monkeypatch):
    reference = 2.8419  # K at c = pi/48, docs/reference-facts.md (Zick & Homsy 1982 table)
    from validation import claims as machinery  # finest_claim looks the reference up there

    monkeypatch.setattr(machinery, "reference_values", lambda case: {"K_periodic": reference})
    seed = SEED_SPHERE
    table = pd.DataFrame([
        _row(seed, "fem", 4, K=2.70),
        _row(seed, "fem", 8, K=reference * (1 + 5e-4)),
        _row(seed, "fem", 16, status="error", error="MemoryError"),
    ])
    claim = case_claims.claim_fem_sphere_drag(table)
    assert claim.passed is True
    assert claim.measured == pytest.approx(reference * (1 + 5e-4))
    assert "finest resolution 8" in claim.note


def test_missing_runs_make_claims_not_evaluated_with_the_backend_error():
    seed = SEED_SPHERE
    table = pd.DataFrame([_row(seed, "fem", 8, status="error", error="ImportError: no module reference")])
    claim = case_claims.claim_fem_sphere_drag(table)
    assert claim.passed is None and "ImportError: no module reference" in claim.note


def test_evaluate_claims_survives_an_empty_table_and_a_broken_claim():
    def broken(table):
        raise KeyError("boom")

    results = evaluate_claims(pd.DataFrame(), [*claims_module.CLAIMS, broken])
    assert len(results) == len(claims_module.CLAIMS) + 1
    assert all(isinstance(c, Claim) and c.passed is None for c in results)
    assert "KeyError" in results[-1].note


def test_sph_order_claim_from_three_resolutions(monkeypatch):
    from validation import claims as machinery

    monkeypatch.setattr(machinery, "reference_values", lambda case: {"K_periodic": 2.0})
    seed = SEED_SPHERE
    table = pd.DataFrame([_row(seed, "sph", n, K=2.0 + 3.0 / n**1.2) for n in (8, 16, 32)])
    claim = case_claims.claim_sph_sphere_order(table)
    assert claim.passed is True and claim.measured == pytest.approx(1.2)
    table = pd.DataFrame([_row(seed, "sph", n, K=2.0 + 3.0 / n**0.5) for n in (8, 16, 32)])
    assert case_claims.claim_sph_sphere_order(table).passed is False
    assert not math.isnan(case_claims.claim_sph_sphere_order(table).measured)


def test_paper_claims_extend_the_quick_ones_and_unknown_tier_is_rejected():
    quick = claims_module.claims_for_tier("quick")
    paper = claims_module.claims_for_tier("paper")
    assert paper[: len(quick)] == quick and len(paper) > len(quick)
    with pytest.raises(ValueError, match="unknown tier 'huge'"):
        claims_module.claims_for_tier("huge")


def test_every_claim_of_the_study_is_evaluated_by_a_tier():
    # A claim that no tier lists is never judged, in the report or by pytest validation/, while
    # the tier still pays for its runs: four did so from 2026-12-13 to 2026-12-24.
    empty = pd.DataFrame(columns=["case", "backend", "resolution", "status"])
    listed = {claim(empty).name for claim in claims_module.claims_for_tier("paper")}
    defined = {name: getattr(module, name) for module in (bed_claims, case_claims)
               for name in module.__all__ if name.startswith("claim_")}
    unlisted = sorted(name for name, claim in defined.items() if claim(empty).name not in listed)
    assert not unlisted, f"claims no tier evaluates: {unlisted}"


def test_zick_homsy_claim_tolerance_is_not_tighter_than_the_table_rounding():
    claim = case_claims.fem_sphere_array_claim(0.343, 15.4)  # tabulated to 3 digits
    case = SphereArray(solid_fraction=0.343)
    # 0.3 % off the printed value: inside half a unit of its last digit (0.05 / 15.4 = 0.32 %).
    result = claim(pd.DataFrame([_row(case, "fem", 16, K=15.4 * 1.003)]))
    assert result.tolerance == pytest.approx(0.05 / 15.4)
    assert result.passed is True
    assert case_claims.fem_sphere_array_claim(0.064, 2.81)(
        pd.DataFrame([_row(SphereArray(solid_fraction=0.064), "fem", 16, K=2.81 * 1.003)])).passed is False


def test_require_raises_with_the_measured_values_unless_passed():
    judge("c", "s", 1.0, 1.0, 1e-3, "src").require()
    with pytest.raises(AssertionError, match="c: FAIL: measured 1.1, reference 1"):
        judge("c", "s", 1.1, 1.0, 1e-3, "src").require()
    with pytest.raises(AssertionError, match="not evaluated"):
        judge("c", "s", None, 1.0, 1e-3, "src").require()


@pytest.mark.parametrize("follows, expected", [("periodic", True), ("clift", False)])
def test_figure3_claim_says_which_reference_the_sph_drag_follows(follows, expected):
    from validation.references import reference_values
    from validation.study.instances import seed_re_sweep

    rows = []
    for case in seed_re_sweep():
        refs = reference_values(case)
        cd = refs[f"drag_coefficient_{follows}"] * 1.03
        rows.append(_row(case, "sph", 32, drag_coefficient=cd, K=cd * case.re / 24))
    claim = case_claims.claim_sph_drag_follows_periodic_array(pd.DataFrame(rows))
    assert claim.passed is expected, claim.message()


def test_figure3_claim_is_not_evaluated_on_part_of_the_sweep():
    # The paper tier's sweep stopped after its first run: one Re decided the claim "over the sweep".
    from validation.references import reference_values
    from validation.study.instances import seed_re_sweep

    sweep = seed_re_sweep()
    rows = [_row(case, "sph", 32, drag_coefficient=reference_values(case)["drag_coefficient_periodic"])
            for case in sweep[:1]]
    rows += [_row(sweep[1], "sph", 32, status="error", error="killed"),
             _row(sweep[2], "sph", 24, drag_coefficient=1.0)]  # another resolution: not the seed's
    claim = case_claims.claim_sph_drag_follows_periodic_array(pd.DataFrame(rows))
    assert claim.passed is None
    assert "Re = 0.02, 0.05, 0.1, 0.2, 0.5, 1 (1 of 7 Re ran)" in claim.message(), claim.message()


def _taylor_green_table(errors):
    from validation.cases import TaylorGreen

    exact = -0.78957  # -8 pi^2 / Re at Re = 100 (sph.setups.taylor_green_decay_rate)
    return pd.DataFrame([_row(TaylorGreen(), "sph", nx, decay_rate=exact * (1 + e), decay_rate_exact=exact)
                         for nx, e in errors.items()])


def test_the_taylor_green_refinement_claim_reads_every_refinement_not_only_the_last():
    # the seed's scheme as the paper tier runs it: 11.1 / 15.7 / 3.7 % (docs/2026-12-17-sph-parameters-history.md)
    rising_then_falling = case_claims.claim_sph_taylor_green_refines(
        _taylor_green_table({25: 0.111, 50: 0.157, 100: 0.0374}))
    assert rising_then_falling.passed is False
    assert rising_then_falling.measured == pytest.approx(0.111 / 0.157)
    assert "worst step nx = 25 -> 50" in rising_then_falling.note
    falling = case_claims.claim_sph_taylor_green_refines(_taylor_green_table({25: 0.12, 50: -0.05, 100: 0.02}))
    assert falling.passed is True and falling.measured == pytest.approx(2.4)
    one_level = case_claims.claim_sph_taylor_green_refines(_taylor_green_table({100: 0.02}))
    assert one_level.passed is None


def test_sph_against_fem_claim_uses_the_finest_fem_run():
    seed = SphereArray()
    table = pd.DataFrame([_row(seed, "fem", 8, K=2.9), _row(seed, "fem", 20, K=2.8436),
                          _row(seed, "sph", 32, K=2.75)])
    claim = case_claims.claim_sph_sphere_matches_fem(table)
    assert claim.reference == pytest.approx(2.8436) and claim.passed is True


def test_bed_sph_against_fem_claim_judges_the_finest_sph_run_and_reports_the_study():
    from validation.study.instances import BED_STUDY, QUICK_BED

    k_fem = 2.0e-12
    sph = [_row(BED_STUDY, "sph", n, permeability=k_fem * (1 + 40.0 / n**2)) for n in (24, 32, 40, 48)]
    table = pd.DataFrame([*sph, _row(BED_STUDY, "fem", 3, permeability=1.9e-12),
                          _row(BED_STUDY, "fem", 5, permeability=k_fem),
                          _row(QUICK_BED, "sph", 64, permeability=k_fem)])  # another packing: ignored
    claim = bed_claims.claim_bed_sph_vs_fem(table)
    assert claim.reference == pytest.approx(k_fem)
    assert claim.measured == pytest.approx(k_fem * (1 + 40.0 / 48**2))
    assert claim.passed is True
    assert "observed order 2.00" in claim.note and "Richardson 2e-12" in claim.note
    # five times the FEM value at the finest resolution: outside 18 %
    table.loc[3, "permeability"] = 5 * k_fem
    assert bed_claims.claim_bed_sph_vs_fem(table).passed is False
    assert bed_claims.claim_bed_sph_vs_fem(table[table["backend"] == "sph"]).passed is None


def test_the_study_bed_sph_against_the_lbm_reads_both_finest_runs_and_says_when_the_lbm_does_not_fall():
    from validation.study.instances import BED_STUDY, QUICK_BED

    lbm = [_row(BED_STUDY, "lbm", n, permeability=k) for n, k in ((8, 2.48e-12), (12, 2.07e-12), (24, 1.86e-12))]
    table = pd.DataFrame([_row(BED_STUDY, "sph", 64, permeability=2.4e-12, d_p_over_h=12.3),
                          _row(BED_STUDY, "sph", 80, permeability=1.90e-12, d_p_over_h=15.4), *lbm,
                          _row(QUICK_BED, "lbm", 32, permeability=1.0e-12)])  # another packing: ignored
    claim = bed_claims.claim_bed_sph_vs_lbm(table)
    assert claim.measured == pytest.approx(1.90e-12) and claim.reference == pytest.approx(1.86e-12)
    assert claim.passed is True and "d_p = 15.4 h" in claim.note and "not falling" not in claim.note
    table.loc[1, "permeability"] = 2.03e-12  # the measured 80 across: 9 % above the LBM's finest
    assert bed_claims.claim_bed_sph_vs_lbm(table).passed is False
    table.loc[3, "permeability"] = 1.8e-12  # a series that turns: said
    assert "not falling" in bed_claims.claim_bed_sph_vs_lbm(table).note
    assert bed_claims.claim_bed_sph_vs_lbm(table[table["backend"] == "sph"]).passed is None


def test_the_study_bed_sph_and_lbm_are_judged_within_their_combined_uncertainty():
    from validation.study.instances import BED_STUDY

    limit = 1.75e-12
    # the LBM's levels with a little scatter about a second-order law: a band of about 1 %
    lbm = [_row(BED_STUDY, "lbm", n, permeability=limit * (1 + 4.0 / n**2) * (1 + s))
           for n, s in ((12, 2e-3), (16, -2e-3), (24, 1e-3), (32, -1e-3))]

    def sph(limit_sph, levels=(96, 112, 128)):
        return [_row(BED_STUDY, "sph", n, permeability=limit_sph * (1 + 3e5 / n**3.5)) for n in levels]

    same = bed_claims.claim_bed_sph_vs_lbm_uncertainty(pd.DataFrame([*sph(limit), *lbm]))
    assert same.passed is True
    assert 0.0 < same.tolerance <= math.hypot(bed_claims.BED_STUDY_MAX_UNCERTAINTY, bed_claims.BED_STUDY_MAX_UNCERTAINTY)
    assert "SPH at 96, 112, 128 across: GCI" in same.note and "least squares over 4 runs" in same.note
    # an SPH converging 15 % above the LBM's limit: outside both bands together
    assert bed_claims.claim_bed_sph_vs_lbm_uncertainty(pd.DataFrame([*sph(1.15 * limit), *lbm])).passed is False
    # the same SPH law on coarser levels: its GCI is too wide to judge with, so it fails, whatever the values
    coarse = bed_claims.claim_bed_sph_vs_lbm_uncertainty(pd.DataFrame([*sph(limit, (48, 64, 80)), *lbm]))
    assert coarse.passed is False and "uncertainty unusable (SPH" in coarse.note
    # too few levels of either: not evaluated
    assert bed_claims.claim_bed_sph_vs_lbm_uncertainty(pd.DataFrame([*sph(limit)[1:], *lbm])).passed is None
    assert bed_claims.claim_bed_sph_vs_lbm_uncertainty(pd.DataFrame([*sph(limit), *lbm[1:]])).passed is None


def test_the_lbm_against_the_fem_is_judged_on_both_packings_and_waits_for_the_second():
    from validation.study.instances import BED_STUDY, QUICK_BED

    rows = [_row(QUICK_BED, "lbm", 24, permeability=2.0e-12, lbm_wall="bouzidi"),
            _row(QUICK_BED, "fem", 5, permeability=2.1e-12),
            _row(BED_STUDY, "lbm", 16, permeability=1.95e-12), _row(BED_STUDY, "lbm", 24, permeability=1.6e-12),
            _row(BED_STUDY, "fem", 6, permeability=2.0e-12)]
    claim = bed_claims.claim_lbm_bed_vs_fem(pd.DataFrame(rows))
    # the study bed's finest LBM run is the pair farthest from the FEM: 0.8
    assert claim.measured == pytest.approx(1.6e-12) and claim.reference == pytest.approx(2.0e-12)
    assert claim.passed is False
    assert "the quick packed bed: k_LBM / k_FEM = 0.952" in claim.note and "k_LBM / k_FEM = 0.800" in claim.note
    rows[3]["permeability"] = 1.85e-12
    assert bed_claims.claim_lbm_bed_vs_fem(pd.DataFrame(rows)).passed is True
    assert bed_claims.claim_lbm_bed_vs_fem(pd.DataFrame(rows[:3])).passed is None


def test_bed_ergun_claim_averages_the_large_ratios_and_says_how_resolved_they_are():
    from validation.study.instances import paper_beds

    beds = [b for b in paper_beds() if b.diameter_ratio >= 10.0]
    rows = [_row(b, "sph", 32, permeability=(1.1 + 0.1 * i) * 1e-13, ergun_permeability=1e-13)
            for i, b in enumerate(beds)]
    claim = bed_claims.claim_bed_ergun_large_ratio(pd.DataFrame(rows))
    assert claim.measured == pytest.approx(1.25) and claim.passed is False  # 1.1 ... 1.4: mean 25 % above
    # d_p / h = 32 / (D/dp) with h = L0 (validation.adapters.sph_bed.BED_SPH_PARAMETERS)
    assert "3.1, 2.8, 2.4, 2.1 smoothing lengths" in claim.note
    rows = [_row(b, "sph", 32, permeability=1.1e-13, ergun_permeability=1e-13) for b in beds]
    assert bed_claims.claim_bed_ergun_large_ratio(pd.DataFrame(rows)).passed is True
    assert bed_claims.claim_bed_ergun_large_ratio(pd.DataFrame(rows[:3])).passed is None


def test_bed_study_uses_one_packing_at_every_resolution():
    from validation.beds.geometry import sph_bed_geometry
    from validation.study.instances import BED_STUDY, BED_STUDY_RESOLUTIONS

    geometries = [sph_bed_geometry(BED_STUDY, n) for n in BED_STUDY_RESOLUTIONS]
    for n, g in zip(BED_STUDY_RESOLUTIONS, geometries):
        assert g.length == pytest.approx(geometries[0].length, rel=1e-12)
        assert (g.packing.centres == geometries[0].packing.centres).all()
        # every level runs the resolution it names, on one period (BED_STUDY's length is chosen so)
        assert g.lattice.periods == 1 and g.lattice.particles_across(BED_STUDY.bed_diameter) == pytest.approx(n)


def test_a_claim_names_its_quantity_and_the_runs_it_read_failed_ones_included():
    table = pd.DataFrame([_row(SphereArray(solid_fraction=0.2), "fem", 8, K=1.0),  # another case: not read
                          *(_row(SEED_SPHERE, "fem", n, K=2.84) for n in (8, 16)),
                          _row(SEED_SPHERE, "fem", 24, status="error", error="RuntimeError: diverged")])
    (claim,) = evaluate_claims(table, [case_claims.claim_fem_sphere_drag])
    assert claim.quantity == "K" and claim.runs == (1, 2, 3)
    (vs_fem,) = evaluate_claims(table, [case_claims.claim_sph_sphere_matches_fem])
    assert vs_fem.passed is None and vs_fem.runs == (1, 2, 3)  # not evaluated: no sph run, the fem runs it had
    (duct,) = evaluate_claims(table, [case_claims.claim_fem_duct_flow_rate])
    assert duct.passed is None and duct.runs == () and duct.quantity == "flow_rate"


def test_every_study_claim_names_the_quantity_it_measures():
    for claim in evaluate_claims(pd.DataFrame(), claims_module.paper_claims()):
        assert claim.quantity, claim.name


def test_the_force_independence_claim_fails_when_the_two_forces_disagree():
    from validation.study.instances import LINEARITY_BED as QUICK_BED
    from validation.study.instances import QUICK_BED_RESOLUTION

    def table(ratio):
        return pd.DataFrame([_row(QUICK_BED, "sph", QUICK_BED_RESOLUTION, permeability=9e-12, force_ratio=ratio,
                                  darcy_velocity=[3e-5, 1e-4], all_steady=True, darcy_r2=1.0)])

    tolerance = bed_claims.FORCE_INDEPENDENCE_TOLERANCE
    assert bed_claims.claim_bed_force_independence(table(1.0 + 0.5 * tolerance)).passed is True
    assert bed_claims.claim_bed_force_independence(table(1.0 + 2.0 * tolerance)).passed is False
    assert bed_claims.claim_bed_force_independence(pd.DataFrame()).passed is None


def test_the_steadiness_claim_names_a_bed_run_that_did_not_settle():
    from validation.cases import PackedBed

    rows = [_row(PackedBed(diameter_ratio=r), "sph", 32, permeability=1e-12, steady_per_velocity=flags)
            for r, flags in ((5.2, [True]), (7.5, [True, False]), (10.4, [True]))]
    claim = bed_claims.claim_beds_steady(pd.DataFrame(rows))
    assert claim.passed is False and claim.measured == pytest.approx(2 / 3)
    assert "D/dp = 7.5 at 32" in claim.note
    rows[1]["steady_per_velocity"] = [True, True]
    assert bed_claims.claim_beds_steady(pd.DataFrame(rows)).passed is True


def test_the_resolved_sweep_claim_reads_only_resolved_sph_runs_beside_a_fem_run():
    from validation.study.instances import paper_beds

    beds = paper_beds()
    rows = [_row(beds[1], "sph", 60, permeability=2.0e-12, resolved=False),
            _row(beds[1], "sph", 90, permeability=1.1e-12, resolved=True),
            _row(beds[1], "fem", 3, permeability=1.0e-12),
            _row(beds[2], "sph", 102, permeability=0.9e-12, resolved=True)]  # no FEM there: not read
    claim = bed_claims.claim_beds_resolved_sph_vs_fem(pd.DataFrame(rows))
    assert claim.passed is True and claim.measured == pytest.approx(1.1)
    rows[1]["permeability"] = 1.3e-12
    assert bed_claims.claim_beds_resolved_sph_vs_fem(pd.DataFrame(rows)).passed is False
    rows[1]["resolved"] = False  # the finest run not resolved: nothing to judge
    assert bed_claims.claim_beds_resolved_sph_vs_fem(pd.DataFrame(rows)).passed is None


def test_the_resolved_sweep_against_the_lbm_reads_the_lbm_limit_and_says_when_the_lbm_does_not_fall():
    from validation.study.instances import paper_beds

    beds = paper_beds()
    # a second-order LBM series 6.9 % above its limit of 1e-12 at 24 voxels per d_p, as the tier's 15.1 bed
    lbm = [_row(beds[0], "lbm", n, permeability=1.0e-12 * (1 + 40.0 / n**2)) for n in (8, 12, 16, 24)]
    rows = [_row(beds[0], "sph", 121, permeability=1.04e-12, resolved=True), *lbm,
            _row(beds[3], "sph", 174, permeability=0.9e-12, resolved=True),
            *(_row(beds[3], "lbm", n, permeability=1.0e-12) for n in (16, 24))]  # two LBM levels: not read
    claim = bed_claims.claim_beds_resolved_sph_vs_lbm(pd.DataFrame(rows))
    assert claim.passed is True and claim.measured == pytest.approx(1.04, rel=1e-6)
    assert "0.972 at 24 voxels per d_p" in claim.note and "D/dp = 7.5" not in claim.note
    assert "not falling" not in claim.note
    rows[0]["permeability"] = 1.0694e-12  # on the LBM's finest run, 6.9 % above its limit: outside
    assert bed_claims.claim_beds_resolved_sph_vs_lbm(pd.DataFrame(rows)).passed is False
    rows[0]["permeability"] = 1.04e-12
    rows[4]["permeability"] = 1.2e-12  # an LBM series that turns up at its finest: said
    assert "not falling with resolution at D/dp = 5.2" in bed_claims.claim_beds_resolved_sph_vs_lbm(
        pd.DataFrame(rows)).note
    rows[0]["resolved"] = False
    assert bed_claims.claim_beds_resolved_sph_vs_lbm(pd.DataFrame(rows)).passed is None


def _lbm_study(values, resolutions=(8, 12, 16), case=None):
    case = case or SphereArray(solid_fraction=0.125)
    return pd.DataFrame([_row(case, "lbm", n, K=k) for n, k in zip(resolutions, values)]), case


def test_lbm_table_claim_judges_the_table_against_the_gci_band():
    from validation.convergence import grid_convergence_index

    # K = 4.2921 (1 - 0.5 n^-2): monotone, second order; the finest run 0.2 % low
    values = [4.2921 * (1.0 - 0.5 * n**-2) for n in (8, 12, 16)]
    table, case = _lbm_study(values)
    gci = grid_convergence_index([1 / 8, 1 / 12, 1 / 16], values)
    inside = lbm_study.lbm_table_claim(table, "c", "s", case, "K", 4.2921, 0.0)
    assert inside.passed is True and inside.tolerance == pytest.approx(gci)
    # a table value outside that band (the runs converging to 1 % above it) fails
    outside = lbm_study.lbm_table_claim(table, "c", "s", case, "K", 4.2921 / 1.01, 0.0)
    assert outside.passed is False



def test_lbm_table_claim_takes_the_least_squares_band_from_four_runs_on():
    from validation.convergence import least_squares_uncertainty

    # second order with a scatter of +-0.05 % about it, as the lattice positions leave it
    resolutions = (12, 14, 16, 19, 22, 26)
    scatter = 5e-4 * np.array([1, -1, 1, -1, 1, -1])
    values = [4.2921 * (1.0 - 2.0 * n**-2) * (1.0 + e) for n, e in zip(resolutions, scatter)]
    table, case = _lbm_study(values, resolutions)
    study = least_squares_uncertainty([1 / n for n in resolutions], values)
    inside = lbm_study.lbm_table_claim(table, "c", "s", case, "K", 4.2921, 0.0)
    assert inside.passed is True and inside.tolerance == pytest.approx(study.relative_uncertainty)
    assert "least squares over 6 runs" in inside.note
    assert lbm_study.lbm_table_claim(table, "c", "s", case, "K", 4.2921 * 1.02, 0.0).passed is False
    # scatter with no trend (a centred sphere's K from one voxel count to the next): a wide band, failed
    noise, case = _lbm_study([4.25 * (1.0 + 4e-3 * (-1) ** i) for i in range(6)], resolutions)
    claim = lbm_study.lbm_table_claim(noise, "c", "s", case, "K", 4.25, 0.0)
    assert claim.passed is False and "above" in claim.note


def test_lbm_table_claim_fails_without_an_error_estimate_and_on_a_wide_band():
    oscillating, case = _lbm_study([4.0, 4.3, 4.25])
    claim = lbm_study.lbm_table_claim(oscillating, "c", "s", case, "K", 4.25, 0.0)
    assert claim.passed is False and "no error estimate" in claim.note
    # converging slowly (first order, 20 % off at 8): a GCI above the cap fails, whatever the table says
    slow, case = _lbm_study([4.0 * (1.0 - 1.6 / n) for n in (8, 12, 16)])
    claim = lbm_study.lbm_table_claim(slow, "c", "s", case, "K", 4.0 * (1 - 1.6 / 16), 0.0)
    assert claim.passed is False and "above" in claim.note
    two, case = _lbm_study([4.0, 4.1], resolutions=(8, 12))
    assert lbm_study.lbm_table_claim(two, "c", "s", case, "K", 4.1, 0.0).passed is None


def _lbm_bed_rows(levels=(8, 12, 16, 24), slow_ratio=None):
    """Every seed bed at ``levels``: k = k_0 (1 + 10 / n^2) (band ~2 %), first order at ``slow_ratio``."""
    from validation.study.instances import paper_beds

    rows = []
    for bed in paper_beds():
        k_0 = 1e-12 / bed.diameter_ratio
        for n in levels:
            error = 2.0 / n if bed.diameter_ratio == slow_ratio else 10.0 / n**2
            rows.append(_row(bed, "lbm", n, permeability=k_0 * (1.0 + error)))
    return rows


def test_lbm_beds_uncertainty_passes_when_every_bed_is_bounded_and_names_the_one_that_is_not():
    claim = bed_claims.claim_lbm_beds_uncertainty(pd.DataFrame(_lbm_bed_rows()))
    assert claim.passed is True and claim.measured == 1.0
    assert "D/dp = 15.1: 0.0" in claim.note and "p 2.00" in claim.note
    # one bed converging at first order (8 % above its limit at 24 voxels): its band is wide, the claim fails
    claim = bed_claims.claim_lbm_beds_uncertainty(pd.DataFrame(_lbm_bed_rows(slow_ratio=10.4)))
    assert claim.passed is False and claim.measured == pytest.approx(7 / 8)
    band = float(claim.note.split("D/dp = 10.4: ")[1].split(" ")[0])
    assert band > bed_claims.LBM_BED_MAX_UNCERTAINTY


def test_lbm_beds_uncertainty_fails_on_the_measured_15_1_series_and_waits_for_four_levels():
    from validation.study.instances import paper_beds

    rows = _lbm_bed_rows()
    # the 15.1 bed as measured (docs/2026-12-17-lbm.md, "15.1 at four levels"): the last step
    # falls a third of what second order predicts from the one before, so no power law holds it
    measured = {8: 1.2732e-13, 12: 1.1439e-13, 16: 1.0949e-13, 24: 1.0822e-13}
    voxels = {8: 8.18, 12: 11.82, 16: 15.91, 24: 24.09}
    for row in rows:
        if row["param_diameter_ratio"] == 15.1:
            n = int(row["resolution"])
            row.update(permeability=measured[n], lattice_voxels_per_diameter=voxels[n])
    claim = bed_claims.claim_lbm_beds_uncertainty(pd.DataFrame(rows))
    assert claim.passed is False and claim.measured == pytest.approx(7 / 8)
    three = [r for r in _lbm_bed_rows() if not (r["param_diameter_ratio"] == paper_beds()[2].diameter_ratio
                                                 and r["resolution"] == 24)]
    claim = bed_claims.claim_lbm_beds_uncertainty(pd.DataFrame(three))
    assert claim.passed is None and "fewer than 4 successful LBM levels at D/dp = 6.6" in claim.note


def test_every_lbm_table_claim_has_a_three_level_study_in_the_paper_tier():
    from validation.study.instances import LBM_CYLINDER_FRACTIONS, PAPER_SPHERE_FRACTIONS
    from validation.study.tiers import tier_specs

    specs = [s for s in tier_specs("paper") if s.backend == "lbm"]
    for name, fractions in (("sphere-array", PAPER_SPHERE_FRACTIONS), ("cylinder-array", LBM_CYLINDER_FRACTIONS)):
        for c in fractions:
            levels = {s.resolution for s in specs
                      if s.case.cli_name == name and s.case.solid_fraction == c}
            assert len(levels) >= 3, (name, c, levels)
