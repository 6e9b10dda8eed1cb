"""The run cache: what a result depends on, the key it is stored under, and the files.

A run's result depends on its case (class and parameters, and the content of any input
file the case names), the backend, the resolution, and the code the run executes. That
code is found, not listed: :func:`imported_modules` follows the import statements of
the backend's adapter module (lazy imports inside functions included, since a run
executes them) through every first-party module, resolving names with the import
system's path finder without executing anything; :func:`code_version` hashes the
source of those modules and the versions of the third-party distributions they import,
with those distributions' own requirements. Editing a module a run imports changes its
key; editing one it does not import (a report, a claim, the other backend) leaves it.

Each successful run is one JSON file ``<cache_dir>/<key>.json`` holding the run's
identity beside its result, written atomically (a temporary file in the same directory,
then :func:`os.replace`). :func:`read_result` answers only for a file whose identity is
the one asked for and whose result has the shape of a successful run; anything else
(another run's file under this name, a hand-edited or truncated file) reads as absent,
so the run is made again.  The packings the bed runs generate are kept in the same way
in :func:`packing_directory` (:mod:`validation.beds.store`), so that a case is packed once
for all its resolutions and backends.
"""

from __future__ import annotations

import ast
import contextlib
import functools
import hashlib
import importlib.machinery
import importlib.metadata
import json
import os
import re
import subprocess
import sys
import tempfile
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from validation.cases import Case

__all__ = [
    "CACHE_ENV_VAR",
    "PACKAGE_NAME",
    "cache_key",
    "code_version",
    "default_cache_dir",
    "distribution_versions",
    "git_commit",
    "imported_modules",
    "modules_version",
    "packing_directory",
    "read_result",
    "run_identity",
    "write_result",
]

CACHE_ENV_VAR = "MPBED_CACHE_DIR"
PACKAGE_NAME = "mpbed-vv"
REPO_ROOT = Path(__file__).resolve().parent.parent
#: The packages of this repository: modules under them are hashed by their source.
FIRST_PARTY = ("sph", "reference", "validation", "reports")


def default_cache_dir() -> Path:
    """``$MPBED_CACHE_DIR`` if set, else ``cache/`` in the current directory."""
    return Path(os.environ.get(CACHE_ENV_VAR, "cache"))


def packing_directory(cache_dir: str | os.PathLike[str]) -> Path:
    """Where the cache ``cache_dir`` keeps its generated packings (:mod:`validation.beds.store`).

    >>> packing_directory("cache").as_posix()
    'cache/packings'
    """
    return Path(cache_dir) / "packings"


# --- what a run imports ------------------------------------------------------------


def _module_file(name: str, root: Path) -> Path | None:
    """The source file of first-party module ``name`` under ``root``, found without importing it."""
    parts = name.split(".")
    if parts[0] not in FIRST_PARTY:
        return None
    search: list[str] | None = [str(root)]
    spec = None
    for depth in range(1, len(parts) + 1):
        spec = importlib.machinery.PathFinder.find_spec(".".join(parts[:depth]), search)
        if spec is None:
            return None
        search = list(spec.submodule_search_locations or [])
    if spec is None or not spec.origin or not spec.origin.endswith(".py"):
        return None
    return Path(spec.origin)


def _imports_of(path: Path, name: str) -> set[str]:
    """Every module name an import statement anywhere in ``path`` (module ``name``) may load."""
    is_package = path.name == "__init__.py"
    package = name if is_package else name.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base_parts = package.split(".")
                if node.level > 1:
                    base_parts = base_parts[: len(base_parts) - node.level + 1]
                base = ".".join(base_parts)
                target = f"{base}.{node.module}" if node.module else base
            else:
                target = node.module or ""
            found.add(target)
            # ``from package import module`` loads the submodule
            found.update(f"{target}.{alias.name}" for alias in node.names if alias.name != "*")
    return found


def imported_modules(roots: Iterable[str], root: Path = REPO_ROOT) -> tuple[dict[str, Path], set[str]]:
    """First-party modules reachable from ``roots`` (name -> file) and the other top-level names imported.

    Follows import statements transitively through first-party modules (those of
    :data:`FIRST_PARTY` under ``root``), including the packages above each module,
    whose ``__init__`` runs first. Names that are not first-party modules are returned
    by their top-level name (``numpy``, ``skfem``, ``os``); attributes imported with
    ``from x import name`` that are not modules are dropped.

    >>> files, others = imported_modules(["validation.beds.darcy"])
    >>> sorted(files), sorted(others)
    (['validation', 'validation.beds', 'validation.beds.darcy'], ['__future__', 'importlib', 'numpy'])
    """
    files: dict[str, Path] = {}
    others: set[str] = set()
    queue = list(roots)
    seen: set[str] = set()
    while queue:
        name = queue.pop()
        if not name or name in seen:
            continue
        seen.add(name)
        parts = name.split(".")
        if parts[0] not in FIRST_PARTY:
            others.add(parts[0])
            continue
        path = _module_file(name, root)
        if path is None:
            continue  # an attribute imported from a module, not a module
        files[name] = path
        queue.extend(".".join(parts[:depth]) for depth in range(1, len(parts)))
        queue.extend(_imports_of(path, name))
    return files, others


def _normalise(distribution: str) -> str:
    return re.sub(r"[-_.]+", "-", distribution).lower()


@functools.cache
def _top_level_distributions() -> dict[str, tuple[str, ...]]:
    return {name: tuple(dists) for name, dists in importlib.metadata.packages_distributions().items()}


def _requirements(distribution: str) -> list[str]:
    """Names of the distributions ``distribution`` requires here: no extras, markers evaluated."""
    # packaging parses requirement strings and markers as pip does; matplotlib requires it
    from packaging.requirements import InvalidRequirement, Requirement

    try:
        requires = importlib.metadata.requires(distribution) or []
    except importlib.metadata.PackageNotFoundError:
        return []
    names = []
    for text in requires:
        try:
            requirement = Requirement(text)
        except InvalidRequirement:
            continue
        if requirement.marker is None or requirement.marker.evaluate({"extra": ""}):
            names.append(requirement.name)
    return names


def distribution_versions(top_level_names: Iterable[str]) -> dict[str, str]:
    """Installed versions of the distributions providing ``top_level_names``, with their requirements.

    Standard-library names are skipped; a top-level name that no installed distribution
    provides (a module found on ``sys.path`` by other means) is recorded as ``unknown``.
    The closure over requirements catches what a library loads beneath it (pyamg's
    scipy, scikit-fem's numpy).
    """
    providers = _top_level_distributions()
    pending: list[str] = []
    versions: dict[str, str] = {}
    for name in top_level_names:
        if name in sys.stdlib_module_names or name in sys.builtin_module_names or name == "__future__":
            continue
        if name in providers:
            pending.extend(providers[name])
        else:
            versions[f"module {name}"] = "unknown"
    while pending:
        distribution = _normalise(pending.pop())
        if distribution in versions or distribution == PACKAGE_NAME:
            continue
        try:
            versions[distribution] = importlib.metadata.version(distribution)
        except importlib.metadata.PackageNotFoundError:
            versions[distribution] = "absent"
            continue
        pending.extend(_requirements(distribution))
    return dict(sorted(versions.items()))


def _backend_root_module(backend: Any) -> str | None:
    if isinstance(backend, str):
        from validation.backends import BACKENDS

        if backend not in BACKENDS:
            return None
        backend = BACKENDS[backend]
    return type(backend).__module__


def code_version(backend: Any = None, root: Path = REPO_ROOT) -> str:
    """The version of the code a run of ``backend`` executes, as part of its cache key.

    ``backend``: a registered name, a backend object, or None. ``<package version>+src<hash>``,
    the hash (SHA-256, 12 hex digits) over the source of every first-party module the
    backend's adapter module imports (:func:`imported_modules`), over
    :func:`distribution_versions` of what they import, and the Python version. A backend
    that is not registered here and not an object of an importable first-party module
    hashes all of ``sph/``, ``reference/`` and ``validation/``. A content hash rather
    than the git commit: an edit changes the key before it is committed, and a commit
    that touches nothing a run imports leaves its results cached (the commit is kept
    beside each result for provenance: :func:`git_commit`).
    """
    try:
        version = importlib.metadata.version(PACKAGE_NAME)
    except importlib.metadata.PackageNotFoundError:
        version = "0+unknown"
    module = _backend_root_module(backend) if backend is not None else None
    if module is not None and module.split(".")[0] in FIRST_PARTY:
        files, others = imported_modules([module, "validation.cases"], root)
    elif module is not None and module in sys.modules and getattr(sys.modules[module], "__file__", None):
        # a backend defined outside this repository: its own file, and what it imports from here
        outside = Path(sys.modules[module].__file__)
        files, others = imported_modules(_imports_of(outside, module) | {"validation.cases"}, root)
        files[module] = outside
    else:
        names = [".".join(path.relative_to(root).with_suffix("").parts)
                 for package in ("sph", "reference", "validation") for path in sorted((root / package).rglob("*.py"))]
        files, others = imported_modules([n.removesuffix(".__init__") for n in names], root)
    return _versioned(version, files, others)


def modules_version(modules: Iterable[str], root: Path = REPO_ROOT) -> str:
    """The version of the code that the first-party ``modules`` execute, as :func:`code_version` forms it.

    For what is cached beside the runs and is computed by a few modules of its own (the
    generated packings of :mod:`validation.beds.store`): the hash over those modules'
    sources, what they import in turn, and the installed versions of the distributions
    they import.

    >>> modules_version(["validation.beds.packing"]) == modules_version(["validation.beds.packing"])
    True
    >>> modules_version(["validation.beds.packing"]) == modules_version(["validation.beds.porosity"])
    False
    """
    try:
        version = importlib.metadata.version(PACKAGE_NAME)
    except importlib.metadata.PackageNotFoundError:
        version = "0+unknown"
    files, others = imported_modules(list(modules), root)
    return _versioned(version, files, others)


def _versioned(version: str, files: Mapping[str, Path], others: set[str]) -> str:
    digest = hashlib.sha256()
    for name in sorted(files):
        digest.update(name.encode() + b"\0" + files[name].read_bytes() + b"\0")
    for distribution, installed in distribution_versions(others).items():
        digest.update(f"{distribution}=={installed}\0".encode())
    digest.update(f"python=={sys.version_info.major}.{sys.version_info.minor}.{sys.version_info.micro}\0".encode())
    return f"{version}+src{digest.hexdigest()[:12]}"


# --- the key and the files ---------------------------------------------------------


def _canonical(value: Any) -> Any:
    """Floats in a form that does not depend on how they were written (1 == 1.0)."""
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return value
    if isinstance(value, (int, float)):
        return repr(float(value))
    raise TypeError(f"cannot key a parameter of type {type(value).__name__}: {value!r}")


def _file_digest(parameter: str, path: str) -> str:
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError as error:
        raise ValueError(f"{parameter} = {path!r} cannot be read: {error.strerror or error}") from None


def run_identity(case: Case, backend: str, resolution: float, version: str) -> dict[str, Any]:
    """What one run's result depends on, as a JSON-ready dict (the content of its key).

    Input files named by the case (:meth:`validation.cases.Case.input_files`) enter by
    the SHA-256 of their content, so an edited file is another run.
    """
    return {
        "case_class": type(case).__qualname__,
        "case": {k: _canonical(v) for k, v in case.parameters().items()},
        "input_files": {name: _file_digest(name, path) for name, path in sorted(case.input_files().items())},
        "backend": backend,
        "resolution": _canonical(resolution),
        "code_version": version,
    }


def cache_key(case: Case, backend: str, resolution: float, version: str) -> str:
    """SHA-256 hex digest of the canonical JSON of :func:`run_identity`.

    >>> from validation.cases import SphereArray
    >>> cache_key(SphereArray(re=0.1), "fem", 16, "v") == cache_key(SphereArray(re=0.1), "fem", 16.0, "v")
    True
    >>> cache_key(SphereArray(re=0.1), "fem", 16, "v") == cache_key(SphereArray(re=0.2), "fem", 16, "v")
    False
    """
    text = json.dumps(run_identity(case, backend, resolution, version), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def write_result(path: Path, identity: Mapping[str, Any], result: Mapping[str, Any]) -> None:
    """Write ``{"identity": ..., "result": ...}`` to ``path`` so that a reader sees nothing or all of it.

    The file is made readable by everyone the directory lets in (mode 0644 before the
    umask), so that a cache shared through ``$MPBED_CACHE_DIR`` serves every user.
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as stream:
            json.dump({"identity": dict(identity), "result": dict(result)}, stream, sort_keys=True, allow_nan=True)
            stream.flush()
            os.fsync(stream.fileno())
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o644 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def _is_quantity(value: Any) -> bool:
    if value is None or isinstance(value, (bool, int, float, str)):
        return True
    return isinstance(value, list) and all(v is None or isinstance(v, (bool, int, float)) for v in value)


def read_result(path: Path, identity: Mapping[str, Any]) -> dict[str, Any] | None:
    """The cached result of the run ``identity`` at ``path``, or None if there is none to trust.

    None when the file is missing or unreadable, was written for another identity, or its
    result is not a successful run's record (a dict with ``status`` "ok" whose values
    are numbers, strings, None or lists of numbers).
    """
    try:
        with open(path) as stream:
            stored = json.load(stream)
    except (OSError, json.JSONDecodeError, UnicodeDecodeError):
        return None
    if not isinstance(stored, dict) or stored.get("identity") != json.loads(json.dumps(dict(identity))):
        return None
    result = stored.get("result")
    if not isinstance(result, dict) or result.get("status") != "ok":
        return None
    if not all(isinstance(key, str) and _is_quantity(value) for key, value in result.items()):
        return None
    return result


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
        out = subprocess.run(["git", *args], cwd=REPO_ROOT, capture_output=True, text=True, timeout=10, check=True)
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip()
