"""Campaigns: cases x backends x resolutions, cached on disk, run on any executor.

A :class:`RunSpec` names one run. :func:`run_campaign` runs a list of them through a
:class:`concurrent.futures.Executor` (local processes by default; pass
``dask.distributed.Client(address).get_executor()`` to use a cluster, see
:func:`campaign_executor`) and returns one tidy :class:`pandas.DataFrame`, one row per
run: case name and parameters (columns ``param_<name>``), backend, resolution, the
quantities of interest, ``wall_time_s``, ``iterations``, ``code_version`` (see
:func:`code_version`), ``git_commit`` (of the code that computed the row), ``status``
(``ok``, ``error`` or ``unsupported``), ``error``, ``cache_key`` and ``cached``.

Each successful run is stored as one JSON file ``<cache_dir>/<key>.json`` whose key is
the SHA-256 of a canonical JSON of (case class, case parameters, backend, resolution,
code version), written atomically (a temporary file in the same directory, then
:func:`os.replace`), so an interrupted campaign resumes where it stopped and a rerun
reads every result back at once. Failed runs are not cached: they are retried on
the next campaign.
"""

from __future__ import annotations

import concurrent.futures
import contextlib
import dataclasses
import hashlib
import importlib.metadata
import json
import math
import os
import subprocess
import tempfile
import time
import traceback
from collections.abc import Iterable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import pandas as pd

from validation.backends import BACKENDS, Backend, supports
from validation.cases import (
    Case,
    CylinderArray,
    PackedBed,
    Pipe,
    PlanePoiseuille,
    RectangularDuct,
    SphereArray,
    TaylorGreen,
    case_name,
)

__all__ = [
    "CACHE_ENV_VAR",
    "RunSpec",
    "TIERS",
    "TierEntry",
    "cache_key",
    "campaign_executor",
    "code_version",
    "git_commit",
    "default_cache_dir",
    "run_campaign",
    "specs_from_entries",
    "tier_specs",
]

CACHE_ENV_VAR = "MPBED_CACHE_DIR"
PACKAGE_NAME = "mpbed-vv"
_REPO_ROOT = Path(__file__).resolve().parent.parent

# What a run executes, hence what its results depend on: the harness files that build
# and adapt the case, the backend's own package, and the numerical libraries beneath.
_HARNESS_SOURCES = ("validation/cases.py", "validation/backends.py")
_BACKEND_PACKAGES = {"fem": ("reference",), "sph": ("sph",)}
# Harness modules that only one backend's runs execute (the SPH adapters of the cases and
# what the bed run imports): part of that backend's code version only.
_BACKEND_HARNESS_SOURCES = {"sph": ("validation/sph_runs.py", "validation/bed_runs.py", "validation/packing.py",
                                    "validation/correlations.py", "validation/porosity.py"),
                            # the FEM bed takes its packing and correlations from the same modules
                            "fem": ("validation/bed_runs.py", "validation/packing.py", "validation/correlations.py",
                                    "validation/porosity.py")}
_NUMERICAL_LIBRARIES = ("numpy", "scipy", "numba", "pyamg", "scikit-fem", "gmsh", "meshio", "fluids")


@dataclasses.dataclass(frozen=True)
class RunSpec:
    """One run: a case, the name of a backend, and a resolution (None: the backend's default)."""

    case: Case
    backend: str
    resolution: float | None = None


def default_cache_dir() -> Path:
    """``$MPBED_CACHE_DIR`` if set, else ``cache/`` in the current directory."""
    return Path(os.environ.get(CACHE_ENV_VAR, "cache"))


def _source_files(backend: str | None) -> list[Path]:
    if backend in _BACKEND_PACKAGES:
        files = [_REPO_ROOT / name for name in _HARNESS_SOURCES]
        for package in _BACKEND_PACKAGES[backend]:
            files += sorted((_REPO_ROOT / package).rglob("*.py"))
        files += [_REPO_ROOT / name for name in _BACKEND_HARNESS_SOURCES.get(backend, ())]
    else:  # a backend from elsewhere: everything that could matter
        files = [f for package in ("sph", "reference", "validation") for f in sorted((_REPO_ROOT / package).rglob("*.py"))]
    return [f for f in files if f.is_file()]


def code_version(backend: str | None = None) -> str:
    """The version of the code a run of ``backend`` executes, as part of its cache key.

    ``<package version>+src<hash>``: the hash (SHA-256, 12 hex digits) is over the
    contents of the sources the run executes (validation/cases.py,
    validation/backends.py and the backend's package: reference/ for ``fem``, sph/ for
    ``sph``; all of sph/, reference/, validation/ for any other backend) and the
    versions of the numerical libraries. A content hash rather than the git commit:
    an edit invalidates the cache before it is committed, and a commit that does not
    touch a backend (a report, a test, the other backend) leaves its results cached.
    The git commit is recorded beside each result (:func:`git_commit`) for provenance.
    """
    try:
        version = importlib.metadata.version(PACKAGE_NAME)
    except importlib.metadata.PackageNotFoundError:
        version = "0+unknown"
    digest = hashlib.sha256()
    for path in _source_files(backend):
        digest.update(str(path.relative_to(_REPO_ROOT)).encode() + b"\0" + path.read_bytes() + b"\0")
    for library in _NUMERICAL_LIBRARIES:
        try:
            digest.update(f"{library}=={importlib.metadata.version(library)}\0".encode())
        except importlib.metadata.PackageNotFoundError:
            digest.update(f"{library} absent\0".encode())
    return f"{version}+src{digest.hexdigest()[:12]}"


def git_commit() -> str | None:
    """The full commit hash of the repository holding this package, or None without git.

    With uncommitted changes under sph/, reference/ or validation/ it ends in ``-dirty``.
    """
    commit = _git("rev-parse", "HEAD")
    if commit and _git("status", "--porcelain", "--", "sph", "reference", "validation"):
        commit += "-dirty"
    return commit


def _git(*args: str) -> str | None:
    try:
        out = subprocess.run(
            ["git", *args], cwd=_REPO_ROOT, capture_output=True, text=True, timeout=10, check=True
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip()


def _canonical(value: Any) -> Any:
    """Floats in a form that does not depend on how they were written (1 == 1.0)."""
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return value
    if isinstance(value, (int, float)):
        return repr(float(value))
    raise TypeError(f"cannot key a parameter of type {type(value).__name__}: {value!r}")


def cache_key(case: Case, backend: str, resolution: float, version: str) -> str:
    """SHA-256 hex digest of the canonical JSON of one run's identity.

    >>> from validation.cases import SphereArray
    >>> cache_key(SphereArray(re=0.1), "fem", 16, "v") == cache_key(SphereArray(re=0.1), "fem", 16.0, "v")
    True
    >>> cache_key(SphereArray(re=0.1), "fem", 16, "v") == cache_key(SphereArray(re=0.2), "fem", 16, "v")
    False
    """
    identity = {
        "case_class": type(case).__qualname__,
        "case": {k: _canonical(v) for k, v in case.parameters().items()},
        "backend": backend,
        "resolution": _canonical(resolution),
        "code_version": version,
    }
    text = json.dumps(identity, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def _write_atomically(path: Path, record: Mapping[str, Any]) -> None:
    """Write JSON to ``path`` so that a reader sees either nothing or the whole file."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as stream:
            json.dump(record, stream, sort_keys=True, allow_nan=True)
            stream.flush()
            os.fsync(stream.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def _read_cached(path: Path) -> dict[str, Any] | None:
    try:
        with open(path) as stream:
            return json.load(stream)
    except FileNotFoundError:
        return None
    except (json.JSONDecodeError, UnicodeDecodeError):
        # Not produced by _write_atomically (which never leaves a partial file): rerun it.
        return None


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
    :func:`code_version` of each spec's backend). Rows come in the order of ``specs``.
    """
    specs = list(specs)
    registry = BACKENDS if backends is None else backends
    cache = Path(cache_dir) if cache_dir is not None else default_cache_dir()
    versions: dict[str, str] = {}

    def version_of(backend: str) -> str:
        if version is not None:
            return version
        if backend not in versions:
            versions[backend] = code_version(backend)
        return versions[backend]

    commit = git_commit()

    rows: list[dict[str, Any] | None] = [None] * len(specs)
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
        key = cache_key(spec.case, spec.backend, resolution, version_of(spec.backend))
        cached = _read_cached(cache / f"{key}.json")
        if cached is not None:
            rows[index] = _row(spec.case, spec.backend, resolution, version_of(spec.backend), commit, key, cached,
                               cached=True)
        else:
            pending.append((index, backend, spec.case, resolution, key))

    if pending:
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
                    _write_atomically(cache / f"{key}.json", result)
                rows[index] = _row(case, name, resolution, version_of(name), commit, key, result, cached=False)
    return pd.DataFrame(rows)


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
                                                  mp_context=multiprocessing.get_context("spawn"))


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


# Square arrays of cylinders of the quick tier (dilute to moderately dense).
CYLINDER_FRACTIONS = (0.05, 0.1, 0.2)

# The seed's Figure 3: C_d of a sphere in a periodic cell against Re (Table 1 cell).
SEED_FIGURE3_RE = (0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0)


def quick_tier() -> list[TierEntry]:
    """CI and the default report: about two minutes of FEM on 2 cores (SPH: see its entries).

    Extend it by appending entries as backends land; each entry is cheap at the
    resolutions given (FEM times measured on this machine: sphere cell at 16, 15-30 s,
    at 20, 37 s; every other run below 3 s).
    """
    seed_sphere = SphereArray(solid_fraction=math.pi / 48.0, re=0.01)
    return [
        # Convergence of the FEM drag in the seed's cell.
        TierEntry((seed_sphere,), ("fem",), (8.0, 12.0, 16.0, 20.0)),
        # SPH in the same cell, coarse (one point of the seed's Figure 3; 3D SPH at the
        # seed's 32 across takes tens of minutes here, so its study is in the paper tier).
        TierEntry((seed_sphere,), ("sph",), (12.0,)),
        # Taylor-Green to t = 2 (SPH, with shifting): stability.
        TierEntry((TaylorGreen(),), ("sph",), (25.0, 50.0)),
        # Square arrays of cylinders against Sangani & Acrivos.
        TierEntry(tuple(CylinderArray(solid_fraction=c) for c in CYLINDER_FRACTIONS), ("fem",), (8.0, 16.0, 32.0)),
        # Channels against their analytic solutions.
        # P2 velocity is exact for the parabola: one FEM run, no convergence study.
        TierEntry((PlanePoiseuille(),), ("fem",), (8.0,)),
        TierEntry((PlanePoiseuille(),), ("sph",), (8.0, 16.0, 32.0)),
        TierEntry((RectangularDuct(), Pipe()), ("fem",), (2.0, 3.0, 4.0)),
        # One coarse bed (D/dp = 5.2, 24 SPH particles across D, the beds' parameters): the
        # bed pipeline end to end in about 20 s here (validation.bed_runs; k is still ~4 x
        # the FEM's at this resolution, 1.25 x at 64 across: the pores are not resolved).
        TierEntry((QUICK_BED,), ("sph",), (QUICK_BED_RESOLUTION,)),
    ]


# Solid fractions of Zick & Homsy's (1982) simple-cubic table and of Sangani & Acrivos'
# (1982) square-array table (as transcribed in reference.analytic), below touching.
PAPER_SPHERE_FRACTIONS = (0.027, 0.064, 0.125, 0.216, 0.343, 0.45)
PAPER_CYLINDER_FRACTIONS = (0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6)
# Bed-to-particle diameter ratios of the seed's micro-packed beds.
SEED_DIAMETER_RATIOS = (5.2, 5.8, 6.6, 7.5, 10.4, 11.6, 13.1, 15.1)
# Superficial velocity of the bed runs [m/s]: Darcy regime (Re_p ~ 4e-3 at D/dp = 5.2) and
# slow enough for the ISPH solver in the pores (validation.bed_runs: at 2.5e-3 m/s the
# n = 16 bed lost a particle within 13 steps; at 1e-4 m/s it ran stably).
BED_SUPERFICIAL_VELOCITY = 1e-4
# The quick tier's bed: the seed's smallest D/dp, coarse (24 across D; at 16 across the
# mirror walls of the seed did not hold, see validation.bed_runs).
QUICK_BED = PackedBed(diameter_ratio=5.2, superficial_velocity=BED_SUPERFICIAL_VELOCITY)
QUICK_BED_RESOLUTION = 24.0
# The SPH resolution study of one bed (the issue's "uncertainty from a resolution study at
# one ratio at least"): D/dp = 5.2 at 24 to 80 particles across D (64: 55,847 particles,
# ~10 minutes here, 80: ~109,000; validation.bed_runs, "Resolution"). The periodic
# length is rounded to the particle spacing (validation.bed_runs.bed_packing), and a packing
# is generated for that length, so the case's 2.2 dp would give a different packing at each
# resolution (measured: porosity 0.422 / 0.436 / 0.431 at 24 / 32 / 40). 3.25 dp = 125 um
# is a multiple of the spacing D / n at all six and at least the 13 spacings the neighbour
# search needs at 24: one packing (75 spheres) for the whole study, and for the FEM beside it.
BED_STUDY = PackedBed(diameter_ratio=5.2, superficial_velocity=BED_SUPERFICIAL_VELOCITY,
                      length_in_particle_diameters=3.25)
BED_STUDY_RESOLUTIONS = (24.0, 32.0, 40.0, 48.0, 64.0, 80.0)
# The FEM beside it, elements per d_p (reference.bed: the mesh has no asymptotic range at
# the contacts, so the finest mesh that fits the machine is the reference).
BED_STUDY_FEM_RESOLUTIONS = (3.0, 4.0, 5.0, 6.0)


# The seed's beds beyond 5.2 that the paper tier also runs with the FEM (see paper_tier).
# Measured 2026-12-15 at 3 elements per d_p: 5.8 in 2.8 min (47,000 elements; its packing has
# a sphere pole 1e-10 m from a periodic plane, which reference.meshes.packed_tube moves the
# plane off), 6.6 in 6.5 min (82,000); 7.5 meshed for 23 min and then failed in the inverse
# isoparametric map of a curved element (reference.mapping); the larger ratios' slices
# (4-6 d_p long, to hold 13 SPH spacings) need 0.3-0.9 million elements, beyond this
# machine's memory.
FEM_BED_SWEEP_RATIOS = (5.8, 6.6)


def paper_beds() -> tuple[PackedBed, ...]:
    """The seed's eight beds (D/dp = SEED_DIAMETER_RATIOS), at BED_SUPERFICIAL_VELOCITY."""
    return tuple(PackedBed(diameter_ratio=r, superficial_velocity=BED_SUPERFICIAL_VELOCITY)
                 for r in SEED_DIAMETER_RATIOS)


def paper_tier() -> list[TierEntry]:
    """The seed's resolutions and sweeps (hours), on top of the quick tier."""
    seed_re = tuple(SphereArray(solid_fraction=math.pi / 48.0, re=re) for re in SEED_FIGURE3_RE)
    return [
        *quick_tier(),
        # Convergence of the SPH drag in the seed's cell, up to its 32 particles across.
        TierEntry((SphereArray(solid_fraction=math.pi / 48.0, re=0.01),), ("sph",), (12.0, 16.0, 24.0, 32.0)),
        # Taylor-Green accuracy and its convergence.
        TierEntry((TaylorGreen(),), ("sph",), (25.0, 50.0, 100.0)),
        TierEntry(tuple(CylinderArray(solid_fraction=c) for c in CYLINDER_FRACTIONS), ("sph",), (20.0, 40.0, 80.0)),
        # The seed's Fig. 3: SPH at its resolution (32 particles across the cell), FEM at its default.
        TierEntry(seed_re, ("sph",), (32.0,)),
        TierEntry(seed_re[:1], ("fem",), (24.0,)),
        # Zick & Homsy's table, FEM.
        TierEntry(tuple(SphereArray(solid_fraction=c) for c in PAPER_SPHERE_FRACTIONS), ("fem",),
                  (12.0, 16.0, 20.0, 24.0)),
        # Sangani & Acrivos' table, FEM.
        TierEntry(tuple(CylinderArray(solid_fraction=c) for c in PAPER_CYLINDER_FRACTIONS), ("fem",),
                  (16.0, 32.0, 64.0)),
        # Channels: SPH refinement beyond the quick tier.
        TierEntry((PlanePoiseuille(),), ("sph",), (8.0, 16.0, 32.0, 64.0)),
        # (the SPH backend declares the pipe but no rectangular duct: validation.backends)
        TierEntry((Pipe(),), ("sph",), (8.0, 16.0, 32.0)),
        # The seed's micro-packed beds (SPH at the seed's L0 = 6.25 um, 32 across D), at the
        # bed runs' velocity BED_SUPERFICIAL_VELOCITY; the bed claims read these.
        TierEntry(paper_beds(), ("sph",), (32.0,)),
        # The second backend on the same packing (validation.backends.fem_bed_packing) at the
        # seed's smallest D/dp: FEM at h = d_p / 3, / 4, / 5, about 1-2 minutes each here
        # (k against mesh size and shrink: reference.bed).
        TierEntry((QUICK_BED,), ("fem",), (3.0, 4.0, 5.0)),
        # and on the packings of FEM_BED_SWEEP_RATIOS at 3 elements per d_p (on the study bed
        # within 2.6 % of 6 per d_p): a second estimate of k beside the SPH at the seed's resolution.
        TierEntry(tuple(b for b in paper_beds() if b.diameter_ratio in FEM_BED_SWEEP_RATIOS), ("fem",), (3.0,)),
        # The resolution study of the SPH bed permeability on one packing, with the FEM on
        # the same packing (claims.claim_bed_sph_vs_fem).
        TierEntry((BED_STUDY,), ("sph",), BED_STUDY_RESOLUTIONS),
        TierEntry((BED_STUDY,), ("fem",), BED_STUDY_FEM_RESOLUTIONS),
    ]


TIERS = {"quick": quick_tier, "paper": paper_tier}


def tier_specs(name: str) -> list[RunSpec]:
    """The run specs of the tier called ``name`` (``quick`` or ``paper``)."""
    try:
        entries = TIERS[name]()
    except KeyError:
        raise ValueError(f"unknown tier {name!r}; known tiers: {', '.join(TIERS)}") from None
    return specs_from_entries(entries)
