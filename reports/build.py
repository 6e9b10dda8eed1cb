"""Build the validation report: ``python -m reports.build [--tier quick|paper] [--out DIR]``.

Runs (or reads back from the cache) the campaign of a tier, evaluates the claims of
:mod:`validation.claims`, draws the figures of :mod:`reports.figures`, and writes

* ``DIR/report.html``: self-contained (figures inline as base64 PNG, no external file);
* ``DIR/report.pdf``: the same sections typeset with reportlab (:mod:`reports.pdf`): a
  title page with the verdicts, a table of contents, wrapped tables, each figure with its
  caption, page numbers (no LaTeX, no system package);
* ``DIR/results.csv``: the tidy campaign table, one row per run (scalar quantities), with
  ``results.series.csv`` (profiles and per-velocity series, one row per value) and
  ``results.columns.csv`` (unit and meaning of every column) beside it (:mod:`validation.tables`);
* ``DIR/claims.json``: one record per claim (:mod:`reports.records`);
* ``DIR/campaign.log``: one line per run of the campaign (case, backend, resolution,
  status, wall time, cached or computed), appended to by every build into ``DIR``
  (:func:`validation.campaign.campaign_log`).

Both documents render the one list of sections that :func:`report_sections` builds, with
the same anchors and contents (:func:`reports.document.outline`): each claim links to the
figure that shows its quantity (:func:`claim_figure`) and to the runs it was judged on,
rows of the runs table numbered as in ``results.csv``.

A backend that is missing or failing shows up in the report (backend status, runs
with their errors, claims "not evaluated"); it does not stop the build.
"""

from __future__ import annotations

import argparse
import base64
import datetime as dt
import html
import importlib.metadata
import io
import os
import platform
import shlex
import sys
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from reports import figures, pdf, records  # noqa: E402
from reports.document import (  # noqa: E402
    Bullets,
    FigureBlock,
    Inline,
    Link,
    Section,
    TableBlock,
    Text,
    anchor,
    cell_plain,
    cell_text,
    figure_heading,
    outline,
    table_block,
)
from validation.adapters.lbm import BED_WALL  # noqa: E402
from validation.backends import BACKENDS, supports, unavailable_reason  # noqa: E402
from validation.cache import code_version, default_cache_dir, git_commit  # noqa: E402
from validation.campaign import LOG_NAME, THREADS_PER_RUN, campaign_executor, campaign_log, run_campaign  # noqa: E402
from validation.cases import CASES, Case, PackedBed, Pipe, PlanePoiseuille, RectangularDuct, SphereArray  # noqa: E402
from validation.claims import Claim, evaluate_claims  # noqa: E402
from validation.study.claims import LBM_BED_MAX_UNCERTAINTY, claims_for_tier  # noqa: E402
from validation.study.instances import (  # noqa: E402
    BED_STUDY,
    FEM_MESH_ERROR,
    FEM_SHRINK_EFFECT,
    SEED_SPHERE,
    SPH_BED_STATED_ACCURACY,
)
from validation.study.tiers import tier_specs  # noqa: E402
from validation.tables import write_results  # noqa: E402

__all__ = ["Report", "build_report", "claim_anchor", "claim_figure", "collect_report", "main", "provenance",
           "report_sections", "run_anchor", "verdict_counts"]

# What the report itself draws and schedules with, beside the libraries the backends import.
_PACKAGES = ("mpbed-vv", "pandas", "matplotlib", "reportlab", "dask", "distributed")
_THREAD_VARIABLES = ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def _computing_libraries() -> dict[str, str]:
    """Versions of every distribution a registered backend's runs import (validation.cache), by name."""
    from validation.cache import distribution_versions, imported_modules

    names: set[str] = set()
    for backend in BACKENDS.values():
        _, others = imported_modules([type(backend).__module__])
        names |= others
    return distribution_versions(names)


def _blas_libraries() -> dict[str, str]:
    """The BLAS that numpy and scipy were built with (their wheels bundle it: no distribution of its own), by module."""
    found = {}
    for name in ("numpy", "scipy"):
        try:
            module = importlib.import_module(name)
            blas = module.show_config(mode="dicts")["Build Dependencies"]["blas"]
        except Exception as error:  # provenance must not take the report down
            found[f"BLAS ({name})"] = f"unknown: {type(error).__name__}: {error}"
        else:
            found[f"BLAS ({name})"] = f"{blas.get('name', '?')} {blas.get('version', '?')}"
    return found


def _numba_threads() -> str:
    """The number of threads numba's parallel loops take in this process (workers inherit its environment)."""
    try:
        import numba
    except ImportError:
        return "numba not installed"
    return f"{numba.config.NUMBA_NUM_THREADS} (numba.config.NUMBA_NUM_THREADS)"


def provenance() -> dict[str, str]:
    """Library versions, thread settings, git commit, code version, machine and date of this build.

    The libraries are every distribution the backends' runs import (found as the cache key
    finds them: :func:`validation.cache.imported_modules`), the BLAS beneath numpy and
    scipy, and those the report uses. Threads: the variables that set them and the count
    numba takes. A cached run was computed by an earlier build, under that build's settings.
    """
    info: dict[str, str] = {
        "date (UTC)": dt.datetime.now(dt.timezone.utc).strftime("%Y-%m-%d %H:%M:%S"),
        "code version": code_version(),
        "git commit": git_commit() or "unknown (no git)",
        "python": sys.version.split()[0],
        "platform": platform.platform(),
        "machine": f"{platform.machine()}, {os.cpu_count()} CPU cores",
    }
    for variable in _THREAD_VARIABLES:
        info[f"threads: {variable}"] = os.environ.get(variable, "unset (the library's default)")
    info["threads: numba in effect"] = _numba_threads()
    for package in _PACKAGES:
        try:
            info[package] = importlib.metadata.version(package)
        except importlib.metadata.PackageNotFoundError:
            info[package] = "not installed"
    try:
        libraries = _computing_libraries()
    except Exception as error:  # provenance must not take the report down
        info["computing libraries"] = f"unavailable: {type(error).__name__}: {error}"
    else:
        info.update({name: version for name, version in libraries.items() if name not in info})
    info.update(_blas_libraries())
    return info


@dataclass
class Report:
    """Everything a report shows, before it is rendered to HTML or PDF."""

    tier: str
    table: pd.DataFrame
    claims: list[Claim]
    backends: dict[str, str]
    gci: list[tuple[str, pd.DataFrame]]
    figures: list[tuple[str, Figure]]
    notes: list[str] = field(default_factory=list)
    provenance: dict[str, str] = field(default_factory=dict)
    tables: list[tuple[str, pd.DataFrame]] = field(default_factory=list)


def support_matrix() -> list[list[str]]:
    """One row per case: the case name, then 'yes' or '-' per registered backend."""
    return [[name, *("yes" if supports(backend, cls) else "-" for backend in BACKENDS.values())]
            for name, cls in CASES.items()]


GCI_LEGEND = (
    "Three finest resolutions (spacing h = 1/resolution), procedure of Celik et al. (2008, J. Fluids Eng. "
    "130, 078001): order = observed order p; extrapolated = Richardson extrapolation; GCI fine = relative "
    "grid convergence index of the finest grid, safety factor 1.25 (Roache 1998); asymptotic = "
    "GCI_32 / (r^p GCI_21), about 1 in the asymptotic range; ref. within GCI = |finest - reference| <= GCI band."
)


def _gci_row(study, finest_resolved: bool) -> pd.DataFrame:
    comparison = study.comparison
    return pd.DataFrame([{
        "finest resolved": "yes" if finest_resolved else "no",
        "convergence": study.convergence_type,
        "order": study.observed_order,
        "finest": study.finest_value,
        "extrapolated": study.extrapolated,
        "GCI fine": study.gci_fine,
        "asymptotic": study.asymptotic_ratio,
        "reference": study.reference,
        "rel. err. finest": comparison["finest_relative_error"],
        "rel. err. extrap.": comparison["extrapolated_relative_error"],
        "ref. within GCI": comparison["within_uncertainty"],
    }])


def _gci_tables(table: pd.DataFrame) -> tuple[list[tuple[str, pd.DataFrame]], list[str]]:
    """Grid-convergence tables (Celik et al. 2008 / Roache GCI) of every series with >= 3 resolutions."""
    try:
        from validation.convergence import convergence_study, spacing_from_counts
    except ImportError as error:
        return [], [f"GCI tables: validation.convergence is not available ({error})"]
    tables, notes = [], []
    for item in figures.convergence_series(table):
        if len(item["resolution"]) < 3:
            continue
        title = figures.series_title(item["case"], item["backend"], item["quantity"])
        try:
            study = convergence_study(spacing_from_counts(item["resolution"], 1), item["value"], item["reference"])
        except Exception as error:  # one study failing is reported, the others are kept
            notes.append(f"GCI {title}: {type(error).__name__}: {error}")
            continue
        tables.append((title, _gci_row(study, bool(item["resolved"][-1]))))
    try:  # the bed study has no analytic reference: the FEM on the same packing is its reference
        study = figures.bed_study_convergence(table)
    except Exception as error:
        notes.append(f"GCI bed resolution study: {type(error).__name__}: {error}")
    else:
        if study is not None:
            sph, _, _ = figures.bed_study_runs(table)
            tables.append(("packed bed D/dp = 5.2 study, sph: permeability (reference: finest FEM, same packing)",
                           _gci_row(study, bool(figures.resolved_mask(sph.tail(1)).all()))))
    return tables, notes


FIGURE3_TITLE = "Drag coefficient of the sphere in the seed's cell against Re (seed Fig. 3 redone)"
CHANNEL_TITLE = "Channel velocity profiles against analytic"
CONVERGENCE_PREFIX = "Convergence: "
CAPTIONS = {
    FIGURE3_TITLE: (
        "C_d = 2 F / (rho U^2 pi a^2) with U the superficial velocity, for one sphere (d = 100 um) in a "
        "periodic 200 um cell, c = pi/48. The seed compared its SPH drag in this cell with the Clift, Grace & "
        "Weber correlation for an isolated sphere (solid line). At this solid fraction the Stokes drag per "
        "sphere is K = 2.84 times the isolated-sphere value at the same superficial velocity (Zick & Homsy "
        "1982), so the reference for this cell is the periodic-array curve 24 K / Re (dashed); Clift is the "
        "dilute limit, shown for comparison with the seed."
    ),
    CHANNEL_TITLE: (
        "Axial velocity at the finest run of each backend (FEM: velocity DOFs within 5 % of the mid-plane) "
        "against the analytic profile: plane Poiseuille (Morris, Fox & Zhu 1997 start-up series at the "
        "case's time), rectangular duct (White 2006, eq. 3-47, across the width at mid-height), pipe "
        "(Hagen-Poiseuille)."
    ),
    "Run times": "Wall time of each run on the machine named in the provenance; cached runs keep the time "
                 "of the run that computed them.",
}
BED_PERMEABILITY_TITLE = "Packed-bed permeability against D/dp (seed Figs 6-7 redone)"
BED_DARCY_TITLE = "Packed-bed pressure gradient against superficial velocity (seed Fig. 5 redone)"
BED_PROFILE_TITLE = "Packed-bed porosity and axial velocity against wall distance (seed Fig. 8 redone)"
BED_TABLE_TITLE = "Packed beds: relative difference of each correlation from each backend's permeability"
BED_RANKING_TITLE = "Packed beds: the correlations closest to each backend's permeability"
BED_STUDY_TITLE = "Packed-bed resolution study: SPH, FEM and LBM on one packing"
BED_SWEEP_TITLE = "Packed beds: the SPH sweep's three finest levels against the LBM on the same packings"
LBM_BED_STUDY_TITLE = "Packed beds: the LBM's resolution study per seed bed"
BED_LBM_VERDICT_TITLE = "Packed beds: the correlations within the LBM's uncertainty"
BED_PACKING_SCATTER_TITLE = "Packed beds: the packing's scatter, the LBM on six packings of each D/dp"
BED_SHARED_TITLE = "Packed beds: the FEM and the resolved SPH against the LBM on the same packing"
#: the LBM beds' wall rule, in words (validation.adapters.lbm.BED_WALL)
_LBM_BED_WALL_WORDS = {"bouzidi": "Bouzidi's interpolated walls at omega = 1",
                       "bounce-back": "half-way bounce-back walls"}[BED_WALL]
CAPTIONS.update({
    BED_PERMEABILITY_TITLE: (
        "SPH permeability k = mu U / (dP/L) of the steady run (validation.adapters.sph_bed; fixed particles and no "
        "convective term, so one body force gives k), finest run per D/dp, and "
        "the FEM's on the same packings where the campaign has it (squares; the paper tier meshes D/dp = 5.2, 5.8 "
        "and 6.6, spheres shrunk by 1 %), against Ergun (seed eq 2) and the wall-corrected correlations, all "
        "at the porosity of each generated packing (Lubachevsky-Stillinger, validation.beds.packing; the seed used "
        "tomography beds). Right: mean porosity of the packings and of the SPH particles (sum m/rho over the "
        "tube volume; the lattice does not fill the pores exactly) against Foumeny's correlation (seed eq 7). "
        "Filled markers: runs at or beyond the resolution the suite measured to resolve the case "
        "(validation.resolution); open markers: not resolved, to be read as under-resolved values, not "
        "predictions."),
    BED_DARCY_TITLE: (
        "dP/L = rho g against the tube superficial velocity of each SPH run: one body force per bed (the discrete "
        "problem is linear in the force), two for the quick bed, whose two k are compared in claim "
        "sph-bed-force-independence; the line is mu U / k through the origin, with the R^2 of the fit where "
        "there are two forces or more (linear by construction: shown, not judged)."),
    BED_PROFILE_TITLE: (
        "Bed with the largest D/dp in this campaign, the finest run of each backend on it. Porosity of coaxial "
        "annuli from the exact sphere volumes (bins of dp/10); per backend, its fluid fraction (SPH particles, "
        "LBM voxels) and the local superficial axial velocity sum V u_z / V_annulus over U (bins of one particle "
        "spacing or one voxel), at the run's last state."),
    BED_TABLE_TITLE: (
        "|k_correlation - k| / k over the beds of the sweep, k from SPH (finest run per bed) and, in their own "
        "rows, from the FEM on the same packings (validation.adapters.fem.fem_packed_bed: spheres shrunk by 1 %, "
        "which reference.bed measures to raise k by ~11 %, and a mesh error of a few %) and from the LBM on the "
        f"same packings (spheres not shrunk, {_LBM_BED_WALL_WORDS}; docs/2026-12-17-lbm.md). The seed's columns are "
        "its SPH against its tomography beds. Where the SPH is under-resolved (see the resolution study) its "
        "rows measure the SPH error as much as the correlations'; the FEM rows are the better-resolved "
        "comparison, over the D/dp they cover. In the Darcy limit Mehta-Hawley's and Reichelt's permeabilities "
        "are the same function (K = 150 A_w^2; they differ only in the inertial term), so their rows coincide; "
        "the seed's different numbers for the two cannot come from these forms at low Re. Against the seed: "
        "the seed has Reichelt 50 % / 26 % (average / median), Foumeny 87 % / 91 % and the others 160-344 % "
        "median. 'resolved beds' counts the runs at or beyond the resolution the suite measured to resolve "
        "a bed (validation.resolution)."),
    BED_RANKING_TITLE: (
        "From the table above, per backend: the two correlations with the smallest median difference (Ergun "
        "apart, since it has no wall term) and Ergun's. The seed found Reichelt closest to its SPH (median "
        "26 %); the last column says whether each backend's permeabilities agree on that. Only the rows with "
        "resolved beds say what the correlations are worth; the others measure the backend's own error too."),
    BED_SWEEP_TITLE: (
        "Per seed bed, the three finest SPH runs (the paper tier's resolved sweep: d_p >= 15.38 h and two "
        "coarser levels at ratio 1.5), Celik et al.'s (2008) study of them, and the LBM's finest run on the "
        "same packing (spheres whole). The finest SPH runs are what the claim sph-beds-resolved-k-vs-lbm "
        "judges; the Richardson values are where the SPH's own levels say it converges, to be read with "
        "their GCI. Rows appear only for beds with three SPH runs or more."),
    LBM_BED_STUDY_TITLE: (
        f"Per seed bed (the case packings, 2.2 d_p, spheres whole, {_LBM_BED_WALL_WORDS}), the LBM's levels in "
        "voxels per d_p as the lattice realised them, k at each, and the uncertainty of the finest: with four "
        "levels or more the least-squares procedure of Eca & Hoekstra (2014; validation.convergence."
        "least_squares_uncertainty: a power law fitted to all levels, its order kept in 0.5-2.1 with safety "
        "factor 1.25, else the better of p = 1 and 2 (and of h + h^2 below 0.5) with 3, each fit made plainly and "
        "with weights 1/h, the one "
        "of smaller scatter kept, the band widened by that scatter), with three Celik et "
        "al.'s (2008) fine-grid GCI. The claim lbm-beds-uncertainty counts a bed as bounded where its band is at "
        f"most {LBM_BED_MAX_UNCERTAINTY:.0%}, the accuracy the SPH bed threshold states."),
    BED_LBM_VERDICT_TITLE: (
        "Per correlation (Ergun and the wall-corrected ones, at each packing's porosity), the seed beds where its "
        "k lies within the band of the LBM's finest run (the table above: Eca & Hoekstra's least squares over the "
        "LBM's levels), and its k over the LBM's. 'holds': inside at every bed, so these runs do not tell it "
        "apart from the others that hold; 'fails': outside at every bed, ruled out by more than the LBM's "
        "uncertainty. A core share of the flow far above the core's share of the cross-section marks a channel "
        "that the packing leaves open along the axis, which no correlation knows of (docs/2026-12-17-lbm.md, "
        "\"An open axial channel at D/dp = 5.8\"). The band is the LBM's resolution uncertainty on the case "
        "packing alone; how far that packing stands from others of its D/dp is the next table's."),
    BED_PACKING_SCATTER_TITLE: (
        "Per seed bed, the LBM at 8 and 12 voxels per d_p on the case packing (seed 0) and on five more packings "
        "of the same D/dp and length from the same generator (validation.study.instances.packing_ensemble): k "
        "over Reichelt's k at each packing's porosity, its mean and sample standard deviation over the packings, "
        "and the case packing's distance from the mean; then Reichelt's k over the LBM's limit, for the case "
        "packing (its least-squares limit, the tables above) and as the mean over the packings with its standard "
        "error (reports.figures.bed_packing_scatter: each packing's two-level Richardson value at p = 2, scaled "
        "by the case packing's ratio of its least-squares limit to its own two-level value; on nine packings "
        "within -2.9 to +2.4 % of their own four-level limits, an error the standard error leaves out: "
        "docs/2026-12-21-packing-scatter.md). A correlation gives "
        "the mean k of beds like these; one 2.2 d_p slice of 50-1300 spheres is one draw from them. The long beds "
        "(8.8 d_p, validation.study.instances.long_packing_ensemble, D/dp up to 7.5) have rows of their own; with "
        "two levels on every packing, their limits are the two-level values alone."),
    BED_SHARED_TITLE: (
        "Per packing that the LBM studied at four levels or more and the FEM or the resolved SPH (d_p >= 15.38 h) "
        "ran too: the LBM's finest k, the band that its least-squares study puts around it (the table above) and "
        "its limit; the finest FEM over the LBM's finest, and without its shrink (over 1 + "
        f"{FEM_SHRINK_EFFECT:g}: its 1 % shrunk spheres raise k by about {100 * FEM_SHRINK_EFFECT:.0f} %, "
        "docs/2026-12-13-fem-bed.md); the finest resolved SPH over the LBM's finest. 'inside': within the errors' "
        f"sizes added, the LBM's band plus {100 * FEM_MESH_ERROR:.0f} % for the FEM's mesh (a lower bound of its "
        f"error, k too low) or plus {100 * SPH_BED_STATED_ACCURACY:.0f} % for the SPH (the accuracy its resolution "
        "threshold states). The claims lbm-bed-k-vs-fem, sph-bed-k-vs-lbm and sph-beds-resolved-k-vs-lbm judge "
        "the same pairs with their own tolerances."),
    BED_STUDY_TITLE: (
        "D/dp = 5.2, 3.25 d_p long (validation.study.instances.BED_STUDY): the same 75 spheres at every SPH "
        "resolution, in the FEM mesh (spheres shrunk by 1 %, which raises k by about 11 %: "
        "docs/2026-12-13-fem-bed.md) and on the LBM's lattice (spheres whole, Bouzidi walls). The SPH's Richardson "
        "value and its GCI are from its three finest runs (Celik et al. 2008); the dense-array benchmark "
        "(benchmarks/sph_dense_array.py) says the SPH drag is recovered once d_p spans ~15 smoothing lengths. "
        "The LBM's limit is Eca & Hoekstra's least squares over its levels and its band that of its finest run "
        "(validation.study.claims.lbm_resolution_study)."),
})


def collect_report(table: pd.DataFrame, tier: str) -> Report:
    """Claims, backend status, GCI tables and figures for a campaign table.

    The report's table is ``table`` with its rows numbered from 0 (as ``results.csv``
    holds them): those numbers are what the claims' ``runs`` name.
    """
    table = table.reset_index(drop=True)
    backends = {name: (unavailable_reason(b) or "available") for name, b in BACKENDS.items()}
    claims = evaluate_claims(table, claims_for_tier(tier))
    gci, notes = _gci_tables(table)
    drawn: list[tuple[str, Figure]] = []
    candidates: list[tuple[str, Any]] = [
        (FIGURE3_TITLE, lambda: figures.drag_coefficient_figure(table)),
        (CHANNEL_TITLE, lambda: figures.channel_profile_figure(table)),
        ("Run times", lambda: figures.run_time_figure(table)),
    ]
    for title, fig in figures.convergence_figures(table):
        drawn.append((CONVERGENCE_PREFIX + title, fig))
    candidates += [
        (BED_PERMEABILITY_TITLE, lambda: figures.bed_permeability_figure(table)),
        (BED_DARCY_TITLE, lambda: figures.bed_darcy_figure(table)),
        (BED_PROFILE_TITLE, lambda: figures.bed_profile_figure(table)),
        (BED_STUDY_TITLE, lambda: figures.bed_resolution_figure(table)),
    ]
    tables: list[tuple[str, pd.DataFrame]] = []
    try:
        bed_table = figures.bed_correlation_table(table)
    except Exception as error:  # reported, like a broken figure
        notes.append(f"table '{BED_TABLE_TITLE}' failed: {type(error).__name__}: {error}")
    else:
        if bed_table is None:
            notes.append(f"table '{BED_TABLE_TITLE}': no packed-bed run in this campaign")
        else:
            tables.append((BED_TABLE_TITLE, bed_table))
            ranking = figures.bed_correlation_ranking(bed_table)
            if ranking is not None:
                tables.append((BED_RANKING_TITLE, ranking))
    # tables that are left out, without a note, where the campaign has no runs for them
    for title, make in ((LBM_BED_STUDY_TITLE, figures.lbm_bed_convergence),
                        (BED_LBM_VERDICT_TITLE, figures.bed_correlations_against_lbm),
                        (BED_PACKING_SCATTER_TITLE, figures.bed_packing_scatter),
                        (BED_SHARED_TITLE, figures.bed_backends_on_shared_packings),
                        (BED_SWEEP_TITLE, figures.bed_sweep_convergence)):
        try:
            made = make(table)
        except Exception as error:  # reported, like a broken figure
            notes.append(f"table '{title}' failed: {type(error).__name__}: {error}")
        else:
            if made is not None:
                tables.append((title, made))
    for title, make in candidates:
        try:
            fig = make()
        except Exception as error:  # a broken figure is reported, the rest of the report is kept
            notes.append(f"figure '{title}' failed: {type(error).__name__}: {error}")
            continue
        if fig is None:
            notes.append(f"figure '{title}': nothing to draw in this campaign")
        else:
            drawn.append((title, fig))
    return Report(tier, table, claims, backends, gci, drawn, notes, provenance(), tables)


# --- rendering -----------------------------------------------------------------------


def _bed_study_sentence(table: pd.DataFrame) -> str:
    """What the bed resolution study of this campaign says about the SPH points, from its runs:
    against the finest FEM and, where the LBM's study of the same spheres exists, against its limit."""
    sph, fem, _ = figures.bed_study_runs(table)
    if sph.empty or fem.empty:
        return "This campaign has no SPH and FEM runs of the bed resolution study to read the SPH points with."
    k_fem = float(fem["permeability"].iloc[-1])
    ratio = sph["permeability"].to_numpy(float) / k_fem
    spans = sph["d_p_over_h"].to_numpy(float) if "d_p_over_h" in sph else np.full(len(sph), np.nan)
    parts = [f"{r:.2f} x at {n:g} across (d_p = {s:.1f} h)"
             for r, n, s in zip(ratio, sph["resolution"].to_numpy(float), spans)]
    sentence = (f"On the study bed's packing (D/dp = 5.2) the SPH k against the finest FEM "
                f"({fem['resolution'].iloc[-1]:g} elements per d_p) is " + ", ".join(parts) + ".")
    lbm = figures.bed_study_lbm(table)
    if lbm is None:
        return sentence + " This campaign has no LBM study of the same spheres (four levels or more)."
    k_sph = float(sph["permeability"].iloc[-1])
    levels = f"{lbm.resolutions[0]:g}-{lbm.resolutions[-1]:g}"
    return (sentence + f" The LBM on the same spheres, whole ({levels} voxels per d_p), has the limit "
            f"{lbm.extrapolated:.4g} m^2 (p {lbm.order:.2f}; its finest {lbm.finest:.4g}, band {100 * lbm.band:.1f} %): "
            f"the finest SPH ({sph['resolution'].iloc[-1]:g} across) is {k_sph / lbm.finest:.3f} x the LBM's finest "
            f"and {k_sph / lbm.extrapolated:.3f} x its limit, the finest FEM {k_fem / lbm.finest:.3f} x and "
            f"{k_fem / lbm.extrapolated:.3f} x.")


def _bed_sweep_sentence(table: pd.DataFrame) -> str:
    """SPH against FEM on the same packing for each swept bed where both ran, from the table."""
    rows = figures._bed_runs(table)
    if rows.empty:
        return ""
    sph, fem = rows[rows["backend"] == "sph"], rows[rows["backend"] == "fem"]
    keys = ["param_diameter_ratio", "param_length_in_particle_diameters", "param_packing_seed"]
    both = sph.merge(fem, on=keys, suffixes=("_sph", "_fem"))
    if both.empty:
        return ""
    parts = []
    for _, row in both.sort_values("param_diameter_ratio").iterrows():
        span = row.get("d_p_over_h_sph", float("nan"))
        span_text = f", d_p = {span:.1f} h" if np.isfinite(span) else ""
        parts.append(f"D/dp = {row['param_diameter_ratio']:g}: {row['permeability_sph'] / row['permeability_fem']:.2f} x"
                     f"{span_text}")
    return " SPH k over the FEM's on the same packing, beds " + "; ".join(parts) + "."


def _bed_verdict_sentence(table: pd.DataFrame) -> str:
    """The correlations that hold and fail within the LBM's band, beside the seed's finding, from the table."""
    verdicts = figures.bed_correlations_against_lbm(table)
    if verdicts is None:
        return " This campaign has no LBM resolution study of the seed beds to judge the correlations with."
    by_verdict = verdicts.groupby(verdicts["verdict"].where(verdicts["verdict"].isin(["holds", "fails"]), "some"))

    def names(kind: str) -> str:
        if kind not in by_verdict.groups:
            return "none"
        block = by_verdict.get_group(kind)
        if kind == "some":
            return ", ".join(f"{row['correlation']} ({row['verdict']}; outside at D/dp = {row['outside at D/dp']})"
                             for _, row in block.iterrows())
        return ", ".join(block["correlation"])

    seed = figures.SEED_CORRELATION_DIFFERENCES
    seed_text = "; ".join(f"{name} median {median} %" for name, (_, median) in seed.items())
    return (f" In this campaign ({int(verdicts['beds'].max())} beds judged): within the band at every bed: "
            f"{names('holds')}; at some: {names('some')}; outside at every bed: {names('fails')}. The seed, "
            f"from its SPH: {seed_text}, the others {figures.SEED_OTHERS_MEDIAN} %.{_core_flow_sentence(table)}")


#: A bed whose axial core (0.5 d_p) carries more than this many times its share of the cross-section's
#: flow is named as having an open axial channel.  On the paper tier's LBM runs the seven beds whose
#: spheres cross the axis carried 0.1-3.5 % of their flow there, at most their area share, and D/dp = 5.8,
#: whose packing leaves the axis open by 0.22 d_p, 15.0 % through 3.0 % of the section, five times it
#: (docs/2026-12-17-lbm.md, "An open axial channel at D/dp = 5.8"); two lies between.
CHANNEL_FLOW_FACTOR = 2.0


def _core_flow_sentence(table: pd.DataFrame) -> str:
    """The share of each seed bed's flow within 0.5 d_p of the axis, finest LBM run, from its radial profile,
    naming the beds with an open axial channel (CHANNEL_FLOW_FACTOR)."""
    from validation.claims import select_runs
    from validation.study.instances import paper_beds

    parts, channels = [], []
    for bed in paper_beds():
        runs = figures._ok(select_runs(table, bed, "lbm"))
        if "profile_velocity_ratio" not in runs:
            continue
        runs = runs[runs["profile_velocity_ratio"].notna()].sort_values("resolution")
        if runs.empty:
            continue
        finest = runs.iloc[-1]
        share = figures.axial_core_flow_fraction(finest["profile_velocity_wall_distance_dp"],
                                                 finest["profile_velocity_ratio"], bed.diameter_ratio)
        area = (1.0 / bed.diameter_ratio) ** 2  # (0.5 d_p / (D / 2))^2
        parts.append(f"{bed.diameter_ratio:g}: {100 * share:.1f} % ({100 * area:.1f} %)")
        if share > CHANNEL_FLOW_FACTOR * area:
            channels.append(f"{bed.diameter_ratio:g}")
    if not parts:
        return ""
    flagged = ""
    if channels:
        flagged = (f" More than {CHANNEL_FLOW_FACTOR:g} times the core's share, an open axial channel, at D/dp = "
                   f"{', '.join(channels)}: there a correlation's verdict measures this packing as much as the "
                   "correlation (the packing scatter table sets it among others of its D/dp).")
    return (" The share of the flow within 0.5 d_p of the axis (reports.figures.axial_core_flow_fraction, finest "
            "LBM run; the core's share of the cross-section in brackets), by D/dp: " + ", ".join(parts) + "."
            + flagged)


def _packing_scatter_sentence(table: pd.DataFrame) -> str:
    """The packings' scatter, the case packings' place in it and each correlation's k over the packings'
    mean limit, for the slices and then for the long beds, from the table (reports.figures.packing_ensembles)."""
    from validation.study.instances import paper_beds

    ensembles = figures.packing_ensembles(table)
    slices = set(paper_beds())
    return (_ensemble_sentence([e for e in ensembles if e["bed"] in slices], "In this campaign")
            + _ensemble_sentence([e for e in ensembles if e["bed"] not in slices], "On the long beds"))


def _ensemble_sentence(ensembles: list, opening: str) -> str:
    from validation.beds.correlations import WALL_CORRELATIONS

    reichelt = [(e["bed"], figures.packing_scatter_numbers(e, "Reichelt"), e["limits"]) for e in ensembles]
    reichelt = [(bed, numbers, limits) for bed, numbers, limits in reichelt if numbers is not None]
    if not reichelt:
        return ""
    scatter = [100 * numbers["scatter"] for _, numbers, _ in reichelt]
    far = [f"{bed.diameter_ratio:g}" for bed, numbers, _ in reichelt if abs(numbers["case_distance"]) > 1.0]
    lengths = sorted({f"{bed.length_in_particle_diameters:g}" for bed, _, _ in reichelt})
    unscaled = sum(limits == "two levels" for _, _, limits in reichelt)
    parts = []
    for name in ("Ergun", *WALL_CORRELATIONS):
        means = [n["limit_ratio"] for n in (figures.packing_scatter_numbers(e, name) for e in ensembles) if n is not None]
        if means:
            parts.append(f"{name} {min(means):.3f}-{max(means):.3f}")
    far_text = (f"more than one standard deviation from the mean at D/dp = {', '.join(far)}" if far else
                "within one standard deviation of the mean at every D/dp")
    limits_text = (f"; the limits of {unscaled} of them are two-level values alone, which ran up to 6 % high on the "
                   "slices where the order is below 2 (docs/2026-12-21-packing-scatter.md)" if unscaled else "")
    return (f" {opening} ({len(reichelt)} D/dp, {' and '.join(lengths)} d_p long{limits_text}): the packings scatter by "
            f"{min(scatter):.1f}-{max(scatter):.1f} % (one standard deviation of k / k_Reichelt), and the case packing "
            f"lies {far_text}. Each correlation's k over the packings' mean limit, its range over the D/dp: "
            + "; ".join(parts) + ".")


#: Captions that quote numbers are computed from the campaign table they describe.
COMPUTED_CAPTIONS = {
    BED_PERMEABILITY_TITLE: lambda table: f"{CAPTIONS[BED_PERMEABILITY_TITLE]} {_bed_study_sentence(table)}"
                                          f"{_bed_sweep_sentence(table)}",
    BED_STUDY_TITLE: lambda table: f"{CAPTIONS[BED_STUDY_TITLE]} {_bed_study_sentence(table)}",
    BED_LBM_VERDICT_TITLE: lambda table: f"{CAPTIONS[BED_LBM_VERDICT_TITLE]}{_bed_verdict_sentence(table)}",
    BED_PACKING_SCATTER_TITLE: lambda table: f"{CAPTIONS[BED_PACKING_SCATTER_TITLE]}{_packing_scatter_sentence(table)}",
}


def _caption(title: str, table: pd.DataFrame | None = None) -> str:
    if title.startswith(CONVERGENCE_PREFIX):
        return ("Relative error against the reference value, log-log, with the least-squares order "
                "(validation.convergence.fit_order_loglog; h = 1 / resolution). Filled markers: resolved runs "
                "(validation.resolution); open: not resolved or not studied.")
    if title in COMPUTED_CAPTIONS and table is not None:
        try:
            return COMPUTED_CAPTIONS[title](table)
        except Exception as error:  # a caption must not take the report down
            return f"{CAPTIONS.get(title, '')} (numbers unavailable: {type(error).__name__}: {error})"
    return CAPTIONS.get(title, "")


_number = cell_text  # one formatting of numbers for the HTML, the PDF and the claim rows


# --- what a claim links to ------------------------------------------------------------


def run_anchor(label: Any) -> str:
    """The anchor of the run in row ``label`` of the report's table (its row in ``results.csv``)."""
    return f"run-{label}"


def claim_anchor(claim: Claim) -> str:
    """The anchor of ``claim``'s row in the claims table."""
    return anchor("claim", claim.name)


def _in_seed_cell(case: Case) -> bool:
    """Whether ``case`` is a sphere in the seed's cell at any Re: the points of Fig. 3 (figures.drag_coefficient_figure)."""
    return (isinstance(case, SphereArray) and np.isclose(case.solid_fraction, SEED_SPHERE.solid_fraction)
            and np.isclose(case.cell_length, SEED_SPHERE.cell_length))


_CHANNELS = (PlanePoiseuille, RectangularDuct, Pipe)

#: The figures other than the convergence plots, each with what it shows: (title,
#: shows(case, quantity)), most specific first (the bed study's packing is also a bed).
_FIGURE_SUBJECTS = (
    (BED_STUDY_TITLE, lambda case, quantity: case == BED_STUDY and quantity == "permeability"),
    (BED_DARCY_TITLE, lambda case, quantity: isinstance(case, PackedBed) and quantity == "darcy_r2"),
    (BED_PERMEABILITY_TITLE, lambda case, quantity: isinstance(case, PackedBed)
        and quantity in ("permeability", "porosity")),
    (FIGURE3_TITLE, lambda case, quantity: _in_seed_cell(case) and quantity in ("K", "drag_coefficient")),
    (CHANNEL_TITLE, lambda case, quantity: isinstance(case, _CHANNELS)
        and quantity in ("flow_rate", "max_velocity", "velocity_error")),
)


def _claim_rows_of(claim: Claim, table: pd.DataFrame) -> pd.DataFrame:
    """The rows of ``table`` that ``claim`` was judged on (labels it names that the table lacks are left out)."""
    return table.loc[[label for label in claim.runs if label in table.index]]


def claim_figure(claim: Claim, table: pd.DataFrame, titles: Sequence[str]) -> str | None:
    """The title, among ``titles``, of the figure that shows ``claim``'s quantity for its runs; None if none does.

    A claim judged on one series (one case, one backend) goes to that series' convergence
    plot where the report drew one; otherwise, and for a claim across cases or backends, to
    the first figure of :data:`_FIGURE_SUBJECTS` that shows the quantity for every case the
    claim read. A claim that read no run has no figure.
    """
    rows = _claim_rows_of(claim, table)
    if rows.empty or not claim.quantity:
        return None
    try:
        series = {(figures.case_of_row(row), row["backend"]) for _, row in rows.iterrows()}
    except (KeyError, TypeError, ValueError):  # a case that cannot be rebuilt: no figure, the runs still link
        return None
    if len(series) == 1:
        ((case, backend),) = series
        title = CONVERGENCE_PREFIX + figures.series_title(case, backend, claim.quantity)
        if title in titles:
            return title
    cases = {case for case, _ in series}
    for title, shows in _FIGURE_SUBJECTS:
        if title in titles and all(shows(case, claim.quantity) for case in cases):
            return title
    return None


def _runs_cell(claim: Claim, table: pd.DataFrame) -> Inline | str:
    """``claim``'s runs grouped by case and backend, ``label, backend: #3 #4; ...``, each number a link to its row."""
    rows = _claim_rows_of(claim, table)
    if rows.empty:
        return "-"
    groups: dict[tuple[str, str], list[Any]] = {}
    for label, row in rows.iterrows():
        groups.setdefault((figures.row_label(row), str(row["backend"])), []).append(label)
    parts: list[str | Link] = []
    for number, ((case, backend), labels) in enumerate(groups.items()):
        parts.append(("; " if number else "") + f"{case}, {backend}:")
        for label in labels:
            parts += [" ", Link(f"#{label}", run_anchor(label))]
    return Inline(tuple(parts))


_number = cell_text  # one formatting of numbers for the HTML, the PDF and the claim rows

CLAIMS_TABLE_TITLE = "Every claim: verdict, measured value, reference, tolerance, figure and runs"
_CLAIM_HEADER = ["verdict", "claim", "statement", "measured", "reference", "tolerance", "tolerance source", "figure",
                 "runs", "note"]


def _claims_table(claims: Sequence[Claim], table: pd.DataFrame, figure_titles: Sequence[str]) -> TableBlock:
    """The claims table: one row per claim, anchored and listed in the contents, linking its figure and its runs.

    ``figure_titles``: the report's figures in the order they are numbered.
    """
    rows = []
    for c in claims:
        tolerance = (f"{c.tolerance:.3g} relative" if c.comparison == "relative"
                     else f">= reference - {c.tolerance:g}")
        title = claim_figure(c, table, figure_titles)
        figure = Link(f"Figure {figure_titles.index(title) + 1}", anchor("figure", title)) if title else "-"
        rows.append([c.verdict(), c.name, c.statement, _number(c.measured), _number(c.reference), tolerance,
                     c.tolerance_source, figure, _runs_cell(c, table), c.note])
    return table_block(_CLAIM_HEADER, rows, title=CLAIMS_TABLE_TITLE,
                       row_anchors=[claim_anchor(c) for c in claims],
                       row_contents=[f"{c.name}: {c.verdict()}" for c in claims])


_RUN_COLUMNS = ["case", "backend", "resolution", "status", "wall_time_s", "iterations", "cached", "error"]
RUNS_TABLE_TITLE = "Every run of the campaign (# is its row in results.csv)"


def _run_summary(table: pd.DataFrame) -> pd.DataFrame:
    """The runs table: ``#`` (the row label), the case by its label, backend, resolution, status, quantities, time."""
    if table.empty:
        return pd.DataFrame(columns=["#", *_RUN_COLUMNS])
    quantities = [q for q in ("K", "F_over_mu_U", "flow_rate", "max_velocity") if q in table]
    columns = [c for c in _RUN_COLUMNS[:4] + quantities + _RUN_COLUMNS[4:] if c in table]
    summary = table[columns].copy()
    if "case" in summary:
        summary["case"] = [figures.row_label(row) for _, row in table.iterrows()]
    summary.insert(0, "#", table.index)
    return summary


def _png(fig: Figure) -> str:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110)
    return base64.b64encode(buffer.getvalue()).decode("ascii")


def _html_cell(cell) -> str:
    """A table cell as HTML: text escaped, links as ``<a href="#anchor">``."""
    if isinstance(cell, str):
        return html.escape(cell)
    return "".join(html.escape(part) if isinstance(part, str)
                   else f'<a href="#{html.escape(part.anchor)}">{html.escape(part.text)}</a>' for part in cell.parts)


def _html_table(block: TableBlock) -> str:
    """The table as HTML: verdict cells coloured, each row with its anchor as id where the block gives one."""
    head = "".join(f"<th>{html.escape(h)}</th>" for h in block.header)
    body = []
    for number, row in enumerate(block.rows):
        cells = []
        for cell in row:
            css = {"pass": "pass", "FAIL": "fail", "not evaluated": "na"}.get(cell_plain(cell), "")
            cells.append(f'<td class="{css}">{_html_cell(cell)}</td>' if css else f"<td>{_html_cell(cell)}</td>")
        row_id = f' id="{html.escape(block.row_anchors[number])}"' if block.row_anchors else ""
        body.append(f"<tr{row_id}>" + "".join(cells) + "</tr>")
    return f"<table><thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>"


_STYLE = """
body { font-family: sans-serif; max-width: 70em; margin: 2em auto; color: #222; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.85em; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.5em; text-align: left; vertical-align: top; }
th { background: #eee; } td.pass { background: #d8f0d8; } td.fail { background: #f6d0d0; }
td.na { background: #f0f0f0; color: #666; } img { max-width: 100%; }
tr:target { outline: 2px solid #1a4f8b; } nav ul { margin: 0.2em 0; } nav li { margin: 0.1em 0; }
"""


def verdict_counts(claims: Sequence[Claim]) -> dict[str, int]:
    """Number of claims per verdict, in the order pass, FAIL, not evaluated (zeros kept)."""
    verdicts = [c.verdict() for c in claims]
    return {v: verdicts.count(v) for v in ("pass", "FAIL", "not evaluated")}


def report_sections(report: Report) -> list[Section]:
    """The report's content as sections, in reading order: what both the HTML and the PDF show.

    Every table has a title (a heading of the contents); the claims table anchors and
    lists each claim, the runs table anchors each run (:func:`run_anchor`).
    """
    figure_titles = [title for title, _ in report.figures]
    sections = [
        Section("Claims", [_claims_table(report.claims, report.table, figure_titles)]),
        Section("Backends", [table_block(["backend", "status"], report.backends.items(), title="Backend status"),
                             table_block(["case", *BACKENDS], support_matrix(),
                                         title="Cases each backend declares it can run")]),
    ]
    if report.gci:
        gci = [Text(GCI_LEGEND)] + [table_block(frame.columns, frame.itertuples(index=False), title=title)
                                    for title, frame in report.gci]
    else:
        gci = [Text("No grid-convergence study in this campaign (see notes).")]
    sections.append(Section("Grid convergence (GCI)", gci))
    if report.tables:
        sections.append(Section("Tables", [table_block(frame.columns, frame.itertuples(index=False), title=title,
                                                       caption=_caption(title, report.table)) for title, frame in report.tables]))
    sections.append(Section("Figures", [FigureBlock(title, fig, _caption(title, report.table)) for title, fig in report.figures]))
    runs = _run_summary(report.table)
    sections.append(Section("Runs", [table_block(runs.columns, runs.itertuples(index=False), title=RUNS_TABLE_TITLE,
                                                 row_anchors=[run_anchor(label) for label in runs["#"]])]))
    if report.notes:
        sections.append(Section("Notes", [Bullets(tuple(report.notes))]))
    sections.append(Section("Provenance", [table_block(["item", "value"], report.provenance.items(),
                                                       title="Libraries, thread settings, code, machine and date")]))
    return sections


def _html_block(block, figure_number: int) -> list[str]:
    """The HTML of one block; ``figure_number`` is the number of the figure, if ``block`` is one."""
    if isinstance(block, Text):
        return [f"<p>{html.escape(block.text)}</p>"]
    if isinstance(block, Bullets):
        return ["<ul>" + "".join(f"<li>{html.escape(item)}</li>" for item in block.items) + "</ul>"]
    if isinstance(block, TableBlock):
        parts = [f'<h3 id="{html.escape(block.anchor)}">{html.escape(block.title)}</h3>'] if block.title else []
        if block.caption:
            parts.append(f"<p>{html.escape(block.caption)}</p>")
        return parts + [_html_table(block)]
    if isinstance(block, FigureBlock):
        heading = html.escape(figure_heading(figure_number, block.title))
        return [f'<figure id="{html.escape(block.anchor)}">'
                f"<img alt='{html.escape(block.title)}' src='data:image/png;base64,{_png(block.figure)}'>"
                f"<figcaption><b>{heading}</b>. {html.escape(block.caption)}</figcaption></figure>"]
    raise TypeError(f"not a report block: {block!r}")


def render_html(report: Report) -> str:
    """The report as one self-contained HTML document (the sections of :func:`report_sections`)."""
    counts = {v: n for v, n in verdict_counts(report.claims).items() if n}
    parts = [
        "<!DOCTYPE html><html><head><meta charset='utf-8'>",
        f"<title>mpbed-vv validation report ({html.escape(report.tier)})</title>",
        f"<style>{_STYLE}</style></head><body>",
        f"<h1>Validation report: {html.escape(report.tier)} tier</h1>",
        f"<p>{len(report.table)} runs; claims: "
        + ", ".join(f"{n} {html.escape(v)}" for v, n in counts.items()) + "</p>",
    ]
    sections = report_sections(report)
    parts.append(_html_contents(sections))
    figure_number = 0
    for section in sections:
        parts.append(f'<section id="{html.escape(section.anchor)}"><h2>{html.escape(section.title)}</h2>')
        for block in section.blocks:
            if isinstance(block, FigureBlock):  # numbered through the document, as outline() and the PDF number them
                figure_number += 1
            parts += _html_block(block, figure_number)
        parts.append("</section>")
    parts.append("</body></html>")
    return "\n".join(parts)


def _html_contents(sections: Sequence[Section]) -> str:
    """The contents (:func:`reports.document.outline`) as nested lists of links, in a collapsible ``nav``."""
    parts, depth = ['<nav id="contents"><details open><summary><b>Contents</b></summary>'], -1
    for entry in outline(sections):
        if entry.level > depth:
            parts += ["<ul>"] * (entry.level - depth)
        else:
            parts += ["</li>" + "</ul></li>" * (depth - entry.level)]
        parts.append(f'<li><a href="#{html.escape(entry.anchor)}">{html.escape(entry.text)}</a>')
        depth = entry.level
    parts += ["</li></ul>" * (depth + 1), "</details></nav>"]
    return "".join(parts)


def render_pdf(report: Report, path: Path, compress: bool = True) -> None:
    """The report as a typeset PDF (:func:`reports.pdf.write_pdf`) of the sections of :func:`report_sections`.

    ``compress=False`` leaves the page streams readable (tests look for text in them).
    """
    facts = [("runs", str(len(report.table)))] + [(key, report.provenance[key]) for key in
                                                   ("date (UTC)", "git commit", "code version") if key in report.provenance]
    pdf.write_pdf(Path(path), report_sections(report), title="mpbed-vv validation report",
                  subtitle=f"{report.tier} tier", facts=facts, claims=report.claims,
                  claim_anchors=[claim_anchor(c) for c in report.claims], compress=compress)


def _campaign_workers(scheduler: str | None, workers: int | None, table: pd.DataFrame | None) -> str:
    """Where this build computed its runs (the dask scheduler's workers or local processes, one run at a time
    each) and how many it computed; ``table`` None: it ran no campaign (a table was given)."""
    if table is None:
        return "none: the campaign table was given, not run by this build"
    where = (f"the workers of the dask scheduler {scheduler}" if scheduler else
             f"{workers or os.cpu_count()} local worker process(es), one run at a time each")
    cached = table["cached"].fillna(False).astype(bool) if "cached" in table else pd.Series(False, index=table.index)
    attempted = (table["status"] != "unsupported") & ~cached if "status" in table else ~cached
    return f"{where}; {int(attempted.sum())} runs computed by this build, {int(cached.sum())} read from the cache"


def build_report(tier: str = "quick", out: str | os.PathLike[str] = "out", cache_dir: str | None = None,
                 scheduler: str | None = None, workers: int | None = None, progress: bool = True,
                 table: pd.DataFrame | None = None, command: str | None = None,
                 threads_per_run: int | None = THREADS_PER_RUN) -> dict[str, Path]:
    """Run (or reuse) the tier's campaign and write report.html, report.pdf, results.csv and claims.json.

    ``table``: use this campaign table instead of running the tier (tests, re-rendering).
    ``command``: the command line to record in the provenance. ``threads_per_run``: see
    :func:`validation.campaign.run_campaign`. The campaign's runs are logged to
    ``out/campaign.log``. Returns the paths written.
    """
    out_dir = Path(out)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths: dict[str, Path] = {}
    ran = None
    if table is None:
        specs = tier_specs(tier)
        paths["log"] = out_dir / LOG_NAME
        with campaign_log(paths["log"]), campaign_executor(scheduler, workers) as executor:
            table = ran = run_campaign(specs, executor=executor, cache_dir=cache_dir, progress=progress,
                                       threads_per_run=threads_per_run)
    report = collect_report(table, tier)
    report.provenance["command"] = command or f"python -m reports.build --tier {tier} --out {out}"
    report.provenance["cache directory"] = str(Path(cache_dir) if cache_dir else default_cache_dir())
    report.provenance["campaign workers"] = _campaign_workers(scheduler, workers, ran)
    paths.update({"csv": out_dir / "results.csv", "claims": out_dir / "claims.json",
                  "html": out_dir / "report.html", "pdf": out_dir / "report.pdf"})
    # the report's table, rows numbered as the claims' runs name them (collect_report)
    _, paths["series"], paths["columns"] = write_results(report.table, paths["csv"])
    records.write_claims_json(report.claims, paths["claims"])
    paths["html"].write_text(render_html(report), encoding="utf-8")
    render_pdf(report, paths["pdf"])
    return paths


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m reports.build", description=__doc__.split("\n\n")[0])
    parser.add_argument("--tier", choices=("quick", "paper"), default="quick")
    parser.add_argument("--out", default="out", help="output directory (default ./out)")
    parser.add_argument("--cache", default=None, help="cache directory (default $MPBED_CACHE_DIR or ./cache)")
    parser.add_argument("--scheduler", default=None, metavar="ADDRESS", help="dask.distributed scheduler address")
    parser.add_argument("--workers", type=int, default=None, help="local worker processes (default: all cores)")
    parser.add_argument("--threads-per-run", type=int, default=None, metavar="N",
                        help="numba threads of each run in its worker (default: 1; runs go side by side)")
    args = parser.parse_args(argv)
    # Before the campaign, not after it: an output folder that cannot be written, a bad
    # worker count or scheduler address is one line and exit status 2 (validation.preflight).
    from validation.preflight import scheduler_address, thread_count, worker_count, writable_directory, writable_file

    try:
        worker_count(args.workers)
        thread_count(args.threads_per_run)
        scheduler_address(args.scheduler)
        writable_directory(args.out, "--out")
        writable_file(Path(args.out) / LOG_NAME, "the campaign log")
    except ValueError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    command = shlex.join(["python", "-m", "reports.build", *(sys.argv[1:] if argv is None else argv)])
    threads = THREADS_PER_RUN if args.threads_per_run is None else args.threads_per_run
    paths = build_report(args.tier, args.out, args.cache, args.scheduler, args.workers, command=command,
                         threads_per_run=threads)
    for kind, path in paths.items():
        print(f"{kind}: {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
