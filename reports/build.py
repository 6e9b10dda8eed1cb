"""Build the validation report: ``python -m reports.build [--tier quick|paper] [--out DIR]``.

Runs (or reads back from the cache) the campaign of a tier, evaluates the claims of
:mod:`validation.claims`, draws the figures of :mod:`reports.figures` and
:mod:`reports.bed_figures` and the tables of :mod:`reports.bed_tables` (captioned by
:mod:`reports.bed_captions`), and writes

* ``DIR/report.html``: self-contained (figures inline as base64 PNG, no external file;
  :mod:`reports.html_page`);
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
import contextlib
import datetime as dt
import importlib.metadata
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

from reports import bed_figures, bed_tables, figures, html_page, pdf, records  # noqa: E402
from reports.bed_captions import (  # noqa: E402
    BED_CAPTIONS,
    BED_COMPUTED_CAPTIONS,
    BED_DARCY_TITLE,
    BED_LBM_VERDICT_TITLE,
    BED_PACKING_SCATTER_TITLE,
    BED_PERMEABILITY_TITLE,
    BED_PROFILE_TITLE,
    BED_RANKING_TITLE,
    BED_SHARED_TITLE,
    BED_STUDY_TITLE,
    BED_SWEEP_TITLE,
    BED_TABLE_TITLE,
    LBM_BED_STUDY_TITLE,
)
from reports.document import (  # noqa: E402
    Bullets,
    FigureBlock,
    Inline,
    Link,
    Section,
    TableBlock,
    Text,
    anchor,
    cell_text,
    table_block,
)
from validation.backends import BACKENDS, supports, unavailable_reason  # noqa: E402
from validation.cache import code_version, default_cache_dir, git_commit  # noqa: E402
from validation.campaign import LOG_NAME, THREADS_PER_RUN, campaign_executor, campaign_log, run_campaign  # noqa: E402
from validation.cases import CASES, Case, PackedBed, Pipe, PlanePoiseuille, RectangularDuct, SphereArray  # noqa: E402
from validation.claims import Claim, case_of_row, evaluate_claims  # noqa: E402
from validation.preflight import UsageError  # noqa: E402
from validation.study.claims import claims_for_tier  # noqa: E402
from validation.study.instances import (  # noqa: E402
    BED_STUDY,
    SEED_SPHERE,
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
        study = bed_tables.bed_study_convergence(table)
    except Exception as error:
        notes.append(f"GCI bed resolution study: {type(error).__name__}: {error}")
    else:
        if study is not None:
            sph, _, _ = bed_tables.bed_study_runs(table)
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
CAPTIONS.update(BED_CAPTIONS)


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
        (BED_PERMEABILITY_TITLE, lambda: bed_figures.bed_permeability_figure(table)),
        (BED_DARCY_TITLE, lambda: bed_figures.bed_darcy_figure(table)),
        (BED_PROFILE_TITLE, lambda: bed_figures.bed_profile_figure(table)),
        (BED_STUDY_TITLE, lambda: bed_figures.bed_resolution_figure(table)),
    ]
    tables: list[tuple[str, pd.DataFrame]] = []
    try:
        bed_table = bed_tables.bed_correlation_table(table)
    except Exception as error:  # reported, like a broken figure
        notes.append(f"table '{BED_TABLE_TITLE}' failed: {type(error).__name__}: {error}")
    else:
        if bed_table is None:
            notes.append(f"table '{BED_TABLE_TITLE}': no packed-bed run in this campaign")
        else:
            tables.append((BED_TABLE_TITLE, bed_table))
            ranking = bed_tables.bed_correlation_ranking(bed_table)
            if ranking is not None:
                tables.append((BED_RANKING_TITLE, ranking))
    # tables that are left out, without a note, where the campaign has no runs for them
    for title, make in ((LBM_BED_STUDY_TITLE, bed_tables.lbm_bed_convergence),
                        (BED_LBM_VERDICT_TITLE, bed_tables.bed_correlations_against_lbm),
                        (BED_PACKING_SCATTER_TITLE, bed_tables.bed_packing_scatter),
                        (BED_SHARED_TITLE, bed_tables.bed_backends_on_shared_packings),
                        (BED_SWEEP_TITLE, bed_tables.bed_sweep_convergence)):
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


def _caption(title: str, table: pd.DataFrame | None = None) -> str:
    if title.startswith(CONVERGENCE_PREFIX):
        return ("Relative error against the reference value, log-log, with the least-squares order "
                "(validation.convergence.fit_order_loglog; h = 1 / resolution). Filled markers: resolved runs "
                "(validation.resolution); open: not resolved or not studied.")
    if title in BED_COMPUTED_CAPTIONS and table is not None:
        try:
            return BED_COMPUTED_CAPTIONS[title](table)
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
        series = {(case_of_row(row), row["backend"]) for _, row in rows.iterrows()}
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


def render_html(report: Report) -> str:
    """The report as one self-contained HTML page (:func:`reports.html_page.render_html`) of the sections of
    :func:`report_sections`."""
    counts = {v: n for v, n in verdict_counts(report.claims).items() if n}
    summary = f"{len(report.table)} runs; claims: " + ", ".join(f"{n} {v}" for v, n in counts.items())
    return html_page.render_html(report_sections(report), f"mpbed-vv validation report ({report.tier})",
                                 f"Validation report: {report.tier} tier", summary)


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
    ``out/campaign.log``. Returns the paths written. :class:`validation.preflight.UsageError`
    before any run if no scheduler answers at ``scheduler`` or the campaign refuses to start
    (a spec it cannot run, a cache folder it cannot write while some run is not cached).
    """
    out_dir = Path(out)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths: dict[str, Path] = {}
    ran = None
    if table is None:
        specs = tier_specs(tier)
        paths["log"] = out_dir / LOG_NAME
        with campaign_log(paths["log"]), contextlib.ExitStack() as stack:
            try:
                executor = stack.enter_context(campaign_executor(scheduler, workers))
            except (OSError, TimeoutError) as error:  # no scheduler answers at that address
                raise UsageError(f"--scheduler {scheduler}: cannot connect: {error}") from None
            try:
                table = ran = run_campaign(specs, executor=executor, cache_dir=cache_dir, progress=progress,
                                           threads_per_run=threads_per_run)
            except ValueError as error:  # refused before any run: a spec, or a cache it cannot write
                raise UsageError(str(error)) from None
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
    try:
        paths = build_report(args.tier, args.out, args.cache, args.scheduler, args.workers, command=command,
                             threads_per_run=threads)
    except UsageError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    for kind, path in paths.items():
        print(f"{kind}: {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
