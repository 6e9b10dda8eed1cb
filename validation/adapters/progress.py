"""Whether runners show a progress bar: on for the CLI's single run, off in campaigns.

A campaign shows one bar over its runs (:mod:`validation.campaign`); a bar per run from
parallel workers would interleave.  A user who runs one long case (``python -m validation
run``) wants to see it move, so the CLI sets :func:`progress_bars` around that run (a
context variable, not passed to campaign workers), and each runner asks
:func:`show_progress` when it calls its solver.
"""

from __future__ import annotations

import contextlib
import contextvars
from collections.abc import Iterator

__all__ = ["progress_bars", "show_progress"]

_ENABLED: contextvars.ContextVar[bool] = contextvars.ContextVar("progress_bars", default=False)


@contextlib.contextmanager
def progress_bars(enabled: bool = True) -> Iterator[None]:
    """Within the block, runners show their solver's progress bar (on stderr).

    >>> show_progress()
    False
    >>> with progress_bars():
    ...     show_progress()
    True
    """
    token = _ENABLED.set(bool(enabled))
    try:
        yield
    finally:
        _ENABLED.reset(token)


def show_progress() -> bool:
    """True inside :func:`progress_bars`."""
    return _ENABLED.get()
