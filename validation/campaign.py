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
:class:`TierEntry` and :func:`specs_from_entries` describe a campaign as blocks of
cases x backends x resolutions; the study's tiers are in :mod:`validation.study.tiers`.
"""

from __future__ import annotations

import concurrent.futures
import contextlib
import dataclasses
import os
import sys
import threading
import time
import traceback
from collections.abc import Iterable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import pandas as pd

from validation.backends import BACKENDS, Backend, supports
from validation.cache import (
    cache_key,
    code_version,
    default_cache_dir,
    git_commit,
    read_result,
    run_identity,
    write_result,
)
from validation.cases import Case, case_name
from validation.preflight import writable_directory

__all__ = [
    "RunSpec",
    "TierEntry",
    "cached_run",
    "campaign_executor",
    "run_campaign",
    "specs_from_entries",
]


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


def run_campaign(
    specs: Iterable[RunSpec],
    executor: concurrent.futures.Executor | None = None,
    cache_dir: str | os.PathLike[str] | None = None,
    progress: bool = True,
    backends: Mapping[str, Backend] | None = None,
    version: str | None = None,
) -> pd.DataFrame:
    """Run every spec not already cached and return all of them as one tidy table.

    ``executor``: any :class:`concurrent.futures.Executor`; default a
    :class:`~concurrent.futures.ProcessPoolExecutor` with ``os.cpu_count()`` workers,
    created only if some run is not cached. ``cache_dir``: default
    :func:`default_cache_dir`. ``backends``: the name -> backend registry (default
    :data:`validation.backends.BACKENDS`); backend objects are sent to the workers, so
    they must pickle. ``version``: the code version in the keys (default
    :func:`validation.cache.code_version` of each spec's backend). Rows come in the order of ``specs``.
    """
    specs = list(specs)
    registry = BACKENDS if backends is None else backends
    cache = Path(cache_dir) if cache_dir is not None else default_cache_dir()
    versions: dict[str, str] = {}

    def version_of(backend: str) -> str:
        if version is not None:
            return version
        if backend not in versions:
            versions[backend] = code_version(registry[backend])
        return versions[backend]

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
            continue
        resolution = float(spec.resolution if spec.resolution is not None else backend.default_resolution(spec.case))
        identity = run_identity(spec.case, spec.backend, resolution, version_of(spec.backend))
        key = cache_key(spec.case, spec.backend, resolution, version_of(spec.backend))
        identities[key] = identity
        cached = read_result(cache / f"{key}.json", identity)
        if cached is not None:
            rows[index] = _row(spec.case, spec.backend, resolution, version_of(spec.backend), commit, key, cached,
                               cached=True)
        else:
            pending.append((index, backend, spec.case, resolution, key))

    if pending:
        writable_directory(cache, "cache directory")  # before the first run, not after the last
        store = _Store(cache)
        with contextlib.ExitStack() as stack:
            if executor is None:
                executor = stack.enter_context(
                    _process_pool(os.cpu_count())
                )
            futures = {
                executor.submit(_execute, backend, case, resolution): (index, case, backend.name, resolution, key)
                for index, backend, case, resolution, key in pending
            }
            for future in _progress(concurrent.futures.as_completed(futures), len(futures), progress):
                index, case, name, resolution, key = futures[future]
                try:
                    result = future.result()
                except Exception as error:  # the executor itself failed (worker died, ...)
                    result = {"status": "error", "error": f"executor: {type(error).__name__}: {error}"}
                if result["status"] == "ok":
                    result["git_commit"] = commit  # provenance of the cached result, not part of its key
                    store.write(key, identities[key], result)
                rows[index] = _row(case, name, resolution, version_of(name), commit, key, result, cached=False)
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
    result = _execute(backend, case, resolution)
    if result["status"] == "ok":
        result["git_commit"] = git_commit()
        if use_cache:
            _Store(cache).write(key, identity, result)
    return result, False


def _progress(iterable: Iterator[Any], total: int, enabled: bool) -> Iterable[Any]:
    if not enabled:
        return iterable
    from tqdm import tqdm

    return tqdm(iterable, total=total, desc="campaign", unit="run")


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
    solvers loaded) and, through their pipes, multiprocessing's resource tracker
    would run on. A daemon thread looks at the parent pid every PARENT_POLL_S seconds
    and exits the process when it has changed (the orphan was re-parented). Not Linux's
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
def campaign_executor(scheduler: str | None = None, max_workers: int | None = None) -> Iterator[concurrent.futures.Executor]:
    """An executor for :func:`run_campaign`: local processes, or a dask cluster.

    With ``scheduler`` (an address such as ``tcp://10.0.0.1:8786``) connect a
    ``dask.distributed.Client`` to it and yield ``client.get_executor()``, a
    :class:`concurrent.futures.Executor` whose tasks run on the cluster's workers.
    """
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
        yield client.get_executor()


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
