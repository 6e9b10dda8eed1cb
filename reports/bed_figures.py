"""Figures of the packed beds (the seed's Figures 5-8 redone, and the bed resolution study), drawn
with matplotlib (Agg) from the tidy campaign table.

Each function takes the table and returns a :class:`matplotlib.figure.Figure`, or ``None`` with
nothing to draw; the runs each figure draws are chosen as in :mod:`reports.bed_tables`.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from reports.bed_tables import (
    bed_study_convergence,
    bed_study_lbm,
    bed_study_runs,
    correlation_columns,
    finest_bed_runs,
)
from reports.figures import BACKEND_COLOURS, BACKEND_MARKERS, plot_points, resolution_status, resolved_mask, row_label
from validation.study.claims.lbm_study import realised_resolutions

__all__ = [
    "bed_darcy_figure",
    "bed_permeability_figure",
    "bed_profile_figure",
    "bed_resolution_figure",
]


def bed_permeability_figure(table: pd.DataFrame) -> Figure | None:
    """The seed's Figures 6 and 7 redone: permeability against D/dp.

    SPH and FEM (finest run per D/dp and backend), Ergun at each packing's porosity (seed eq 2) and every wall
    correlation of ``validation.beds.correlations.WALL_CORRELATIONS`` at the same porosity;
    right panel: porosity of the packings against D/dp (the inset of Fig. 6). None
    without bed runs.
    """
    rows = finest_bed_runs(table)
    if rows.empty:
        return None
    ratio = rows["param_diameter_ratio"].to_numpy(float)
    fig = Figure(figsize=(10.0, 4.5), layout="constrained")
    ax, ax_eps = fig.subplots(1, 2, width_ratios=(2.2, 1.0))
    lengths = rows["param_length_in_particle_diameters"] if "param_length_in_particle_diameters" in rows \
        else pd.Series(np.nan, index=rows.index)
    several = lengths.nunique(dropna=False) > 1
    for (backend, length), group in rows.groupby([rows["backend"], lengths], dropna=False):
        label = f"{backend}, beds {length:g} d_p long" if several else f"{backend} (this suite)"
        plot_points(ax.semilogy, group["param_diameter_ratio"], group["permeability"], BACKEND_MARKERS.get(backend, "^"),
                resolved_mask(group), label, ms=8, mew=1.5, color=BACKEND_COLOURS.get(backend, "C3"))
    if "ergun_permeability" in rows:
        ax.semilogy(ratio, rows["ergun_permeability"], "ks--", mfc="none", label="Ergun (seed eq 2)")
    for number, (name, column) in enumerate(correlation_columns(rows).items()):
        ax.semilogy(ratio, rows[column].astype(float), ".:", color=f"C{number + 2}", lw=0.8, label=name)
    ax.set_xlabel("D / d_p")
    ax.set_ylabel("permeability k [m^2]")
    ax.set_title("Permeability against D/dp (seed Figs 6-7)", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    ax_eps.plot(ratio, rows["porosity"], "ko-", mfc="none", label="packing")
    if "sph_porosity" in rows:
        ax_eps.plot(ratio, rows["sph_porosity"], "o", color="C1", label="SPH particles, sum(m/rho)/V")
    try:
        from validation.beds.porosity import mean_porosity_foumeny

        grid = np.linspace(min(ratio.min(), 5.0), max(ratio.max(), 16.0), 100)
        ax_eps.plot(grid, [mean_porosity_foumeny(r) for r in grid], "k-", lw=0.8, label="Foumeny (seed eq 7)")
    except ImportError:
        pass
    ax_eps.set_xlabel("D / d_p")
    ax_eps.set_ylabel("mean porosity")
    ax_eps.set_title("Porosity (Fig. 6 inset)", fontsize=10)
    ax_eps.grid(True, alpha=0.3)
    ax_eps.legend(fontsize=7)
    return fig


def bed_darcy_figure(table: pd.DataFrame) -> Figure | None:
    """The seed's Figure 5 redone: dP/L against U of each SPH body-force run, and mu U / k through 0."""
    rows = finest_bed_runs(table)
    if rows.empty or "darcy_velocity" not in rows:
        return None
    # only runs with a Darcy fit (the FEM bed is one linear Stokes solve: no velocity series)
    rows = rows[rows["darcy_velocity"].map(lambda v: isinstance(v, (list, tuple, np.ndarray)) and len(v) > 0)]
    if rows.empty:
        return None
    fig = Figure(figsize=(6.0, 4.5), layout="constrained")
    ax = fig.add_subplot()
    for number, (_, row) in enumerate(rows.iterrows()):
        u = np.asarray(row["darcy_velocity"], dtype=float)
        g = np.asarray(row["darcy_pressure_gradient"], dtype=float)
        color = f"C{number % 10}"
        # R^2 only where there is a fit of two or more forces; a one-force bed is one point and its line
        fit = f", R^2 = {row['darcy_r2']:.4f}" if u.size > 1 and pd.notna(row.get("darcy_r2")) else ", one force"
        ax.plot(u * 1e3, g * 1e-3, "o", color=color,
                label=f"{row_label(row)}:\n{row['backend']}, n = {row['resolution']:g} ({resolution_status(row)}){fit}")
        line = np.array([0.0, u.max()])
        slope = float(row["param_viscosity"]) / float(row["permeability"])  # mu / k: Darcy through the origin
        ax.plot(line * 1e3, slope * line * 1e-3, "--", color=color, lw=0.8)
    ax.set_xlabel("superficial velocity U [mm/s]")
    ax.set_ylabel("dP/L [kPa/m]")
    ax.set_title("Pressure gradient against U, fits through the origin (seed Fig. 5)", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="upper left")  # the lines rise to the right: the upper left is empty
    return fig


def bed_profile_figure(table: pd.DataFrame) -> Figure | None:
    """The seed's Figure 8 redone: porosity and u/U against distance from the wall.

    For the bed with the largest D/dp in the table (the seed shows 15.1; of the seed's slice
    length where the table has it): porosity of the packing (exact annulus volumes), and per
    backend that ran it (the finest run of each) its fluid fraction (SPH particles, LBM
    voxels) and the local superficial axial velocity over the mean (annuli one SPH spacing or
    one voxel wide).
    """
    rows = finest_bed_runs(table)
    if rows.empty or "profile_porosity" not in rows:
        return None
    rows = rows[rows["profile_porosity"].map(lambda value: isinstance(value, (list, np.ndarray)))]
    if rows.empty:
        return None
    if "param_length_in_particle_diameters" in rows:
        # the seed's slices where the campaign has them (long beds are other packings)
        from validation.cases import PackedBed

        seed_length = rows["param_length_in_particle_diameters"] == PackedBed().length_in_particle_diameters
        rows = rows[seed_length] if seed_length.any() else rows
    largest = rows["param_diameter_ratio"].max()
    rows = rows[rows["param_diameter_ratio"] == largest]
    fig = Figure(figsize=(6.5, 4.5), layout="constrained")
    ax = fig.add_subplot()
    first = rows.iloc[0]
    ax.plot(first["profile_porosity_wall_distance_dp"], first["profile_porosity"], "k.-", ms=4,
            label="porosity (packing)")
    ax2 = ax.twinx()
    fractions = {"sph": ("profile_sph_porosity", "fluid fraction of the SPH particles"),
                 "lbm": ("profile_voxel_porosity", "fluid fraction of the LBM voxels")}
    for _, row in rows.iterrows():
        backend = row["backend"]
        colour = BACKEND_COLOURS.get(backend, "C3")
        column, label = fractions.get(backend, (None, None))
        if column is not None and isinstance(row.get(column), (list, np.ndarray)):
            ax.plot(row["profile_velocity_wall_distance_dp"], row[column], "o", color=colour, mfc="none", ms=3,
                    label=label)
        ax2.plot(row["profile_velocity_wall_distance_dp"], row["profile_velocity_ratio"], "-",
                 marker=BACKEND_MARKERS.get(backend, "^"), color=colour, ms=3,
                 label=f"u/U, local superficial axial velocity ({backend}, n = {row['resolution']:g}, "
                       f"{resolution_status(row)})")
    ax.set_xlabel("distance from the wall / d_p")
    ax.set_ylabel("porosity")
    ax.set_ylim(0.0, 1.05)
    ax.grid(True, alpha=0.3)
    ax2.set_ylabel("u / U")
    handles = ax.get_legend_handles_labels()
    handles2 = ax2.get_legend_handles_labels()
    ax.legend(handles[0] + handles2[0], handles[1] + handles2[1], fontsize=7, loc="upper right")
    ax.set_title(f"{row_label(first)}: porosity and velocity against wall distance (seed Fig. 8)", fontsize=9)
    return fig


def bed_resolution_figure(table: pd.DataFrame) -> Figure | None:
    """The SPH bed permeability against resolution beside the FEM and the LBM on the same packing.

    Left: k against lattice spacings across D (SPH particles; LBM voxels, D/dp voxels per
    d_p), the FEM values (one per mesh) as lines, the SPH's Richardson value with the
    fine-grid GCI band where its study is monotonic, and the LBM's least-squares limit with
    the band of its finest run (:func:`bed_study_lbm`). Right: |k_SPH / k_ref - 1| against
    particles across D, log-log, for the finest FEM and for the LBM's limit. None without
    SPH runs of the study.
    """
    from validation.study.instances import BED_STUDY

    sph, fem, lbm = bed_study_runs(table)
    if sph.empty:
        return None
    n = sph["resolution"].to_numpy(float)
    k = sph["permeability"].to_numpy(float)
    fig = Figure(figsize=(10.0, 4.2), layout="constrained")
    ax, ax_err = fig.subplots(1, 2)
    ax.plot(n, k, "-", color="0.6", lw=0.8)
    plot_points(ax.plot, n, k, "o", resolved_mask(sph), "SPH", ms=7, color="C1")
    for number, (_, row) in enumerate(fem.iterrows()):
        ax.axhline(row["permeability"], color="C0", lw=0.8 + 0.5 * number, ls="--",
                   label=f"FEM, {row['resolution']:g} elements per d_p")
    right = n.max()
    if not lbm.empty:
        realised = realised_resolutions(lbm) * BED_STUDY.diameter_ratio
        ax.plot(realised, lbm["permeability"].to_numpy(float), "s-", color="C3", ms=5, lw=0.8,
                label="LBM, spheres whole (voxels across)")
        right = max(right, realised.max())
    # the limits to the right of every run they extrapolate
    study = bed_study_convergence(table)
    if study is not None and np.isfinite(study.extrapolated):
        band = study.uncertainty if np.isfinite(study.uncertainty) else 0.0  # absolute, >= 0
        ax.errorbar([right * 1.1], [study.extrapolated], yerr=[[band], [band]], fmt="D",
                    color="C2", capsize=4, label=f"SPH Richardson (order {study.observed_order:.2f}) +- GCI")
    lbm_study = bed_study_lbm(table)
    if lbm_study is not None:
        band = lbm_study.band * lbm_study.finest  # the band is relative to the finest run
        ax.errorbar([right * 1.18], [lbm_study.extrapolated], yerr=[[band], [band]], fmt="D", color="C3", capsize=4,
                    label=f"LBM limit (p {lbm_study.order:.2f}) +- band of its finest")
    ax.set_xlabel("SPH particles or LBM voxels across the tube")
    ax.set_ylabel("permeability k [m^2]")
    ax.set_title("Bed resolution study, D/dp = 5.2, one packing", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    references = []
    if not fem.empty:
        references.append(("the finest FEM (spheres shrunk)", float(fem["permeability"].iloc[-1]), "C0"))
    if lbm_study is not None:
        references.append(("the LBM's limit (spheres whole)", float(lbm_study.extrapolated), "C3"))
    for label, reference, colour in references:
        error = np.abs(k / reference - 1.0)
        ax_err.loglog(n, error, "-", color=colour, lw=0.8)
        plot_points(ax_err.loglog, n, error, "o", resolved_mask(sph), f"SPH against {label}", ms=7, color=colour)
    if references:
        ax_err.set_xlabel("SPH particles across the tube")
        ax_err.set_ylabel("|k_SPH / k_ref - 1|")
        ax_err.grid(True, which="both", alpha=0.3)
        ax_err.legend(fontsize=7)
    else:
        ax_err.set_axis_off()
    return fig
