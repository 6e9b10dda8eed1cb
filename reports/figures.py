"""Figures of the report, drawn with matplotlib (Agg) from the tidy campaign table.

Each function takes the table and returns a :class:`matplotlib.figure.Figure`, or
``None`` with nothing to draw; a figure never needs a backend to be installed, it
draws what the table holds.  The packed beds' figures are in :mod:`reports.bed_figures`,
their tables in :mod:`reports.bed_tables`; the helpers here (which runs succeeded, which
are resolved, each backend's marker) are shared by the three.
"""

from __future__ import annotations

from typing import Any

import matplotlib

matplotlib.use("Agg")  # files only; no display is needed or wanted on a build machine

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from validation.claims import case_of_row, observed_order  # noqa: E402
from validation.references import reference_values  # noqa: E402
from validation.study.instances import SEED_SPHERE  # noqa: E402

__all__ = [
    "BACKEND_COLOURS",
    "BACKEND_MARKERS",
    "REFERENCE_KEYS",
    "channel_profile_figure",
    "convergence_figures",
    "convergence_series",
    "drag_coefficient_figure",
    "figure_is_empty",
    "ok_runs",
    "plot_points",
    "resolution_status",
    "resolved_mask",
    "row_label",
    "run_time_figure",
    "series_title",
]

# Quantity of interest -> key of its reference in validation.references.reference_values.
# (max_velocity is left out: a maximum over sample points is not a smooth function of h.)
REFERENCE_KEYS = {
    "K": "K_periodic",
    "F_over_mu_U": "F_over_mu_U",
    "flow_rate": "flow_rate",
    "decay_rate": "decay_rate",
}


#: Marker and colour of each backend, the same in every figure.
BACKEND_MARKERS = {"fem": "s", "sph": "o", "lbm": "D"}
BACKEND_COLOURS = {"fem": "C0", "sph": "C1", "lbm": "C2"}


def ok_runs(table: pd.DataFrame) -> pd.DataFrame:
    """The rows of ``table`` whose run ended ``ok`` (none if it has no ``status`` column)."""
    if table.empty or "status" not in table:
        return table.iloc[0:0]
    return table[table["status"] == "ok"]


def resolved_mask(rows: pd.DataFrame) -> np.ndarray:
    """True for the runs whose record says they are resolved (``resolved`` column), else False.

    A run without the column, or with ``resolved`` None (no threshold measured), counts as
    not shown to be resolved.
    """
    if "resolved" not in rows:
        return np.zeros(len(rows), dtype=bool)
    return rows["resolved"].map(lambda value: value is True or value == 1.0 or value == "True").to_numpy(bool)


def resolution_status(row: pd.Series) -> str:
    """'resolved', 'not resolved' or 'not studied' for one run, from its ``resolved`` field."""
    value = row.get("resolved") if hasattr(row, "get") else None
    if value is True or value == 1.0 or value == "True":
        return "resolved"
    if value is False or value == 0.0 or value == "False":
        return "not resolved"
    return "not studied"


def plot_points(plot: Any, x: Any, y: Any, marker: str, resolved: np.ndarray, label: str, **style: Any) -> None:
    """Points drawn filled where resolved and open where not, one legend entry for each kind present."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    for keep, kind, face in ((resolved, "resolved", None), (~resolved, "not resolved", "none")):
        if keep.any():
            extra = {} if face is None else {"mfc": face}
            plot(x[keep], y[keep], marker, label=f"{label}, {kind}", **style, **extra)


def row_label(row: pd.Series) -> str:
    """The label (:meth:`validation.cases.Case.label`) of the case of a table row; its case name if it cannot be rebuilt.

    A row's case cannot be rebuilt when, say, the bed file it names is gone: the report
    still names the run, by its case name.
    """
    try:
        return case_of_row(row).label()
    except (KeyError, TypeError, ValueError):
        return str(row.get("case", "?"))


def series_title(case: Any, backend: str, quantity: str) -> str:
    """The title of a convergence series: the case's label, the backend and the quantity."""
    return f"{case.label()}, {backend}: {quantity}"


def convergence_series(table: pd.DataFrame) -> list[dict[str, Any]]:
    """Every (case, backend, quantity) with >= 2 successful resolutions and a reference.

    Each item: ``case`` (the case object), ``backend``, ``quantity``, ``resolution``,
    ``value`` (arrays), ``reference`` (float) and ``order`` (fitted, or None).
    """
    ok = ok_runs(table)
    series = []
    if ok.empty:
        return series
    param_columns = [c for c in ok.columns if c.startswith("param_")]
    for (case_name, backend), group in ok.groupby(["case", "backend"], sort=True):
        columns = [c for c in param_columns if group[c].notna().any()]
        for _, same in group.groupby(columns, dropna=False, sort=True) if columns else [(None, group)]:
            case = case_of_row(same.iloc[0])
            refs = reference_values(case)
            same = same.sort_values("resolution")
            for quantity, ref_key in REFERENCE_KEYS.items():
                if quantity not in same or ref_key not in refs or same[quantity].notna().sum() < 2:
                    continue
                rows = same[same[quantity].notna()]
                resolution = rows["resolution"].to_numpy(float)
                value = rows[quantity].to_numpy(float)
                reference = float(refs[ref_key])
                try:
                    order = observed_order(resolution, value, reference)
                except ValueError:
                    order = None
                series.append({"case": case, "backend": backend, "quantity": quantity,
                               "resolution": resolution, "value": value, "reference": reference, "order": order,
                               "resolved": resolved_mask(rows)})
    return series


def convergence_figures(table: pd.DataFrame) -> list[tuple[str, Figure]]:
    """One log-log plot of relative error against resolution per convergence series."""
    figures = []
    for item in convergence_series(table):
        error = np.abs(item["value"] - item["reference"]) / abs(item["reference"])
        fig = Figure(figsize=(5.5, 4.0), layout="constrained")
        ax = fig.add_subplot()
        ax.loglog(item["resolution"], error, "-", color="0.6", lw=0.8)
        plot_points(ax.loglog, item["resolution"], error, BACKEND_MARKERS.get(item["backend"], "^"), item["resolved"],
                item["backend"], color="C0", ms=7)
        if item["order"] is not None and np.all(error > 0):
            n = item["resolution"]
            fit = error[-1] * (n / n[-1]) ** (-item["order"])
            ax.loglog(n, fit, "k--", lw=0.8, label=f"fitted order {item['order']:.2f}")
        ax.set_xlabel("resolution (elements or particles across the cell)")
        ax.set_ylabel(f"|{item['quantity']} - reference| / reference")
        title = series_title(item["case"], item["backend"], item["quantity"])
        ax.set_title(title, fontsize=9, wrap=True)
        ax.legend(fontsize=8)
        ax.grid(True, which="both", alpha=0.3)
        figures.append((title, fig))
    return figures


def drag_coefficient_figure(table: pd.DataFrame, re_range: tuple[float, float] = (1e-3, 10.0)) -> Figure:
    """The seed's Figure 3 redone: C_d of the sphere in the seed's cell against Re.

    Curves: Clift, Grace & Weber (isolated sphere) and the periodic-array Stokes drag
    C_d = 24 K / Re (the right reference for this cell, see docs/reference-facts.md); points:
    the SPH and FEM runs of ``sphere-array`` at the seed's solid fraction (the finest
    resolution of each Re).
    """
    from validation import drag
    from validation.references import drag_coefficient_from_K

    seed = SEED_SPHERE
    re = np.geomspace(*re_range, 200)
    fig = Figure(figsize=(6.0, 4.5), layout="constrained")
    ax = fig.add_subplot()
    ax.loglog(re, [drag.clift_drag_coefficient(r) for r in re], "k-",
              label="Clift, Grace & Weber (1978), isolated sphere")
    K_periodic = reference_values(seed).get("K_periodic")
    if K_periodic is not None:
        ax.loglog(re, [drag_coefficient_from_K(K_periodic, r) for r in re], "b--",
                  label=f"periodic array, Stokes: 24 K/Re, K = {K_periodic:.4f}")
    ok = ok_runs(table)
    if not ok.empty and "K" in ok:
        rows = ok[(ok["case"] == "sphere-array")
                  & np.isclose(ok["param_solid_fraction"].astype(float), seed.solid_fraction)
                  & np.isclose(ok["param_cell_length"].astype(float), seed.cell_length)]
        for backend, group in rows.groupby("backend"):
            finest = group.sort_values("resolution").groupby("param_re").tail(1)
            cd = [drag_coefficient_from_K(k, r) for k, r in zip(finest["K"], finest["param_re"])]
            plot_points(ax.loglog, finest["param_re"], cd, BACKEND_MARKERS.get(backend, "^"), resolved_mask(finest),
                    f"{backend} (this suite)", ms=7, color=BACKEND_COLOURS.get(backend, "C3"))
            if backend == "fem" and len(finest) == 1:
                # The FEM solves Stokes flow: K does not depend on Re, so one run gives the whole line.
                K = float(finest["K"].iloc[0])
                ax.loglog(re, [drag_coefficient_from_K(K, r) for r in re], ":", color="C0", lw=1,
                          label=f"fem, Stokes: 24 K/Re, K = {K:.4f}")
    ax.set_xlabel("Re = rho U d / mu (superficial velocity, sphere diameter)")
    ax.set_ylabel("C_d = 2 F / (rho U^2 pi a^2)")
    ax.set_title("Sphere in a periodic cell, c = pi/48 (seed Fig. 3)", fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    return fig


def channel_profile_figure(table: pd.DataFrame) -> Figure | None:
    """Velocity profiles of the channel cases (finest run per backend) against analytic.

    One panel per case, titled by its label (:meth:`validation.cases.Case.label`): a
    start-up channel compared at t = 1 s and the steady one at t = 5 s are two cases, each
    against its own analytic profile. Uses the ``profile_position`` / ``profile_velocity``
    lists a backend returns and ``validation.references.reference_profile`` for the
    analytic curve; None if no run has a profile.
    """
    ok = ok_runs(table)
    if ok.empty or "profile_velocity" not in ok:
        return None
    rows = ok[ok["profile_velocity"].notna() & ok["case"].isin(["plane-poiseuille", "duct", "pipe"])]
    if rows.empty:
        return None
    labels = rows.apply(row_label, axis=1)
    names = sorted(labels.unique())
    columns = min(3, len(names))
    panels = -(-len(names) // columns)
    fig = Figure(figsize=(5.0 * columns, 4.0 * panels), layout="constrained")
    axes = fig.subplots(panels, columns, squeeze=False).ravel()
    for ax in axes[len(names):]:
        ax.set_axis_off()
    for ax, name in zip(axes, names):
        case_rows = rows[labels == name]
        for backend, group in case_rows.groupby("backend"):
            finest = group.sort_values("resolution").iloc[-1]
            ax.plot(np.asarray(finest["profile_position"]) * 1e6, finest["profile_velocity"],
                    BACKEND_MARKERS.get(backend, "^"), ms=3,
                    label=f"{backend}, resolution {finest['resolution']:g} ({resolution_status(finest)})")
        try:
            from validation.references import reference_profile

            position = np.linspace(*_profile_span(case_rows), 200)
            ax.plot(position * 1e6, reference_profile(case_of_row(case_rows.iloc[0]), position), "k-", lw=1,
                    label="analytic")
        except (KeyError, ValueError) as error:  # a param_ column missing, or a case with no analytic profile
            ax.text(0.99, 0.01, f"no analytic profile: {type(error).__name__}", fontsize=7, ha="right",
                    transform=ax.transAxes)
        ax.set_xlabel("position across the channel [um]")
        ax.set_ylabel("velocity [m/s]")
        ax.set_title(name, fontsize=9, loc="left")
        ax.legend(fontsize=7)
        ax.grid(True, alpha=0.3)
    return fig


def _profile_span(rows: pd.DataFrame) -> tuple[float, float]:
    positions = np.concatenate([np.asarray(p, dtype=float) for p in rows["profile_position"]])
    return float(positions.min()), float(positions.max())


def run_time_figure(table: pd.DataFrame) -> Figure | None:
    """Wall time of every successful run against its resolution, one line per case name and backend.

    A line may join several cases of one name (the cylinder arrays of a sweep): its label
    is then the case name with the number of cases, else the case's label.
    """
    ok = ok_runs(table)
    if ok.empty or "wall_time_s" not in ok:
        return None
    fig = Figure(figsize=(10.0, 4.5), layout="constrained")
    ax = fig.add_subplot()
    labels = ok.apply(row_label, axis=1)
    for (case, backend), group in ok.groupby(["case", "backend"]):
        cases = labels[group.index].unique()
        name = cases[0] if len(cases) == 1 else f"{case}, {len(cases)} cases"
        group = group.groupby("resolution", as_index=False)["wall_time_s"].max()
        ax.loglog(group["resolution"], group["wall_time_s"], BACKEND_MARKERS.get(backend, "^") + "-",
                  label=f"{name}, {backend}")
    ax.set_xlabel("resolution")
    ax.set_ylabel("wall time per run [s]")
    ax.set_title("Run times (longest run per resolution)", fontsize=10)
    fig.legend(fontsize=7, loc="outside right upper")  # beside the axes: the labels are longer than the lines
    ax.grid(True, which="both", alpha=0.3)
    return fig


def figure_is_empty(fig: Figure | None) -> bool:
    """True when there is no figure or it holds no drawn data."""
    return fig is None or not any(ax.lines or ax.collections for ax in fig.axes)
