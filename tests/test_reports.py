"""Report builder: self-contained HTML, typeset PDF of the same sections, CSV, claims.json; robust to missing backends."""

from __future__ import annotations

import html
import json
import re

import numpy as np
import pandas as pd
import pytest

from reports import bed_captions, bed_figures, bed_tables, build, figures, pdf, records
from reports.document import FigureBlock, Inline, Link, Section, TableBlock, anchor, links, outline
from validation.cases import CylinderArray, PlanePoiseuille, SphereArray
from validation.study import claims as claims_module
from validation.study.claims import reference_cases as case_claims

K_SEED = 2.8419  # K at c = pi/48 (docs/reference-facts.md); only used to make a synthetic table here


def _row(case, backend, resolution, status="ok", error=None, **quantities):
    row = {"case": case.cli_name, "backend": backend, "resolution": float(resolution), "status": status,
           "error": error, "wall_time_s": 0.01 * resolution, "iterations": 10, "cached": False}
    row.update({f"param_{k}": v for k, v in case.parameters().items()})
    row.update(quantities)
    return row


@pytest.fixture
def references(monkeypatch):
    """Known references, so the report test does not depend on reference/ being finished."""
    def values(case):
        if isinstance(case, SphereArray):
            return {"K_periodic": K_SEED}
        if isinstance(case, PlanePoiseuille):
            return {"flow_rate": 1.0}
        return {}

    from validation import claims as machinery

    monkeypatch.setattr(case_claims, "reference_values", values)
    monkeypatch.setattr(machinery, "reference_values", values)
    monkeypatch.setattr(figures, "reference_values", values)


def _table():
    seed = SphereArray()
    rows = [_row(seed, "fem", n, K=K_SEED * (1 + 0.5 * n**-2.0)) for n in (4, 8, 16)]
    rows += [_row(SphereArray(re=re), "sph", 32, K=K_SEED * 1.03) for re in (0.01, 0.1, 1.0)]
    rows += [_row(PlanePoiseuille(), "fem", n, flow_rate=1 + 0.1 / n**2, profile_position=list(np.linspace(0, 1e-3, 5)),
                  profile_velocity=[0.0, 1.0, 1.3, 1.0, 0.0]) for n in (8, 16)]
    rows += [_row(PlanePoiseuille(), "sph", 8, status="error", error="RuntimeError: diverged at step 12")]
    return pd.DataFrame(rows)


def _pdf_pages(path):
    return len(re.findall(rb"/Type\s*/Page\b(?!s)", path.read_bytes()))


def test_report_files_are_written_and_html_is_self_contained(references, tmp_path):
    paths = build.build_report(out=tmp_path, table=_table())
    assert set(paths) == {"csv", "series", "columns", "claims", "html", "pdf"} and all(p.exists() for p in paths.values())
    text = paths["html"].read_text()
    # Self-contained: every image inline, nothing fetched from elsewhere, every link inside the page.
    sources = re.findall(r"src='([^']*)'", text)
    assert sources and all(s.startswith("data:image/png;base64,") for s in sources)
    assert not re.search(r"<link|<script|href=['\"](?!#)|src=['\"]http", text)
    for claim in claims_module.CLAIMS:
        assert claim(_table()).name in text
    assert "diverged at step 12" in text
    assert pd.read_csv(paths["csv"]).shape[0] == len(_table())


def _pdf_string(text):
    """``text`` as a literal string in a PDF content stream or outline entry."""
    return b"(" + text.replace("\\", "\\\\").replace("(", "\\(").replace(")", "\\)").encode("cp1252") + b")"


def test_pdf_is_a_typeset_document_of_the_report_sections(references, tmp_path):
    report = build.collect_report(_table(), "paper")
    assert len(report.figures) >= 4  # convergence (fem K, fem flow rate), Fig. 3, profiles, run times
    path = tmp_path / "report.pdf"
    build.render_pdf(report, path, compress=False)  # readable page streams
    data = path.read_bytes()
    assert data.startswith(b"%PDF")
    assert _pdf_pages(path) > 2  # title page, contents, sections
    # every claim is listed on the title page and in the claims table, as text
    for claim in report.claims:
        assert data.count(_pdf_string(claim.name)) >= 2, claim.name
    # every section is a heading, a table-of-contents line and a bookmark
    for section in build.report_sections(report):
        assert data.count(_pdf_string(section.title)) >= 3, section.title
    assert data.count(_pdf_string("Contents")) >= 1
    # each figure is an image (no figure drawn as text pages), with its numbered heading
    assert len(re.findall(rb"/Subtype\s*/Image", data)) >= len(report.figures)
    for number, (title, _) in enumerate(report.figures, start=1):
        assert _pdf_string(f"Figure {number}. {title}") in data
    assert _pdf_string("Verdicts at a glance") in data
    assert _pdf_string(f"page {_pdf_pages(path)}") in data  # footer page numbers, to the last page


def test_verdict_counts_keep_the_order_and_the_zeros(references):
    report = build.collect_report(_table(), "paper")
    counts = build.verdict_counts(report.claims)
    assert list(counts) == ["pass", "FAIL", "not evaluated"]
    assert sum(counts.values()) == len(report.claims)
    assert counts["FAIL"] == 1  # fem-sphere-array-K, 0.2 % off at n = 16
    assert build.verdict_counts([]) == {"pass": 0, "FAIL": 0, "not evaluated": 0}


def test_html_and_pdf_render_the_same_sections(references):
    report = build.collect_report(_table(), "quick")
    sections = build.report_sections(report)
    text = build.render_html(report)
    assert [s.title for s in sections] == re.findall(r"<h2>(.*?)</h2>", text)
    assert [s.title for s in sections][:3] == ["Claims", "Backends", "Grid convergence (GCI)"]
    (claims,) = sections[0].blocks
    assert [row[1] for row in claims.rows] == [c.name for c in report.claims]


def test_pdf_table_wraps_long_cells_into_a_full_width_line_without_cutting_them():
    note = "measured over the packing; " * 30  # 810 characters: taller than a page in a narrow column
    block = TableBlock(("verdict", "claim", "measured", "note"),
                       (("pass", "short-claim", "1.5", note), ("FAIL", "other-claim", "2", "-")))
    width = 480.0
    table = pdf._table(block, width, pdf._styles())
    cells = table._cellvalues
    # header without the long column, the first row and its note line, the second row (no note)
    assert [len(r) for r in cells] == [3, 3, 3, 3]
    assert [p.getPlainText() for p in cells[0]] == ["verdict", "claim", "measured"]
    detail = " ".join(cells[2][0].paragraph.getPlainText().split())
    assert detail == "note: " + " ".join(note.split())  # labelled, and not shortened
    assert table.repeatRows == 1
    assert sum(table._colWidths) <= width + 1e-6


def test_pdf_sets_a_note_longer_than_a_page_in_full(tmp_path):
    # a traceback-sized note: one table cell would not fit a page; it must be split, not cut
    words = [f"w{i:05d}" for i in range(6000)]  # 42 000 characters, each word once
    block = TableBlock(("verdict", "claim", "measured", "note"), (("FAIL", "long-note", "1", " ".join(words)),))
    path = tmp_path / "long.pdf"
    pdf.write_pdf(path, [Section("Claims", [block])], title="t", subtitle="s", compress=False)
    data = path.read_bytes()
    assert _pdf_pages(path) >= 6  # title, contents, at least 4 pages of note
    assert all(word.encode() in data for word in words[::97] + words[-3:])
    assert pdf._chunks("ab cd ef", 5) == ["ab cd", "ef"] and pdf._chunks("abcdefg", 3) == ["abc", "def", "g"]


def test_pdf_column_widths_keep_header_words_whole_and_fit_the_frame():
    header = ("convergence", "order", "extrapolated", "statement")
    rows = [("monotonic", "2", "2.84194", "a long statement of what was measured " * 4)]
    widths = pdf._column_widths(header, rows, 200.0, 7.0)  # too narrow for the natural widths
    assert sum(widths) == pytest.approx(200.0)
    for title, w in zip(header, widths):
        assert w >= pdf.stringWidth(title, pdf._BOLD, 7.0) + 2 * pdf._CELL_PAD
    assert widths[3] == max(widths)  # the column with the most text gets the most room
    # a table that fits keeps its natural widths
    assert sum(pdf._column_widths(("a", "b"), [("1", "2")], 300.0, 7.0)) < 60


def test_pdf_text_is_cp1252_for_the_standard_fonts():
    assert pdf._plain("k \u2248 2.8 \u00b5m, \u03c0/48 <= c") == "k ? 2.8 \u00b5m, ?/48 <= c"
    assert pdf._markup("a < b & c\nd") == "a &lt; b &amp; c<br/>d"


def test_claims_json_has_one_record_per_claim_and_round_trips(references, tmp_path):
    paths = build.build_report(out=tmp_path, table=_table(), tier="paper")
    report = build.collect_report(_table(), "paper")
    data = json.loads(paths["claims"].read_text(encoding="utf-8"))
    assert paths["claims"].parent == paths["csv"].parent
    assert [r["name"] for r in data] == [c.name for c in report.claims]
    assert data == records.claim_records(report.claims)
    by_name = {r["name"]: r for r in data}
    for claim in report.claims:
        record = by_name[claim.name]
        assert set(record) == set(records.FIELDS)
        assert record["verdict"] == claim.verdict() and record["statement"] == claim.statement
        assert record["tolerance_source"] == claim.tolerance_source and record["note"] == claim.note
        assert record["measured"] == claim.measured and record["reference"] == claim.reference
    assert by_name["fem-sphere-array-K"]["verdict"] == "FAIL"
    assert by_name["sph-plane-poiseuille-order"]["measured"] is None  # JSON null, not NaN
    # the runs are rows of results.csv: the seed cell's FEM runs, at 4, 8 and 16
    results = pd.read_csv(paths["csv"])
    fem = by_name["fem-sphere-array-K"]
    assert fem["quantity"] == "K" and fem["runs"] == [0, 1, 2]
    assert results.loc[fem["runs"], "resolution"].tolist() == [4.0, 8.0, 16.0]
    assert set(results.loc[fem["runs"], "backend"]) == {"fem"}


def test_claims_json_writes_no_nan(tmp_path):
    from validation.claims import Claim

    broken = Claim("broken", "raises", None, None, float("nan"), "", passed=None, note="evaluation failed")
    path = tmp_path / "claims.json"
    records.write_claims_json([broken], path)
    assert "NaN" not in path.read_text()
    assert json.loads(path.read_text())[0]["tolerance"] is None


def test_claim_verdicts_and_gci_from_the_synthetic_table(references):
    # the paper tier holds the claim on the SPH drag at the seed's resolution
    report = build.collect_report(_table(), "paper")
    verdicts = {c.name: c.passed for c in report.claims}
    # fem K at n = 16: 0.5/256 = 0.2 % off -> outside 0.1 %; sph 3 % off -> inside 5 %.
    assert verdicts["fem-sphere-array-K"] is False
    assert verdicts["sph-sphere-array-K"] is True
    assert verdicts["sph-plane-poiseuille-order"] is None
    (title, gci), = [(t, g) for t, g in report.gci if "sphere-array" in t]
    assert gci["order"].iloc[0] == pytest.approx(2.0, abs=1e-9)
    assert gci["extrapolated"].iloc[0] == pytest.approx(K_SEED, rel=1e-9)


def test_report_builds_with_no_successful_run(tmp_path):
    table = pd.DataFrame([_row(SphereArray(), "fem", 8, status="error", error="ImportError: reference")])
    paths = build.build_report(out=tmp_path, table=table)
    text = paths["html"].read_text()
    assert "not evaluated" in text and "ImportError: reference" in text
    assert _pdf_pages(paths["pdf"]) >= 2  # text page and the Clift curve of Fig. 3


def test_provenance_names_commit_versions_and_machine():
    info = build.provenance()
    for key in ("git commit", "code version", "numpy", "scikit-fem", "fluids", "platform", "date (UTC)"):
        assert info[key]
    assert info["numpy"] == np.__version__


def test_provenance_names_every_computing_library_and_the_thread_counts():
    import numba

    info = build.provenance()
    # the packing generator (validation.beds.packing) and the LBM's code generator compute numbers too
    for library in ("spheropack", "lbmpy", "pystencils", "numba", "scipy", "pyamg", "gmsh"):
        assert info.get(library, "not installed") != "not installed", library
    assert info["BLAS (numpy)"].startswith(np.show_config(mode="dicts")["Build Dependencies"]["blas"]["name"])
    assert info["threads: numba in effect"].startswith(f"{numba.config.NUMBA_NUM_THREADS} ")
    for variable in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
        assert info[f"threads: {variable}"]


class _SquareBackend:
    """K = 2 + 1/n^2 on the seed sphere: enough for the command-line path of the build."""

    name = "square"
    cases = frozenset({SphereArray})

    def default_resolution(self, case):
        return 4.0

    def run(self, case, resolution):
        return {"K": 2.0 + resolution**-2, "iterations": 1}


def test_command_line_runs_the_tier_and_records_the_command(monkeypatch, tmp_path, capsys):
    from validation import backends, campaign
    from validation.study import tiers

    monkeypatch.setitem(backends.BACKENDS, "square", _SquareBackend())
    monkeypatch.setitem(tiers.TIERS, "quick", lambda: [campaign.TierEntry((SphereArray(),), ("square",), (4, 8, 16))])
    out = tmp_path / "out"
    assert build.main(["--out", str(out), "--cache", str(tmp_path / "cache"), "--workers", "1"]) == 0
    assert "html:" in capsys.readouterr().out
    text = (out / "report.html").read_text()
    assert "python -m reports.build --out" in text  # provenance: how to rebuild it
    assert "1 local worker process(es), one run at a time each; 3 runs computed by this build, 0 read from the cache" in text
    assert pd.read_csv(out / "results.csv")["K"].tolist() == pytest.approx([2 + 1 / 16, 2 + 1 / 64, 2 + 1 / 256])
    runs = [line for line in (out / "campaign.log").read_text().splitlines() if " INFO run " in line]
    assert len(runs) == 3 and all("sphere-array square" in line and "| status ok |" in line for line in runs)


def test_darcy_figure_leaves_out_bed_runs_without_a_darcy_fit():
    # The FEM bed record has a permeability but no velocity series (one Stokes solve).
    from validation.cases import PackedBed

    bed = PackedBed(diameter_ratio=5.2)
    table = pd.DataFrame([
        _row(bed, "sph", 16, permeability=2.5e-11, porosity=0.43, darcy_velocity=[1e-4, 2e-4],
             darcy_pressure_gradient=[4.0, 8.0], darcy_slope=4e4, darcy_r2=1.0),
        _row(bed, "fem", 5, permeability=1.8e-12, porosity=0.43),
    ])
    fig = bed_figures.bed_darcy_figure(table)
    labels = [text.get_text() for text in fig.axes[0].get_legend().get_texts()]
    assert len(labels) == 1 and "sph" in labels[0]
    assert bed_figures.bed_darcy_figure(table[table["backend"] == "fem"]) is None


def test_permeability_figure_keeps_a_bed_of_another_length_apart():
    # the resolution-study bed (validation.study.instances.BED_STUDY) has the paper bed's D/dp but
    # another length, hence another packing: its finest run must not replace the paper bed's
    from validation.study.instances import BED_STUDY, QUICK_BED

    table = pd.DataFrame([
        _row(QUICK_BED, "sph", 32, permeability=1.0e-11, porosity=0.436, ergun_permeability=2.6e-12),
        _row(BED_STUDY, "sph", 48, permeability=6.0e-12, porosity=0.43, ergun_permeability=2.5e-12),
    ])
    assert len(bed_tables.finest_bed_runs(table)) == 2
    fig = bed_figures.bed_permeability_figure(table)
    labels = [text.get_text() for text in fig.axes[0].get_legend().get_texts()]
    assert "sph, beds 2.2 d_p long, not resolved" in labels and "sph, beds 3.25 d_p long, not resolved" in labels



def test_correlation_table_gives_long_beds_a_block_of_their_own():
    from validation.study.instances import long_beds, paper_beds

    slice_, long = paper_beds()[0], long_beds()[0]
    quantities = dict(porosity=0.43, ergun_permeability=2.5e-12, k_reichelt=1.8e-12)
    table = pd.DataFrame([_row(slice_, "lbm", 16, permeability=1.9e-12, **quantities),
                          _row(long, "lbm", 12, permeability=1.5e-12, **quantities)])
    blocks = bed_tables.bed_correlation_table(table)
    assert set(blocks["against"]) == {"lbm, 2.2 d_p", "lbm, 8.8 d_p"}
    reichelt = blocks.set_index(["against", "correlation"])["median difference [%]"]
    assert reichelt[("lbm, 8.8 d_p", "Reichelt")] == pytest.approx(20.0)  # |1.8 - 1.5| / 1.5
    assert set(bed_tables.bed_correlation_table(table.iloc[[0]])["against"]) == {"lbm"}



def test_the_sph_sweep_table_sets_each_bed_s_richardson_value_beside_the_lbm():
    from validation.study.instances import paper_beds

    bed = paper_beds()[1]
    k0 = 1.5e-12  # an exact second-order SPH sequence towards k0, the LBM 3 % above it
    rows = [_row(bed, "sph", n, permeability=k0 * (1 + 500.0 / n**2), porosity=0.4, d_p_over_h=n / bed.diameter_ratio)
            for n in (32, 40, 60, 90)]
    rows += [_row(bed, "lbm", 16, permeability=1.03 * k0), _row(paper_beds()[2], "sph", 46, permeability=3e-12)]
    report = build.collect_report(pd.DataFrame(rows), "paper")
    sweep = dict(report.tables)[bed_captions.BED_SWEEP_TITLE]
    assert len(sweep) == 1  # the bed with one SPH run has no study
    row = sweep.iloc[0]
    assert row["SPH across"] == "40 / 60 / 90"  # the three finest
    assert row["Richardson / LBM"] == pytest.approx(1 / 1.03, rel=1e-9)
    assert row["SPH finest / LBM"] == pytest.approx((1 + 500.0 / 90**2) / 1.03, rel=1e-12)
    assert row["x finest"] == pytest.approx(0.4 / 0.6 * 90 / bed.diameter_ratio, rel=1e-12)  # of the finest run


def test_the_lbm_bed_study_table_gives_each_bed_its_levels_fit_and_band():
    from validation.study.instances import paper_beds

    beds = paper_beds()
    # D/dp = 5.2: four levels of an exact second-order series; 7.5: three levels (GCI); 15.1: two (no row)
    rows = [_row(beds[0], "lbm", n, permeability=2e-12 * (1 + 10.0 / n**2), lattice_voxels_per_diameter=n + 0.1)
            for n in (8, 12, 16, 24)]
    rows += [_row(beds[3], "lbm", n, permeability=6e-13 * (1 + 10.0 / n**2)) for n in (8, 12, 16)]
    rows += [_row(beds[7], "lbm", n, permeability=1e-13) for n in (8, 12)]
    report = build.collect_report(pd.DataFrame(rows), "paper")
    study = dict(report.tables)[bed_captions.LBM_BED_STUDY_TITLE].set_index("D/dp")
    assert list(study.index) == [5.2, 7.5]
    assert study.loc[5.2, "voxels per d_p"] == "8.1 / 12.1 / 16.1 / 24.1"
    assert study.loc[5.2, "method"] == "least squares" and study.loc[7.5, "method"] == "GCI"
    # the fit on the realised voxels: second order, not quite 2 on the asked-for ones; extrapolated near 2e-12
    assert study.loc[5.2, "extrapolated [m^2]"] == pytest.approx(2e-12, rel=2e-3)
    assert study.loc[7.5, "order"] == pytest.approx(2.0, rel=1e-6)
    assert study.loc[7.5, "finest / extrapolated"] == pytest.approx(1 + 10.0 / 256, rel=1e-9)
    assert 0 < study.loc[5.2, "band [%]"] < 5


def test_the_axial_core_flow_of_poiseuille_flow_in_a_tube():
    # u / U = 2 (1 - (r / R)^2) on 2000 annuli: the share within a is 2 (a/R)^2 - (a/R)^4
    ratio, bins = 6.0, 2000
    width = 0.5 * ratio / bins
    centres = width * (np.arange(bins) + 0.5)
    r = 0.5 * ratio - centres
    profile = 2.0 * (1.0 - (r / (0.5 * ratio)) ** 2)
    for a in (0.5, 1.3, 3.0):
        x = a / (0.5 * ratio)
        assert bed_tables.axial_core_flow_fraction(centres, profile, ratio, a) == pytest.approx(2 * x**2 - x**4, rel=1e-5)


def test_the_correlations_are_judged_against_each_bed_s_lbm_band():
    from validation.study.instances import paper_beds

    beds = paper_beds()
    series = {beds[0]: 2e-12, beds[3]: 6e-13}  # four levels each, exact second order: small bands
    k_finest = {bed: k0 * (1 + 10.0 / 24**2) for bed, k0 in series.items()}
    bands = {}
    for bed, k0 in series.items():
        rows = [_row(bed, "lbm", n, permeability=k0 * (1 + 10.0 / n**2)) for n in (8, 12, 16, 24)]
        bands[bed] = 0.01 * dict(build.collect_report(pd.DataFrame(rows), "paper").tables)[
            bed_captions.LBM_BED_STUDY_TITLE].iloc[0]["band [%]"]
    # Ergun 1.3 x (outside both), Reichelt 0.5 band off (inside both), Cheng inside at 7.5 only
    cheng = {beds[0]: 1 + 1.5 * bands[beds[0]], beds[3]: 1 - 0.5 * bands[beds[3]]}
    # plug flow over annuli 0.1 d_p wide at 5.2 (R = 2.6 d_p): the core's share of the flow is its share of the area
    plug = {"profile_velocity_wall_distance_dp": list(0.05 + 0.1 * np.arange(26)), "profile_velocity_ratio": [1.0] * 26}
    # at 7.5 (R = 3.75 d_p; annuli 0.1 d_p wide from the wall, so their edges lie at r = 0.05, 0.15, ...)
    # a channel: u / U = 3 within 0.45 d_p of the axis, 1 beyond, so that the core (0.5 d_p) carries
    # (3 x 0.45^2 + 0.5^2 - 0.45^2) / 3.75^2 = 4.66 % of the flow, 2.62 times its area share
    distance = 0.05 + 0.1 * np.arange(38)
    channel = {"profile_velocity_wall_distance_dp": list(distance),
               "profile_velocity_ratio": list(np.where(distance > 3.3, 3.0, 1.0))}
    rows = [_row(bed, "lbm", n, permeability=k0 * (1 + 10.0 / n**2), ergun_permeability=1.3 * k_finest[bed],
                 k_reichelt=(1 + 0.5 * bands[bed]) * k_finest[bed], k_cheng=cheng[bed] * k_finest[bed],
                 **(plug if bed is beds[0] else channel))
            for bed, k0 in series.items() for n in (8, 12, 16, 24)]
    report = build.collect_report(pd.DataFrame(rows), "paper")
    verdicts = dict(report.tables)[bed_captions.BED_LBM_VERDICT_TITLE].set_index("correlation")
    assert list(verdicts["verdict"]) == ["fails", "holds", "1 of 2"]
    assert verdicts.loc["Cheng", "outside at D/dp"] == "5.2"
    assert verdicts.loc["Ergun", "k_corr / k_LBM"] == "1.300-1.300"
    caption = build._caption(bed_captions.BED_LBM_VERDICT_TITLE, report.table)
    assert "within the band at every bed: Reichelt;" in caption and "outside at every bed: Ergun." in caption
    assert "Cheng (1 of 2; outside at D/dp = 5.2)" in caption
    assert "by D/dp: 5.2: 3.7 % (3.7 %), 7.5: 4.7 % (1.8 %)." in caption
    # plug flow is at its area share and not named; the channel is
    assert "an open axial channel, at D/dp = 7.5:" in caption


def test_the_packing_scatter_sets_each_case_packing_among_others_of_its_d_dp():
    import dataclasses

    from validation.study.instances import PACKING_ENSEMBLE_SEEDS, paper_beds

    bed, k0 = paper_beds()[0], 2e-12
    # every packing converges as k0 m (1 + 3 / n^1.5), so that the two-level Richardson value at p = 2
    # misses the limit and only the case packing's four levels (a power law, p = 1.5) find it
    m = np.array([1.0, 1.1, 0.9, 1.05, 0.95, 1.2])
    seeds = (bed.packing_seed, *PACKING_ENSEMBLE_SEEDS)

    def k(factor, n):
        return k0 * factor * (1 + 3.0 / n**1.5)

    rows = [_row(dataclasses.replace(bed, packing_seed=seed), "lbm", n, permeability=k(factor, n), porosity=0.42,
                 ergun_permeability=1.3 * k0, k_reichelt=k0)
            for seed, factor in zip(seeds, m) for n in ((8, 12, 16, 24) if seed == bed.packing_seed else (8, 12))]
    table = pd.DataFrame(rows)
    row = bed_tables.bed_packing_scatter(table).set_index("D/dp").loc["5.2"]
    at_12 = m * (1 + 3.0 / 12**1.5)
    assert row["packings"] == 6
    assert row["k / k_corr at 12, mean"] == f"{at_12.mean():.3f}"
    assert row["scatter (sd)"] == f"{100 * np.std(m, ddof=1) / m.mean():.1f} %"
    assert row["case packing from the mean"] == f"{(m[0] - m.mean()) / np.std(m, ddof=1):+.2f} sd"
    # the limits are k0 m once scaled by the case packing's study: Reichelt's k0 over them is 1 / m
    assert row["k_corr / k limit, case packing"] == "1.000"
    assert row["k_corr / k limit, mean"] == f"{np.mean(1 / m):.3f} +- {np.std(1 / m, ddof=1) / np.sqrt(6):.3f}"
    assert row["limits"].startswith("scaled by") and row["limits"] != "scaled by 1.000"
    caption = build._caption(bed_captions.BED_PACKING_SCATTER_TITLE, table)
    assert f"scatter by {100 * np.std(m, ddof=1) / m.mean():.1f}-" in caption
    assert f"Ergun {np.mean(1.3 / m):.3f}-{np.mean(1.3 / m):.3f}" in caption
    # without the case packing's four levels the two-level values stand alone, and are not the limit
    two_level = bed_tables.bed_packing_scatter(table[table["resolution"] <= 12]).iloc[0]
    assert two_level["limits"] == "two levels" and two_level["k_corr / k limit, case packing"] != "1.000"
    # two packings are no scatter
    assert bed_tables.bed_packing_scatter(table[table["param_packing_seed"] <= 1]) is None


def test_the_long_beds_packings_get_their_own_rows_and_sentence_with_two_level_limits():
    import dataclasses

    from validation.study.instances import PACKING_ENSEMBLE_SEEDS, long_beds, paper_beds

    k0 = 2e-12
    m = np.array([1.0, 1.1, 0.9, 1.05, 0.95, 1.2])

    def rows_of(bed, factor_of_k):
        return [_row(dataclasses.replace(bed, packing_seed=seed), "lbm", n, permeability=k0 * f * factor_of_k *
                     (1 + 3.0 / n**2), porosity=0.42, ergun_permeability=1.3 * k0, k_reichelt=k0)
                for seed, f in zip((0, *PACKING_ENSEMBLE_SEEDS), m) for n in (8, 12)]

    table = pd.DataFrame(rows_of(paper_beds()[0], 1.0) + rows_of(long_beds()[0], 0.9))
    scatter = bed_tables.bed_packing_scatter(table)
    assert scatter[["D/dp", "length [d_p]"]].values.tolist() == [["5.2", "2.2"], ["5.2", "8.8"]]
    long_row = scatter.iloc[1]
    # exact second order, so the two-level limits are k0 m 0.9 and Reichelt over them 1 / (0.9 m)
    assert long_row["limits"] == "two levels"
    assert long_row["k_corr / k limit, mean"].startswith(f"{np.mean(1 / (0.9 * m)):.3f} +- ")
    caption = build._caption(bed_captions.BED_PACKING_SCATTER_TITLE, table)
    assert "In this campaign (1 D/dp, 2.2 d_p long; the limits of 1 of them are two-level values alone" in caption
    assert "On the long beds (1 D/dp, 8.8 d_p long; the limits of 1 of them" in caption
    assert f"Ergun {np.mean(1.3 / (0.9 * m)):.3f}-{np.mean(1.3 / (0.9 * m)):.3f}" in caption


def test_bed_resolution_study_is_drawn_and_tabulated_against_the_fem_on_its_packing():
    from validation.study.instances import BED_STUDY, QUICK_BED

    k_fem = 2.0e-12
    rows = [_row(BED_STUDY, "sph", n, permeability=k_fem * (1 + 40.0 / n**2)) for n in (24, 32, 48, 64)]
    rows += [_row(BED_STUDY, "fem", 3, permeability=1.9e-12), _row(BED_STUDY, "fem", 5, permeability=k_fem),
             _row(QUICK_BED, "sph", 24, permeability=9e-12)]  # another packing: not part of the study
    table = pd.DataFrame(rows)
    study = bed_tables.bed_study_convergence(table)
    # the three finest SPH runs of an exact second-order sequence, against the finest FEM
    assert study.observed_order == pytest.approx(2.0, rel=1e-9)
    assert study.extrapolated == pytest.approx(k_fem, rel=1e-9)
    assert study.reference == pytest.approx(k_fem)
    report = build.collect_report(table, "quick")
    assert bed_captions.BED_STUDY_TITLE in [title for title, _ in report.figures]
    gci_titles = [title for title, _ in report.gci]
    assert any(title.startswith("packed bed D/dp = 5.2 study") for title in gci_titles), gci_titles
    # two SPH runs are no study, and without SPH runs there is nothing to draw
    assert bed_tables.bed_study_convergence(table.iloc[[2, 3, 4, 5]]) is None
    assert bed_figures.bed_resolution_figure(table[table["backend"] == "fem"]) is None
    assert "no LBM study of the same spheres" in build._caption(bed_captions.BED_STUDY_TITLE, table)


def test_bed_resolution_study_reads_the_lbm_limit_on_the_same_spheres():
    from validation.study.instances import BED_STUDY

    k_fem, k_lbm = 2.0e-12, 1.8e-12
    rows = [_row(BED_STUDY, "sph", n, permeability=k_fem * (1 + 40.0 / n**2)) for n in (24, 32, 48, 64)]
    rows += [_row(BED_STUDY, "fem", 5, permeability=k_fem)]
    # a second-order LBM series whose lattice realised other voxels per d_p than were asked for
    realised = {8: 8.2, 12: 11.8, 16: 16.0, 24: 24.1}
    rows += [_row(BED_STUDY, "lbm", n, permeability=k_lbm * (1 + 3.0 / m**2), lattice_voxels_per_diameter=m)
             for n, m in realised.items()]
    table = pd.DataFrame(rows)
    lbm = bed_tables.bed_study_lbm(table)
    assert lbm.extrapolated == pytest.approx(k_lbm, rel=1e-9) and lbm.order == pytest.approx(2.0, rel=1e-6)
    finest_sph, finest_lbm = k_fem * (1 + 40.0 / 64**2), k_lbm * (1 + 3.0 / 24.1**2)
    caption = build._caption(bed_captions.BED_STUDY_TITLE, table)
    assert f"limit {k_lbm:.4g} m^2" in caption
    assert f"{finest_sph / finest_lbm:.3f} x the LBM's finest and {finest_sph / k_lbm:.3f} x its limit" in caption
    assert f"the finest FEM {k_fem / finest_lbm:.3f} x and {k_fem / k_lbm:.3f} x" in caption
    assert bed_figures.bed_resolution_figure(table) is not None
    # three LBM levels give no least-squares limit, and the caption says so
    assert bed_tables.bed_study_lbm(table[table["resolution"] != 8]) is None


def test_the_backends_are_set_against_the_lbms_band_on_the_packings_they_share():
    from validation.study.instances import BED_STUDY, FEM_SHRINK_EFFECT, QUICK_BED

    k_lbm = 2.0e-12
    rows = [_row(QUICK_BED, "lbm", n, permeability=k_lbm * (1 + 4.0 / n**2)) for n in (8, 12, 16, 24)]
    finest = k_lbm * (1 + 4.0 / 24**2)
    band = bed_tables.lbm_bed_convergence(pd.DataFrame(rows)).iloc[0]["band [%]"] / 100.0
    # the FEM unshrunk just inside the band plus its mesh's 2 %, the SPH just outside the band plus 5 %
    k_fem = finest * (1 + FEM_SHRINK_EFFECT) * (1 - band - 0.019)
    rows += [_row(QUICK_BED, "fem", 5, permeability=k_fem),
             _row(QUICK_BED, "sph", 80, permeability=finest * (1 + band + 0.051), resolved=True),
             _row(QUICK_BED, "sph", 120, permeability=0.5 * finest, resolved=False)]  # not resolved: not read
    # the study bed with its LBM but only an unresolved SPH run: no row
    rows += [_row(BED_STUDY, "lbm", n, permeability=k_lbm * (1 + 4.0 / n**2)) for n in (12, 16, 24, 32)]
    rows += [_row(BED_STUDY, "sph", 64, permeability=finest, resolved=False)]
    shared = bed_tables.bed_backends_on_shared_packings(pd.DataFrame(rows))
    assert shared["packing"].tolist() == ["D/dp = 5.2, 2.2 d_p, seed 0"]
    row = shared.iloc[0]
    assert row["k_LBM finest [m^2]"] == pytest.approx(finest)
    assert row["FEM / LBM"] == f"{k_fem / finest:.3f} (5 per d_p)" and row["FEM inside"] == "yes"
    assert row["FEM unshrunk / LBM"] == f"{1 - band - 0.019:.3f}"
    assert row["SPH / LBM"].endswith("(80 across)") and row["SPH inside"] == "no"
    assert bed_captions.BED_SHARED_TITLE in [title for title, _ in build.collect_report(pd.DataFrame(rows), "paper").tables]
    # three LBM levels are no band to judge against
    assert bed_tables.bed_backends_on_shared_packings(pd.DataFrame(rows[1:4] + rows[4:7])) is None


def test_figures_mark_unresolved_runs_with_open_markers():
    rows = pd.DataFrame({"resolved": [True, False, None, np.nan]})
    assert figures.resolved_mask(rows).tolist() == [True, False, False, False]
    assert figures.resolved_mask(pd.DataFrame({"x": [1.0]})).tolist() == [False]
    fig = figures.Figure()
    ax = fig.add_subplot()
    figures.plot_points(ax.plot, [1, 2, 3], [1, 2, 3], "o", np.array([True, False, False]), "sph")
    lines = {line.get_label(): line for line in ax.get_lines()}
    assert set(lines) == {"sph, resolved", "sph, not resolved"}
    assert lines["sph, not resolved"].get_markerfacecolor() == "none"
    assert len(lines["sph, not resolved"].get_xdata()) == 2


def test_bed_captions_quote_the_numbers_of_the_table_they_describe():
    from validation.study.instances import BED_STUDY

    table = pd.DataFrame([_row(BED_STUDY, "sph", n, permeability=k, d_p_over_h=n / 5.2, resolved=n >= 80)
                          for n, k in ((32.0, 5.6e-12), (80.0, 2.0e-12))]
                         + [_row(BED_STUDY, "fem", 6.0, permeability=1.94e-12)])
    caption = build._caption(bed_captions.BED_STUDY_TITLE, table)
    assert "2.89 x at 32 across (d_p = 6.2 h)" in caption and "1.03 x at 80 across (d_p = 15.4 h)" in caption
    assert "no SPH and FEM runs" in build._caption(bed_captions.BED_STUDY_TITLE, table[table["backend"] == "sph"])


def test_every_run_label_says_whether_it_is_resolved():
    assert [figures.resolution_status(pd.Series({"resolved": v})) for v in (True, False, None)] == \
        ["resolved", "not resolved", "not studied"]
    assert figures.resolution_status(pd.Series({"K": 1.0})) == "not studied"


# --- contents, anchors and links ---------------------------------------------------------


def _ids(text):
    return re.findall(r'\bid="([^"]*)"', text)


def _hrefs(text):
    return re.findall(r'href="#([^"]*)"', text)


def _dangling(text):
    """The targets of the page's links that no element of the page has as its id."""
    ids = set(_ids(text))
    return sorted({target for target in _hrefs(text) if target not in ids})


def _contents(text):
    return _hrefs(re.search(r'<nav id="contents">(.*?)</nav>', text, re.S).group(1))


def _table_with_cylinders():
    """The synthetic table with cylinder arrays, one at the default c (0.1) and one at c = 0.2."""
    rows = [_row(CylinderArray(), "fem", 8, F_over_mu_U=30.0), _row(CylinderArray(solid_fraction=0.2), "fem", 8,
                                                                      F_over_mu_U=60.0)]
    return pd.concat([_table(), pd.DataFrame(rows)], ignore_index=True)


def test_html_contents_lists_and_anchors_every_section_table_figure_and_claim(references):
    report = build.collect_report(_table(), "paper")
    sections = build.report_sections(report)
    text = build.render_html(report)
    contents, ids = _contents(text), _ids(text)
    blocks = [b for s in sections for b in s.blocks]
    assert all(b.title for b in blocks if isinstance(b, TableBlock))  # every table has a heading to go to
    expected = [s.anchor for s in sections] + [b.anchor for b in blocks if isinstance(b, (TableBlock, FigureBlock))]
    expected += [build.claim_anchor(c) for c in report.claims]
    assert len(expected) > len(sections) + len(report.figures) + len(report.claims)
    for name in expected:
        assert name in contents and ids.count(name) == 1, name
    assert len(ids) == len(set(ids))
    # the contents is the outline the PDF's is made from, in reading order, numbering the figures as it does
    assert contents == [entry.anchor for entry in outline(sections)]
    for number, (title, _) in enumerate(report.figures, start=1):
        assert f"<b>Figure {number}. {html.escape(title)}</b>" in text


def test_every_link_of_the_html_leads_to_an_element_of_it(references):
    text = build.render_html(build.collect_report(_table(), "paper"))
    assert any(t.startswith("run-") for t in _hrefs(text)) and any(t.startswith("figure-") for t in _hrefs(text))
    assert _dangling(text) == []
    # the check can fail: without the id of the first figure, the links to it lead nowhere
    first = re.search(r'<figure id="([^"]+)"', text).group(1)
    assert _dangling(text.replace(f'id="{first}"', "", 1)) == [first]


def test_each_claim_links_to_the_figure_of_its_quantity_and_to_its_runs(references):
    report = build.collect_report(_table(), "paper")
    text = build.render_html(report)
    ids = set(_ids(text))
    rows = dict(re.findall(r'<tr id="(claim-[^"]+)">(.*?)</tr>', text))
    assert set(rows) == {build.claim_anchor(c) for c in report.claims}
    for claim in report.claims:
        targets = _hrefs(rows[build.claim_anchor(claim)])
        assert [t for t in targets if t.startswith("run-")] == [build.run_anchor(label) for label in claim.runs]
        assert all(t in ids for t in targets), claim.name
    # one series: its convergence plot; the rows of the seed cell's FEM runs, 0 to 2
    fem = rows["claim-fem-sphere-array-K"]
    convergence = "Convergence: sphere-array (c = 0.06545, Re = 0.01, simple cubic), fem: K"
    assert _hrefs(fem) == [anchor("figure", convergence), "run-0", "run-1", "run-2"]
    assert "sphere-array (c = 0.06545, Re = 0.01, simple cubic), fem:" in fem
    # the SPH claim at the seed's resolution has one run and no convergence plot: the seed's Fig. 3
    assert _hrefs(rows["claim-sph-sphere-array-K"]) == [anchor("figure", build.FIGURE3_TITLE), "run-3"]
    # a claim not evaluated links to the run that failed, whose row says why
    assert _hrefs(rows["claim-sph-plane-poiseuille-order"])[-1:] == ["run-8"]
    failed = re.search(r'<tr id="run-8">(.*?)</tr>', text).group(1)
    assert "plane-poiseuille (H = 0.001 m, t = 1 s)" in failed and "diverged at step 12" in failed
    # a figure link says the number of the figure it leads to
    entries = {entry.anchor: entry.text for entry in outline(build.report_sections(report))}
    for link in links(build.report_sections(report)):
        if link.anchor.startswith("figure-"):
            assert entries[link.anchor].startswith(link.text + ". "), link


def test_a_claim_across_cases_or_backends_links_the_figure_that_shows_them_all():
    from validation.cases import PackedBed
    from validation.claims import Claim
    from validation.study.instances import BED_STUDY, QUICK_BED

    table = pd.DataFrame([_row(BED_STUDY, "sph", 24, permeability=3e-12), _row(BED_STUDY, "fem", 3, permeability=2e-12),
                          _row(QUICK_BED, "lbm", 8, permeability=3e-12), _row(QUICK_BED, "fem", 3, permeability=2e-12),
                          _row(PackedBed(diameter_ratio=10.4), "sph", 32, darcy_r2=0.99)])
    titles = [bed_captions.BED_PERMEABILITY_TITLE, bed_captions.BED_DARCY_TITLE, bed_captions.BED_STUDY_TITLE,
              build.FIGURE3_TITLE]

    def claim(quantity, runs):
        return Claim("c", "s", 1.0, 1.0, 0.1, "src", passed=True, quantity=quantity, runs=runs)

    assert build.claim_figure(claim("permeability", (0, 1)), table, titles) == bed_captions.BED_STUDY_TITLE
    assert build.claim_figure(claim("permeability", (2, 3)), table, titles) == bed_captions.BED_PERMEABILITY_TITLE
    assert build.claim_figure(claim("permeability", (0, 2)), table, titles) == bed_captions.BED_PERMEABILITY_TITLE
    assert build.claim_figure(claim("darcy_r2", (4,)), table, titles) == bed_captions.BED_DARCY_TITLE
    assert build.claim_figure(claim("darcy_r2", (4,)), table, titles[:1]) is None  # not drawn: no link
    assert build.claim_figure(claim("simulated_time", (4,)), table, titles) is None
    assert build.claim_figure(claim("permeability", ()), table, titles) is None


def test_labels_name_the_default_parameters_of_a_case(references):
    report = build.collect_report(_table_with_cylinders(), "paper")
    text = build.render_html(report)
    seed = "sphere-array (c = 0.06545, Re = 0.01, simple cubic)"  # every parameter at its default
    assert any(title.startswith(seed) for title, _ in report.gci)
    assert any(title == f"Convergence: {seed}, fem: K" for title, _ in report.figures)
    runs = {label: row for label, row in re.findall(r'<tr id="run-(\d+)">(.*?)</tr>', text)}
    assert "<td>cylinder-array (c = 0.1, Re = 0.01, square)</td>" in runs["9"]  # c = 0.1 is the default
    assert "<td>cylinder-array (c = 0.2, Re = 0.01, square)</td>" in runs["10"]
    assert f"<td>{seed}</td>" in runs["0"]


def test_outline_refuses_an_anchor_used_twice():
    table = TableBlock(("a",), (("1",),), title="same")
    with pytest.raises(ValueError, match="table-same"):
        outline([Section("one", [table]), Section("two", [table])])


def test_pdf_links_lead_to_destinations_and_a_link_to_none_is_refused(references, tmp_path):
    report = build.collect_report(_table(), "paper")
    path = tmp_path / "report.pdf"
    build.render_pdf(report, path, compress=False)
    data = path.read_bytes()
    annotations = len(re.findall(rb"/Dest \[", data))
    sections = build.report_sections(report)
    # a link per cell link, per claim on the title page, per line of the contents
    assert annotations >= len(links(sections)) + len(report.claims)
    # the PDF's contents are the outline's headings (its claims are listed, linked, on the title page)
    for entry in outline(sections):
        if entry.level <= 1:
            assert data.count(_pdf_string(entry.text)) >= 2, entry.text  # the heading and its contents line
    orphan = TableBlock(("claim",), ((Inline((Link("nowhere", "figure-none"),)),),), title="t")
    with pytest.raises(ValueError, match="figure-none"):
        pdf.write_pdf(tmp_path / "orphan.pdf", [Section("s", [orphan])], title="t", subtitle="s")
    assert not (tmp_path / "orphan.pdf").exists()  # no half-written file for a viewer to open


def test_pdf_sets_the_wordiest_column_as_a_line_when_the_longest_words_do_not_fit(references):
    from reportlab.lib.pagesizes import A4

    from reports.document import cell_plain

    # the claims table: ten columns whose longest words do not fit an A4 frame side by side
    (claims,) = build.report_sections(build.collect_report(_table(), "paper"))[0].blocks
    texts = [[cell_plain(cell) for cell in row] for row in claims.rows]
    width = A4[0] - 2 * pdf._MARGIN
    least = [pdf._least_width(title, [row[c] for row in texts], width, 7.0) for c, title in enumerate(claims.header)]
    assert sum(least) > width
    lines = pdf._line_columns(claims.header, texts, width, 7.0)
    assert claims.header.index("tolerance source") in lines  # the most text
    assert sum(w for c, w in enumerate(least) if c not in lines) <= width
    assert pdf._line_columns(claims.header[:2], [row[:2] for row in texts], 60.0, 7.0) == []  # two columns stay


def test_a_row_read_back_from_results_csv_keeps_its_label(tmp_path):
    from validation.study.instances import QUICK_BED
    from validation.tables import read_results, write_results

    write_results(pd.DataFrame([_row(QUICK_BED, "sph", 24, permeability=1e-11)]), tmp_path / "r.csv")
    ((_, row),) = read_results(tmp_path / "r.csv").iterrows()
    assert figures.row_label(row) == QUICK_BED.label()
