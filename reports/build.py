"""Build the validation report: ``python -m reports.build [--tier quick|paper] [--out DIR]``.

Runs (or reads back from the cache) the campaign of a tier, evaluates the claims of
:mod:`validation.claims`, draws the figures of :mod:`reports.figures`, and writes

* ``DIR/report.html``: self-contained (figures inline as base64 PNG, no external file);
* ``DIR/report.pdf``: the same content, through matplotlib's PdfPages (text pages for
  the tables and provenance, then the figures; no LaTeX, no system package);
* ``DIR/results.csv``: the tidy campaign table.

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
import textwrap
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")

import pandas as pd  # noqa: E402
from matplotlib.backends.backend_pdf import PdfPages  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from reports import figures  # noqa: E402
from validation.backends import BACKENDS, supports, unavailable_reason  # noqa: E402
from validation.cases import CASES  # noqa: E402
from validation.cache import code_version, default_cache_dir, git_commit  # noqa: E402
from validation.campaign import campaign_executor, run_campaign  # noqa: E402
from validation.claims import Claim, evaluate_claims  # noqa: E402
from validation.study.claims import claims_for_tier  # noqa: E402
from validation.study.tiers import tier_specs  # noqa: E402

__all__ = ["Report", "build_report", "collect_report", "main", "provenance"]

_PACKAGES = ("mpbed-vv", "numpy", "scipy", "numba", "pyamg", "scikit-fem", "gmsh", "meshio", "fluids",
             "pandas", "matplotlib", "dask", "distributed")


def provenance() -> dict[str, str]:
    """Package versions, git commit, code version, machine and date of this build."""
    info: dict[str, str] = {
        "date (UTC)": dt.datetime.now(dt.timezone.utc).strftime("%Y-%m-%d %H:%M:%S"),
        "code version": code_version(),
        "git commit": git_commit() or "unknown (no git)",
        "python": sys.version.split()[0],
        "platform": platform.platform(),
        "machine": f"{platform.machine()}, {os.cpu_count()} CPU cores",
    }
    for package in _PACKAGES:
        try:
            info[package] = importlib.metadata.version(package)
        except importlib.metadata.PackageNotFoundError:
            info[package] = "not installed"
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


def _gci_row(study) -> pd.DataFrame:
    comparison = study.comparison
    return pd.DataFrame([{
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
        title = f"{figures.case_label(item['case'])}, {item['backend']}: {item['quantity']}"
        try:
            study = convergence_study(spacing_from_counts(item["resolution"], 1), item["value"], item["reference"])
        except Exception as error:  # one study failing is reported, the others are kept
            notes.append(f"GCI {title}: {type(error).__name__}: {error}")
            continue
        tables.append((title, _gci_row(study)))
    try:  # the bed study has no analytic reference: the FEM on the same packing is its reference
        study = figures.bed_study_convergence(table)
    except Exception as error:
        notes.append(f"GCI bed resolution study: {type(error).__name__}: {error}")
    else:
        if study is not None:
            tables.append(("packed bed D/dp = 5.2 study, sph: permeability (reference: finest FEM, same packing)",
                           _gci_row(study)))
    return tables, notes


FIGURE3_TITLE = "Drag coefficient of the sphere in the seed's cell against Re (seed Fig. 3 redone)"
CAPTIONS = {
    FIGURE3_TITLE: (
        "C_d = 2 F / (rho U^2 pi a^2) with U the superficial velocity, for one sphere (d = 100 um) in a "
        "periodic 200 um cell, c = pi/48. The seed compared its SPH drag in this cell with the Clift, Grace & "
        "Weber correlation for an isolated sphere (solid line). At this solid fraction the Stokes drag per "
        "sphere is K = 2.84 times the isolated-sphere value at the same superficial velocity (Zick & Homsy "
        "1982), so the reference for this cell is the periodic-array curve 24 K / Re (dashed); Clift is the "
        "dilute limit, shown for comparison with the seed."
    ),
    "Channel velocity profiles against analytic": (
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
BED_TABLE_TITLE = "Packed beds: relative difference of each correlation from the SPH and the FEM permeability"
BED_STUDY_TITLE = "Packed-bed resolution study: SPH against FEM on one packing"
CAPTIONS.update({
    BED_PERMEABILITY_TITLE: (
        "SPH permeability k = mu U / (dP/L) from the Darcy fit (validation.adapters.sph_bed), finest run per D/dp, and "
        "the FEM's on the same packings where the campaign has it (squares; the paper tier meshes D/dp = 5.2, 5.8 "
        "and 6.6, spheres shrunk by 1 %), against Ergun (seed eq 2) and the wall-corrected correlations, all "
        "at the porosity of each generated packing (Lubachevsky-Stillinger, validation.beds.packing; the seed used "
        "tomography beds). Right: mean porosity of the packings and of the SPH particles (sum m/rho over the "
        "tube volume; the lattice does not fill the pores exactly) against Foumeny's correlation (seed eq 7). "
        "Read the SPH points with the bed resolution study below: on its packing (D/dp = 5.2) the SPH k is "
        "2.9 x the FEM's at d_p = 6.2 h (32 across) and within 5 % of it only from d_p ~ 15 h (80 across); at "
        "a fixed number of particles across D, d_p spans fewer smoothing lengths the larger D/dp (4.8 h at "
        "D/dp = 6.6, where the SPH k is 4.6 x the FEM's), so those SPH values are under-resolved upper "
        "values, not predictions."),
    BED_DARCY_TITLE: (
        "dP/L = rho g against the tube superficial velocity of each steady SPH run (4 velocities per bed), "
        "with the least-squares line through the origin and its R^2 (centred)."),
    BED_PROFILE_TITLE: (
        "Bed with the largest D/dp in this campaign. Porosity of coaxial annuli from the exact sphere volumes "
        "(bins of dp/10), fluid fraction of the SPH particles and the local superficial axial velocity "
        "sum (m/rho) u_z / V_annulus over U (bins of one particle spacing), at the fastest run."),
    BED_TABLE_TITLE: (
        "|k_correlation - k| / k over the beds of the sweep, k from SPH (finest run per bed) and, in its own "
        "rows, from the FEM on the same packings (validation.adapters.fem.fem_packed_bed: spheres shrunk by 1 %, "
        "which reference.bed measures to raise k by ~11 %, and a mesh error of a few %). The seed's columns are "
        "its SPH against its tomography beds. Where the SPH is under-resolved (see the resolution study) its "
        "rows measure the SPH error as much as the correlations'; the FEM rows are the better-resolved "
        "comparison, over the D/dp they cover. In the Darcy limit Mehta-Hawley's and Reichelt's permeabilities "
        "are the same function (K = 150 A_w^2; they differ only in the inertial term), so their rows coincide; "
        "the seed's different numbers for the two cannot come from these forms at low Re. Against the seed: "
        "the FEM rows agree in part (Reichelt's wall correction far closer than Foumeny's; Ergun off by tens "
        "of per cent at small D/dp), but find Cheng's and Eisfeld-Schnitzlein's as close as Reichelt's, where "
        "the seed has them 160-344 % off; and the SPH at the seed's resolution does not approach Ergun above "
        "D/dp = 10 as the seed's does (claim sph-beds-ergun-large-ratio): there d_p spans 2-3 smoothing "
        "lengths, where the study bed's SPH k is several times too high."),
    BED_STUDY_TITLE: (
        "D/dp = 5.2, 3.25 d_p long (validation.study.instances.BED_STUDY): the same 75 spheres at every SPH "
        "resolution and in the FEM mesh (spheres shrunk by 1 %). The Richardson value and its GCI are from "
        "the three finest SPH runs (Celik et al. 2008); the dense-array benchmark "
        "(benchmarks/sph_dense_array.py) says the SPH drag is recovered once d_p spans ~15 smoothing lengths."),
})


def collect_report(table: pd.DataFrame, tier: str) -> Report:
    """Claims, backend status, GCI tables and figures for a campaign table."""
    backends = {name: (unavailable_reason(b) or "available") for name, b in BACKENDS.items()}
    claims = evaluate_claims(table, claims_for_tier(tier))
    gci, notes = _gci_tables(table)
    drawn: list[tuple[str, Figure]] = []
    candidates: list[tuple[str, Any]] = [
        (FIGURE3_TITLE, lambda: figures.drag_coefficient_figure(table)),
        ("Channel velocity profiles against analytic", lambda: figures.channel_profile_figure(table)),
        ("Run times", lambda: figures.run_time_figure(table)),
    ]
    for title, fig in figures.convergence_figures(table):
        drawn.append((f"Convergence: {title}", fig))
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


def _caption(title: str) -> str:
    if title.startswith("Convergence: "):
        return ("Relative error against the reference value, log-log, with the least-squares order "
                "(validation.convergence.fit_order_loglog; h = 1 / resolution).")
    return CAPTIONS.get(title, "")


def _number(value: Any) -> str:
    if value is None or (isinstance(value, float) and value != value):
        return "-"
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def _claim_rows(claims: Sequence[Claim]) -> list[list[str]]:
    rows = []
    for c in claims:
        tolerance = (f"{c.tolerance:.3g} relative" if c.comparison == "relative"
                     else f">= reference - {c.tolerance:g}")
        rows.append([c.verdict(), c.name, c.statement, _number(c.measured), _number(c.reference), tolerance,
                     c.tolerance_source, c.note])
    return rows


_CLAIM_HEADER = ["verdict", "claim", "statement", "measured", "reference", "tolerance", "tolerance source", "note"]
_RUN_COLUMNS = ["case", "backend", "resolution", "status", "wall_time_s", "iterations", "cached", "error"]


def _run_summary(table: pd.DataFrame) -> pd.DataFrame:
    if table.empty:
        return pd.DataFrame(columns=_RUN_COLUMNS)
    quantities = [q for q in ("K", "F_over_mu_U", "flow_rate", "max_velocity") if q in table]
    columns = [c for c in _RUN_COLUMNS[:4] + quantities + _RUN_COLUMNS[4:] if c in table]
    return table[columns]


def _png(fig: Figure) -> str:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110)
    return base64.b64encode(buffer.getvalue()).decode("ascii")


def _html_table(header: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    head = "".join(f"<th>{html.escape(str(h))}</th>" for h in header)
    body = []
    for row in rows:
        cells = []
        for value in row:
            text = html.escape(_number(value))
            css = {"pass": "pass", "FAIL": "fail", "not evaluated": "na"}.get(text, "")
            cells.append(f'<td class="{css}">{text}</td>' if css else f"<td>{text}</td>")
        body.append("<tr>" + "".join(cells) + "</tr>")
    return f"<table><thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>"


_STYLE = """
body { font-family: sans-serif; max-width: 70em; margin: 2em auto; color: #222; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.85em; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.5em; text-align: left; vertical-align: top; }
th { background: #eee; } td.pass { background: #d8f0d8; } td.fail { background: #f6d0d0; }
td.na { background: #f0f0f0; color: #666; } img { max-width: 100%; }
"""


def render_html(report: Report) -> str:
    """The report as one self-contained HTML document."""
    counts = pd.Series([c.verdict() for c in report.claims]).value_counts().to_dict() if report.claims else {}
    parts = [
        "<!DOCTYPE html><html><head><meta charset='utf-8'>",
        f"<title>mpbed-vv validation report ({html.escape(report.tier)})</title>",
        f"<style>{_STYLE}</style></head><body>",
        f"<h1>Validation report: {html.escape(report.tier)} tier</h1>",
        f"<p>{len(report.table)} runs; claims: "
        + ", ".join(f"{n} {html.escape(v)}" for v, n in counts.items()) + "</p>",
        "<h2>Claims</h2>",
        _html_table(_CLAIM_HEADER, _claim_rows(report.claims)),
        "<h2>Backends</h2>",
        _html_table(["backend", "status"], list(report.backends.items())),
        "<p>Cases each backend declares it can run:</p>",
        _html_table(["case", *BACKENDS], support_matrix()),
        "<h2>Grid convergence (GCI)</h2>",
    ]
    if report.gci:
        parts.append(f"<p>{html.escape(GCI_LEGEND)}</p>")
        for title, frame in report.gci:
            parts.append(f"<h3>{html.escape(title)}</h3>")
            parts.append(_html_table(list(frame.columns), frame.itertuples(index=False)))
    else:
        parts.append("<p>No grid-convergence study in this campaign (see notes).</p>")
    if report.tables:
        parts.append("<h2>Tables</h2>")
        for title, frame in report.tables:
            parts.append(f"<h3>{html.escape(title)}</h3>")
            if _caption(title):
                parts.append(f"<p>{html.escape(_caption(title))}</p>")
            parts.append(_html_table(list(frame.columns), frame.itertuples(index=False)))
    parts.append("<h2>Figures</h2>")
    for title, fig in report.figures:
        parts.append(f"<figure><img alt='{html.escape(title)}' src='data:image/png;base64,{_png(fig)}'>"
                     f"<figcaption><b>{html.escape(title)}</b>. {html.escape(_caption(title))}</figcaption></figure>")
    parts.append("<h2>Runs</h2>")
    runs = _run_summary(report.table)
    parts.append(_html_table(list(runs.columns), runs.itertuples(index=False)))
    if report.notes:
        parts.append("<h2>Notes</h2><ul>" + "".join(f"<li>{html.escape(n)}</li>" for n in report.notes) + "</ul>")
    parts.append("<h2>Provenance</h2>")
    parts.append(_html_table(["item", "value"], list(report.provenance.items())))
    parts.append("</body></html>")
    return "\n".join(parts)


_PAGE = (8.27, 11.69)  # A4 portrait, inches
_LINES_PER_PAGE = 95  # 6.5 pt monospace, 1.2 line spacing, 94 % of an A4 page


def _text_pages(lines: list[str]) -> list[Figure]:
    pages = []
    for start in range(0, max(len(lines), 1), _LINES_PER_PAGE):
        fig = Figure(figsize=_PAGE)
        fig.text(0.05, 0.97, "\n".join(lines[start:start + _LINES_PER_PAGE]), family="monospace",
                 fontsize=6.5, va="top", ha="left")
        pages.append(fig)
    return pages


def _text_table(header: Sequence[str], rows: Sequence[Sequence[Any]], width: int = 40) -> list[str]:
    cells = [[textwrap.shorten(_number(v), width, placeholder="...") for v in row] for row in rows]
    widths = [max([len(h)] + [len(r[i]) for r in cells]) for i, h in enumerate(header)]
    line = "  ".join(h.ljust(w) for h, w in zip(header, widths))
    return [line, "-" * len(line)] + ["  ".join(v.ljust(w) for v, w in zip(r, widths)) for r in cells]


def _claim_lines(claims: Sequence[Claim]) -> list[str]:
    lines = []
    for row in _claim_rows(claims):
        verdict, name, statement, measured, reference, tolerance, source, note = row
        lines.append(f"[{verdict}] {name}")
        lines += textwrap.wrap(statement, 120, initial_indent="    ", subsequent_indent="    ")
        lines.append(f"    measured {measured}, reference {reference}, tolerance {tolerance}")
        lines += textwrap.wrap(f"tolerance source: {source}", 120, initial_indent="    ", subsequent_indent="      ")
        if note:
            lines += textwrap.wrap(f"note: {note}", 120, initial_indent="    ", subsequent_indent="      ")
    return lines


def render_pdf(report: Report, path: Path) -> None:
    """The report as a PDF: text pages (claims, backends, GCI, runs, notes, provenance), figures."""
    lines = [f"Validation report: {report.tier} tier ({len(report.table)} runs)", "", "CLAIMS", ""]
    lines += _claim_lines(report.claims)
    lines += ["", "BACKENDS", ""] + [f"  {k}: {v}" for k, v in report.backends.items()]
    lines += [""] + _text_table(["case", *BACKENDS], support_matrix())
    lines += ["", "GRID CONVERGENCE (GCI)", ""] + textwrap.wrap(GCI_LEGEND, 120) + [""]
    for title, frame in report.gci:
        lines += [title] + _text_table(list(frame.columns), list(frame.itertuples(index=False)), 14) + [""]
    if not report.gci:
        lines.append("  no grid-convergence study in this campaign (see notes)")
    for title, frame in report.tables:
        lines += ["", title.upper(), ""] + textwrap.wrap(_caption(title), 120)
        lines += _text_table(list(frame.columns), list(frame.itertuples(index=False)), 30)
    runs = _run_summary(report.table)
    brief = runs.drop(columns=[c for c in ("error", "cached") if c in runs])  # errors listed below, wrapped
    lines += ["", "RUNS", ""] + _text_table(list(brief.columns), list(brief.itertuples(index=False)), 30)
    if "error" in runs:
        failed = runs[runs["error"].notna()]
        if not failed.empty:
            lines += ["", "Runs that did not give a result:"]
            for _, row in failed.iterrows():
                lines += textwrap.wrap(f"{row['case']} / {row['backend']} / {row['resolution']:g}: {row['status']}: "
                                       f"{row['error']}", 120, initial_indent="  - ", subsequent_indent="    ")
    if report.notes:
        lines += ["", "NOTES", ""]
        for note in report.notes:
            lines += textwrap.wrap(note, 120, initial_indent="  - ", subsequent_indent="    ")
    lines += ["", "FIGURES (the pages that follow)", ""]
    for number, (title, _) in enumerate(report.figures, start=1):
        lines += textwrap.wrap(f"{number}. {title}. {_caption(title)}", 120, subsequent_indent="   ")
    lines += ["", "PROVENANCE", ""] + [f"  {k:<14} {v}" for k, v in report.provenance.items()]
    with PdfPages(path) as pdf:
        for page in _text_pages(lines):
            pdf.savefig(page)
        for _, fig in report.figures:  # each figure carries its own axes title
            pdf.savefig(fig)
        info = pdf.infodict()
        info["Title"] = f"mpbed-vv validation report ({report.tier})"


def build_report(tier: str = "quick", out: str | os.PathLike[str] = "out", cache_dir: str | None = None,
                 scheduler: str | None = None, workers: int | None = None, progress: bool = True,
                 table: pd.DataFrame | None = None, command: str | None = None) -> dict[str, Path]:
    """Run (or reuse) the tier's campaign and write report.html, report.pdf and results.csv.

    ``table``: use this campaign table instead of running the tier (tests, re-rendering).
    ``command``: the command line to record in the provenance. Returns the paths written.
    """
    out_dir = Path(out)
    out_dir.mkdir(parents=True, exist_ok=True)
    if table is None:
        specs = tier_specs(tier)
        with campaign_executor(scheduler, workers) as executor:
            table = run_campaign(specs, executor=executor, cache_dir=cache_dir, progress=progress)
    report = collect_report(table, tier)
    report.provenance["command"] = command or f"python -m reports.build --tier {tier} --out {out}"
    report.provenance["cache directory"] = str(Path(cache_dir) if cache_dir else default_cache_dir())
    paths = {"csv": out_dir / "results.csv", "html": out_dir / "report.html", "pdf": out_dir / "report.pdf"}
    table.to_csv(paths["csv"], index=False)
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
    args = parser.parse_args(argv)
    # Before the campaign, not after it: an output folder that cannot be written, a bad
    # worker count or scheduler address is one line and exit status 2 (validation.preflight).
    from validation.preflight import scheduler_address, worker_count, writable_directory

    try:
        worker_count(args.workers)
        scheduler_address(args.scheduler)
        writable_directory(args.out, "--out")
    except ValueError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    command = shlex.join(["python", "-m", "reports.build", *(sys.argv[1:] if argv is None else argv)])
    paths = build_report(args.tier, args.out, args.cache, args.scheduler, args.workers, command=command)
    for kind, path in paths.items():
        print(f"{kind}: {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
