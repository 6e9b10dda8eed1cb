"""The claims on the cases with a published or analytic answer, for every backend.

The seed's sphere cell against the periodic array (Sangani & Acrivos' series) and Clift's
correlation, the simple cubic arrays against Zick & Homsy's table, the square cylinder arrays
against Sangani & Acrivos, the channels against their analytic flow rates, and the
Taylor-Green vortex against its exact decay. The FEM is judged at its finest run, the SPH at
the seed's resolution or by its observed order, the LBM against the band of its own
resolution study (:mod:`validation.study.claims.lbm_study`).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pandas as pd

from validation.cases import CylinderArray, Pipe, PlanePoiseuille, RectangularDuct, SphereArray, TaylorGreen
from validation.claims import (
    Claim,
    convergence_claim,
    finest_claim,
    finest_ok,
    half_unit_of_last_digit,
    judge,
    missing,
    run_labels,
    select_runs,
    why_missing,
)
from validation.references import reference_values
from validation.study.claims.lbm_study import LBM_NOTE, lbm_table_claim
from validation.study.instances import SEED_SPH_RESOLUTION, SEED_SPHERE, STEADY_CHANNEL, seed_re_sweep

__all__ = ["claim_fem_duct_flow_rate", "claim_fem_pipe_flow_rate", "claim_fem_poiseuille_flow_rate",
           "claim_fem_sphere_drag", "claim_lbm_poiseuille_order", "claim_lbm_sphere_drag",
           "claim_sph_drag_follows_periodic_array", "claim_sph_poiseuille_order", "claim_sph_sphere_drag",
           "claim_sph_sphere_matches_fem", "claim_sph_sphere_order", "claim_sph_taylor_green_decay",
           "claim_sph_taylor_green_refines", "claim_sph_taylor_green_stable", "fem_cylinder_array_claim",
           "fem_sphere_array_claim", "lbm_cylinder_array_claim", "lbm_sphere_array_claim"]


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
    """Which reference the SPH C_d of the seed's Figure 3 follows: the periodic array or Clift.

    Read on the SPH's runs of :func:`validation.study.instances.seed_re_sweep` at the seed's
    resolution, every Re of it. A sweep with some Re missing or failed is not evaluated: the
    statement is about the sweep, and the periodic-array reference is a Stokes-flow value
    (its C_d is 24 K / Re) while the SPH at Re up to 1 carries inertia, which the lowest Re
    alone does not probe.
    """
    name = "sph-drag-follows-periodic-array"
    statement = ("Over the seed's Re sweep the SPH C_d of the periodic cell is closer to the periodic-array value "
                 "than to Clift's isolated-sphere correlation (docs/reference-facts.md: the seed's comparison mixes them)")
    source = "the measured ratio of the mean relative distances to Clift and to the periodic array must exceed 1"
    sweep = seed_re_sweep()
    selected = {case.re: _at_resolution(select_runs(table, case, "sph"), SEED_SPH_RESOLUTION) for case in sweep}
    read = {"quantity": "drag_coefficient", "runs": run_labels(*selected.values())}
    ok = {re: rows[rows["status"] == "ok"] for re, rows in selected.items() if not rows.empty}
    absent = [re for re in selected if re not in ok or ok[re].empty or "drag_coefficient" not in ok[re]]
    if absent:
        return missing(name, statement, 0.0, source,
                       f"no successful sph run of the seed cell at {SEED_SPH_RESOLUTION:g} across at Re = "
                       + ", ".join(f"{re:g}" for re in absent) + f" ({len(sweep) - len(absent)} of {len(sweep)} Re ran)",
                       "at_least", **read)
    to_periodic, to_clift = [], []
    for case in sweep:
        refs = reference_values(case)
        cd = float(ok[case.re].iloc[-1]["drag_coefficient"])
        to_periodic.append(abs(cd / refs["drag_coefficient_periodic"] - 1))
        to_clift.append(abs(cd / refs["drag_coefficient_clift"] - 1))
    ratio = float(np.mean(to_clift) / max(np.mean(to_periodic), 1e-300))
    return judge(name, statement, ratio, 1.0, 0.0, source, "at_least",
                  note=f"{len(sweep)} Re values; mean distance to the periodic array "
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


def fem_cylinder_array_claim(solid_fraction: float) -> Callable[[pd.DataFrame], Claim]:
    def claim(table: pd.DataFrame) -> Claim:
        return finest_claim(
            table, f"fem-cylinder-array-c{solid_fraction:g}",
            f"FEM drag F/(mu U) of a square array of cylinders at c = {solid_fraction:g} matches Sangani & Acrivos",
            CylinderArray(solid_fraction=solid_fraction), "fem", "F_over_mu_U", "F_over_mu_U",
            2e-3, "docs/targets.md: FEM within 0.2 % of Sangani & Acrivos' (1982) table (0.02 % measured at 32)")

    claim.__name__ = f"claim_fem_cylinder_array_c{solid_fraction:g}"
    return claim


def fem_sphere_array_claim(solid_fraction: float, K_table: float) -> Callable[[pd.DataFrame], Claim]:
    # docs/targets.md: FEM within 0.2 % of Zick & Homsy; but no tighter than the table's own rounding.
    # (The tuple drops trailing zeros, 2.810 -> 2.81, so the rounding bound is conservative there.)
    tolerance = max(2e-3, half_unit_of_last_digit(K_table) / K_table)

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
    statement = "The SPH Taylor-Green decay-rate error falls at every refinement of the tier's resolutions"
    source = ("a consistent discretisation: its error must fall under refinement; every step is read, the "
              "worst coarse / fine error ratio must be at least 1")
    rows, ok = _taylor_green_errors(table)
    read = {"quantity": "decay_rate", "runs": run_labels(rows)}
    if len(ok) < 2:
        return missing(name, statement, 0.0, source,
                        why_missing(rows, "sph", "taylor-green at two or more resolutions"), "at_least", **read)
    err = (ok["decay_rate"] / ok["decay_rate_exact"] - 1.0).abs().to_numpy()
    resolutions = ok["resolution"].to_numpy()
    # a zero error at a finer level is a fall, whatever the coarser one was
    ratios = [float(coarse / fine) if fine > 0 else math.inf for coarse, fine in zip(err[:-1], err[1:])]
    worst = int(np.argmin(ratios))
    return judge(name, statement, ratios[worst], 1.0, 0.0, source, "at_least",
                  note=f"|error| at nx = {', '.join(f'{r:g}' for r in resolutions)}: "
                       f"{', '.join(f'{e:.3g}' for e in err)}; worst step nx = {resolutions[worst]:g} -> "
                       f"{resolutions[worst + 1]:g}", **read)


def claim_lbm_sphere_drag(table: pd.DataFrame) -> Claim:
    return finest_claim(
        table, "lbm-sphere-array-K",
        "LBM drag K of a sphere in the seed's periodic cell (c = pi/48) matches the periodic-array value",
        SEED_SPHERE, "lbm", "K", "K_periodic", 1e-2,
        f"{LBM_NOTE}: Bouzidi walls, the mean over 4 lattice positions, K -3.5 / -1.5 / -0.8 % at 8 / 12 / 16 "
        "voxels per diameter (monotonic)")


def claim_lbm_poiseuille_order(table: pd.DataFrame) -> Claim:
    return convergence_claim(
        table, "lbm-plane-poiseuille-order",
        "LBM steady plane-Poiseuille flow rate converges at second order",
        STEADY_CHANNEL, "lbm", "flow_rate", "flow_rate", 2.0, 0.2,
        f"{LBM_NOTE}: half-way walls hold the parabola at the nodes, the flow rate errs by 1/(2 n^2) "
        "(order 2); 0.2 allows the Bouzidi walls' measured 2.04-2.14")


def lbm_sphere_array_claim(solid_fraction: float, K_table: float) -> Callable[[pd.DataFrame], Claim]:
    def claim(table: pd.DataFrame) -> Claim:
        return lbm_table_claim(
            table, f"lbm-sphere-array-c{solid_fraction:g}",
            f"Zick & Homsy's K at c = {solid_fraction:g} lies within the GCI band of the finest LBM run",
            SphereArray(solid_fraction=solid_fraction), "K", K_table,
            half_unit_of_last_digit(K_table) / K_table)

    claim.__name__ = f"claim_lbm_sphere_array_c{solid_fraction:g}"
    return claim


def lbm_cylinder_array_claim(solid_fraction: float) -> Callable[[pd.DataFrame], Claim]:
    case = CylinderArray(solid_fraction=solid_fraction)

    def claim(table: pd.DataFrame) -> Claim:
        reference = reference_values(case).get("F_over_mu_U")
        return lbm_table_claim(
            table, f"lbm-cylinder-array-c{solid_fraction:g}",
            f"Sangani & Acrivos' F/(mu U) at c = {solid_fraction:g} lies within the GCI band of the finest LBM run",
            case, "F_over_mu_U", reference, half_unit_of_last_digit(reference) / reference)

    claim.__name__ = f"claim_lbm_cylinder_array_c{solid_fraction:g}"
    return claim
