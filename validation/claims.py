"""Scientific claims evaluated on a campaign table: measured, reference, tolerance, verdict.

Each claim is one sentence that a result either supports or not ("the FEM drag of the
seed's sphere cell is within 0.1 % of the periodic-array value"). A claim function
takes the tidy campaign table (:func:`validation.campaign.run_campaign`) and returns a
:class:`Claim`; when the runs it needs are missing or failed, the claim is returned
with ``passed=None`` and a note that says why, so the report shows what is missing
instead of crashing. The same functions serve the report and ``pytest validation/``.
This module holds the machinery; the study's claims are in :mod:`validation.study.claims`.

Two kinds of comparison:

* ``relative``: passed when |measured - reference| <= tolerance |reference|;
* ``at_least``: passed when measured >= reference - tolerance (observed orders of
  convergence against the expected order).

A claim also says what it read: ``quantity``, the results column its measured value
comes from, and ``runs``, the index labels of the table rows it selected to judge on
(:func:`run_labels`), failed runs included, so that a report can link a verdict, or the
reason it is missing, to the runs behind it.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import pandas as pd

from validation.cases import CASES, Case
from validation.convergence import fit_order_loglog, spacing_from_counts
from validation.references import reference_values

__all__ = ["Claim", "case_of_row", "convergence_claim", "evaluate_claims", "finest_claim", "finest_ok",
           "half_unit_of_last_digit", "judge", "missing", "observed_order", "run_labels", "select_runs", "why_missing"]


@dataclasses.dataclass(frozen=True)
class Claim:
    """One claim and its verdict. ``passed`` is None when it could not be evaluated.

    ``quantity``: the results column the measured value is computed from (empty when none
    is); ``runs``: the index labels of the campaign-table rows the claim selected
    (see the module docstring).
    """

    name: str
    statement: str
    measured: float | None
    reference: float | None
    tolerance: float
    tolerance_source: str
    comparison: str = "relative"
    passed: bool | None = None
    note: str = ""
    quantity: str = ""
    runs: tuple[Any, ...] = ()

    @property
    def relative_error(self) -> float | None:
        """|measured - reference| / |reference|, or None when either is missing."""
        if self.measured is None or self.reference is None or self.reference == 0:
            return None
        return abs(self.measured - self.reference) / abs(self.reference)

    def verdict(self) -> str:
        """``pass``, ``FAIL`` or ``not evaluated``."""
        return {True: "pass", False: "FAIL", None: "not evaluated"}[self.passed]

    def require(self) -> None:
        """Raise AssertionError with :meth:`message` unless the claim passed (for ``pytest validation/``)."""
        if self.passed is not True:
            raise AssertionError(self.message())

    def message(self) -> str:
        """One line for a test failure or the report: what was measured against what."""
        if self.passed is None:
            return f"{self.name}: not evaluated: {self.note}"
        if self.comparison == "relative":
            detail = (f"measured {self.measured:.6g}, reference {self.reference:.6g}, "
                      f"relative error {self.relative_error:.3g} (tolerance {self.tolerance:.3g})")
        else:
            detail = (f"measured {self.measured:.3g}, required >= {self.reference:.3g} - {self.tolerance:.3g}")
        return f"{self.name}: {self.verdict()}: {detail}; {self.note}".rstrip("; ")


def run_labels(*selections: pd.DataFrame | None) -> tuple[Any, ...]:
    """The index labels of the rows of ``selections`` (subsets of one table), each once, in table order."""
    labels = {label for rows in selections if rows is not None for label in rows.index}
    return tuple(sorted(labels))


def judge(name: str, statement: str, measured: float | None, reference: float | None,
           tolerance: float, tolerance_source: str, comparison: str = "relative", note: str = "",
           quantity: str = "", runs: tuple[Any, ...] = ()) -> Claim:
    """The claim with its verdict: ``passed`` by ``comparison`` (module docstring), None when a value is missing."""
    passed: bool | None
    if measured is None or reference is None or not (math.isfinite(measured) and math.isfinite(reference)):
        passed = None
        note = note or "measured or reference value missing"
    elif comparison == "relative":
        passed = bool(abs(measured - reference) <= tolerance * abs(reference))
    elif comparison == "at_least":
        passed = bool(measured >= reference - tolerance)
    else:
        raise ValueError(f"comparison must be 'relative' or 'at_least', got {comparison!r}")
    return Claim(name, statement, measured, reference, tolerance, tolerance_source, comparison, passed, note,
                 quantity, runs)


def missing(name: str, statement: str, tolerance: float, tolerance_source: str, note: str,
             comparison: str = "relative", quantity: str = "", runs: tuple[Any, ...] = ()) -> Claim:
    """The claim not evaluated, ``note`` saying why."""
    return Claim(name, statement, None, None, tolerance, tolerance_source, comparison, None, note, quantity, runs)


def select_runs(table: pd.DataFrame, case: Case, backend: str) -> pd.DataFrame:
    """The rows of ``table`` for exactly ``case`` (all parameters equal) and ``backend``."""
    if table.empty or "case" not in table:
        return table.iloc[0:0]
    mask = (table["case"] == case.cli_name) & (table["backend"] == backend)
    for key, value in case.parameters().items():
        column = f"param_{key}"
        if column not in table:
            return table.iloc[0:0]
        if isinstance(value, float):
            mask &= np.isclose(table[column].astype(float), value, rtol=1e-12, atol=0.0)
        else:
            mask &= table[column] == value
    return table[mask].sort_values("resolution")


def case_of_row(row: pd.Series) -> Case:
    """The case of a campaign table row, rebuilt from its ``case`` and ``param_<name>`` columns.

    The inverse of :func:`select_runs`: ``select_runs(table, case_of_row(row), row["backend"])``
    holds ``row``. An empty text parameter comes back as "" although a CSV read without
    :func:`validation.tables.read_results` gives NaN; a whole number in a float column (NaN in
    other cases' rows) becomes an int in the case itself (:class:`validation.cases.Case`).
    KeyError for a case or column the table does not have.

    >>> from validation.cases import SphereArray
    >>> case = SphereArray(solid_fraction=0.2, re=0.01)
    >>> row = pd.Series({"case": case.cli_name, **{f"param_{k}": v for k, v in case.parameters().items()}})
    >>> case_of_row(row) == case
    True
    """
    cls = CASES[row["case"]]
    params = {}
    for field in dataclasses.fields(cls):
        value = row[f"param_{field.name}"]
        value = value.item() if isinstance(value, np.generic) else value
        if field.type in ("str", str) and not isinstance(value, str):
            value = "" if pd.isna(value) else str(value)
        params[field.name] = value
    return cls(**params)


def why_missing(rows: pd.DataFrame, backend: str, what: str) -> str:
    if rows.empty:
        return f"no {backend} run of {what} in the campaign"
    errors = rows.loc[rows["status"] != "ok", "error"].dropna().unique()
    return f"no successful {backend} run of {what}: " + "; ".join(map(str, errors[:2]))


def observed_order(resolutions: Sequence[float], values: Sequence[float], reference: float) -> float:
    """Observed order p of |value - reference| ~ C h^p, h = 1 / resolution, fitted in log-log.

    Delegates to :func:`validation.convergence.fit_order_loglog` (least squares); the
    resolution is a count across one length, so h = resolution^-1
    (:func:`validation.convergence.spacing_from_counts` with dimension 1).

    >>> round(observed_order([4, 8, 16], [1 + 4**-2, 1 + 8**-2, 1 + 16**-2], 1.0), 12)
    2.0
    """
    error = np.asarray(values, dtype=float) - reference
    order, _ = fit_order_loglog(spacing_from_counts(resolutions, 1), error)
    return order


def finest_ok(table: pd.DataFrame, case: Case, backend: str, quantity: str) -> tuple[pd.DataFrame, Any]:
    rows = select_runs(table, case, backend)
    ok = rows[(rows["status"] == "ok")] if not rows.empty else rows
    if not ok.empty and quantity in ok:
        ok = ok[ok[quantity].notna()]
    return rows, (ok.iloc[-1] if not ok.empty else None)


def convergence_claim(table: pd.DataFrame, name: str, statement: str, case: Case, backend: str,
                       quantity: str, reference_key: str, expected_order: float, tolerance: float,
                       source: str) -> Claim:
    reference = reference_values(case).get(reference_key)
    rows = select_runs(table, case, backend)
    ok = rows[rows["status"] == "ok"] if not rows.empty else rows
    read = {"quantity": quantity, "runs": run_labels(rows)}
    if quantity not in ok or ok[quantity].notna().sum() < 3:
        return missing(name, statement, tolerance, source,
                        why_missing(rows, backend, f"{case.cli_name} at 3 or more resolutions"), "at_least", **read)
    if reference is None:
        return missing(name, statement, tolerance, source, f"no reference {reference_key} for {case.cli_name}",
                        "at_least", **read)
    ok = ok[ok[quantity].notna()]
    try:
        order = observed_order(ok["resolution"], ok[quantity].astype(float), reference)
    except ValueError as error:
        return missing(name, statement, tolerance, source, str(error), "at_least", **read)
    return judge(name, statement, order, expected_order, tolerance, source, "at_least",
                  note=f"resolutions {', '.join(f'{r:g}' for r in ok['resolution'])}", **read)


def finest_claim(table: pd.DataFrame, name: str, statement: str, case: Case, backend: str, quantity: str,
                  reference_key: str, tolerance: float, source: str) -> Claim:
    """The finest successful run of ``case`` against one reference value."""
    reference = reference_values(case).get(reference_key)
    rows, best = finest_ok(table, case, backend, quantity)
    read = {"quantity": quantity, "runs": run_labels(rows)}
    if best is None:
        return missing(name, statement, tolerance, source, why_missing(rows, backend, case.cli_name), **read)
    return judge(name, statement, float(best[quantity]), reference, tolerance, source,
                  note=f"finest resolution {best['resolution']:g}", **read)


def evaluate_claims(table: pd.DataFrame, claims: Sequence[Callable[[pd.DataFrame], Claim]]) -> list[Claim]:
    """Every claim of ``claims`` on ``table``; one that raises is returned not evaluated."""
    results = []
    for claim in claims:
        try:
            results.append(claim(table))
        except Exception as error:  # one broken claim must not hide the others in the report
            results.append(Claim(claim.__name__, claim.__doc__ or claim.__name__, None, None, float("nan"),
                                 "", passed=None, note=f"evaluation failed: {type(error).__name__}: {error}"))
    return results


def half_unit_of_last_digit(value: float) -> float:
    """Half a unit in the last printed digit of a tabulated value: the table's rounding, absolute.

    A tolerance against a published table can be no tighter than this. The digits are those
    of ``repr(float(value))``, which drops trailing zeros (2.810 is read as 2.81), so the
    bound is conservative for a table printed with them.

    >>> half_unit_of_last_digit(15.4), half_unit_of_last_digit(2.81)
    (0.05, 0.005)
    """
    text = repr(float(value))
    decimals = len(text.split(".")[1]) if "." in text and "e" not in text else 0
    return 0.5 * 10.0**-decimals
