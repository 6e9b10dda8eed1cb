"""Whether a run is resolved: its resolution in the case's own terms against a measured threshold.

A backend's resolution is one number per case family (particles or elements across a
length); whether a result can be trusted depends on what that number means for the case
(how many smoothing lengths span a particle diameter, how many elements a sphere). A
:class:`Resolution` names that measure, computes it from a case and a resolution, and
holds the threshold from which the suite has measured the backend's answer to be within
a stated accuracy, with where that was measured. Each adapter declares one per case it
can judge, beside its runner (``validation.adapters``); a case without one is reported
as ``resolved = None``: nobody has measured it.

Every measure here is proportional to the resolution (a count across a length), so the
resolution that reaches a threshold is ``threshold / measure(case, 1)``, rounded up.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from validation.cases import Case

__all__ = ["Resolution", "Runner", "accuracy_record", "itself"]


def itself(case: Case) -> float:
    """The per-unit measure of a resolution that is its own measure (cells across the length scale)."""
    return 1.0


@dataclass(frozen=True)
class Resolution:
    """A resolution measure of one case class on one backend, and the threshold where it is resolved.

    ``measure``: the record field the measure is written to (e.g. ``d_p_over_h``);
    ``per_unit``: the measure at resolution 1 for a case (the measure is that times the
    resolution); ``threshold``: the smallest measure at which the backend's answer was
    found within ``accuracy`` (text, e.g. "5 % of the FEM permeability"); ``source``: where
    that was measured (a claim, a study, a file of the repository).

    >>> r = Resolution("cells_across", lambda case: 1.0, 10.0, "1 %", "a test")
    >>> r.value(None, 12), r.resolution_for(None), r.is_resolved(None, 9.5)
    (12.0, 10.0, False)
    """

    measure: str
    per_unit: Callable[[Any], float]
    threshold: float
    accuracy: str
    source: str

    def value(self, case: Case, resolution: float) -> float:
        """The measure of ``case`` at ``resolution``."""
        return float(self.per_unit(case)) * float(resolution)

    def resolution_for(self, case: Case) -> float:
        """The smallest whole resolution whose measure reaches the threshold."""
        return float(math.ceil(self.threshold / float(self.per_unit(case)) - 1e-9))

    def is_resolved(self, case: Case, resolution: float) -> bool:
        """Whether ``resolution`` reaches the threshold for ``case`` (to 1e-9 relative)."""
        return self.value(case, resolution) >= self.threshold * (1.0 - 1e-9)


def accuracy_record(resolution_rule: Resolution | None, case: Case, resolution: float) -> dict[str, Any]:
    """The fields a record carries about what its accuracy rests on.

    ``<measure>`` (the measure's value), ``resolved`` (True, False, or None where no
    threshold has been measured), ``resolved_threshold``, ``resolved_resolution`` (the
    resolution that would reach it), ``resolved_accuracy`` and ``resolved_source``.
    """
    if resolution_rule is None:
        return {"resolved": None, "resolved_threshold": None, "resolved_resolution": None,
                "resolved_accuracy": None,
                "resolved_source": "no resolution study of this case on this backend in the suite"}
    return {
        resolution_rule.measure: resolution_rule.value(case, resolution),
        "resolved": resolution_rule.is_resolved(case, resolution),
        "resolved_threshold": resolution_rule.threshold,
        "resolved_resolution": resolution_rule.resolution_for(case),
        "resolved_accuracy": resolution_rule.accuracy,
        "resolved_source": resolution_rule.source,
    }


@dataclass(frozen=True)
class Runner:
    """How an adapter runs one case class: the one row an adapter's table holds per case.

    ``run``: the function that solves it; ``resolution``: the measure that says whether a
    run is resolved, with the threshold the suite measured (None: not studied);
    ``fallback_resolution``: the default where no threshold is known; ``seed_resolution``:
    the seed paper's resolution of this case, where it has one (``--resolution seed``).
    The default resolution is the one that reaches the threshold, else the fallback.
    """

    run: Callable[..., dict[str, Any]]
    resolution: Resolution | None = None
    fallback_resolution: float | None = None
    seed_resolution: float | None = None

    def __post_init__(self) -> None:
        if self.resolution is None and self.fallback_resolution is None:
            raise ValueError("a Runner needs a resolution threshold or a fallback_resolution")

    def default_resolution(self, case: Case) -> float:
        """The resolution a run takes when none is given (see the class docstring)."""
        if self.resolution is not None:
            return self.resolution.resolution_for(case)
        return float(self.fallback_resolution)

    def accuracy(self, case: Case, resolution: float) -> dict[str, Any]:
        """The record fields saying whether ``resolution`` resolves ``case`` (:func:`accuracy_record`)."""
        return accuracy_record(self.resolution, case, resolution)
