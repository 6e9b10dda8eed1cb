"""How much memory a run may take here, and the refusal of one that would take more.

Each adapter estimates the peak memory of a run from the case and the resolution alone,
before anything is allocated (``estimate_memory_bytes`` in ``validation.adapters.sph``
and ``validation.adapters.fem``); :func:`check_memory` refuses an estimate above
:func:`memory_limit_bytes` with a ValueError that gives the estimate and the override.
A refused run is a usage error (exit status 2 on the command line), not a crash
minutes later. Time-stepped runs are bounded the same way by their number of steps
(:func:`check_steps`), which a resolution or an end time can make astronomical while
the memory stays small.
"""

from __future__ import annotations

import os
from collections.abc import Callable

__all__ = ["MAX_STEPS", "MEMORY_ENV_VAR", "MEMORY_FRACTION", "STEPS_ENV_VAR", "check_memory", "check_steps",
           "largest_fitting_resolution", "memory_limit_bytes", "step_limit"]

#: Environment variable that sets the memory a run may take, in GB (10^9 bytes).
MEMORY_ENV_VAR = "MPBED_MAX_MEMORY_GB"

#: Share of this machine's physical memory a run may take by default: the rest is for
#: the system and whatever else runs beside it (a campaign runs two at a time here).
MEMORY_FRACTION = 0.8

#: Environment variable that sets the most time steps a run may take.
STEPS_ENV_VAR = "MPBED_MAX_STEPS"

#: Default most time steps: 1e7 is days of a 2D channel here, and 700 times the
#: plane-Poiseuille start-up of the paper tier at 64 across (14.6k steps).
MAX_STEPS = 1e7


def memory_limit_bytes() -> float:
    """The memory one run may take [bytes]: ``$MPBED_MAX_MEMORY_GB`` x 1e9 if set, else
    :data:`MEMORY_FRACTION` of the physical memory.

    The physical memory, not the memory free at this instant, so that whether a run is
    accepted does not depend on what else happens to be running. ValueError naming the
    variable if it is set to anything but a positive number.
    """
    gigabytes = _positive_env(MEMORY_ENV_VAR)
    if gigabytes is not None:
        return gigabytes * 1e9
    return MEMORY_FRACTION * os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")


def _positive_env(name: str) -> float | None:
    text = os.environ.get(name)
    if text is None or not text.strip():
        return None
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not value > 0 or value == float("inf"):
        raise ValueError(f"{name} must be a positive number, got {text!r}")
    return value


def step_limit() -> float:
    """The most time steps one run may take: ``$MPBED_MAX_STEPS`` if set, else :data:`MAX_STEPS`."""
    value = _positive_env(STEPS_ENV_VAR)
    return MAX_STEPS if value is None else value


def check_steps(estimate: float | None, what: str) -> float | None:
    """Return ``estimate`` (time steps; None: not time-stepped) if within :func:`step_limit`, else ValueError."""
    limit = step_limit()
    if estimate is not None and not estimate <= limit:
        raise ValueError(
            f"{what} needs at least {estimate:.3g} time steps, more than the {limit:.3g} allowed: lower the "
            f"resolution or the end time, or set {STEPS_ENV_VAR} to allow more")
    return estimate


def check_memory(estimate_bytes: float, what: str) -> float:
    """Return ``estimate_bytes`` if it fits :func:`memory_limit_bytes`, else raise ValueError.

    ``what`` names the run in the message (e.g. "sph plane-poiseuille at resolution 1e+05").
    """
    limit = memory_limit_bytes()
    if not estimate_bytes <= limit:
        source = (f"{MEMORY_ENV_VAR}" if os.environ.get(MEMORY_ENV_VAR, "").strip()
                  else f"{MEMORY_FRACTION:.0%} of this machine's memory")
        raise ValueError(
            f"{what} needs about {estimate_bytes / 1e9:.3g} GB of memory, more than the {limit / 1e9:.3g} GB "
            f"allowed ({source}): lower the resolution, or set {MEMORY_ENV_VAR} to allow more")
    return estimate_bytes


def largest_fitting_resolution(memory: Callable[[float], float], low: int,
                               steps: Callable[[float], float | None] | None = None) -> int:
    """Largest integer resolution >= ``low`` whose ``memory`` estimate [bytes] fits :func:`memory_limit_bytes`
    and whose ``steps`` (None: not time-stepped) fit :func:`step_limit`.

    Both estimates must grow with the resolution. ``low`` itself if even it does not
    fit (the check then refuses every resolution, with the estimate in its message).
    """
    memory_limit, steps_limit = memory_limit_bytes(), step_limit()

    def fits(resolution: int) -> bool:
        needed = steps(resolution) if steps is not None else None
        return memory(resolution) <= memory_limit and (needed is None or needed <= steps_limit)

    high = int(low)
    while fits(2 * high) and high < 10**9:
        high *= 2
    step = high // 2
    while step >= 1:  # bisection between high and 2 high, on integers
        if fits(high + step):
            high += step
        step //= 2
    return high
