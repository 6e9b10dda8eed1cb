"""Generated packings kept on disk, so that a case is packed once for all its runs.

A packed bed's spheres are a property of the case alone (:func:`validation.beds.geometry.
case_packing`): the same for every backend and every resolution.  Generating them is not
free: one Lubachevsky-Stillinger packing of the D/d_p = 15.1 tube over 8.8 d_p took 45 s
here, of 2.2 d_p 10 s (docs/2026-12-25-setup-costs.md), and the paper tier runs each of its
77 bed packings at two to four resolutions.  Inside :func:`packings_stored_in` a packing
is read from the directory if it was stored there, else generated and stored.

Each packing is one JSON file ``<directory>/<key>.json`` written and read by the run
cache's own functions (:func:`validation.cache.write_result`, :func:`validation.cache.
read_result`): atomically, and answered only for the identity asked for.  The identity
is what the packing depends on, the generator's arguments and
:func:`validation.cache.modules_version` of the generator's module (its source, what it
imports, the spheropack installed), so an edit of the generator packs again.  The
floats are stored as JSON numbers, which Python writes with the shortest repr that reads
back to the same double: a stored packing is the generated one to the bit.

Outside :func:`packings_stored_in` nothing is stored.  The store reaches
:func:`~validation.beds.geometry.case_packing` through its hook
(:data:`~validation.beds.geometry.packing_source`), not by an import, so that the code
version of a run (:func:`validation.cache.code_version`, the sources its adapter
imports) takes in neither this module nor the cache's, which do not change what is
computed.  A directory that cannot be
written (a worker on another host) costs the write only: the packing is generated.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import json
import logging
import os
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from validation.beds.geometry import packing_source
from validation.beds.packing import Packing
from validation.cache import modules_version, read_result, write_result

__all__ = ["PACKING_GENERATOR_MODULES", "packing_identity", "packings_stored_in", "stored_packing"]

logger = logging.getLogger(__name__)

#: The modules whose code a generated packing depends on (their imports are followed).
PACKING_GENERATOR_MODULES = ("validation.beds.packing",)

@contextlib.contextmanager
def packings_stored_in(directory: str | os.PathLike[str] | None) -> Iterator[None]:
    """Meanwhile, :func:`validation.beds.geometry.case_packing` reads and writes its generated
    packings in ``directory`` (None: neither), through :func:`stored_packing`."""
    source = None if directory is None else functools.partial(stored_packing, Path(directory))
    token = packing_source.set(source)
    try:
        yield
    finally:
        packing_source.reset(token)


@functools.lru_cache(maxsize=None)
def _generator_version() -> str:
    # once per process: the sources do not change under a running process
    return modules_version(PACKING_GENERATOR_MODULES)


def packing_identity(generator: str, arguments: Mapping[str, Any]) -> dict[str, Any]:
    """What a generated packing depends on: the generator's name, its arguments, its code's version.

    >>> identity = packing_identity("random_packing", {"seed": 0})
    >>> sorted(identity), identity["arguments"]
    (['arguments', 'code_version', 'generator'], {'seed': 0})
    """
    return {"generator": generator, "arguments": dict(arguments), "code_version": _generator_version()}


def _key(identity: Mapping[str, Any]) -> str:
    return hashlib.sha256(json.dumps(identity, sort_keys=True, separators=(",", ":")).encode()).hexdigest()


def _record(packing: Packing) -> dict[str, Any]:
    centres = packing.centres
    return {"status": "ok", "x": centres[:, 0].tolist(), "y": centres[:, 1].tolist(), "z": centres[:, 2].tolist(),
            "radii": packing.radii.tolist(), "tube_diameter": packing.tube_diameter, "length": packing.length}


def _packing(record: Mapping[str, Any]) -> Packing | None:
    try:
        centres = np.column_stack([np.asarray(record[axis], dtype=float) for axis in "xyz"])
        return Packing(centres, np.asarray(record["radii"], dtype=float), record["tube_diameter"], record["length"])
    except (KeyError, TypeError, ValueError):
        return None


def stored_packing(directory: Path, generator: str, arguments: Mapping[str, Any],
                   make: Callable[[], Packing]) -> Packing:
    """The packing ``make()`` generates, read from ``directory`` when it holds one of the same identity.

    ``generator`` and ``arguments`` (JSON values) name what ``make`` computes
    (:func:`packing_identity`); a packing generated here is stored there.
    """
    identity = packing_identity(generator, arguments)
    path = directory / f"{_key(identity)}.json"
    record = read_result(path, identity)
    packing = None if record is None else _packing(record)
    if packing is not None:
        return packing
    packing = make()
    try:
        write_result(path, identity, _record(packing))
    except OSError as error:
        logger.warning("cannot store the packing in %s: %s", directory, error.strerror or error)
    return packing
