"""Where a run writes its fields for ParaView, when it is asked to (``python -m validation run --vtk DIR``).

Results are records of numbers; the fields behind them (SPH particles, the FEM mesh with
its velocity and pressure, the LBM voxels) are large and wanted only for the run a user
looks at. :func:`fields_to` sets a directory for the code that runs inside it (the CLI's
single run: a context variable, not passed to campaign workers), and each runner hands
its solver's result to :func:`save_fields`, which calls that result's ``write_vtk`` when a
directory is set and does nothing otherwise.
"""

from __future__ import annotations

import contextlib
import contextvars
from collections.abc import Iterator
from pathlib import Path
from typing import Any

__all__ = ["fields_to", "save_fields", "saved_fields"]

_DIRECTORY: contextvars.ContextVar[Path | None] = contextvars.ContextVar("fields_directory", default=None)
_SAVED: contextvars.ContextVar[list[Path] | None] = contextvars.ContextVar("saved_fields", default=None)


@contextlib.contextmanager
def fields_to(directory: str | Path) -> Iterator[list[Path]]:
    """Within the block, runners write their fields to ``directory`` (created); yields the files written."""
    path = Path(directory)
    path.mkdir(parents=True, exist_ok=True)
    saved: list[Path] = []
    tokens = (_DIRECTORY.set(path), _SAVED.set(saved))
    try:
        yield saved
    finally:
        _DIRECTORY.reset(tokens[0])
        _SAVED.reset(tokens[1])


def saved_fields() -> list[Path]:
    """The files written so far in the current :func:`fields_to` block (empty outside one)."""
    return list(_SAVED.get() or [])


def save_fields(result: Any, name: str) -> Path | None:
    """Write ``result.write_vtk`` to ``<directory>/<name>.vtu`` if a directory is set; the path or None."""
    directory = _DIRECTORY.get()
    if directory is None:
        return None
    path = directory / f"{name}.vtu"
    result.write_vtk(str(path))
    saved = _SAVED.get()
    if saved is not None:
        saved.append(path)
    return path
