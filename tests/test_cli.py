"""``python -m validation``: list, run (JSON record), usage errors as one line + exit 2."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from validation import backends
from validation.cases import CASES, SphereArray, parameter_info
from validation.cli import main


class EchoBackend:
    """Returns the case's own superficial velocity and a K that depends on the resolution."""

    name = "echo"
    cases = frozenset({SphereArray})

    def default_resolution(self, case):
        return 5.0

    def run(self, case, resolution):
        if case.re == 7.0:
            raise RuntimeError("pressure solve did not converge")
        return {"K": 2.0 + 1.0 / resolution, "superficial_velocity": case.superficial_velocity,
                "drag_pressure": 1.0, "drag_viscous": 2.0, "iterations": 3, "wall_time_s": 0.0,
                "not_a_number": float("nan")}


@pytest.fixture(autouse=True)
def _own_cache(monkeypatch, tmp_path):
    # `run` reads and writes the cache: each test its own, never ./cache
    monkeypatch.setenv("MPBED_CACHE_DIR", str(tmp_path / "cache"))


@pytest.fixture
def echo(monkeypatch):
    backend = EchoBackend()
    monkeypatch.setitem(backends.BACKENDS, "echo", backend)
    return backend


def test_run_json_prints_one_record_with_the_quantities(echo, capsys):
    status = main(["run", "sphere-array", "--backend", "echo", "--param", "re=0.1", "--json"])
    out, err = capsys.readouterr()
    assert status == 0, err
    (line,) = out.strip().splitlines()
    record = json.loads(line)  # strict JSON: NaN must have become null
    assert record["case"] == "sphere-array" and record["backend"] == "echo"
    assert record["resolution"] == 5.0  # the backend's default
    assert record["parameters"]["re"] == 0.1
    assert record["K"] == pytest.approx(2.2)
    assert record["superficial_velocity"] == pytest.approx(SphereArray(re=0.1).superficial_velocity)
    assert record["not_a_number"] is None
    assert record["reference"]["drag_coefficient_clift"] > 24 / 0.1  # Clift lies above Stokes


def test_run_with_resolution(echo, capsys):
    assert main(["run", "sphere-array", "--backend", "echo", "--resolution", "10", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["K"] == pytest.approx(2.1)


@pytest.mark.parametrize(
    "argv, message",
    [
        (["run", "sphere-arrays", "--backend", "echo"], "unknown case 'sphere-arrays'"),
        (["run", "sphere-array", "--backend", "dpd"], "unknown backend 'dpd'"),
        (["run", "sphere-array", "--backend", "echo", "--param", "Re=1"], "unknown parameter 'Re'"),
        (["run", "sphere-array", "--backend", "echo", "--param", "re=20"], "re = 20.0 is out of range"),
        (["run", "sphere-array", "--backend", "echo", "--param", "re"], "--param expects NAME=VALUE"),
        (["run", "sphere-array", "--backend", "echo", "--resolution", "-1"], "--resolution must be a positive"),
        (["run", "pipe", "--backend", "echo"], "backend 'echo' does not run case 'pipe'; it runs: sphere-array"),
        (["run", "sphere-array"], "--backend"),
        (["frobnicate"], "invalid choice"),
    ],
)
def test_usage_errors_are_one_line_on_stderr_and_status_2(echo, capsys, argv, message):
    status = main(argv)
    out, err = capsys.readouterr()
    assert status == 2
    assert out == ""
    assert len(err.strip().splitlines()) == 1, err
    assert message in err


def test_failed_run_is_one_line_and_status_1(echo, capsys):
    assert main(["run", "sphere-array", "--backend", "echo", "--param", "re=7"]) == 1
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "did not converge" in err


def test_list_shows_every_case_and_parameter_with_unit_and_range(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    for name, cls in CASES.items():
        assert name in out
        for info in parameter_info(cls):
            assert info.name in out
    assert "0 < solid_fraction < 0.5236" in out
    assert "[Pa s]" in out


def test_module_entry_point_exits_2_on_unknown_case():
    # The real `python -m validation` process: exit status and stderr as a user sees them.
    done = subprocess.run([sys.executable, "-m", "validation", "run", "nope", "--backend", "fem"],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 2
    assert done.stderr.strip() == "error: unknown case 'nope'; known cases: " + ", ".join(CASES)


def _echo_tier():
    from validation.campaign import TierEntry

    return [TierEntry((SphereArray(re=0.01), SphereArray(re=0.1)), ("echo",), (4.0, 8.0))]


def test_campaign_command_runs_a_tier_through_the_cache_and_writes_csv(echo, monkeypatch, tmp_path, capsys):
    import pandas as pd

    from validation.study import tiers as campaign

    monkeypatch.setitem(campaign.TIERS, "quick", _echo_tier)
    out = tmp_path / "results.csv"
    argv = ["campaign", "--tier", "quick", "--cache", str(tmp_path / "cache"), "--workers", "1", "--out", str(out)]
    assert main(argv) == 0
    table = pd.read_csv(out)
    assert len(table) == 4 and (table["status"] == "ok").all()
    assert table["K"].tolist() == pytest.approx([2.25, 2.125, 2.25, 2.125])
    assert "4 runs (4 ok)" in capsys.readouterr().out
    assert main(argv) == 0
    assert pd.read_csv(out)["cached"].all()
    runs = [line for line in (tmp_path / "campaign.log").read_text().splitlines() if " INFO run " in line]
    assert len(runs) == 8  # one line per run and campaign, beside --out
    assert all("| computed" in line for line in runs[:4]) and all(line.endswith("| cached") for line in runs[4:])


def test_campaign_command_on_a_dask_scheduler_address(echo, monkeypatch, tmp_path):
    import pandas as pd
    from dask import distributed

    from validation.study import tiers as campaign

    monkeypatch.setitem(campaign.TIERS, "quick", _echo_tier)
    out = tmp_path / "results.csv"
    with distributed.LocalCluster(n_workers=1, processes=False, dashboard_address=None) as cluster:
        status = main(["campaign", "--scheduler", cluster.scheduler_address, "--cache", str(tmp_path / "cache"),
                       "--out", str(out)])
    assert status == 0
    assert (pd.read_csv(out)["status"] == "ok").all()


def test_campaign_command_rejects_an_unknown_tier(capsys):
    assert main(["campaign", "--tier", "huge"]) == 2
    assert "unknown tier 'huge'" in capsys.readouterr().err
