"""Robustness against bad input: every mistake is one line naming the culprit and exit 2.

One section per item of the robustness issue (CSV beds, unwritable outputs, cost,
overflowing values, orphaned workers, tracebacks, the exit-2 contract, the ``run``
command), then a property test drawing parameters for every case and backend.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from validation import backends
from validation.beds.packing import Packing
from validation.campaign import RunSpec, run_campaign
from validation.cases import (
    CASES,
    PackedBed,
    SphereArray,
    case_from_params,
    parameter_info,
)
from validation.cli import main
from validation.testing import FakeBackend

REPO = Path(__file__).resolve().parent.parent


def _one_line_exit_2(capsys, argv, *fragments):
    """Run the CLI in-process; assert status 2, nothing on stdout, one line on stderr holding ``fragments``."""
    status = main(argv)
    out, err = capsys.readouterr()
    assert status == 2, (status, out, err)
    assert out == ""
    assert len(err.strip().splitlines()) == 1, err
    for fragment in fragments:
        assert fragment in err, err
    return err


@pytest.fixture
def fake(monkeypatch):
    backend = FakeBackend()
    monkeypatch.setitem(backends.BACKENDS, "fake", backend)
    return backend


# --- 2. a CSV bed: what the file fixes comes from the file --------------------------------


def _bed_csv(path, d_ratio=5.2, tube_diameter=2e-4, length_dp=4.0):
    """Two spheres on the axis of a tube, D/d_p = d_ratio, ``length_dp`` particle diameters long."""
    dp = tube_diameter / d_ratio
    Packing([[0.0, 0.0, 0.5 * dp], [0.0, 0.0, 2.0 * dp]], [0.5 * dp, 0.5 * dp],
            tube_diameter=tube_diameter, length=length_dp * dp).to_csv(path)
    return str(path)


def test_csv_bed_with_another_diameter_ratio_is_refused_naming_both_values(tmp_path):
    path = _bed_csv(tmp_path / "bed.csv")
    with pytest.raises(ValueError, match=r"diameter_ratio = 10.* file .*5\.2"):
        PackedBed(sphere_centres_csv=path, diameter_ratio=10.0, length_in_particle_diameters=4.0)
    with pytest.raises(ValueError, match=r"bed_diameter"):
        PackedBed(sphere_centres_csv=path, diameter_ratio=5.2, bed_diameter=1e-3, length_in_particle_diameters=4.0)
    with pytest.raises(ValueError, match=r"length_in_particle_diameters"):
        PackedBed(sphere_centres_csv=path, diameter_ratio=5.2, length_in_particle_diameters=2.2)
    case = PackedBed(sphere_centres_csv=path, diameter_ratio=5.2, length_in_particle_diameters=4.0)
    assert case.diameter_ratio == 5.2


def test_csv_bed_from_the_command_line_takes_what_the_file_fixes(tmp_path):
    path = _bed_csv(tmp_path / "bed.csv", d_ratio=5.2, tube_diameter=3e-4, length_dp=4.0)
    case = case_from_params("packed-bed", {"sphere_centres_csv": path})
    assert case.diameter_ratio == pytest.approx(5.2, rel=1e-12)
    assert case.bed_diameter == pytest.approx(3e-4, rel=1e-12)
    assert case.length_in_particle_diameters == pytest.approx(4.0, rel=1e-12)


def test_csv_bed_mismatch_and_bad_files_exit_2_on_the_command_line(tmp_path, capsys):
    path = _bed_csv(tmp_path / "bed.csv")
    _one_line_exit_2(capsys, ["run", "packed-bed", "--backend", "fem", "--param", f"sphere_centres_csv={path}",
                              "--param", "diameter_ratio=40"], "diameter_ratio", "40", "5.2")
    bad = tmp_path / "bad.csv"
    bad.write_text("x,y,z\n0,0,0\n")
    _one_line_exit_2(capsys, ["run", "packed-bed", "--backend", "sph", "--param", f"sphere_centres_csv={bad}"],
                     "sphere_centres_csv")
    overlapping = tmp_path / "overlap.csv"
    Packing([[0.0, 0.0, 1e-5], [0.0, 0.0, 2e-5]], [2e-5, 2e-5], tube_diameter=2e-4, length=2e-4).to_csv(overlapping)
    _one_line_exit_2(capsys, ["run", "packed-bed", "--backend", "fem", "--param",
                              f"sphere_centres_csv={overlapping}"], "sphere_centres_csv", "overlap")


# --- 4. an unwritable cache or output fails before the first run, and loses nothing -------


def test_unwritable_cache_directory_is_refused_before_any_run(fake, tmp_path):
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    specs = [RunSpec(SphereArray(re=re), "fake", 4.0) for re in (0.01, 0.1, 1.0, 2.0)]
    with pytest.raises(ValueError, match="cache"):
        run_campaign(specs, executor=_threads(), cache_dir=blocker / "cache", progress=False,
                     backends={"fake": fake}, version="v")
    assert fake.calls == 0


def test_read_only_cache_directory_is_refused_before_any_run(fake, tmp_path, monkeypatch):
    # root writes through permission bits, so the folder is made to refuse as a read-only
    # file system would: the probe file cannot be created in it
    from validation import preflight

    cache = tmp_path / "cache"
    cache.mkdir()
    real = preflight.tempfile.NamedTemporaryFile

    def refuse(*args, dir=None, **kwargs):
        if dir is not None and Path(dir) == cache:
            raise PermissionError(13, "Read-only file system")
        return real(*args, dir=dir, **kwargs)

    monkeypatch.setattr(preflight.tempfile, "NamedTemporaryFile", refuse)
    with pytest.raises(ValueError, match="cache"):
        run_campaign([RunSpec(SphereArray(), "fake", 4.0)], executor=_threads(), cache_dir=cache, progress=False,
                     backends={"fake": fake}, version="v")
    assert fake.calls == 0


def _threads():
    import concurrent.futures

    return concurrent.futures.ThreadPoolExecutor(max_workers=2)


def test_a_failed_cache_write_keeps_the_result_and_warns_once(fake, tmp_path, monkeypatch, capsys):
    from validation import campaign

    def full_disk(*args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(campaign, "write_result", full_disk)
    specs = [RunSpec(SphereArray(re=re), "fake", 4.0) for re in (0.01, 0.1, 1.0)]
    table = run_campaign(specs, executor=_threads(), cache_dir=tmp_path, progress=False,
                         backends={"fake": fake}, version="v")
    assert (table["status"] == "ok").all() and table["K"].notna().all()
    assert table["cache_error"].str.contains("No space left").all()
    err = capsys.readouterr().err
    assert err.count("No space left") == 1, err


def test_campaign_out_into_a_missing_folder_exits_2_before_running(fake, tmp_path, capsys, monkeypatch):
    _echo_tier(monkeypatch)
    _one_line_exit_2(capsys, ["campaign", "--cache", str(tmp_path / "cache"), "--workers", "1",
                              "--out", str(tmp_path / "nodir" / "x.csv")], "--out")
    _one_line_exit_2(capsys, ["campaign", "--cache", str(tmp_path / "cache"), "--workers", "1",
                              "--out", str(tmp_path)], "--out")
    assert fake.calls == 0


def _echo_tier(monkeypatch):
    from validation.campaign import TierEntry
    from validation.study import tiers

    monkeypatch.setitem(tiers.TIERS, "quick", lambda: [TierEntry((SphereArray(),), ("fake",), (4.0,))])


# --- 5. cost: what does not fit this machine is refused with the estimate -----------------


@pytest.mark.parametrize("argv, fragments", [
    (["plane-poiseuille", "--backend", "fem", "--param", "time=10", "--resolution", "100000"],
     ("memory", "GB", "MPBED_MAX_MEMORY_GB")),
    # 2D: a small lattice for its resolution, but ~1e10 time steps to t = 1 s
    (["plane-poiseuille", "--backend", "sph", "--resolution", "100000"], ("time steps", "MPBED_MAX_STEPS")),
    (["sphere-array", "--backend", "sph", "--resolution", "3000"], ("memory", "GB", "MPBED_MAX_MEMORY_GB")),
])
def test_a_run_too_large_for_this_machine_is_refused_with_the_estimate(capsys, argv, fragments):
    _one_line_exit_2(capsys, ["run", *argv], "resolution", *fragments)


def test_memory_estimates_grow_with_resolution_and_fit_the_defaults():
    from validation.adapters import fem, sph
    from validation.adapters.resources import memory_limit_bytes

    for module in (sph, fem):
        for case_class, runner in module.RUNNERS.items():
            case = case_class()
            default = runner.default_resolution(case)
            small, large = module.estimate_memory_bytes(case, default), module.estimate_memory_bytes(case, 4 * default)
            assert 0 < small < large < math.inf, (module.__name__, case_class)
            assert small < memory_limit_bytes(), (module.__name__, case_class, small)


@pytest.mark.parametrize("tier", ["quick", "paper"])
def test_every_tier_run_passes_its_backends_checks(tier):
    # the limits refuse what cannot run here, never a run of the study
    from validation.study.tiers import tier_specs

    for spec in tier_specs(tier):
        backend = backends.BACKENDS[spec.backend]
        if backends.supports(backend, spec.case):
            resolution = spec.resolution if spec.resolution is not None else backend.default_resolution(spec.case)
            assert backends.check_run(backend, spec.case, resolution) > 0


def test_a_large_bed_is_refused_by_both_backends_and_the_limit_can_be_raised(monkeypatch):
    huge = PackedBed(diameter_ratio=20.0, length_in_particle_diameters=100.0)  # ~4 x 10^4 spheres
    # each at the seed's resolution of a particle: 6 SPH spacings, 5 FEM elements per d_p
    resolutions = {"sph": 300.0, "fem": 5.0}
    for name, resolution in resolutions.items():
        with pytest.raises(ValueError, match="MPBED_MAX_MEMORY_GB"):
            backends.BACKENDS[name].check(huge, resolution)
    monkeypatch.setenv("MPBED_MAX_MEMORY_GB", "1e9")
    for name, resolution in resolutions.items():
        backends.BACKENDS[name].check(huge, resolution)
    monkeypatch.setenv("MPBED_MAX_MEMORY_GB", "lots")
    with pytest.raises(ValueError, match="MPBED_MAX_MEMORY_GB"):
        backends.BACKENDS["fem"].check(huge, 5.0)


# --- 7. values that pass validation must not overflow later -------------------------------


@pytest.mark.parametrize(
    "case, param, culprit",
    [
        ("plane-poiseuille", "viscosity=1e308", "viscosity"),
        ("packed-bed", "packing_seed=inf", "packing_seed"),
        ("packed-bed", "packing_seed=nan", "packing_seed"),
        ("packed-bed", "packing_seed=2.5", "packing_seed"),
        ("packed-bed", "packing_seed=1e400", "packing_seed"),
        ("plane-poiseuille", "time=1e308", "time"),
        ("plane-poiseuille", "density=1e-300", "density"),
        ("taylor-green", "velocity_amplitude=1e300", "velocity_amplitude"),
    ],
)
def test_values_that_would_overflow_are_refused(capsys, case, param, culprit):
    _one_line_exit_2(capsys, ["run", case, "--backend", "sph", "--param", param], culprit)


def test_every_bound_states_its_reason():
    for cls in CASES.values():
        for info in parameter_info(cls):
            if info.type is float:
                assert info.low is not None and info.high is not None, (cls.cli_name, info.name)
                assert info.range_note, (cls.cli_name, info.name)


def test_integer_parameters_reject_non_integral_and_non_finite_values():
    for value in (2.5, math.inf, math.nan, "3"):
        with pytest.raises(ValueError, match="packing_seed"):
            PackedBed(packing_seed=value)
    assert PackedBed(packing_seed=3.0).packing_seed == 3 and isinstance(PackedBed(packing_seed=3.0).packing_seed, int)


# --- 8. workers die with their parent ------------------------------------------------------


def test_pool_workers_die_when_the_parent_is_killed(tmp_path):
    psutil = pytest.importorskip("psutil")
    script = tmp_path / "parent.py"
    script.write_text(textwrap.dedent("""
        import os, sys, time
        from validation.campaign import _process_pool
        pool = _process_pool(2)
        futures = [pool.submit(time.sleep, 120) for _ in range(2)]
        time.sleep(0.5)
        while len(pool._processes) < 2:
            time.sleep(0.1)
        print(" ".join(str(p) for p in pool._processes), flush=True)
        time.sleep(120)
    """))
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    # Popen as a context manager closes its stdout pipe (else a ResourceWarning under -W error)
    with subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True, env=env,
                          cwd=tmp_path) as parent:
        try:
            workers = [psutil.Process(int(p)) for p in parent.stdout.readline().split()]
            assert len(workers) == 2
            # the campaign's other child processes (besides its two workers) must end with it too
            helpers = [c for c in psutil.Process(parent.pid).children() if c.pid not in {w.pid for w in workers}]
            os.kill(parent.pid, signal.SIGKILL)
            parent.wait(10)
            _, alive = psutil.wait_procs(workers + helpers, timeout=10)
            assert not alive, f"still running after the parent was killed: {alive}"
        finally:
            if parent.poll() is None:
                parent.kill()


def test_local_dask_cluster_workers_die_when_the_parent_is_killed(tmp_path):
    # A LocalCluster's worker processes are the children of the process that made it (its
    # nannies run there); distributed's own parent-alive pipe ends them when that
    # process is gone (distributed.process.AsyncProcess). Measured: gone about 1.4 s after
    # the SIGKILL. Workers of a cluster started elsewhere (dask-scheduler, dask-worker) are
    # the cluster's and outlive any client, by design.
    psutil = pytest.importorskip("psutil")
    pytest.importorskip("dask.distributed")
    script = tmp_path / "parent.py"
    script.write_text(textwrap.dedent("""
        import os, time
        from dask import distributed
        if __name__ == "__main__":
            cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                               dashboard_address=None)
            client = distributed.Client(cluster)
            print(" ".join(str(pid) for pid in client.run(os.getpid).values()), flush=True)
            time.sleep(120)
    """))
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    children = []
    with subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                          text=True, env=env, cwd=tmp_path) as parent:
        try:
            workers = [psutil.Process(int(p)) for p in parent.stdout.readline().split()]
            assert len(workers) == 2
            children = psutil.Process(parent.pid).children(recursive=True)  # the workers and any helper
            assert {w.pid for w in workers} <= {c.pid for c in children}
            os.kill(parent.pid, signal.SIGKILL)
            parent.wait(10)
            _, alive = psutil.wait_procs(children, timeout=20)
            assert not alive, f"still running after the parent was killed: {alive}"
        finally:
            if parent.poll() is None:
                parent.kill()
            for child in children:  # a failed test leaves nothing running
                with contextlib.suppress(psutil.NoSuchProcess):
                    child.kill()


# --- 9. no tracebacks for bad output folders, worker counts or scheduler addresses --------


@pytest.mark.parametrize("argv, fragment", [
    (["campaign", "--workers", "-1"], "--workers"),
    (["campaign", "--workers", "0"], "--workers"),
    (["campaign", "--scheduler", "notanaddress"], "--scheduler"),
    (["campaign", "--scheduler", "tcp://host:port"], "--scheduler"),
])
def test_bad_campaign_options_exit_2(fake, monkeypatch, tmp_path, capsys, argv, fragment):
    _echo_tier(monkeypatch)
    _one_line_exit_2(capsys, argv + ["--cache", str(tmp_path / "cache"), "--out", str(tmp_path / "r.csv")], fragment)
    assert fake.calls == 0


def test_report_out_onto_a_file_exits_2_before_the_campaign(tmp_path, capsys, monkeypatch):
    from reports import build

    def no_campaign(*args, **kwargs):
        raise AssertionError("the campaign must not start")

    monkeypatch.setattr(build, "build_report", no_campaign)
    target = tmp_path / "a-file"
    target.write_text("")
    for out in (target, target / "sub"):
        status = build.main(["--out", str(out), "--cache", str(tmp_path / "cache")])
        _, err = capsys.readouterr()
        assert status == 2 and len(err.strip().splitlines()) == 1 and "--out" in err, err
    status = build.main(["--out", str(tmp_path / "out"), "--workers", "-2"])
    assert status == 2 and "--workers" in capsys.readouterr().err


def test_report_with_an_unwritable_cache_or_no_scheduler_exits_2_before_any_run(fake, monkeypatch, tmp_path, capsys):
    # Found only once the campaign starts: run_campaign probes the cache when some run is not
    # cached, and a scheduler address is only known to be dead when the client connects.
    from reports import build

    _echo_tier(monkeypatch)
    not_a_folder = tmp_path / "a-file"
    not_a_folder.write_text("")
    status = build.main(["--out", str(tmp_path / "out"), "--cache", str(not_a_folder), "--workers", "1"])
    _, err = capsys.readouterr()
    assert status == 2 and len(err.strip().splitlines()) == 1 and "cache" in err and str(not_a_folder) in err, err

    @contextlib.contextmanager
    def unreachable(scheduler, workers):
        raise OSError(f"Timed out trying to connect to {scheduler} after 30 s")
        yield

    monkeypatch.setattr(build, "campaign_executor", unreachable)
    status = build.main(["--out", str(tmp_path / "out"), "--cache", str(tmp_path / "cache"),
                         "--scheduler", "tcp://10.0.0.1:8786"])
    _, err = capsys.readouterr()
    assert status == 2 and len(err.strip().splitlines()) == 1 and "--scheduler tcp://10.0.0.1:8786" in err, err
    assert fake.calls == 0


# --- 10. the exit-2 contract ---------------------------------------------------------------


def test_too_coarse_sph_resolution_exits_2_naming_the_resolution(capsys):
    err = _one_line_exit_2(capsys, ["run", "sphere-array", "--backend", "sph", "--resolution", "6"], "resolution")
    assert "box_length" not in err
    _one_line_exit_2(capsys, ["run", "plane-poiseuille", "--backend", "sph", "--resolution", "2"], "resolution")


def test_duplicate_params_are_refused(capsys):
    _one_line_exit_2(capsys, ["run", "plane-poiseuille", "--backend", "sph", "--param", "time=5",
                              "--param", "time=6"], "time", "twice")


def test_list_shows_each_backends_resolution_range(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    assert "resolution: sph 10 <= resolution <=" in out  # the periodic sphere cell
    assert "fem 1 <= resolution <=" in out


# --- 11. the run command -------------------------------------------------------------------


class NoisyBackend(FakeBackend):
    """Writes to file descriptor 1 during the run, as gmsh does."""

    name = "noisy"

    def run(self, case, resolution):
        os.write(1, b"\nInfo    : Meshing 3D...\n")
        return super().run(case, resolution)


def test_run_json_is_the_only_thing_on_stdout(monkeypatch, capfd, tmp_path):
    monkeypatch.setitem(backends.BACKENDS, "noisy", NoisyBackend())
    assert main(["run", "sphere-array", "--backend", "noisy", "--json", "--cache", str(tmp_path)]) == 0
    out, err = capfd.readouterr()
    assert out.count("\n") == 1 and json.loads(out)["K"] > 2, repr(out)
    assert "Meshing" in err


def test_sph_refuses_a_non_integral_resolution(capsys):
    _one_line_exit_2(capsys, ["run", "plane-poiseuille", "--backend", "sph", "--resolution", "8.4"],
                     "resolution", "8.4", "integer")


def test_run_reads_and_writes_the_cache_unless_told_not_to(fake, tmp_path, capsys):
    argv = ["run", "sphere-array", "--backend", "fake", "--resolution", "4", "--json", "--cache", str(tmp_path)]
    assert main(argv) == 0 and fake.calls == 1
    first = json.loads(capsys.readouterr().out)
    assert main(argv) == 0 and fake.calls == 1
    second = json.loads(capsys.readouterr().out)
    assert second["cached"] and not first["cached"] and second["K"] == first["K"]
    assert main(argv + ["--no-cache"]) == 0 and fake.calls == 2


def test_campaign_tests_run_from_another_folder(tmp_path):
    # the packages of this checkout importable as an installed suite would make them,
    # without its root on the path (which would make `tests` importable by accident)
    site = tmp_path / "site"
    site.mkdir()
    for package in ("validation", "sph", "reference", "reports"):
        (site / package).symlink_to(REPO / package)
    done = subprocess.run([sys.executable, "-m", "pytest", str(REPO / "tests" / "test_campaign.py"), "-q",
                           "-p", "no:cacheprovider", "-k", "default_process_pool"],
                          cwd=tmp_path, capture_output=True, text=True, timeout=300, check=False,
                          env={**os.environ, "PYTHONPATH": str(site)})
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]


# --- the contract, drawn -----------------------------------------------------------------


def _values(info):
    """Values for one parameter: in range, at and beyond the bounds, non-finite, huge, wrong types, text."""
    numbers = st.one_of(
        st.floats(allow_nan=True, allow_infinity=True),
        st.sampled_from([0.0, -0.0, 1e308, -1e308, 1e-308, 5e-324, 2**31, 2**63, -1]),
        st.integers(min_value=-2**70, max_value=2**70),
        *(st.floats(min_value=info.low, max_value=info.high) for _ in [0] if info.low is not None
          and info.high is not None),
        *(st.just(b) for b in (info.low, info.high) if b is not None),
    )
    if info.type is str:
        return st.one_of(st.just(""), st.text(max_size=20), st.just("/nonexistent/bed.csv"))
    return st.one_of(numbers, numbers.map(repr), numbers.map(str), st.text(max_size=8), st.none(),
                     st.booleans(), st.just([1.0]))


@st.composite
def _invocations(draw):
    name = draw(st.sampled_from(sorted(CASES)))
    infos = parameter_info(CASES[name])
    chosen = draw(st.lists(st.sampled_from(infos), unique_by=lambda i: i.name, max_size=3))
    params = {info.name: draw(_values(info)) for info in chosen}
    backend = draw(st.sampled_from(sorted(backends.builtin_backends())))
    resolution = draw(st.one_of(st.none(), st.floats(allow_nan=True, allow_infinity=True),
                                st.integers(-10, 10 ** 7), st.sampled_from([1, 4, 10, 16, 8.5]),
                                st.text(max_size=6)))
    return name, params, backend, resolution


@settings(max_examples=50, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(_invocations())
def test_any_parameters_give_a_checked_case_or_one_line_and_exit_2(invocation):
    """The contract of the command line before any solver runs.

    Either the case is accepted by every stage of its backend (parameters, the backend's
    declaration, its resolution and memory checks) and the estimate fits this machine,
    or ``run`` refuses with one line on stderr and exit status 2. No traceback either way.
    The solver itself is never started: ``run`` is stopped right after the checks.
    """
    from validation.adapters.resources import memory_limit_bytes

    name, params, backend_name, resolution = invocation
    argv = ["run", name, "--backend", backend_name]
    for key, value in params.items():
        argv += ["--param", f"{key}={value}"]
    if resolution is not None:
        argv += ["--resolution", str(resolution)]
    started = []

    def stop(*args, **kwargs):
        started.append(True)
        raise _Stop

    import contextlib
    import io

    err = io.StringIO()
    with pytest.MonkeyPatch.context() as mp, contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        mp.setattr("validation.cli._execute_run", stop)
        try:
            status = main(argv + ["--no-cache"])
        except _Stop:
            status = None
    if status is None:  # accepted: check it against the stages directly
        case = case_from_params(name, {k: str(v) for k, v in params.items()})
        backend = backends.BACKENDS[backend_name]
        assert backends.supports(backend, case)
        res = float(resolution) if resolution is not None else backend.default_resolution(case)
        estimate = backends.check_run(backend, case, res)
        assert 0 < estimate <= memory_limit_bytes()
    else:
        assert status == 2, err.getvalue()
        lines = err.getvalue().strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("error: "), err.getvalue()
        assert "Traceback" not in err.getvalue()
        # it names the culprit: a drawn parameter, the resolution, or the case the backend lacks
        culprits = [*params, "resolution", "does not run case"]
        assert any(c in lines[0] for c in culprits), (lines[0], culprits)


class _Stop(Exception):
    pass
