"""One protocol for every solver: ``run(case, resolution) -> dict`` of quantities of interest.

A backend declares which case classes it can run (``cases``); the harness asks
:func:`supports` before running anything, so an unsupported pair is a declared fact
in the campaign table, not an exception discovered at run time. ``resolution`` is one
number per case family whose meaning each backend documents (larger is finer for
both backends here), so a convergence study can sweep it.

The adapters (``validation.adapters``, one module per backend) import their solver
packages (``sph``, ``reference``) lazily, inside ``run``: the harness, the command line
and the report then work, and say what is missing, while a solver package is absent or
broken. This module knows no case and no solver.
"""

from __future__ import annotations

from typing import Any, Protocol, runtime_checkable

from validation.cases import Case

__all__ = [
    "BACKENDS",
    "Backend",
    "accuracy",
    "builtin_backends",
    "check_run",
    "get_backend",
    "seed_resolution",
    "resolution_range",
    "supports",
    "unavailable_reason",
]


@runtime_checkable
class Backend(Protocol):
    """What the campaign and the command line need from a solver.

    ``run`` returns a JSON-serialisable dict: the case's quantities of interest (floats,
    or lists of floats for profiles) plus ``wall_time_s`` and ``iterations`` (solver
    iterations or time steps; ``None`` where the notion does not apply).
    """

    name: str
    cases: frozenset[type]

    def default_resolution(self, case: Case) -> float:
        """The resolution used when the user gives none."""
        ...

    def run(self, case: Case, resolution: float) -> dict[str, Any]:
        """Solve ``case`` at ``resolution`` and return its quantities of interest."""
        ...


def supports(backend: Backend, case: Case | type[Case]) -> bool:
    """Whether ``backend`` declares that it can run ``case`` (an instance or a class)."""
    case_class = case if isinstance(case, type) else type(case)
    return case_class in backend.cases


def accuracy(backend: Backend, case: Case, resolution: float) -> dict[str, Any]:
    """What a run's accuracy rests on (:func:`validation.resolution.accuracy_record`), where the backend says."""
    check = getattr(backend, "accuracy", None)
    if callable(check):
        return check(case, resolution)
    return {"resolved": None, "resolved_source": f"backend {backend.name!r} declares no resolution threshold"}


def seed_resolution(backend: Backend, case: Case) -> float | None:
    """The seed paper's resolution of ``case`` on ``backend``, or None where it has none."""
    check = getattr(backend, "seed_resolution", None)
    return check(case) if callable(check) else None


def check_run(backend: Backend, case: Case, resolution: float) -> float | None:
    """Refuse, before anything is allocated, a run ``backend`` cannot make; return its memory estimate.

    Calls the backend's optional ``check(case, resolution)``, which raises ValueError
    naming the parameter at fault (the resolution, a parameter the backend cannot run,
    a run too large for this machine) and returns the estimated peak memory in bytes.
    None for a backend without ``check`` (nothing is known before it runs).
    """
    check = getattr(backend, "check", None)
    return check(case, resolution) if callable(check) else None


def resolution_range(backend: Backend, case: Case) -> tuple[float, float] | None:
    """(coarsest, finest) resolution ``backend`` takes for ``case`` here, or None if it does not say."""
    known = getattr(backend, "resolution_range", None)
    return known(case) if callable(known) else None


def unavailable_reason(backend: Backend) -> str | None:
    """Why ``backend`` cannot run at all here (its solver package is missing), or None."""
    check = getattr(backend, "unavailable_reason", None)
    return check() if callable(check) else None


def builtin_backends() -> dict[str, Backend]:
    """The backends of this suite, by name: the adapters of ``validation.adapters``."""
    from validation.adapters.fem import FEMBackend
    from validation.adapters.lbm import LBMBackend
    from validation.adapters.sph import SPHBackend

    return {backend.name: backend for backend in (SPHBackend(), FEMBackend(), LBMBackend())}


#: The registry the campaign, the CLI and the report look backends up in; add to it to
#: register a backend of your own (README, "Adding a backend").
BACKENDS: dict[str, Backend] = builtin_backends()


def get_backend(name: str) -> Backend:
    """The registered backend called ``name``; ValueError listing the known ones."""
    try:
        return BACKENDS[name]
    except KeyError:
        raise ValueError(f"unknown backend {name!r}; known backends: {', '.join(BACKENDS)}") from None
