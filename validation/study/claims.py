"""The study's claims: what the suite asserts about the seed's cases, one function each.

Each function reads the campaign table and returns a :class:`validation.claims.Claim`
(the machinery is in :mod:`validation.claims`); :func:`claims_for_tier` lists the claims
each tier's campaign is meant to evaluate. The cases they read are the named instances of
:mod:`validation.study.instances`, the same objects the tiers run.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable

import numpy as np
import pandas as pd

from validation.adapters.sph_bed import BED_SPH_PARAMETERS, STEADY_TOLERANCE
from validation.beds.porosity import mean_porosity_benyahia_oneil, mean_porosity_dixon, mean_porosity_foumeny
from validation.cases import Case, CylinderArray, Pipe, PlanePoiseuille, RectangularDuct, SphereArray, TaylorGreen
from validation.claims import (
    Claim,
    convergence_claim,
    finest_claim,
    finest_ok,
    judge,
    missing,
    run_labels,
    select_runs,
    why_missing,
)
from validation.convergence import (
    convergence_study,
    grid_convergence_index,
    least_squares_uncertainty,
    spacing_from_counts,
)
from validation.references import reference_values
from validation.study.instances import (
    BED_STUDY,
    CYLINDER_FRACTIONS,
    FEM_MESH_ERROR,
    FEM_SHRINK_EFFECT,
    LBM_CYLINDER_FRACTIONS,
    LINEARITY_BED,
    PAPER_CYLINDER_FRACTIONS,
    PAPER_SPHERE_FRACTIONS,
    QUICK_BED,
    QUICK_BED_RESOLUTION,
    SEED_BED_RESOLUTION,
    SEED_SPH_RESOLUTION,
    SEED_SPHERE,
    SPH_BED_STATED_ACCURACY,
    STEADY_CHANNEL,
    paper_beds,
)

__all__ = ["CLAIMS", "LBM_BED_MAX_UNCERTAINTY", "PAPER_BED_CLAIMS", "LBMStudy", "claims_for_tier", "lbm_resolution_study",
           "paper_claims"]


def claim_fem_sphere_drag(table: pd.DataFrame) -> Claim:
    return finest_claim(
        table, "fem-sphere-array-K",
        "FEM drag K of a sphere in the seed's periodic cell (c = pi/48) matches the periodic-array value",
        SEED_SPHERE, "fem", "K", "K_periodic", 1e-3,
        "docs/targets.md: FEM converged to about 0.1 % (0.06 % measured at 20 elements across); "
        "docs/reference-facts.md: the series is good to ~0.1 % at c <= 0.125")


def _at_resolution(rows: pd.DataFrame, resolution: float) -> pd.DataFrame:
    """The rows of ``rows`` at ``resolution`` (to round-off)."""
    return rows[np.isclose(rows["resolution"].astype(float), resolution)] if not rows.empty else rows


def claim_sph_sphere_drag(table: pd.DataFrame) -> Claim:
    name = "sph-sphere-array-K"
    statement = "SPH drag K at the seed's resolution (L0 = 6.25 um) matches the periodic-array value"
    tolerance, source = 0.05, "seed (Navvab Kashani et al.), Fig. 3: SPH within about 5 % of its reference"
    reference = reference_values(SEED_SPHERE).get("K_periodic")
    rows = _at_resolution(select_runs(table, SEED_SPHERE, "sph"), SEED_SPH_RESOLUTION)
    ok = rows[rows["status"] == "ok"] if not rows.empty else rows
    read = {"quantity": "K", "runs": run_labels(rows)}
    if ok.empty or "K" not in ok:
        return missing(name, statement, tolerance, source, why_missing(rows, "sph", "the seed sphere cell"), **read)
    return judge(name, statement, float(ok.iloc[-1]["K"]), reference, tolerance, source, **read)


def claim_sph_sphere_matches_fem(table: pd.DataFrame) -> Claim:
    name = "sph-sphere-array-K-vs-fem"
    statement = "SPH drag K at the seed's resolution lies within 5 % of the FEM value in the same cell"
    tolerance, source = 0.05, "seed (Navvab Kashani et al.), Fig. 3: SPH within about 5 % of its reference"
    rows = _at_resolution(select_runs(table, SEED_SPHERE, "sph"), SEED_SPH_RESOLUTION)
    ok = rows[rows["status"] == "ok"] if not rows.empty else rows
    fem_rows, fem = finest_ok(table, SEED_SPHERE, "fem", "K")
    read = {"quantity": "K", "runs": run_labels(rows, fem_rows)}
    if ok.empty or "K" not in ok or fem is None:
        return missing(name, statement, tolerance, source,
                        why_missing(rows if fem is not None else fem_rows,
                                     "sph" if fem is not None else "fem", "the seed sphere cell"), **read)
    return judge(name, statement, float(ok.iloc[-1]["K"]), float(fem["K"]), tolerance, source,
                  note=f"FEM at resolution {fem['resolution']:g}", **read)


def claim_sph_drag_follows_periodic_array(table: pd.DataFrame) -> Claim:
    """Which reference the SPH C_d of the seed's Figure 3 follows: the periodic array or Clift."""
    name = "sph-drag-follows-periodic-array"
    statement = ("Over the seed's Re sweep the SPH C_d of the periodic cell is closer to the periodic-array value "
                 "than to Clift's isolated-sphere correlation (docs/reference-facts.md: the seed's comparison mixes them)")
    source = "the measured ratio of the mean relative distances to Clift and to the periodic array must exceed 1"
    rows = table[(table["backend"] == "sph") & (table["case"] == "sphere-array") & (table["status"] == "ok")] \
        if not table.empty and "case" in table else table
    if rows.empty or "drag_coefficient" not in rows:
        return missing(name, statement, 0.0, source, "no successful sph sphere-array run", "at_least",
                       quantity="drag_coefficient")
    rows = _at_resolution(rows, SEED_SPH_RESOLUTION)
    read = {"quantity": "drag_coefficient", "runs": run_labels(rows)}
    to_periodic, to_clift = [], []
    for _, row in rows.iterrows():
        case = SphereArray(solid_fraction=float(row["param_solid_fraction"]), re=float(row["param_re"]))
        refs = reference_values(case)
        cd = float(row["drag_coefficient"])
        to_periodic.append(abs(cd / refs["drag_coefficient_periodic"] - 1))
        to_clift.append(abs(cd / refs["drag_coefficient_clift"] - 1))
    if not to_periodic:
        return missing(name, statement, 0.0, source, "no sph sphere-array run at the seed's resolution", "at_least",
                       **read)
    ratio = float(np.mean(to_clift) / max(np.mean(to_periodic), 1e-300))
    return judge(name, statement, ratio, 1.0, 0.0, source, "at_least",
                  note=f"{len(to_periodic)} Re values; mean distance to the periodic array "
                       f"{np.mean(to_periodic):.3g}, to Clift {np.mean(to_clift):.3g}", **read)


def claim_sph_sphere_order(table: pd.DataFrame) -> Claim:
    return convergence_claim(
        table, "sph-sphere-array-order", "SPH drag K converges to the periodic-array value at order >= 1",
        SEED_SPHERE, "sph", "K", "K_periodic", 1.0, 0.0,
        "docs/targets.md: first order, the least the suite requires of a consistent scheme")


def claim_sph_poiseuille_order(table: pd.DataFrame) -> Claim:
    return convergence_claim(
        table, "sph-plane-poiseuille-order", "SPH start-up Poiseuille flow rate converges to the Morris series at order >= 1",
        PlanePoiseuille(), "sph", "flow_rate", "flow_rate", 1.0, 0.0,
        "docs/targets.md: first order, the least the suite requires of a consistent scheme")


_FEM_CHANNEL_TOLERANCE = (1e-3, "docs/targets.md: FEM converged to about 0.1 % (duct, pipe within 1.1e-4 at 4)")


def claim_fem_poiseuille_flow_rate(table: pd.DataFrame) -> Claim:
    return finest_claim(table, "fem-plane-poiseuille-flow-rate",
                         "FEM flow rate of plane Poiseuille flow matches the analytic value",
                         PlanePoiseuille(), "fem", "flow_rate", "flow_rate", *_FEM_CHANNEL_TOLERANCE)


def claim_fem_duct_flow_rate(table: pd.DataFrame) -> Claim:
    return finest_claim(table, "fem-duct-flow-rate",
                         "FEM flow rate of the rectangular duct matches White's series (eq. 3-48)",
                         RectangularDuct(), "fem", "flow_rate", "flow_rate", *_FEM_CHANNEL_TOLERANCE)


def claim_fem_pipe_flow_rate(table: pd.DataFrame) -> Claim:
    return finest_claim(table, "fem-pipe-flow-rate", "FEM flow rate of the pipe matches Hagen-Poiseuille",
                         Pipe(), "fem", "flow_rate", "flow_rate", *_FEM_CHANNEL_TOLERANCE)



def _cylinder_claim(solid_fraction: float) -> Callable[[pd.DataFrame], Claim]:
    def claim(table: pd.DataFrame) -> Claim:
        return finest_claim(
            table, f"fem-cylinder-array-c{solid_fraction:g}",
            f"FEM drag F/(mu U) of a square array of cylinders at c = {solid_fraction:g} matches Sangani & Acrivos",
            CylinderArray(solid_fraction=solid_fraction), "fem", "F_over_mu_U", "F_over_mu_U",
            2e-3, "docs/targets.md: FEM within 0.2 % of Sangani & Acrivos' (1982) table (0.02 % measured at 32)")

    claim.__name__ = f"claim_fem_cylinder_array_c{solid_fraction:g}"
    return claim


def _taylor_green_errors(table: pd.DataFrame) -> tuple[pd.DataFrame, pd.DataFrame]:
    rows = select_runs(table, TaylorGreen(), "sph")
    ok = rows[rows["status"] == "ok"] if not rows.empty else rows
    if not ok.empty and "decay_rate" in ok:
        ok = ok[ok["decay_rate"].notna()].sort_values("resolution")
    return rows, ok


def claim_sph_taylor_green_stable(table: pd.DataFrame) -> Claim:
    name = "sph-taylor-green-stable"
    statement = "SPH (shifting, non-negative pressure) runs the Taylor-Green vortex to t = 2 without blowing up"
    source = ("docs/targets.md: stable to t = 2 (PySPH 1.0b2's ISPH without shifting blew up at t = 0.65, "
              "nx = 50); the time reached must be the end time to one time step")
    rows, ok = _taylor_green_errors(table)
    read = {"quantity": "simulated_time", "runs": run_labels(rows)}
    if ok.empty:
        return missing(name, statement, 0.0, source, why_missing(rows, "sph", "taylor-green"), **read)
    best = ok.iloc[-1]
    error = float(best["decay_rate"] / best["decay_rate_exact"] - 1.0)
    return judge(name, statement, float(best["simulated_time"]), TaylorGreen().end_time,
                  float(best["time_step"]) / TaylorGreen().end_time, source, **read,
                  note=f"nx = {best['resolution']:g}; decay-rate error {error:+.1%} (not part of this claim: "
                       f"see sph-taylor-green-decay-rate in the paper tier)")


def claim_sph_taylor_green_decay(table: pd.DataFrame) -> Claim:
    name = "sph-taylor-green-decay-rate"
    statement = "SPH decays the Taylor-Green vortex at the exact rate -8 pi^2 / Re"
    tolerance = 0.05
    source = "docs/targets.md: 5 % on the decay rate at nx = 100 (the seed's Fig. 3 accuracy)"
    rows, ok = _taylor_green_errors(table)
    read = {"quantity": "decay_rate", "runs": run_labels(rows)}
    if ok.empty:
        return missing(name, statement, tolerance, source, why_missing(rows, "sph", "taylor-green"), **read)
    best = ok.iloc[-1]
    return judge(name, statement, float(best["decay_rate"]), float(best["decay_rate_exact"]), tolerance,
                  source, note=f"nx = {best['resolution']:g}, t = {best['simulated_time']:.3g}", **read)


def claim_sph_taylor_green_refines(table: pd.DataFrame) -> Claim:
    name = "sph-taylor-green-error-falls"
    statement = "The SPH Taylor-Green decay-rate error falls as the resolution doubles"
    source = "a consistent discretisation: its error must fall under refinement"
    rows, ok = _taylor_green_errors(table)
    read = {"quantity": "decay_rate", "runs": run_labels(rows)}
    if len(ok) < 2:
        return missing(name, statement, 0.0, source,
                        why_missing(rows, "sph", "taylor-green at two or more resolutions"), "at_least", **read)
    err = (ok["decay_rate"] / ok["decay_rate_exact"] - 1.0).abs().to_numpy()
    ratio = float(err[-2] / err[-1]) if err[-1] > 0 else float("inf")
    return judge(name, statement, ratio, 1.0, 0.0, source, "at_least",
                  note=f"error ratio coarse/fine at nx = {', '.join(f'{r:g}' for r in ok['resolution'])}: "
                       f"{', '.join(f'{e:.3g}' for e in err)}", **read)


CLAIMS: list[Callable[[pd.DataFrame], Claim]] = [
    claim_fem_sphere_drag,
    claim_sph_taylor_green_stable,
    *(_cylinder_claim(c) for c in CYLINDER_FRACTIONS),
    claim_fem_poiseuille_flow_rate,
    claim_fem_duct_flow_rate,
    claim_fem_pipe_flow_rate,
    claim_sph_poiseuille_order,
]


# --- Micro-packed beds (validation.adapters.sph_bed) -----------------------------------------

def _bed_rows(table: pd.DataFrame, cases, resolution: float | None) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(all rows, successful rows) of the SPH runs of ``cases`` (at ``resolution`` if given)."""
    parts = [select_runs(table, case, "sph") for case in cases]
    parts = [p for p in parts if not p.empty]
    rows = pd.concat(parts) if parts else table.iloc[0:0]
    if not rows.empty and resolution is not None:
        rows = rows[np.isclose(rows["resolution"].astype(float), resolution)]
    ok = rows[rows["status"] == "ok"] if not rows.empty else rows
    if not ok.empty and "permeability" in ok:
        ok = ok[ok["permeability"].notna()]
    elif not ok.empty:
        ok = ok.iloc[0:0]
    return rows, ok


#: Tolerance of the force-independence claim: see claim_bed_force_independence.
FORCE_INDEPENDENCE_TOLERANCE = 2 * STEADY_TOLERANCE


def claim_bed_force_independence(table: pd.DataFrame) -> Claim:
    """The quick-tier SPH bed gives one permeability at two body forces.

    With fixed particles there is no repulsion, no shifting and no convective term
    (``BED_SPH_PARAMETERS``, ``sph.parameters.SPHParameters.fixed_particles``), so the
    discrete bed problem is linear in the body force, which is why one steady run per
    bed gives k. With the accelerated solver (the default) both forces are solved from rest,
    independently, so the ratio measures anything in the scheme that is not linear in
    the force (the PPE tolerance, the pressure gauge, a clipped quantity) plus each
    solve's distance from its fixed point. With time stepping the second run continues
    from the first one's state scaled to the second force, and the ratio measures how far
    the first run was from steady when its test stopped it. Tolerance: a time-stepped run
    stops when U changes by less than STEADY_TOLERANCE over a window
    (``validation.adapters.sph_bed``), so two steady runs may differ by up to twice that;
    an accelerated solve at ``sph.steady.DEFAULT_RTOL`` came within 3e-5 of the time-stepped k
    (docs/2026-12-17-sph-bed-sweep.md, "Steady state by acceleration"), well inside it.
    """
    name = "sph-bed-force-independence"
    statement = (f"The coarse SPH bed (D/dp = {LINEARITY_BED.diameter_ratio:g}) gives the same permeability at two body "
                 "forces: k(g_2) / k(g_1) = 1")
    source = ("validation.adapters.sph_bed: each run is steady to STEADY_TOLERANCE = 1e-3 relative change of U "
              "per window, so two runs agree to twice that")
    rows, ok = _bed_rows(table, (LINEARITY_BED,), QUICK_BED_RESOLUTION)
    read = {"quantity": "force_ratio", "runs": run_labels(rows)}
    if ok.empty or "force_ratio" not in ok or ok["force_ratio"].isna().all():
        return missing(name, statement, FORCE_INDEPENDENCE_TOLERANCE, source,
                       why_missing(rows, "sph", "the quick packed bed at two forces"), **read)
    best = ok.iloc[-1]
    u = best.get("darcy_velocity")
    spread = f"U = {', '.join(f'{v:.3g}' for v in u)} m/s; " if isinstance(u, (list, tuple)) else ""
    note = (f"resolution {best['resolution']:g}; {spread}steady at every force: {best.get('all_steady')}; "
            f"Darcy R^2 through the origin {best.get('darcy_r2', float('nan')):.6f} (linear by construction, not judged)")
    return judge(name, statement, float(best["force_ratio"]), 1.0, FORCE_INDEPENDENCE_TOLERANCE, source, note=note,
                 **read)


def claim_bed_porosity(table: pd.DataFrame) -> Claim:
    """The generated bed's mean porosity against Foumeny's correlation (seed eq 7)."""

    name = "bed-porosity-foumeny"
    statement = ("The mean porosity of the quick-tier packing (D/dp = 5.2) matches Foumeny's correlation "
                 "(seed eq 7)")
    tolerance = 0.06
    source = ("docs/2026-12-17-packing.md (benchmarks/packing.py, seeds 1-3): LS packings within 0.024 of Foumeny "
              "for the seed's 2.2 dp cells, i.e. 6 % at D/dp = 5.2")
    reference = mean_porosity_foumeny(QUICK_BED.diameter_ratio)
    rows, ok = _bed_rows(table, (QUICK_BED,), QUICK_BED_RESOLUTION)
    read = {"quantity": "porosity", "runs": run_labels(rows)}
    if ok.empty or "porosity" not in ok:
        return missing(name, statement, tolerance, source, why_missing(rows, "sph", "the quick packed bed"), **read)
    best = ok.iloc[-1]
    note = (f"Benyahia-O'Neill {mean_porosity_benyahia_oneil(QUICK_BED.diameter_ratio):.4f}, Dixon "
            f"{mean_porosity_dixon(QUICK_BED.diameter_ratio):.4f}; slice {best.get('bed_length_dp', float('nan')):.3g} dp")
    return judge(name, statement, float(best["porosity"]), reference, tolerance, source, note=note, **read)


def claim_beds_steady(table: pd.DataFrame) -> Claim:
    """Every SPH bed run of the campaign reached its steady state.

    A permeability is a steady-state quantity (seed eq. 1: k = mu U / (dP/L)). An SPH
    bed run solved by Anderson acceleration (``validation.adapters.sph_bed.STEADY_SOLVER``,
    the default) is steady when its last step changed the velocity by less than
    ``sph.steady.DEFAULT_RTOL`` times the first step from rest;
    a time-stepped one when U changes by less than STEADY_TOLERANCE over a window. Either
    may instead hit its step cap (fewer below 24 across, the smoke-level
    runs) and then is not steady. This claim counts the runs of every SPH bed run of the table, each body force of each bed
    and resolution, that ended steady; one that did not is named in the note.
    """
    name = "sph-beds-steady"
    statement = ("Every SPH packed-bed run reached steady state (accelerated: fixed-point residual below 1e-4; "
                 "time stepping: relative change of U per window below 1e-3)")
    source = ("seed eq. 1 (k from the steady flow); sph.steady.DEFAULT_RTOL, "
              "validation.adapters.sph_bed.STEADY_TOLERANCE")
    rows = table[(table["case"] == "packed-bed") & (table["backend"] == "sph")] if "case" in table else table.iloc[0:0]
    read = {"quantity": "steady_per_velocity", "runs": run_labels(rows)}
    ok = rows[rows["status"] == "ok"] if not rows.empty else rows
    if ok.empty or "steady_per_velocity" not in ok:
        return missing(name, statement, 0.0, source, why_missing(rows, "sph", "a packed bed"), "at_least", **read)
    runs, unsteady = 0, []
    for _, row in ok.iterrows():
        flags = row["steady_per_velocity"]
        if not isinstance(flags, (list, tuple, np.ndarray)):
            continue
        runs += len(flags)
        if not all(flags):
            unsteady.append(f"D/dp = {row['param_diameter_ratio']:g} at {row['resolution']:g}")
    if runs == 0:
        return missing(name, statement, 0.0, source, "no SPH bed run recorded its steadiness", "at_least", **read)
    fraction = (len(ok) - len(unsteady)) / len(ok)
    note = (f"{len(ok)} bed runs, {runs} body-force runs; not steady: {', '.join(unsteady)}" if unsteady
            else f"{len(ok)} bed runs, {runs} body-force runs, all steady")
    return judge(name, statement, fraction, 1.0, 0.0, source, "at_least", note=note, **read)


def claim_bed_ergun_large_ratio(table: pd.DataFrame) -> Claim:
    """Mean k_SPH / k_Ergun over the beds with D/dp >= 10 is 1 within 20 %."""

    name = "sph-beds-ergun-large-ratio"
    statement = ("SPH bed permeability approaches Ergun's (at each packing's porosity) for D/dp >= 10: "
                 "mean k_SPH / k_Ergun over D/dp = 10.4, 11.6, 13.1, 15.1 within 20 % of 1")
    tolerance = 0.2
    source = ("seed, Fig. 6 and conclusion: 'in line with that given by the Ergun model for D/dp > 10' (no "
              "number given; 20 % is this suite's reading of 'in line' in Fig. 6)")
    beds = [b for b in paper_beds() if b.diameter_ratio >= 10.0]
    rows, ok = _bed_rows(table, beds, SEED_BED_RESOLUTION)
    read = {"quantity": "permeability", "runs": run_labels(rows)}
    if len(ok) < len(beds) or "ergun_permeability" not in ok:
        return missing(name, statement, tolerance, source,
                        why_missing(rows, "sph", "the D/dp >= 10 seed beds at 32 across") +
                        f" ({len(ok)} of {len(beds)} ok)", **read)
    ratios = ok["permeability"].astype(float) / ok["ergun_permeability"].astype(float)
    # what the study bed says about these runs: its SPH k is within 5 % of the FEM's only
    # from d_p ~ 15 h (docs/2026-12-13-sph-bed-runs.md, "Resolution")
    spans = ok["resolution"].astype(float) / (ok["param_diameter_ratio"].astype(float)
                                              * BED_SPH_PARAMETERS["h_over_spacing"])  # d_p / h
    return judge(name, statement, float(ratios.mean()), 1.0, tolerance, source,
                  note=f"k_SPH / k_Ergun: {', '.join(f'{r:.3g}' for r in ratios)}; d_p spans "
                       f"{', '.join(f'{n:.1f}' for n in spans)} smoothing lengths (the study bed's SPH k "
                       f"is within 5 % of the FEM's from ~15)", **read)


def _resolution_study_note(resolutions: np.ndarray, values: np.ndarray) -> str:
    """Celik et al.'s (2008) study of the finest three runs, in words (no reference)."""

    if len(resolutions) < 3:
        return f"{len(resolutions)} resolutions: no convergence study"
    try:
        study = convergence_study(spacing_from_counts(resolutions, 1), values)
    except ValueError as error:
        return f"convergence study: {error}"
    if study.convergence_type != "monotonic":
        return f"convergence {study.convergence_type}"
    return (f"monotonic, observed order {study.observed_order:.2f}, Richardson {study.extrapolated:.3g}, "
            f"GCI fine {study.gci_fine:.2g}")


def claim_bed_sph_vs_fem(table: pd.DataFrame) -> Claim:
    """The SPH bed permeability at the finest resolution of its study against the FEM's."""

    name = "sph-bed-k-vs-fem"
    statement = ("SPH permeability of the D/dp = 5.2 study bed at the finest resolution of its study "
                 "(up to 80 particles across D) lies within 18 % of the FEM permeability of the same packing")
    tolerance = 0.18
    source = ("5 %: the seed's SPH accuracy on its sphere benchmark (Fig. 3); 13 %: the FEM bed's estimated "
              "error (reference.bed: >= 2 % from the mesh, +11 % from the 1 % sphere shrink)")
    rows = select_runs(table, BED_STUDY, "sph")
    ok = rows[rows["status"] == "ok"] if not rows.empty else rows
    if not ok.empty and "permeability" in ok:
        ok = ok[ok["permeability"].notna()]
    fem_rows, fem = finest_ok(table, BED_STUDY, "fem", "permeability")
    read = {"quantity": "permeability", "runs": run_labels(rows, fem_rows)}
    if ok.empty or "permeability" not in ok or fem is None:
        return missing(name, statement, tolerance, source,
                        why_missing(rows if fem is not None else fem_rows,
                                     "sph" if fem is not None else "fem", "the D/dp = 5.2 study bed"), **read)
    resolutions = ok["resolution"].to_numpy(float)
    k = ok["permeability"].to_numpy(float)
    note = (f"SPH k at {', '.join(f'{r:g}' for r in resolutions)} across: {', '.join(f'{v:.3g}' for v in k)} "
            f"m^2 ({_resolution_study_note(resolutions, k)}); FEM at {fem['resolution']:g} elements per d_p")
    return judge(name, statement, float(k[-1]), float(fem["permeability"]), tolerance, source, note=note, **read)


def claim_beds_resolved_sph_vs_fem(table: pd.DataFrame) -> Claim:
    """The resolved SPH sweep against the FEM on the same packings, wherever both exist.

    The finest run of the sweep (d_p >= 15.38 h, :func:`validation.study.instances.sph_bed_sweep_resolutions`)
    of each seed bed against the finest FEM run of the same case; measured: the ratio
    k_SPH / k_FEM farthest from 1, with every bed's ratio in the note. Tolerance as for
    the study bed (claim sph-bed-k-vs-fem): 5 % SPH, 13 % FEM.
    """
    name = "sph-beds-resolved-k-vs-fem"
    statement = ("Resolved SPH (d_p >= 15.38 h) gives the FEM permeability of the same packing within 18 % at every "
                 "seed bed the FEM reaches")
    tolerance = 0.18
    source = ("as sph-bed-k-vs-fem: 5 % the SPH's accuracy at the threshold (validation.adapters.sph, RUNNERS), 13 % "
              "the FEM bed's estimated error (docs/2026-12-13-fem-bed.md)")
    pairs, all_rows = [], []
    for bed in paper_beds():
        rows, sph = finest_ok(table, bed, "sph", "permeability")
        fem_rows, fem = finest_ok(table, bed, "fem", "permeability")
        all_rows += [rows, fem_rows]
        if sph is not None and fem is not None and bool(sph.get("resolved")):
            pairs.append((bed.diameter_ratio, float(sph["permeability"]) / float(fem["permeability"])))
    read = {"quantity": "permeability", "runs": run_labels(*all_rows)}
    if not pairs:
        return missing(name, statement, tolerance, source,
                       "no seed bed has both a resolved SPH run and a FEM run in the campaign", **read)
    worst = max(pairs, key=lambda pair: abs(pair[1] - 1.0))
    note = "k_SPH / k_FEM: " + ", ".join(f"{ratio:.3f} at D/dp = {r:g}" for r, ratio in pairs)
    return judge(name, statement, worst[1], 1.0, tolerance, source, note=note, **read)



def claim_beds_resolved_sph_vs_lbm(table: pd.DataFrame) -> Claim:
    """The resolved SPH sweep against the LBM on the same packings, wherever both exist.

    The FEM of claim sph-beds-resolved-k-vs-fem shrinks its spheres by 1 %, which raises its
    k by ~11 % (docs/2026-12-13-fem-bed.md); the LBM keeps them whole, so it is the
    reference the SPH's resolution threshold should have been set against. Measured: the
    ratio k_SPH / k_LBM farthest from 1 over the seed beds with a resolved SPH run and at
    least two LBM levels, the LBM at its finest. The LBM beds run with Bouzidi's walls
    (validation.adapters.lbm.BED_WALL), whose k falls monotonically with resolution at
    about second order at every level measured (D/dp = 5.2 at 8-48 voxels per d_p, 6.6 at
    8-32: docs/2026-12-17-lbm.md, "Bouzidi walls on the beds"), so the finest run lies above
    its limit (at 24 voxels per d_p 3.8 % above the 5.2 limit of 1.94e-12 m^2, on which the
    half-way and Bouzidi series agree) and a ratio above 1 understates the SPH's excess; the
    note names any series that does not fall, where that reading does not hold.  (The
    half-way walls used before turned: their finest tier runs lay 3.7-3.9 % below the 5.2
    limit, "The 5.2 bed at 48 voxels per d_p, on two more places".)
    """
    name = "sph-beds-resolved-k-vs-lbm"
    statement = ("Resolved SPH (d_p >= 15.38 h) gives the permeability of the LBM at its finest on the same packing "
                 f"(spheres whole) within {100 * SPH_BED_STATED_ACCURACY:.0f} % at every seed bed where both ran")
    tolerance = SPH_BED_STATED_ACCURACY
    source = ("5 %: the accuracy the SPH bed threshold states (validation.adapters.sph, RUNNERS); nothing is added for "
              "the LBM: with Bouzidi walls its k falls monotonically with resolution (5.2: 8-48 voxels per d_p, 6.6: "
              "8-32), so its error can only make the measured excess smaller (the finest tier run lies ~4 % above the "
              "5.2 limit: docs/2026-12-17-lbm.md, \"Bouzidi walls on the beds\")")
    pairs, not_falling, all_rows = [], [], []
    for bed in paper_beds():
        rows, sph = finest_ok(table, bed, "sph", "permeability")
        lbm_rows = select_runs(table, bed, "lbm")
        all_rows += [rows, lbm_rows]
        lbm_ok = lbm_rows[lbm_rows["status"] == "ok"] if not lbm_rows.empty else lbm_rows
        if sph is None or not bool(sph.get("resolved")) or len(lbm_ok) < 2:
            continue
        k_lbm = lbm_ok["permeability"].to_numpy(float)
        if not np.all(np.diff(k_lbm) < 0.0):
            not_falling.append(f"{bed.diameter_ratio:g}")
        pairs.append((bed.diameter_ratio, float(sph["permeability"]) / k_lbm[-1], float(lbm_ok["resolution"].iloc[-1])))
    read = {"quantity": "permeability", "runs": run_labels(*all_rows)}
    if not pairs:
        return missing(name, statement, tolerance, source,
                       "no seed bed has both a resolved SPH run and two LBM levels in the campaign", **read)
    worst = max(pairs, key=lambda pair: abs(pair[1] - 1.0))
    note = "k_SPH / k_LBM: " + ", ".join(f"{ratio:.3f} at D/dp = {r:g} (LBM {n:g} voxels per d_p)"
                                        for r, ratio, n in pairs)
    if not_falling:
        note += f"; LBM k not falling with resolution at D/dp = {', '.join(not_falling)}"
    return judge(name, statement, worst[1], 1.0, tolerance, source, note=note, **read)


# --- Lattice Boltzmann (validation.adapters.lbm) -----------------------------------------

_LBM_NOTE = "docs/2026-12-17-lbm.md"


def claim_lbm_sphere_drag(table: pd.DataFrame) -> Claim:
    return finest_claim(
        table, "lbm-sphere-array-K",
        "LBM drag K of a sphere in the seed's periodic cell (c = pi/48) matches the periodic-array value",
        SEED_SPHERE, "lbm", "K", "K_periodic", 1e-2,
        f"{_LBM_NOTE}: Bouzidi walls, the mean over 4 lattice positions, K -3.5 / -1.5 / -0.8 % at 8 / 12 / 16 "
        "voxels per diameter (monotonic)")


def claim_lbm_poiseuille_order(table: pd.DataFrame) -> Claim:
    return convergence_claim(
        table, "lbm-plane-poiseuille-order",
        "LBM steady plane-Poiseuille flow rate converges at second order",
        STEADY_CHANNEL, "lbm", "flow_rate", "flow_rate", 2.0, 0.2,
        f"{_LBM_NOTE}: half-way walls hold the parabola at the nodes, the flow rate errs by 1/(2 n^2) "
        "(order 2); 0.2 allows the Bouzidi walls' measured 2.04-2.14")


#: How far the LBM's finest tier run of a bed lies above the limit of its series: +3.8 % at D/dp = 5.2,
#: 24 voxels per d_p, Bouzidi walls (docs/2026-12-17-lbm.md, "Bouzidi walls on the beds").
_LBM_BED_FINEST_ABOVE_LIMIT = 0.038


def claim_lbm_bed_vs_fem(table: pd.DataFrame) -> Claim:
    """The LBM bed permeability at its finest resolution against the FEM's, on each packing both run.

    The two D/dp = 5.2 packings with an FEM study: the quick bed's (the case packing, 2.2 d_p)
    and the study bed's (:data:`validation.study.instances.BED_STUDY`, 75 spheres). Measured:
    the ratio k_LBM / k_FEM farthest from 1, every packing's in the note; not evaluated until
    both packings have an LBM and an FEM run.
    """
    name = "lbm-bed-k-vs-fem"
    # the estimated errors' sizes added, rounded up to a whole per cent
    tolerance = math.ceil(100 * (FEM_SHRINK_EFFECT + FEM_MESH_ERROR + _LBM_BED_FINEST_ABOVE_LIMIT) - 1e-9) / 100
    statement = ("LBM permeability of the D/dp = 5.2 packings of the quick bed and the study bed (spheres touching) "
                 f"at its finest resolution lies within {100 * tolerance:.0f} % of the FEM's on the same packing "
                 "(spheres shrunk by 1 %)")
    source = (f"the estimated errors' sizes added, rounded up: FEM +{100 * FEM_SHRINK_EFFECT:.0f} % from the 1 % "
              f"shrink and >= {100 * FEM_MESH_ERROR:.0f} % from the mesh (docs/2026-12-13-fem-bed.md); LBM Bouzidi walls "
              f"+{100 * _LBM_BED_FINEST_ABOVE_LIMIT:.1f} % at 24 voxels per d_p against the "
              f"limit of their series ({_LBM_NOTE}, \"Bouzidi walls on the beds\"; with half-way walls, -1.2 % from 16 "
              "to 24, the sum was 15 %)")
    pairs, all_rows = [], []
    for label, case in (("the quick packed bed", QUICK_BED), ("the bed resolution study", BED_STUDY)):
        rows, lbm = finest_ok(table, case, "lbm", "permeability")
        fem_rows, fem = finest_ok(table, case, "fem", "permeability")
        all_rows += [rows, fem_rows]
        if lbm is None or fem is None:
            read = {"quantity": "permeability", "runs": run_labels(*all_rows)}
            return missing(name, statement, tolerance, source,
                           why_missing(rows if lbm is None else fem_rows, "lbm" if lbm is None else "fem", label), **read)
        pairs.append((label, lbm, fem, float(lbm["permeability"]) / float(fem["permeability"])))
    read = {"quantity": "permeability", "runs": run_labels(*all_rows)}
    worst = max(pairs, key=lambda pair: abs(pair[3] - 1.0))
    note = "; ".join(f"{label}: k_LBM / k_FEM = {ratio:.3f} (LBM at {lbm['resolution']:g} voxels per d_p, "
                     f"{lbm.get('lbm_wall')} walls; FEM at {fem['resolution']:g} elements per d_p)"
                     for label, lbm, fem, ratio in pairs)
    return judge(name, statement, float(worst[1]["permeability"]), float(worst[2]["permeability"]), tolerance, source,
                 note=note, **read)


def claim_bed_sph_vs_lbm(table: pd.DataFrame) -> Claim:
    """The SPH bed permeability at the finest resolution of its study against the LBM's on the same spheres.

    The study bed (:data:`validation.study.instances.BED_STUDY`) is where the SPH bed
    threshold d_p >= 15.38 h was read off, against the FEM (claim sph-bed-k-vs-fem), whose 1 %
    shrink raises its k by about 11 % (docs/2026-12-13-fem-bed.md). The LBM keeps the spheres
    whole; this claim holds the threshold's 5 % against it, as claim
    sph-beds-resolved-k-vs-lbm does on the sweep. With Bouzidi walls the LBM's k falls with
    resolution, so its finest run lies above its limit and a ratio above 1 understates the
    SPH's excess; the note names the LBM's series where it does not fall.
    """
    name = "sph-bed-k-vs-lbm"
    statement = ("SPH permeability of the D/dp = 5.2 study bed at the finest resolution of its study (up to 80 "
                 f"particles across D) lies within {100 * SPH_BED_STATED_ACCURACY:.0f} % of the LBM's finest on the same 75 "
                 "spheres (spheres whole)")
    tolerance = SPH_BED_STATED_ACCURACY
    source = ("5 %: the accuracy the SPH bed threshold states (validation.adapters.sph, RUNNERS), set on this bed "
              "against the FEM; nothing is added for the LBM, whose Bouzidi series falls with resolution, so that "
              "its error can only make the measured excess smaller (docs/2026-12-17-lbm.md, \"Bouzidi walls on the "
              "beds\")")
    rows, sph = finest_ok(table, BED_STUDY, "sph", "permeability")
    lbm_rows, lbm = finest_ok(table, BED_STUDY, "lbm", "permeability")
    read = {"quantity": "permeability", "runs": run_labels(rows, lbm_rows)}
    if sph is None or lbm is None:
        return missing(name, statement, tolerance, source,
                       why_missing(rows if sph is None else lbm_rows, "sph" if sph is None else "lbm",
                                   "the D/dp = 5.2 study bed"), **read)
    lbm_ok = lbm_rows[(lbm_rows["status"] == "ok") & lbm_rows["permeability"].notna()].sort_values("resolution")
    k_lbm = lbm_ok["permeability"].to_numpy(float)
    span = sph.get("d_p_over_h", float("nan"))
    note = (f"SPH at {sph['resolution']:g} across (d_p = {span:.1f} h), LBM at {lbm['resolution']:g} voxels per d_p; "
            f"k_SPH / k_LBM = {float(sph['permeability']) / float(lbm['permeability']):.3f}; LBM k at "
            + ", ".join(f"{r:g}: {v:.4g}" for r, v in zip(lbm_ok["resolution"], k_lbm)) + " m^2")
    if len(k_lbm) > 1 and not np.all(np.diff(k_lbm) < 0.0):
        note += " (not falling with resolution: the finest need not lie above the limit)"
    return judge(name, statement, float(sph["permeability"]), float(lbm["permeability"]), tolerance, source,
                 note=note, **read)


#: The largest uncertainty (least-squares or fine-grid GCI, relative) at which an LBM array study
#: counts as converged enough to judge its table comparison: the seed cell's Bouzidi error at 8
#: voxels per diameter (1.7 % centred, 3.5 % as the mean over lattice positions:
#: docs/2026-12-17-lbm.md), the coarsest level the studies use, rounded up; a wider band would
#: pass against almost any table.
LBM_ARRAY_MAX_GCI = 0.05


@dataclasses.dataclass(frozen=True)
class LBMStudy:
    """An LBM resolution study of one case: its successful runs and the uncertainty of the finest.

    ``resolutions`` are those asked for, coarse to fine, and ``values`` the quantity at each;
    ``band`` is the relative numerical uncertainty of the finest value (None where the runs
    give no estimate, ``what`` then saying why), ``method`` how it was found: four or more
    runs, the least-squares uncertainty of Eca & Hoekstra (2014); three, the fine-grid GCI
    of Celik et al. (2008).  ``extrapolated`` and ``order`` are those of the estimate.
    """

    resolutions: tuple[float, ...]
    values: tuple[float, ...]
    band: float | None
    method: str
    what: str
    extrapolated: float | None = None
    order: float | None = None

    @property
    def finest(self) -> float:
        return self.values[-1]


def lbm_resolution_study(table: pd.DataFrame, case: Case, quantity: str,
                         minimum: int = 3) -> tuple[pd.DataFrame, LBMStudy | None]:
    """(all LBM rows of ``case``, the study of its successful runs) from the campaign table.

    The spacing is 1 / ``lattice_voxels_per_diameter``, the resolution the lattice realised
    (the one asked for where a record lacks it).  The study is None with fewer than
    ``minimum`` (at least 3) successful runs carrying ``quantity``.

    >>> from validation.cases import SphereArray
    >>> case = SphereArray(solid_fraction=0.125)
    >>> rows = [{"case": case.cli_name, "backend": "lbm", "resolution": n, "status": "ok",
    ...          "K": 4.0 * (1 - 2 / n**2), **{f"param_{k}": v for k, v in case.parameters().items()}}
    ...         for n in (8, 12, 16, 24)]
    >>> _, study = lbm_resolution_study(pd.DataFrame(rows), case, "K")
    >>> study.method, round(study.order, 6), round(study.extrapolated, 9)
    ('least squares', 2.0, 4.0)
    """
    rows = select_runs(table, case, "lbm")
    ok = rows[rows["status"] == "ok"] if not rows.empty else rows
    if quantity not in ok or ok[quantity].notna().sum() < max(3, minimum):
        return rows, None
    ok = ok[ok[quantity].notna()].sort_values("resolution")
    realised = ok["lattice_voxels_per_diameter"] if "lattice_voxels_per_diameter" in ok else ok["resolution"]
    h = 1.0 / realised.fillna(ok["resolution"]).to_numpy(float)
    values = ok[quantity].to_numpy(float)
    resolutions = tuple(float(r) for r in ok["resolution"])
    kept = {"resolutions": resolutions, "values": tuple(float(v) for v in values)}
    try:
        if len(values) >= 4:
            fit = least_squares_uncertainty(h, values)
            kind = f"{fit.fit}, weighted" if fit.weighted else fit.fit
            return rows, LBMStudy(**kept, band=float(fit.relative_uncertainty), method="least squares",
                                  what=(f"least squares over {len(values)} runs ({kind}, p {fit.order:.2f}, "
                                        f"extrapolated {fit.extrapolated:.5g}, sigma {fit.sigma:.2g})"),
                                  extrapolated=float(fit.extrapolated), order=float(fit.order))
        band = float(grid_convergence_index(h[-3:], values[-3:]))
        three = convergence_study(h[-3:], values[-3:])
        return rows, LBMStudy(**kept, band=band, method="GCI", what="GCI_fine of the three finest",
                              extrapolated=float(three.extrapolated), order=float(three.observed_order))
    except ValueError as error:
        listed = ", ".join(f"{r:g}" for r in resolutions)
        return rows, LBMStudy(**kept, band=None, method="none",
                              what=f"no error estimate from resolutions {listed}: {error}")


def lbm_table_claim(table: pd.DataFrame, name: str, statement: str, case: Case, quantity: str,
                    table_value: float, rounding: float) -> Claim:
    """The LBM's finest value against a published table, within the LBM's own error estimate.

    The tolerance is not chosen: it is the LBM's own numerical uncertainty of its finest
    run plus the table's rounding (relative), from :func:`lbm_resolution_study`: with four
    or more runs of ``case`` the least-squares uncertainty of Eca & Hoekstra (2014) over all
    of them (:func:`validation.convergence.least_squares_uncertainty`), which takes the
    scatter of the runs about their power law into account; with three, the fine-grid
    convergence index (Celik et al. 2008, F_s = 1.25,
    :func:`validation.convergence.grid_convergence_index`).  The claim says that the table
    lies inside the band the LBM's own resolution study puts around its finest value.  It
    fails where that band misses the table (converging to another value, or an error
    estimate too small) and, so that a wide band cannot pass by itself, where the study
    gives no estimate or one above LBM_ARRAY_MAX_GCI.
    """
    source = (f"the LBM's numerical uncertainty of its finest run (four or more runs: least squares, Eca & Hoekstra "
              f"2014; three: the fine-grid GCI, Celik et al. 2008) plus the table's rounding {rounding:.2g}; at most "
              f"{LBM_ARRAY_MAX_GCI:g} ({_LBM_NOTE})")
    rows, study = lbm_resolution_study(table, case, quantity)
    read = {"quantity": quantity, "runs": run_labels(rows)}
    if study is None:
        return missing(name, statement, LBM_ARRAY_MAX_GCI, source,
                       why_missing(rows, "lbm", f"{case.cli_name} at 3 or more resolutions"), **read)
    resolutions = ", ".join(f"{r:g}" for r in study.resolutions)
    if study.band is None:
        failed = study.what
    elif study.band > LBM_ARRAY_MAX_GCI:
        failed = f"uncertainty {study.band:.3g} ({study.what}) above {LBM_ARRAY_MAX_GCI:g} at resolutions {resolutions}"
    else:
        failed = None
    if failed is not None:
        # judged, and failed: a study without a usable error band says nothing about the table
        return dataclasses.replace(judge(name, statement, study.finest, table_value, 0.0, source, note=failed, **read),
                                   passed=False)
    return judge(name, statement, study.finest, table_value, study.band + rounding, source,
                 note=f"resolutions {resolutions}: uncertainty {study.band:.3g} ({study.what}), error of the finest "
                      f"{study.finest / table_value - 1.0:+.3g}", **read)


#: The largest least-squares uncertainty of an LBM bed permeability at which the claim
#: lbm-beds-uncertainty counts a seed bed as bounded: the accuracy the SPH bed threshold states
#: (5 %, validation.adapters.sph, RUNNERS[PackedBed]), since the LBM on the same packing is the
#: reference that threshold is judged against (claim sph-beds-resolved-k-vs-lbm); a reference
#: less certain than the tolerance it judges cannot judge it.
LBM_BED_MAX_UNCERTAINTY = 0.05
#: Fewest LBM levels of a bed for its uncertainty: the least-squares fit needs four
#: (three-level GCIs of the beds are indications, not bounds: docs/2026-12-17-lbm.md, "The seed's
#: beds on their case packings, three levels each").
LBM_BED_MIN_LEVELS = 4


def claim_lbm_beds_uncertainty(table: pd.DataFrame) -> Claim:
    """Every seed bed's LBM permeability is bounded by the LBM's own resolution study.

    Per seed bed (:func:`validation.study.instances.paper_beds`, the case packings), the
    least-squares uncertainty (Eca & Hoekstra 2014) of the finest LBM run over all its
    levels, :func:`lbm_resolution_study` with at least LBM_BED_MIN_LEVELS runs.  Measured:
    the fraction of the eight beds whose band is at most LBM_BED_MAX_UNCERTAINTY; it passes
    only at 1.  The note gives every bed's band, fit and extrapolated k.  Not evaluated
    while a seed bed has fewer levels in the campaign (the note names which).
    """
    name = "lbm-beds-uncertainty"
    statement = (f"The LBM's resolution study bounds the permeability of every seed bed: the least-squares "
                 f"uncertainty of its finest run is at most {LBM_BED_MAX_UNCERTAINTY:.0%} at each D/dp")
    source = ("5 %: the accuracy the SPH bed threshold states (validation.adapters.sph, RUNNERS), which the LBM on "
              "the same packing is the reference for (claim sph-beds-resolved-k-vs-lbm); least squares after "
              f"Eca & Hoekstra (2014), validation.convergence.least_squares_uncertainty ({_LBM_NOTE})")
    studies, lacking, all_rows = [], [], []
    for bed in paper_beds():
        rows, study = lbm_resolution_study(table, bed, "permeability", minimum=LBM_BED_MIN_LEVELS)
        all_rows.append(rows)
        if study is None:
            lacking.append(f"{bed.diameter_ratio:g}")
        else:
            studies.append((bed.diameter_ratio, study))
    read = {"quantity": "permeability", "runs": run_labels(*all_rows)}
    bands = "; ".join(
        f"D/dp = {ratio:g}: " + ("no estimate" if s.band is None else
                                 f"{s.band:.3g} (p {s.order:.2f}, extrapolated {s.extrapolated:.4g} m^2, "
                                 f"finest {s.finest:.4g} at {s.resolutions[-1]:g})")
        for ratio, s in studies)
    if lacking:
        return missing(name, statement, 0.0, source,
                       f"fewer than {LBM_BED_MIN_LEVELS} successful LBM levels at D/dp = {', '.join(lacking)}"
                       + (f"; {bands}" if bands else ""), "at_least", **read)
    bounded = [s.band is not None and s.band <= LBM_BED_MAX_UNCERTAINTY for _, s in studies]
    return judge(name, statement, sum(bounded) / len(bounded), 1.0, 0.0, source, "at_least", note=bands, **read)


def _lbm_zick_homsy_claim(solid_fraction: float, K_table: float) -> Callable[[pd.DataFrame], Claim]:
    def claim(table: pd.DataFrame) -> Claim:
        return lbm_table_claim(
            table, f"lbm-sphere-array-c{solid_fraction:g}",
            f"Zick & Homsy's K at c = {solid_fraction:g} lies within the GCI band of the finest LBM run",
            SphereArray(solid_fraction=solid_fraction), "K", K_table,
            _half_unit_of_last_digit(K_table) / K_table)

    claim.__name__ = f"claim_lbm_sphere_array_c{solid_fraction:g}"
    return claim


def _lbm_cylinder_claim(solid_fraction: float) -> Callable[[pd.DataFrame], Claim]:
    case = CylinderArray(solid_fraction=solid_fraction)

    def claim(table: pd.DataFrame) -> Claim:
        reference = reference_values(case).get("F_over_mu_U")
        return lbm_table_claim(
            table, f"lbm-cylinder-array-c{solid_fraction:g}",
            f"Sangani & Acrivos' F/(mu U) at c = {solid_fraction:g} lies within the GCI band of the finest LBM run",
            case, "F_over_mu_U", reference, _half_unit_of_last_digit(reference) / reference)

    claim.__name__ = f"claim_lbm_cylinder_array_c{solid_fraction:g}"
    return claim


CLAIMS += [claim_bed_force_independence, claim_bed_porosity, claim_lbm_sphere_drag, claim_lbm_poiseuille_order]
PAPER_BED_CLAIMS: list[Callable[[pd.DataFrame], Claim]] = [claim_lbm_bed_vs_fem, claim_lbm_beds_uncertainty,
                                                           claim_beds_steady,
                                                           claim_bed_ergun_large_ratio,
                                                           claim_bed_sph_vs_fem, claim_bed_sph_vs_lbm,
                                                           claim_beds_resolved_sph_vs_fem,
                                                           claim_beds_resolved_sph_vs_lbm]


def _half_unit_of_last_digit(value: float) -> float:
    """Half a unit in the last printed digit of a tabulated value: 15.4 -> 0.05, 2.810 -> 0.0005.

    >>> _half_unit_of_last_digit(15.4), _half_unit_of_last_digit(2.81)
    (0.05, 0.005)
    """
    text = repr(float(value))
    decimals = len(text.split(".")[1]) if "." in text and "e" not in text else 0
    return 0.5 * 10.0**-decimals


def _zick_homsy_claim(solid_fraction: float, K_table: float) -> Callable[[pd.DataFrame], Claim]:
    # docs/targets.md: FEM within 0.2 % of Zick & Homsy; but no tighter than the table's own rounding.
    # (The tuple drops trailing zeros, 2.810 -> 2.81, so the rounding bound is conservative there.)
    tolerance = max(2e-3, _half_unit_of_last_digit(K_table) / K_table)

    def claim(table: pd.DataFrame) -> Claim:
        case = SphereArray(solid_fraction=solid_fraction)
        rows, best = finest_ok(table, case, "fem", "K")
        name = f"fem-sphere-array-c{solid_fraction:g}"
        statement = f"FEM drag K of a simple cubic array at c = {solid_fraction:g} matches Zick & Homsy's table"
        source = ("docs/targets.md: within 0.2 % of Zick & Homsy (1982), or half a unit of the table's last "
                  "digit if larger")
        read = {"quantity": "K", "runs": run_labels(rows)}
        if best is None:
            return missing(name, statement, tolerance, source, why_missing(rows, "fem", case.cli_name), **read)
        return judge(name, statement, float(best["K"]), K_table, tolerance, source,
                      note=f"finest resolution {best['resolution']:g}", **read)

    claim.__name__ = f"claim_fem_sphere_array_c{solid_fraction:g}"
    return claim


def paper_claims() -> list[Callable[[pd.DataFrame], Claim]]:
    """The quick claims plus the table sweeps of the paper tier."""

    extra: list[Callable[[pd.DataFrame], Claim]] = []
    try:
        from reference.analytic import ZICK_HOMSY_SIMPLE_CUBIC
    except ImportError:
        table_K = {}
    else:
        table_K = dict(ZICK_HOMSY_SIMPLE_CUBIC)
    extra += [_zick_homsy_claim(c, table_K[c]) for c in PAPER_SPHERE_FRACTIONS if c in table_K]
    extra += [_cylinder_claim(c) for c in PAPER_CYLINDER_FRACTIONS if c not in CYLINDER_FRACTIONS]
    extra += [_lbm_zick_homsy_claim(c, table_K[c]) for c in PAPER_SPHERE_FRACTIONS if c in table_K]
    extra += [_lbm_cylinder_claim(c) for c in LBM_CYLINDER_FRACTIONS]
    return [*CLAIMS, claim_sph_sphere_drag, claim_sph_sphere_order, *extra, *PAPER_BED_CLAIMS]


def claims_for_tier(tier: str) -> list[Callable[[pd.DataFrame], Claim]]:
    """The claims a tier's campaign is meant to evaluate (``quick`` or ``paper``)."""
    if tier == "quick":
        return list(CLAIMS)
    if tier == "paper":
        return paper_claims()
    raise ValueError(f"unknown tier {tier!r}; known tiers: quick, paper")
