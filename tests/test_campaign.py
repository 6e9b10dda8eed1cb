"""Campaign runner: tidy table, on-disk cache, resumption, failures, executors (incl. dask)."""

from __future__ import annotations

import concurrent.futures
import json
import re
import threading

import pandas as pd
import pytest

from validation.campaign import (
    RunSpec,
    TierEntry,
    cache_key,
    code_version,
    run_campaign,
    specs_from_entries,
    tier_specs,
)
from validation.cases import PlanePoiseuille, SphereArray

FAILING_RESOLUTION = 13.0


class FakeBackend:
    """A backend whose answer is known in closed form: K = 2 + 1 / resolution^2.

    Counts its runs so that the tests can tell a cache hit from a rerun.
    """

    name = "fake"
    cases = frozenset({SphereArray})

    def __init__(self):
        self.calls = 0
        self._lock = threading.Lock()

    def __getstate__(self):  # locks do not pickle; the process-pool test sends a copy
        return {"calls": self.calls}

    def __setstate__(self, state):
        self.calls = state["calls"]
        self._lock = threading.Lock()

    def default_resolution(self, case):
        return 8.0

    def run(self, case, resolution):
        with self._lock:
            self.calls += 1
        if resolution == FAILING_RESOLUTION:
            raise RuntimeError("diverged at step 7")
        return {"K": 2.0 + 1.0 / resolution**2, "superficial_velocity": case.superficial_velocity,
                "iterations": int(resolution)}


@pytest.fixture
def fake():
    return FakeBackend()


def _run(specs, fake, tmp_path, executor=None, version="test-1"):
    own = executor is None
    executor = executor or concurrent.futures.ThreadPoolExecutor(max_workers=2)
    try:
        return run_campaign(specs, executor=executor, cache_dir=tmp_path, progress=False,
                            backends={"fake": fake}, version=version)
    finally:
        if own:
            executor.shutdown()


def _specs():
    return [RunSpec(SphereArray(re=re), "fake", res) for re in (0.01, 0.1) for res in (4.0, 8.0)]


def test_table_is_tidy_one_row_per_run_in_spec_order(fake, tmp_path):
    table = _run(_specs(), fake, tmp_path)
    assert len(table) == 4
    assert list(table["param_re"]) == [0.01, 0.01, 0.1, 0.1]
    assert list(table["resolution"]) == [4.0, 8.0, 4.0, 8.0]
    assert (table["status"] == "ok").all()
    assert table["K"].tolist() == pytest.approx([2 + 1 / 16, 2 + 1 / 64] * 2)
    for column in ("case", "backend", "wall_time_s", "iterations", "code_version", "param_solid_fraction"):
        assert column in table.columns
    assert set(table["case"]) == {"sphere-array"}


def test_rerun_is_served_from_the_cache(fake, tmp_path):
    first = _run(_specs(), fake, tmp_path)
    assert fake.calls == 4
    second = _run(_specs(), fake, tmp_path)
    assert fake.calls == 4, "a rerun must not call the backend again"
    assert second["cached"].all() and not first["cached"].any()
    pd.testing.assert_series_equal(first["K"], second["K"])
    assert second["git_commit"].tolist() == first["git_commit"].tolist()  # provenance kept with the result
    assert len(list(tmp_path.glob("*.json"))) == 4
    assert not list(tmp_path.glob("*.tmp")), "no temporary file may be left behind"


def test_interrupted_campaign_resumes_with_only_the_missing_runs(fake, tmp_path):
    specs = _specs()
    _run(specs[:2], fake, tmp_path)
    fake.calls = 0
    table = _run(specs, fake, tmp_path)
    assert fake.calls == 2
    assert table["cached"].tolist() == [True, True, False, False]


def test_new_code_version_invalidates_the_cache(fake, tmp_path):
    _run(_specs(), fake, tmp_path, version="test-1")
    _run(_specs(), fake, tmp_path, version="test-2")
    assert fake.calls == 8


def test_corrupt_cache_file_is_rerun(fake, tmp_path):
    spec = RunSpec(SphereArray(), "fake", 4.0)
    _run([spec], fake, tmp_path)
    (path,) = tmp_path.glob("*.json")
    path.write_text('{"status": "ok", "K":')  # as if written by something non-atomic
    table = _run([spec], fake, tmp_path)
    assert fake.calls == 2 and not table["cached"].iloc[0]
    assert json.loads(path.read_text())["K"] == pytest.approx(2 + 1 / 16)


def test_failed_run_is_a_row_with_its_error_and_is_not_cached(fake, tmp_path):
    specs = [RunSpec(SphereArray(), "fake", 4.0), RunSpec(SphereArray(), "fake", FAILING_RESOLUTION)]
    table = _run(specs, fake, tmp_path)
    assert table["status"].tolist() == ["ok", "error"]
    assert "diverged at step 7" in table["error"].iloc[1]
    assert len(list(tmp_path.glob("*.json"))) == 1
    _run(specs, fake, tmp_path)
    assert fake.calls == 3, "the failed run is retried, the good one is not"


def test_undeclared_case_is_recorded_unsupported_without_running(fake, tmp_path):
    table = _run([RunSpec(PlanePoiseuille(), "fake", 4.0)], fake, tmp_path)
    assert table["status"].iloc[0] == "unsupported"
    assert fake.calls == 0


def test_default_resolution_is_resolved_before_keying(fake, tmp_path):
    table = _run([RunSpec(SphereArray(), "fake"), RunSpec(SphereArray(), "fake", 8.0)], fake, tmp_path)
    assert table["resolution"].tolist() == [8.0, 8.0]
    assert table["cache_key"].iloc[0] == table["cache_key"].iloc[1]


def test_unknown_backend_is_a_value_error(fake, tmp_path):
    with pytest.raises(ValueError, match="unknown backend 'nope'"):
        _run([RunSpec(SphereArray(), "nope", 4.0)], fake, tmp_path)


def test_runs_on_a_local_dask_cluster(fake, tmp_path):
    from dask import distributed
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        table = _run(_specs(), fake, tmp_path, executor=client.get_executor())
    assert (table["status"] == "ok").all()
    assert table["K"].tolist() == pytest.approx([2 + 1 / 16, 2 + 1 / 64] * 2)


def test_runs_on_the_default_process_pool(tmp_path):
    fake = FakeBackend()
    table = run_campaign([RunSpec(SphereArray(), "fake", 4.0)], cache_dir=tmp_path, progress=False,
                         backends={"fake": fake}, version="test-1")
    assert table["status"].iloc[0] == "ok", table["error"].iloc[0]
    assert table["K"].iloc[0] == pytest.approx(2 + 1 / 16)


def test_cache_key_depends_on_every_part_of_the_identity():
    base = cache_key(SphereArray(), "fem", 8, "v1")
    assert base == cache_key(SphereArray(), "fem", 8.0, "v1")
    assert len({base, cache_key(SphereArray(re=0.02), "fem", 8, "v1"), cache_key(SphereArray(), "sph", 8, "v1"),
                cache_key(SphereArray(), "fem", 9, "v1"), cache_key(SphereArray(), "fem", 8, "v2")}) == 5


def test_code_version_is_package_version_plus_source_hash():
    assert re.fullmatch(r"\d+\.\d+\.\d+\+src[0-9a-f]{12}", code_version("fem"))
    assert code_version("fem") == code_version("fem")
    assert code_version("fem") != code_version("sph")


def test_code_version_of_a_backend_changes_with_its_own_sources_only(tmp_path, monkeypatch):
    from validation import campaign

    for name in ("validation/cases.py", "validation/backends.py", "reference/stokes.py", "sph/ppe.py",
                 "validation/claims.py"):
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text("x = 1\n")
    monkeypatch.setattr(campaign, "_REPO_ROOT", tmp_path)
    fem, sph = code_version("fem"), code_version("sph")
    (tmp_path / "sph/ppe.py").write_text("x = 2\n")
    (tmp_path / "validation/claims.py").write_text("x = 2\n")  # the report's side: no result depends on it
    assert code_version("fem") == fem and code_version("sph") != sph
    (tmp_path / "reference/stokes.py").write_text("x = 2\n")
    assert code_version("fem") != fem
    (tmp_path / "reference/stokes.py").write_text("x = 1\n")
    assert code_version("fem") == fem
    (tmp_path / "validation/backends.py").write_text("x = 2\n")  # the adapters: every backend
    assert code_version("fem") != fem


def test_tier_entries_expand_to_every_combination_once():
    entry = TierEntry((SphereArray(re=0.01), SphereArray(re=0.1)), ("fem", "sph"), (4, 8))
    specs = specs_from_entries([entry, entry])
    assert len(specs) == 8
    assert specs[0] == RunSpec(SphereArray(re=0.01), "fem", 4.0)


def test_tiers_build_spec_lists_and_unknown_tier_is_rejected():
    quick = tier_specs("quick")
    assert quick and all(isinstance(spec, RunSpec) for spec in quick)
    assert len(tier_specs("paper")) > len(quick)
    with pytest.raises(ValueError, match="unknown tier 'huge'"):
        tier_specs("huge")


def test_cache_directory_defaults_to_cache_and_follows_the_environment(monkeypatch, tmp_path, fake):
    from validation.campaign import CACHE_ENV_VAR, default_cache_dir

    monkeypatch.delenv(CACHE_ENV_VAR, raising=False)
    assert str(default_cache_dir()) == "cache"
    monkeypatch.setenv(CACHE_ENV_VAR, str(tmp_path / "elsewhere"))
    with concurrent.futures.ThreadPoolExecutor(max_workers=1) as pool:
        run_campaign([RunSpec(SphereArray(), "fake", 4.0)], executor=pool, progress=False,
                     backends={"fake": fake}, version="test-1")
    assert len(list((tmp_path / "elsewhere").glob("*.json"))) == 1


@pytest.mark.parametrize("tier", ["quick", "paper"])
def test_every_run_of_a_tier_is_one_its_backend_declares(tier):
    # an undeclared pair would only show up as an 'unsupported' row after hours of campaign
    from validation.backends import BACKENDS, supports
    from validation.campaign import tier_specs
    from validation.cases import case_name

    undeclared = [(case_name(s.case), s.backend) for s in tier_specs(tier) if not supports(BACKENDS[s.backend], s.case)]
    assert not undeclared, f"{tier} tier lists runs its backends do not declare: {sorted(set(undeclared))}"
