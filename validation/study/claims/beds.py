"""The claims on the micro-packed beds: the packings, the steady state, and the backends on them.

The SPH's bed runs (``validation.adapters.sph_bed``) are judged for linearity in the force,
steadiness and the seed's Ergun reading at its own resolution; the SPH, the FEM and the LBM
against each other on the same packings (the quick bed, the 75 spheres of the resolution
study :data:`validation.study.instances.BED_STUDY`, the seed's eight ratios); and the LBM's
own resolution study bounds each seed bed's permeability (claim lbm-beds-uncertainty).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pandas as pd

from validation.adapters.sph_bed import BED_SPH_PARAMETERS, STEADY_TOLERANCE
from validation.beds.porosity import mean_porosity_benyahia_oneil, mean_porosity_dixon, mean_porosity_foumeny
from validation.claims import Claim, finest_ok, judge, missing, run_labels, select_runs, why_missing
from validation.convergence import convergence_study, spacing_from_counts
from validation.study.claims.lbm_study import LBM_NOTE, lbm_resolution_study
from validation.study.instances import (
    BED_STUDY,
    BED_STUDY_RESOLUTIONS,
    FEM_MESH_ERROR,
    FEM_SHRINK_EFFECT,
    LINEARITY_BED,
    QUICK_BED,
    QUICK_BED_RESOLUTION,
    SEED_BED_RESOLUTION,
    SPH_BED_STATED_ACCURACY,
    SPH_BED_THRESHOLD,
    paper_beds,
)

__all__ = ["BED_STUDY_MAX_UNCERTAINTY", "claim_bed_ergun_large_ratio", "claim_bed_force_independence",
           "claim_bed_porosity", "claim_bed_sph_vs_fem", "claim_bed_sph_vs_lbm", "claim_bed_sph_vs_lbm_uncertainty",
           "claim_beds_resolved_sph_vs_fem", "claim_beds_resolved_sph_vs_lbm", "claim_beds_steady",
           "claim_lbm_bed_vs_fem", "claim_lbm_beds_uncertainty", "FORCE_INDEPENDENCE_TOLERANCE",
           "LBM_BED_MAX_UNCERTAINTY", "LBM_BED_MIN_LEVELS"]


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


#: The SPH against the FEM on one bed packing: the SPH's 5 % and the FEM bed's estimated error (+11 % from its 1 %
#: sphere shrink, >= 2 % from its mesh: docs/2026-12-13-fem-bed.md), added.
_SPH_VS_FEM_BED_TOLERANCE = round(SPH_BED_STATED_ACCURACY + FEM_SHRINK_EFFECT + FEM_MESH_ERROR, 6)


def claim_bed_sph_vs_fem(table: pd.DataFrame) -> Claim:
    """The SPH bed permeability at the finest resolution of its study against the FEM's."""

    name = "sph-bed-k-vs-fem"
    statement = ("SPH permeability of the D/dp = 5.2 study bed at the finest resolution of its study "
                 f"(up to {max(BED_STUDY_RESOLUTIONS):g} particles across D) lies within "
                 f"{100 * _SPH_VS_FEM_BED_TOLERANCE:.0f} % of the FEM permeability of the same packing")
    tolerance = _SPH_VS_FEM_BED_TOLERANCE
    source = (f"{100 * SPH_BED_STATED_ACCURACY:.0f} %: the seed's SPH accuracy on its sphere benchmark (Fig. 3); "
              f"{100 * (FEM_SHRINK_EFFECT + FEM_MESH_ERROR):.0f} %: the FEM bed's estimated error (reference.bed: "
              f">= {100 * FEM_MESH_ERROR:.0f} % from the mesh, +{100 * FEM_SHRINK_EFFECT:.0f} % from the 1 % sphere "
              "shrink)")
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

    The finest run of the sweep (d_p / h at least SPH_BED_THRESHOLD,
    :func:`validation.study.instances.sph_bed_sweep_resolutions`) of each seed bed against the
    finest FEM run of the same case; measured: the ratio k_SPH / k_FEM farthest from 1, with
    every bed's ratio in the note. Tolerance as for the study bed (claim sph-bed-k-vs-fem):
    5 % SPH, 13 % FEM.
    """
    name = "sph-beds-resolved-k-vs-fem"
    statement = (f"Resolved SPH (d_p >= {SPH_BED_THRESHOLD:g} h) gives the FEM permeability of the same packing within "
                 f"{100 * _SPH_VS_FEM_BED_TOLERANCE:.0f} % at every seed bed the FEM reaches")
    tolerance = _SPH_VS_FEM_BED_TOLERANCE
    source = (f"as sph-bed-k-vs-fem: {100 * SPH_BED_STATED_ACCURACY:.0f} % the SPH's accuracy at the threshold "
              f"(validation.adapters.sph, RUNNERS), {100 * (FEM_SHRINK_EFFECT + FEM_MESH_ERROR):.0f} % the FEM bed's "
              "estimated error (docs/2026-12-13-fem-bed.md)")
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
    """The resolved SPH sweep against the LBM's limit on the same packings, wherever both exist.

    The FEM of claim sph-beds-resolved-k-vs-fem shrinks its spheres by 1 %, which raises its
    k by ~11 % (docs/2026-12-13-fem-bed.md); the LBM keeps them whole, and its limit is the
    reference the SPH's bed threshold states its accuracy against
    (validation.adapters.sph.BED_RESOLVED_D_P_OVER_H, read off the eight seed beds' runs
    against the LBM's five-level limits; at the FEM's threshold of before, d_p = 15.4 h, the
    SPH was 13-31 % above them). Measured: the ratio k_SPH / k_LBM,limit farthest from 1 over
    the seed beds with a resolved SPH run and an LBM study of at least LBM_BED_MIN_LEVELS
    levels (:func:`lbm_resolution_study`: Eca & Hoekstra's least squares), the SPH at its
    finest. The note gives every bed's ratio to the limit and to the LBM's finest run, and
    the limit's band. The LBM beds run with Bouzidi's walls (validation.adapters.lbm.BED_WALL),
    whose k falls with resolution at about second order (docs/2026-12-17-lbm.md, "Bouzidi walls
    on the beds"), so the finest run lies above the limit (3.4-6.9 % at 24 voxels per d_p) and a
    ratio to it would read an SPH on the limit as 3-7 % low; the note names any series that does
    not fall, whose limit is then no more than a fit.
    """
    name = "sph-beds-resolved-k-vs-lbm"
    statement = (f"Resolved SPH (d_p >= {SPH_BED_THRESHOLD:g} h) gives the LBM's extrapolated permeability on the same "
                 f"packing (spheres whole) within {100 * SPH_BED_STATED_ACCURACY:.0f} % at every seed bed where both ran")
    tolerance = SPH_BED_STATED_ACCURACY
    source = (f"{100 * SPH_BED_STATED_ACCURACY:.0f} %: the accuracy the SPH bed threshold states, against this limit "
              "(validation.adapters.sph, RUNNERS); the limit's own band (Eca & Hoekstra's least squares over the "
              "campaign's LBM levels) is in the note, not added: claim sph-bed-k-vs-lbm-uncertainty is the one that "
              "combines the two backends' uncertainties")
    beds, not_falling, all_rows = [], [], []
    for bed in paper_beds():
        rows, sph = finest_ok(table, bed, "sph", "permeability")
        lbm_rows, lbm = lbm_resolution_study(table, bed, "permeability", minimum=LBM_BED_MIN_LEVELS)
        all_rows += [rows, lbm_rows]
        if sph is None or not bool(sph.get("resolved")) or lbm is None or lbm.band is None:
            continue
        if not np.all(np.diff(lbm.values) < 0.0):
            not_falling.append(f"{bed.diameter_ratio:g}")
        k_sph = float(sph["permeability"])
        beds.append((bed.diameter_ratio, k_sph / lbm.extrapolated, k_sph / lbm.values[-1], lbm))
    read = {"quantity": "permeability", "runs": run_labels(*all_rows)}
    if not beds:
        return missing(name, statement, tolerance, source,
                       f"no seed bed has both a resolved SPH run and {LBM_BED_MIN_LEVELS} LBM levels with a band in "
                       "the campaign", **read)
    worst = max(beds, key=lambda bed: abs(bed[1] - 1.0))
    note = "k_SPH / k_LBM limit (band; / LBM finest): " + ", ".join(
        f"{to_limit:.3f} at D/dp = {r:g} ({lbm.band:.1%}; {to_finest:.3f} at {lbm.resolutions[-1]:g} voxels per d_p)"
        for r, to_limit, to_finest, lbm in beds)
    if not_falling:
        note += f"; LBM k not falling with resolution at D/dp = {', '.join(not_falling)}"
    return judge(name, statement, worst[1], 1.0, tolerance, source, note=note, **read)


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
              f"limit of their series ({LBM_NOTE}, \"Bouzidi walls on the beds\"; with half-way walls, -1.2 % from 16 "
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
    threshold was first read off, at d_p = 15.4 h against the FEM (claim sph-bed-k-vs-fem), whose
    1 % shrink raises its k by about 11 % (docs/2026-12-13-fem-bed.md). The LBM keeps the spheres
    whole, and the threshold now stands on it (SPH_BED_THRESHOLD); this claim holds the threshold's
    5 % against it on the study bed's finest run, as claim
    sph-beds-resolved-k-vs-lbm does on the sweep. With Bouzidi walls the LBM's k falls with
    resolution, so its finest run lies above its limit and a ratio above 1 understates the
    SPH's excess; the note names the LBM's series where it does not fall.
    """
    name = "sph-bed-k-vs-lbm"
    statement = ("SPH permeability of the D/dp = 5.2 study bed at the finest resolution of its study (up to "
                 f"{max(BED_STUDY_RESOLUTIONS):g} particles across D) lies within {100 * SPH_BED_STATED_ACCURACY:.0f} % "
                 "of the LBM's finest on the same 75 spheres (spheres whole)")
    tolerance = SPH_BED_STATED_ACCURACY
    source = (f"{100 * SPH_BED_STATED_ACCURACY:.0f} %: the accuracy the SPH bed threshold states (validation.adapters.sph, "
              "RUNNERS), against the LBM's limit on the seed beds' case packings; nothing is added for the LBM, "
              "whose Bouzidi series falls with resolution, so that its error can only make an SPH excess smaller "
              "(docs/2026-12-17-lbm.md, \"Bouzidi walls on the beds\")")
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


#: The largest numerical uncertainty (relative) of either backend at which claim
#: sph-bed-k-vs-lbm-uncertainty judges: the accuracy the SPH bed threshold states; a wider band
#: would pass against almost any reference.
BED_STUDY_MAX_UNCERTAINTY = SPH_BED_STATED_ACCURACY


def claim_bed_sph_vs_lbm_uncertainty(table: pd.DataFrame) -> Claim:
    """The SPH and the LBM on the study bed's spheres agree within their combined numerical uncertainty.

    Each backend's finest run of the study bed (:data:`validation.study.instances.BED_STUDY`)
    carries its own estimate of its numerical uncertainty: the SPH's, the fine-grid GCI of
    Celik et al. (2008) over its three finest levels
    (:func:`validation.convergence.convergence_study`); the LBM's, the least-squares band of
    Eca & Hoekstra (2014) over its levels (:func:`lbm_resolution_study`, at least
    LBM_BED_MIN_LEVELS). The two solvers are independent, so their uncertainties combine by
    root sum square, as ASME V&V 20-2009 combines the uncertainties of a comparison.
    Measured: k_SPH against k_LBM at the finest runs; tolerance: sqrt(U_SPH^2 + U_LBM^2).
    It fails where the two differ by more and, so that a wide band cannot pass by itself,
    where either study gives no estimate or one above BED_STUDY_MAX_UNCERTAINTY.
    """
    name = "sph-bed-k-vs-lbm-uncertainty"
    statement = ("On the D/dp = 5.2 study bed's 75 spheres the SPH's and the LBM's finest permeabilities agree within "
                 "their combined numerical uncertainty (the SPH's fine-grid GCI of its three finest levels and the "
                 f"LBM's least-squares band, root sum square; each at most {BED_STUDY_MAX_UNCERTAINTY:.0%})")
    source = ("each backend's own resolution study: Celik et al. (2008) for the SPH, Eca & Hoekstra (2014) for the "
              "LBM; combined by root sum square (ASME V&V 20-2009); at most "
              f"{BED_STUDY_MAX_UNCERTAINTY:.0%} each, the accuracy the SPH bed threshold states")
    rows, ok = _bed_rows(table, (BED_STUDY,), None)
    ok = ok.sort_values("resolution") if not ok.empty else ok
    lbm_rows, lbm = lbm_resolution_study(table, BED_STUDY, "permeability", minimum=LBM_BED_MIN_LEVELS)
    read = {"quantity": "permeability", "runs": run_labels(rows, lbm_rows)}
    if len(ok) < 3 or "permeability" not in ok or lbm is None:
        lacking = "sph" if len(ok) < 3 or "permeability" not in ok else "lbm"
        levels = "three SPH levels" if lacking == "sph" else f"{LBM_BED_MIN_LEVELS} LBM levels"
        return missing(name, statement, BED_STUDY_MAX_UNCERTAINTY, source,
                       why_missing(rows if lacking == "sph" else lbm_rows, lacking,
                                   f"the D/dp = 5.2 study bed at {levels}"), **read)
    resolutions = ok["resolution"].to_numpy(float)[-3:]
    k = ok["permeability"].to_numpy(float)[-3:]
    k_sph, k_lbm = float(k[-1]), lbm.finest
    sph = convergence_study(spacing_from_counts(resolutions, 1), k)
    levels = ", ".join(f"{n:g}" for n in resolutions)
    sph_text = (f"SPH at {levels} across: {sph.convergence_type}" if sph.convergence_type != "monotonic" else
                f"SPH at {levels} across: GCI {sph.gci_fine:.3g} (p {sph.observed_order:.2f}, Richardson "
                f"{sph.extrapolated:.4g})")
    lbm_text = f"LBM at {', '.join(f'{n:g}' for n in lbm.resolutions)} voxels per d_p: {lbm.what}"
    note = f"k_SPH / k_LBM = {k_sph / k_lbm:.4f}; {sph_text}; {lbm_text}"
    u_sph = float(sph.gci_fine) if sph.convergence_type == "monotonic" else None
    bands = {"SPH": u_sph, "LBM": lbm.band}
    unusable = [f"{who} {'no estimate' if u is None else f'{u:.3g}'}" for who, u in bands.items()
                if u is None or not u <= BED_STUDY_MAX_UNCERTAINTY]
    if unusable:
        # judged, and failed: a study without a usable band says nothing about the other backend
        return dataclasses.replace(judge(name, statement, k_sph, k_lbm, 0.0, source,
                                         note=f"uncertainty unusable ({', '.join(unusable)}); {note}", **read),
                                   passed=False)
    tolerance = math.hypot(u_sph, lbm.band)
    return judge(name, statement, k_sph, k_lbm, tolerance, source, note=note, **read)


#: The largest least-squares uncertainty of an LBM bed permeability at which the claim
#: lbm-beds-uncertainty counts a seed bed as bounded: the accuracy the SPH bed threshold states
#: (validation.adapters.sph.BED_STATED_ACCURACY), since the LBM on the same packing is the
#: reference that threshold is judged against (claim sph-beds-resolved-k-vs-lbm); a reference
#: less certain than the tolerance it judges cannot judge it.
LBM_BED_MAX_UNCERTAINTY = SPH_BED_STATED_ACCURACY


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
    source = (f"{100 * LBM_BED_MAX_UNCERTAINTY:.0f} %: the accuracy the SPH bed threshold states (validation.adapters.sph, "
              "RUNNERS), which the LBM on "
              "the same packing is the reference for (claim sph-beds-resolved-k-vs-lbm); least squares after "
              f"Eca & Hoekstra (2014), validation.convergence.least_squares_uncertainty ({LBM_NOTE})")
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
