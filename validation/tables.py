"""The results table as files that pandas reads back: scalars wide, series long, units beside.

A campaign table holds one row per run; most quantities are numbers, a few are series
(velocity profiles, the per-velocity lists of a Darcy fit). In a CSV a list becomes a
string, so :func:`write_results` writes three files that round-trip through pandas:

* ``<name>.csv``: one row per run, the scalar columns only;
* ``<name>.series.csv``: one row per element of every series: ``cache_key`` (the run; with
  ``case``, ``backend`` and ``resolution`` for reading it alone), ``series`` (the column
  name), ``index`` (position in the series) and ``value``;
* ``<name>.columns.csv``: the data dictionary (column, unit, meaning) of both
  (:func:`validation.quantities.data_dictionary`).

:func:`read_results` puts the series back as lists, so ``read_results(write_results(t))``
gives the table back (numbers as pandas parses them; a flag in a series comes back as 1 or 0;
an empty text parameter, such as a bed without a sphere file, comes back empty, not NaN, so
that :func:`validation.claims.select_runs` finds the runs of a case in a table read back).
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import pandas as pd

from validation.quantities import data_dictionary

__all__ = ["read_results", "series_columns", "split_series", "write_results"]

_RUN_COLUMNS = ("cache_key", "case", "backend", "resolution")


def series_columns(table: pd.DataFrame) -> list[str]:
    """The columns of ``table`` holding a list (or tuple) in some row."""
    return [column for column in table.columns
            if table[column].map(lambda value: isinstance(value, (list, tuple))).any()]


def split_series(table: pd.DataFrame) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(scalar table, long series table) of a campaign table; see the module docstring.

    >>> t = pd.DataFrame({"cache_key": ["a", "b"], "case": ["c", "c"], "backend": ["fem", "sph"],
    ...                   "resolution": [1.0, 2.0], "K": [2.8, 2.9], "profile": [[1.0, 2.0], None]})
    >>> scalars, series = split_series(t)
    >>> list(scalars.columns), series[["cache_key", "series", "index", "value"]].values.tolist()
    (['cache_key', 'case', 'backend', 'resolution', 'K'], [['a', 'profile', 0, 1.0], ['a', 'profile', 1, 2.0]])
    """
    lists = series_columns(table)
    scalars = table.drop(columns=lists)
    run_columns = [c for c in _RUN_COLUMNS if c in table.columns]
    records = []
    for _, row in table.iterrows():
        for column in lists:
            values = row[column]
            if not isinstance(values, (list, tuple)):
                continue
            for index, value in enumerate(values):
                # one numeric column: a flag is written as 1 or 0
                records.append({**{c: row[c] for c in run_columns}, "series": column, "index": index,
                                "value": int(value) if isinstance(value, bool) else value})
    series = pd.DataFrame(records, columns=[*run_columns, "series", "index", "value"])
    return scalars, series


def _paths(path: str | Path) -> tuple[Path, Path, Path]:
    path = Path(path)
    stem = path.name[: -len(path.suffix)] if path.suffix else path.name
    return path, path.with_name(f"{stem}.series.csv"), path.with_name(f"{stem}.columns.csv")


def write_results(table: pd.DataFrame, path: str | Path) -> tuple[Path, Path, Path]:
    """Write the scalar table to ``path`` and its series and data dictionary beside it; return the three paths."""
    table_path, series_path, dictionary_path = _paths(path)
    scalars, series = split_series(table)
    scalars.to_csv(table_path, index=False)
    series.to_csv(series_path, index=False)
    columns = list(scalars.columns) + [c for c in series_columns(table)]
    data_dictionary(columns + ["series", "index", "value"]).to_csv(dictionary_path, index=False)
    return table_path, series_path, dictionary_path


def _number(value: object) -> object:
    if isinstance(value, float) and math.isnan(value):
        return None
    return value


def _restore_empty_text(table: pd.DataFrame) -> pd.DataFrame:
    """Put back the empty strings of the text parameters, which a CSV cell cannot tell from a missing value.

    Only in the rows of the cases that have the parameter: in the others it was missing when written.
    """
    from validation.cases import CASES

    if "case" not in table:
        return table
    for name, cls in CASES.items():
        rows = table["case"] == name
        for field in dataclasses.fields(cls):
            column = f"param_{field.name}"
            if field.type in ("str", str) and column in table:
                blank = rows & table[column].isna()
                if blank.any():
                    table[column] = table[column].astype(object)
                    table.loc[blank, column] = ""
    return table


def read_results(path: str | Path) -> pd.DataFrame:
    """The table :func:`write_results` wrote to ``path``, with its series back as lists."""
    table_path, series_path, _ = _paths(path)
    table = _restore_empty_text(pd.read_csv(table_path))
    if not series_path.exists():
        return table
    series = pd.read_csv(series_path)
    if series.empty or "cache_key" not in table:
        return table
    columns = {}
    for column, group in series.groupby("series", sort=False):
        lists = {key: [_number(v) for v in part.sort_values("index")["value"].tolist()]
                 for key, part in group.groupby("cache_key", sort=False)}
        columns[column] = [lists.get(key) for key in table["cache_key"]]
    # joined at once: a column added at a time fragments a wide table (pandas warns at ~100)
    return pd.concat([table.drop(columns=[c for c in columns if c in table]),
                      pd.DataFrame(columns, index=table.index)], axis=1)
