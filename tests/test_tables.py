"""The results files round-trip through pandas: scalars wide, series long, a unit for every column."""

import pandas as pd

from validation.tables import read_results, split_series, write_results


def _table():
    return pd.DataFrame({
        "cache_key": ["k1", "k2", None], "case": ["packed-bed", "pipe", "pipe"], "backend": ["sph", "fem", "sph"],
        "resolution": [24.0, 4.0, 8.0], "status": ["ok", "ok", "error"], "permeability": [8.1e-12, None, None],
        "darcy_velocity": [[2.5e-5, 5e-5], None, None], "steady_per_velocity": [[True, False], None, None],
        "profile_velocity": [None, [0.0, 1.5, 0.0], None]})


def test_results_round_trip_and_series_are_a_long_table(tmp_path):
    table = _table()
    main, series, columns = write_results(table, tmp_path / "results.csv")
    scalars = pd.read_csv(main)
    assert "darcy_velocity" not in scalars and scalars["permeability"].iloc[0] == 8.1e-12
    long = pd.read_csv(series)
    assert set(long["series"]) == {"darcy_velocity", "steady_per_velocity", "profile_velocity"}
    assert long[long["series"] == "profile_velocity"]["value"].tolist() == [0.0, 1.5, 0.0]
    back = read_results(main)
    assert back["darcy_velocity"].iloc[0] == [2.5e-5, 5e-5] and back["profile_velocity"].iloc[1] == [0.0, 1.5, 0.0]
    assert back["steady_per_velocity"].iloc[0] == [1, 0] and back["darcy_velocity"].iloc[2] is None
    dictionary = pd.read_csv(columns)
    assert dictionary.set_index("column").loc["permeability", "unit"] == "m^2"
    assert not (dictionary["unit"] == "?").any(), dictionary[dictionary["unit"] == "?"]


def test_a_table_without_series_has_an_empty_series_file(tmp_path):
    table = _table().drop(columns=["darcy_velocity", "steady_per_velocity", "profile_velocity"])
    scalars, series = split_series(table)
    assert series.empty and list(scalars.columns) == list(table.columns)
    main, _, _ = write_results(table, tmp_path / "r.csv")
    assert list(read_results(main).columns) == list(table.columns)


def test_a_bed_read_back_is_found_and_judged_as_it_was_written(tmp_path):
    """A CSV cell cannot tell "" from missing, so a generated bed's empty sphere-file name came back NaN:
    no run of a bed was found in a table read back, and the bed claims went unevaluated."""
    from validation.cases import Pipe
    from validation.claims import select_runs
    from validation.study.claims.beds import claim_lbm_bed_vs_fem
    from validation.study.instances import BED_STUDY, QUICK_BED

    def row(case, backend, resolution, **quantities):
        return {"cache_key": f"{case.cli_name}-{backend}-{resolution}", "case": case.cli_name, "backend": backend,
                "resolution": float(resolution), "status": "ok",
                **{f"param_{k}": v for k, v in case.parameters().items()}, **quantities}

    table = pd.DataFrame([row(QUICK_BED, "lbm", 8, permeability=2.6e-12), row(QUICK_BED, "fem", 3, permeability=2.0e-12),
                          row(BED_STUDY, "lbm", 32, permeability=1.8e-12), row(BED_STUDY, "fem", 6, permeability=1.9e-12),
                          row(Pipe(), "fem", 8, flow_rate=1e-9)])
    main, _, _ = write_results(table, tmp_path / "results.csv")
    back = read_results(main)
    assert len(select_runs(back, QUICK_BED, "lbm")) == 1 and len(select_runs(back, BED_STUDY, "fem")) == 1
    # empty where the case has the parameter, missing where it has not (the pipe), as written
    assert back["param_sphere_centres_csv"].iloc[0] == "" and pd.isna(back["param_sphere_centres_csv"].iloc[4])
    written, read = claim_lbm_bed_vs_fem(table), claim_lbm_bed_vs_fem(back)
    assert written.verdict() == "FAIL"  # 2.6 / 2.0 is 30 % off, outside its 17 %: judged, not "not evaluated"
    assert (read.verdict(), read.measured, read.reference) == (written.verdict(), written.measured, written.reference)


def test_a_wide_table_reads_back_without_fragmenting(tmp_path):
    # a paper-tier table has over a hundred series columns; added one at a time, pandas warned
    # (PerformanceWarning) at every read
    import warnings

    series = {f"profile_{k}": [[0.0, float(k)], None] for k in range(120)}
    table = pd.DataFrame({"cache_key": ["a", "b"], "case": ["pipe", "pipe"], "backend": ["fem", "fem"],
                          "resolution": [4.0, 8.0], "status": ["ok", "ok"], **series})
    main, _, _ = write_results(table, tmp_path / "results.csv")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        back = read_results(main)
    assert list(back.columns) == list(table.columns) and back["profile_7"].iloc[0] == [0.0, 7.0]
