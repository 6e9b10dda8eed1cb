"""Campaigns: cases x backends x resolutions, cached on disk, run on any executor.

A :class:`RunSpec` names one run. :func:`run_campaign` runs a list of them through a
:class:`concurrent.futures.Executor` (local processes by default; pass
``dask.distributed.Client(address).get_executor()`` to use a cluster, see
:func:`campaign_executor`) and returns one tidy :class:`pandas.DataFrame`, one row per
run: case name and parameters (columns ``param_<name>``), backend, resolution, the
quantities of interest, ``wall_time_s``, ``iterations``, ``code_version`` (see
:func:`validation.cache.code_version`), ``git_commit`` (of the code that computed the
row), ``status`` (``ok``, ``error`` or ``unsupported``), ``error``, ``cache_key`` and
``cached``.

Each successful run is stored in the cache (:mod:`validation.cache`) as soon as it
finishes, so an interrupted campaign resumes where it stopped and a rerun reads every
result back at once. Failed runs are not cached: they are retried on the next campaign.
The cache folder is probed before the first run (ValueError if it cannot be written);
a write that fails later all the same (a full disk) keeps its row, with the reason in
``cache_error``, and is reported once on stderr. Local worker processes end themselves
when the campaign's process is gone (:func:`_die_with_parent`), even if it was killed.

In a worker each run gets :data:`THREADS_PER_RUN` numba threads unless asked otherwise
(a campaign's parallelism is its runs), and returns the code version of its backend as
that worker computed it; a result whose worker ran other code than the campaign's is
recorded as failed and never cached. Each run is logged (logger ``validation.campaign``,
one INFO line per run: case, backend, resolution, status, wall time, cached or
computed); :func:`campaign_log` appends those lines to a file.
:class:`TierEntry` and :func:`specs_from_entries` describe a campaign as blocks of
cases x backends x resolutions; the study's tiers are in :mod:`validation.study.tiers`.
"""

from __future__ import annotations

import concurrent.futures
import contextlib
import dataclasses
import functools
import logging
import os
import socket
import sys
import threading
import time
import traceback
from collections.abc import Iterable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import pandas as pd

from validation.backends import BACKENDS, Backend, supports
from validation.beds.store import packings_stored_in
from validation.cache import (
    cache_key,
    code_version,
    default_cache_dir,
    git_commit,
    packing_directory,
    read_result,
    run_identity,
    write_result,
)
from validation.cases import Case, case_name
from validation.preflight import writable_directory

__all__ = [
    "DASK_RETRIES",
    "LOG_NAME",
    "THREADS_PER_RUN",
    "RunSpec",
    "TierEntry",
    "cached_run",
    "campaign_executor",
    "campaign_log",
    "run_campaign",
    "run_label",
    "specs_from_entries",
]

logger = logging.getLogger(__name__)

#: Numba threads of one run in a campaign worker, unless ``threads_per_run`` says
#: otherwise. A campaign runs as many runs at a time as it has worker slots (processes
#: x threads); a run that also started one numba thread per core would put cores x
#: slots threads on the cores. (The LBM's OpenMP threads and gmsh's are 1 already.)
THREADS_PER_RUN = 1

#: Times a dask task that raised on its worker outside the run is submitted again
#: (``Client.submit(retries=)``; see :func:`campaign_executor`).
DASK_RETRIES = 2

#: Name of the campaign log that the command lines write in their output folder.
LOG_NAME = "campaign.log"


@dataclasses.dataclass(frozen=True)
class RunSpec:
    """One run: a case, the name of a backend, and a resolution (None: the backend's default)."""

    case: Case
    backend: str
    resolution: float | None = None


def _execute(backend: Backend, case: Case, resolution: float) -> dict[str, Any]:
    """Run one spec (in a worker); never raises, so one failure does not stop the campaign."""
    start = time.perf_counter()
    try:
        quantities = dict(backend.run(case, resolution))
    except Exception as error:
        last = traceback.format_exception_only(type(error), error)[-1].strip()
        return {"status": "error", "error": last, "wall_time_s": time.perf_counter() - start}
    quantities.setdefault("wall_time_s", time.perf_counter() - start)
    quantities.setdefault("iterations", None)
    return {"status": "ok", "error": None, **quantities}


def _execute_in_worker(backend: Backend, case: Case, resolution: float, threads_per_run: int | None,
                       packing_dir: str | None = None) -> dict[str, Any]:
    """What a campaign runs in its worker: :func:`_execute` with the run's numba threads limited
    and the generated packings stored in ``packing_dir`` (:func:`validation.beds.store.packings_stored_in`).

    Adds ``numba_threads`` (the threads the run's parallel loops had), ``worker``
    (``host:pid``) and ``worker_code_version`` (:func:`validation.cache.code_version` of
    the backend, as this worker process first computed it), which the campaign compares
    with its own before it keeps the result.
    """
    threads = _limit_numba_threads(threads_per_run)
    version = _worker_code_version(backend)
    with packings_stored_in(packing_dir):
        result = _execute(backend, case, resolution)
    result.update(numba_threads=threads, worker=f"{socket.gethostname()}:{os.getpid()}", worker_code_version=version)
    return result


def _limit_numba_threads(threads: int | None) -> int:
    """Give the calling thread's numba parallel loops ``threads`` threads (None: leave them); return how many.

    In the calling thread, not once per process: numba's setting is per thread (a dask
    worker runs its tasks in a pool of threads, so a setting made elsewhere, by a worker
    plugin, does not reach them), and NUMBA_NUM_THREADS is read once, when numba is
    imported, so setting it in a running worker changes nothing. At most NUMBA_NUM_THREADS,
    the size of numba's pool in this process. (No run starts a computing child process
    whose environment would need OMP_NUM_THREADS or NUMBA_NUM_THREADS.)
    """
    import numba

    if threads is not None:
        numba.set_num_threads(min(int(threads), numba.config.NUMBA_NUM_THREADS))
    return int(numba.get_num_threads())


_worker_versions: dict[str, str] = {}
_worker_versions_lock = threading.Lock()


def _worker_code_version(backend: Backend) -> str:
    """:func:`validation.cache.code_version` of ``backend`` as this process first computed it.

    Computed once per process and backend module, at the first run: the code a worker
    runs is what it imported then, so a later edit of the sources on a shared file system
    must not change the version it reports (the campaign would accept results of the
    old code under the new key).
    """
    module = type(backend).__module__
    with _worker_versions_lock:
        if module not in _worker_versions:
            _worker_versions[module] = code_version(backend)
        return _worker_versions[module]


def _checked(result: dict[str, Any], expected: str) -> dict[str, Any]:
    """``result`` from a worker if its ``worker_code_version`` is ``expected``, else a failed record saying why."""
    version = result.pop("worker_code_version", None)
    if result.get("status") != "ok" or version == expected:
        return result
    return {"status": "error", "wall_time_s": result.get("wall_time_s"), "worker": result.get("worker"),
            "error": f"refused: computed by code version {version} on worker {result.get('worker')}, not this "
                     f"campaign's {expected}: the worker imports other sources or libraries (give every worker "
                     f"the campaign's checkout and environment)"}


def _executor_failure(error: BaseException) -> dict[str, Any]:
    """The record of a run whose executor failed (its worker died, the pool broke), with what that means."""
    text = f"executor: {type(error).__name__}: {error}"
    if type(error).__name__ == "KilledWorker":  # dask: its worker died on every try the scheduler allows
        text += (" (the scheduler reran it after each lost worker, up to distributed.scheduler.allowed-failures; "
                 "a run that kills every worker it meets is most likely out of memory: see the worker logs)")
    return {"status": "error", "error": text}


def _row(spec_case: Case, backend: str, resolution: float | None, version: str, commit: str | None,
         key: str | None, result: Mapping[str, Any], cached: bool) -> dict[str, Any]:
    row: dict[str, Any] = {
        "case": case_name(spec_case),
        "backend": backend,
        "resolution": resolution,
    }
    row.update({f"param_{k}": v for k, v in spec_case.parameters().items()})
    row.update(result)
    row.update({"code_version": version, "git_commit": result.get("git_commit", commit), "cache_key": key,
                "cached": cached})
    return row


def run_label(case: Case, backend: str, resolution: float | None) -> str:
    """A run in a few words, for the log and the progress bar: the case with its parameters that
    differ from their defaults, the backend and the resolution.

    >>> from validation.cases import SphereArray
    >>> run_label(SphereArray(re=0.1), "fem", 16.0)
    'sphere-array(re=0.1) fem 16'
    """
    defaults = _default_parameters(type(case))
    changed = [f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}"
               for k, v in case.parameters().items() if defaults.get(k, object()) != v]
    where = "default" if resolution is None else f"{resolution:g}"
    return f"{case_name(case)}{'(' + ', '.join(changed) + ')' if changed else ''} {backend} {where}"


@functools.cache
def _default_parameters(cls: type) -> dict[str, Any]:
    try:
        return dict(cls().parameters())
    except Exception:  # a case class without a default instance: every parameter is named
        return {}


def _log_run(case: Case, row: Mapping[str, Any]) -> str:
    """Log one INFO line for a finished (or read back) run; return its status word (ok, failed, unsupported)."""
    status = {"ok": "ok", "error": "failed"}.get(row["status"], row["status"])
    source = "cached" if row["cached"] else ("computed" if row["status"] != "unsupported" else "not run")
    wall = row.get("wall_time_s")
    wall_text = f"{wall:.3g} s" if isinstance(wall, (int, float)) and wall == wall else "-"
    error = f": {row['error']}" if row.get("error") else ""
    logger.info("run %s | status %s | wall time %s | %s%s", run_label(case, row["backend"], row["resolution"]),
                status, wall_text, source, error)
    return status


def run_campaign(
    specs: Iterable[RunSpec],
    executor: concurrent.futures.Executor | None = None,
    cache_dir: str | os.PathLike[str] | None = None,
    progress: bool = True,
    backends: Mapping[str, Backend] | None = None,
    version: str | None = None,
    threads_per_run: int | None = THREADS_PER_RUN,
) -> pd.DataFrame:
    """Run every spec not already cached and return all of them as one tidy table.

    ``executor``: any :class:`concurrent.futures.Executor`; default a
    :class:`~concurrent.futures.ProcessPoolExecutor` with ``os.cpu_count()`` workers,
    created only if some run is not cached. ``cache_dir``: default
    :func:`default_cache_dir`. ``backends``: the name -> backend registry (default
    :data:`validation.backends.BACKENDS`); backend objects are sent to the workers, so
    they must pickle. ``version``: the code version in the keys (default
    :func:`validation.cache.code_version` of each spec's backend). ``threads_per_run``:
    numba threads of each run in its worker (a positive integer, at most the worker's
    NUMBA_NUM_THREADS; None leaves the worker's setting). Rows come in the order of ``specs``.

    A result is kept only if the worker's :func:`validation.cache.code_version` of its
    backend is this process's (whatever ``version`` says): otherwise its row is an error
    naming both versions, and nothing is cached. Each run is logged on the logger
    ``validation.campaign`` (see :func:`campaign_log`); ``progress`` shows a bar on
    stderr that names the run that finished last.
    """
    if threads_per_run is not None and not (isinstance(threads_per_run, int) and not isinstance(threads_per_run, bool)
                                            and threads_per_run >= 1):
        raise ValueError(f"threads_per_run must be a positive integer or None, got {threads_per_run!r}")
    specs = list(specs)
    registry = BACKENDS if backends is None else backends
    cache = Path(cache_dir) if cache_dir is not None else default_cache_dir()
    own_versions: dict[str, str] = {}

    def version_of(backend: str) -> str:
        if version is not None:
            return version
        return own_version(backend)

    def own_version(backend: str) -> str:
        if backend not in own_versions:
            own_versions[backend] = code_version(registry[backend])
        return own_versions[backend]

    commit = git_commit()

    rows: list[dict[str, Any] | None] = [None] * len(specs)
    identities: dict[str, dict[str, Any]] = {}
    pending: list[tuple[int, Backend, Case, float, str]] = []
    for index, spec in enumerate(specs):
        if spec.backend not in registry:
            raise ValueError(f"unknown backend {spec.backend!r}; known backends: {', '.join(registry)}")
        backend = registry[spec.backend]
        if not supports(backend, spec.case):
            rows[index] = _row(spec.case, spec.backend, spec.resolution, version_of(spec.backend), commit, None,
                               {"status": "unsupported",
                                "error": f"backend {spec.backend!r} does not declare case {case_name(spec.case)!r}"},
                               cached=False)
            _log_run(spec.case, rows[index])
            continue
        resolution = float(spec.resolution if spec.resolution is not None else backend.default_resolution(spec.case))
        identity = run_identity(spec.case, spec.backend, resolution, version_of(spec.backend))
        key = cache_key(spec.case, spec.backend, resolution, version_of(spec.backend))
        identities[key] = identity
        cached = read_result(cache / f"{key}.json", identity)
        if cached is not None:
            rows[index] = _row(spec.case, spec.backend, resolution, version_of(spec.backend), commit, key, cached,
                               cached=True)
            _log_run(spec.case, rows[index])
        else:
            pending.append((index, backend, spec.case, resolution, key))
    logger.info("campaign: %d runs, %d cached, %d to compute", len(specs),
                sum(row is not None and row["cached"] for row in rows), len(pending))

    if pending:
        writable_directory(cache, "cache directory")  # before the first run, not after the last
        store = _Store(cache)
        with contextlib.ExitStack() as stack:
            if executor is None:
                executor = stack.enter_context(
                    _process_pool(os.cpu_count())
                )
            futures = {
                executor.submit(_execute_in_worker, backend, case, resolution, threads_per_run,
                                str(packing_directory(cache).resolve())):
                    (index, case, backend.name, resolution, key)
                for index, backend, case, resolution, key in pending
            }
            bar = stack.enter_context(_progress(len(futures), progress))
            for future in concurrent.futures.as_completed(futures):
                index, case, name, resolution, key = futures[future]
                try:
                    result = _checked(future.result(), own_version(name))
                except Exception as error:  # the executor itself failed (worker died, ...)
                    result = _executor_failure(error)
                if result["status"] == "ok":
                    result["git_commit"] = commit  # provenance of the cached result, not part of its key
                    store.write(key, identities[key], result)
                rows[index] = _row(case, name, resolution, version_of(name), commit, key, result, cached=False)
                status = _log_run(case, rows[index])
                bar.finished(f"{run_label(case, name, resolution)}: {status}")
    return pd.DataFrame(rows)


class _Store:
    """Writes results to the cache; a failed write is kept on the row, reported once on stderr."""

    def __init__(self, cache: Path) -> None:
        self.cache = cache
        self.warned = False

    def write(self, key: str, identity: Mapping[str, Any], result: dict[str, Any]) -> bool:
        """Store ``result``; on OSError set ``result["cache_error"]`` (the result is kept) and return False."""
        try:
            write_result(self.cache / f"{key}.json", identity, result)
        except OSError as error:
            result["cache_error"] = f"{type(error).__name__}: {error.strerror or error}"
            logger.warning("cannot write %s to the cache: %s", key, result["cache_error"])
            if not self.warned:
                print(f"warning: cannot write to the cache {str(self.cache)!r}: {result['cache_error']}; "
                      "results are kept in the table but not cached", file=sys.stderr)
                self.warned = True
            return False
        return True


def cached_run(backend: Backend, case: Case, resolution: float, cache_dir: str | os.PathLike[str] | None = None,
               use_cache: bool = True, version: str | None = None) -> tuple[dict[str, Any], bool]:
    """One run in this process, through the cache: ``(result, cached)``.

    The result is what :func:`run_campaign` puts in a row (``status`` ``ok`` or
    ``error``, ``error``, the quantities, ``git_commit``, maybe ``cache_error``); a
    cached result is read back as in a campaign, a new successful one stored.
    ``use_cache`` False neither reads nor writes. ``version``: default
    :func:`validation.cache.code_version` of ``backend``.
    """
    cache = Path(cache_dir) if cache_dir is not None else default_cache_dir()
    version = code_version(backend) if version is None else version
    identity = run_identity(case, backend.name, resolution, version)
    key = cache_key(case, backend.name, resolution, version)
    if use_cache:
        cached = read_result(cache / f"{key}.json", identity)
        if cached is not None:
            return cached, True
    with packings_stored_in(packing_directory(cache) if use_cache else None):
        result = _execute(backend, case, resolution)
    if result["status"] == "ok":
        result["git_commit"] = git_commit()
        if use_cache:
            _Store(cache).write(key, identity, result)
    return result, False


class _Bar:
    """A progress bar on stderr (tqdm) that names the run that finished last; or nothing."""

    def __init__(self, total: int, enabled: bool) -> None:
        self._bar = None
        if enabled:
            from tqdm import tqdm

            self._bar = tqdm(total=total, desc="campaign", unit="run")

    def finished(self, label: str) -> None:
        if self._bar is not None:
            self._bar.set_postfix_str(f"last: {label}", refresh=False)
            self._bar.update(1)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()


@contextlib.contextmanager
def _progress(total: int, enabled: bool) -> Iterator[_Bar]:
    bar = _Bar(total, enabled)
    try:
        yield bar
    finally:
        bar.close()


@contextlib.contextmanager
def campaign_log(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Append the campaign's log (logger ``validation.campaign``, INFO and above) to the file ``path`` meanwhile.

    One line per run, ``<time> INFO run <case(parameters)> <backend> <resolution> | status
    ok|failed|unsupported | wall time <s> | cached|computed|not run[: error]``, one per
    campaign with its counts, and the warnings (a cache that cannot be written). The file
    is appended to, so that it keeps every campaign written into one output folder.
    OSError if it cannot be opened for appending. The logger's level is lowered to INFO
    meanwhile if it was higher, and restored afterwards.
    """
    handler = logging.FileHandler(path, mode="a", encoding="utf-8")
    handler.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(message)s"))
    previous = logger.level
    if logger.getEffectiveLevel() > logging.INFO:
        logger.setLevel(logging.INFO)
    logger.addHandler(handler)
    try:
        yield Path(path)
    finally:
        logger.removeHandler(handler)
        handler.close()
        logger.setLevel(previous)


def _process_pool(max_workers: int | None) -> concurrent.futures.ProcessPoolExecutor:
    """Worker processes started fresh ('spawn'), not forked.

    A forked child inherits the parent's numba thread pool and gmsh state, which are not
    fork-safe: after the solvers have run in the parent (as in one pytest session), a
    forked worker dies on its first parallel loop or mesh.
    """
    import multiprocessing

    return concurrent.futures.ProcessPoolExecutor(max_workers=max_workers,
                                                  mp_context=multiprocessing.get_context("spawn"),
                                                  initializer=_die_with_parent, initargs=(os.getpid(),))


#: Seconds between a worker's looks at its parent: about how long it outlives a killed campaign.
PARENT_POLL_S = 0.5


def _die_with_parent(parent: int) -> None:
    """Worker initializer: end this worker once the process ``parent`` that started it is gone.

    A campaign killed with SIGKILL cannot shut its pool down: its workers (each with the
    solvers loaded) and the pool's other child process, kept alive through their pipes,
    would run on (tests/test_bad_input.py kills a campaign and waits for all of them). A
    daemon thread looks at the parent pid every PARENT_POLL_S seconds and exits the process
    when it has changed (the orphan was re-parented). Not Linux's
    PR_SET_PDEATHSIG: it fires when the parent *thread* that started the worker ends,
    which for a pool created in a short-lived thread is long before the campaign ends.
    A worker inside a compiled loop that holds the GIL notices when the loop returns.
    """
    if os.getppid() != parent:  # the parent died while this worker was starting
        os._exit(1)
    threading.Thread(target=_watch_parent, args=(parent,), name="die-with-parent", daemon=True).start()


def _watch_parent(parent: int) -> None:
    while os.getppid() == parent:
        time.sleep(PARENT_POLL_S)
    os._exit(1)  # not sys.exit: no clean-up that could wait on the dead parent


@contextlib.contextmanager
def campaign_executor(scheduler: str | None = None, max_workers: int | None = None,
                      retries: int = DASK_RETRIES) -> Iterator[concurrent.futures.Executor]:
    """An executor for :func:`run_campaign`: local processes, or a dask cluster.

    With ``scheduler`` (an address such as ``tcp://10.0.0.1:8786``) connect a
    ``dask.distributed.Client`` to it and yield ``client.get_executor(retries=retries)``, a
    :class:`concurrent.futures.Executor` whose tasks run on the cluster's workers.

    What is retried where, with dask: a run whose worker is lost while it runs (killed,
    pre-empted, its node gone) is rerun on another worker by the scheduler itself, up to
    the scheduler's ``distributed.scheduler.allowed-failures`` (default 3) lost workers,
    after which its row says KilledWorker; that count is the scheduler's setting, not the
    client's (``Client.submit(retries=)`` does not count lost workers: it reruns tasks that
    raised). ``retries`` (>= 0) is that number of times a task that raised on its worker is
    submitted again: what raises there is what happens around the run (the worker's code
    version cannot be read from a shared file system for a moment), since a failing run
    itself returns its error (solvers are deterministic: rerunning it would fail again).
    """
    if not (isinstance(retries, int) and not isinstance(retries, bool) and retries >= 0):
        raise ValueError(f"retries must be a non-negative integer, got {retries!r}")
    if scheduler is None:
        with _process_pool(max_workers or os.cpu_count()) as pool:
            yield pool
        return
    try:
        from dask.distributed import Client
    except ImportError as error:
        raise RuntimeError(
            "a dask scheduler was given but dask.distributed is not installed: pip install 'mpbed-vv[cluster]'"
        ) from error
    with Client(scheduler) as client:
        yield client.get_executor(retries=retries)


# --- Tiers -------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True)
class TierEntry:
    """Cases x backends x resolutions: every combination is one run.

    ``resolutions`` None means one run at each backend's default resolution.
    """

    cases: tuple[Case, ...]
    backends: tuple[str, ...]
    resolutions: tuple[float, ...] | None = None


def specs_from_entries(entries: Sequence[TierEntry]) -> list[RunSpec]:
    """Expand tier entries into run specs, in order, without duplicates."""
    specs: list[RunSpec] = []
    seen = set()
    for entry in entries:
        for case in entry.cases:
            for backend in entry.backends:
                for resolution in entry.resolutions or (None,):
                    spec = RunSpec(case, backend, None if resolution is None else float(resolution))
                    if spec not in seen:
                        seen.add(spec)
                        specs.append(spec)
    return specs
