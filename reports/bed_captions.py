"""The packed beds' part of the report: the titles of their figures and tables, and the captions.

Each figure and table of the beds (:mod:`reports.bed_figures`, :mod:`reports.bed_tables`) is
named by a title here, and ``BED_CAPTIONS`` says what it shows and where its numbers come
from.  A caption that quotes numbers is computed from the campaign table it describes
(``BED_COMPUTED_CAPTIONS``: title -> function of the table), so that it never quotes a run
the report does not hold; :func:`reports.build.collect_report` pairs the titles with what
they caption.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from reports.bed_tables import (
    SEED_CORRELATION_DIFFERENCES,
    SEED_OTHERS_MEDIAN,
    axial_core_flow_fraction,
    bed_correlations_against_lbm,
    bed_study_lbm,
    bed_study_runs,
    finest_bed_runs,
    packing_ensembles,
    packing_scatter_numbers,
)
from reports.figures import ok_runs
from validation.adapters.lbm import BED_WALL
from validation.study.claims.beds import LBM_BED_MAX_UNCERTAINTY
from validation.study.instances import FEM_MESH_ERROR, FEM_SHRINK_EFFECT, SPH_BED_STATED_ACCURACY, SPH_BED_THRESHOLD

BED_PERMEABILITY_TITLE = "Packed-bed permeability against D/dp (seed Figs 6-7 redone)"


BED_DARCY_TITLE = "Packed-bed pressure gradient against superficial velocity (seed Fig. 5 redone)"


BED_PROFILE_TITLE = "Packed-bed porosity and axial velocity against wall distance (seed Fig. 8 redone)"


BED_TABLE_TITLE = "Packed beds: relative difference of each correlation from each backend's permeability"


BED_RANKING_TITLE = "Packed beds: the correlations closest to each backend's permeability"


BED_STUDY_TITLE = "Packed-bed resolution study: SPH, FEM and LBM on one packing"


BED_SWEEP_TITLE = "Packed beds: the SPH sweep's three finest levels against the LBM on the same packings"


LBM_BED_STUDY_TITLE = "Packed beds: the LBM's resolution study per seed bed"


BED_LBM_VERDICT_TITLE = "Packed beds: the correlations within the LBM's uncertainty"


BED_PACKING_SCATTER_TITLE = "Packed beds: the packing's scatter, the LBM on six packings of each D/dp"


BED_SHARED_TITLE = "Packed beds: the FEM and the resolved SPH against the LBM on the same packing"


#: the LBM beds' wall rule, in words (validation.adapters.lbm.BED_WALL)
_LBM_BED_WALL_WORDS = {"bouzidi": "Bouzidi's interpolated walls at omega = 1",
                       "bounce-back": "half-way bounce-back walls"}[BED_WALL]


BED_CAPTIONS = {
    BED_PERMEABILITY_TITLE: (
        "SPH permeability k = mu U / (dP/L) of the steady run (validation.adapters.sph_bed; fixed particles and no "
        "convective term, so one body force gives k), finest run per D/dp, and "
        "the FEM's on the same packings where the campaign has it (squares; the paper tier meshes D/dp = 5.2, 5.8 "
        "and 6.6, spheres shrunk by 1 %), against Ergun (seed eq 2) and the wall-corrected correlations, all "
        "at the porosity of each generated packing (Lubachevsky-Stillinger, validation.beds.packing; the seed used "
        "tomography beds). Right: mean porosity of the packings and of the SPH particles (sum m/rho over the "
        "tube volume; the lattice does not fill the pores exactly) against Foumeny's correlation (seed eq 7). "
        "Filled markers: runs at or beyond the resolution the suite measured to resolve the case "
        "(validation.resolution); open markers: not resolved, to be read as under-resolved values, not "
        "predictions."),
    BED_DARCY_TITLE: (
        "dP/L = rho g against the tube superficial velocity of each SPH run: one body force per bed (the discrete "
        "problem is linear in the force), two for the quick bed, whose two k are compared in claim "
        "sph-bed-force-independence; the line is mu U / k through the origin, with the R^2 of the fit where "
        "there are two forces or more (linear by construction: shown, not judged)."),
    BED_PROFILE_TITLE: (
        "Bed with the largest D/dp in this campaign, the finest run of each backend on it. Porosity of coaxial "
        "annuli from the exact sphere volumes (bins of dp/10); per backend, its fluid fraction (SPH particles, "
        "LBM voxels) and the local superficial axial velocity sum V u_z / V_annulus over U (bins of one particle "
        "spacing or one voxel), at the run's last state."),
    BED_TABLE_TITLE: (
        "|k_correlation - k| / k over the beds of the sweep, k from SPH (finest run per bed) and, in their own "
        "rows, from the FEM on the same packings (validation.adapters.fem.fem_packed_bed: spheres shrunk by 1 %, "
        "which reference.bed measures to raise k by ~11 %, and a mesh error of a few %) and from the LBM on the "
        f"same packings (spheres not shrunk, {_LBM_BED_WALL_WORDS}; docs/2026-12-17-lbm.md). The seed's columns are "
        "its SPH against its tomography beds. Where the SPH is under-resolved (see the resolution study) its "
        "rows measure the SPH error as much as the correlations'; the FEM rows are the better-resolved "
        "comparison, over the D/dp they cover. In the Darcy limit Mehta-Hawley's and Reichelt's permeabilities "
        "are the same function (K = 150 A_w^2; they differ only in the inertial term), so their rows coincide; "
        "the seed's different numbers for the two cannot come from these forms at low Re. Against the seed: "
        "the seed has Reichelt 50 % / 26 % (average / median), Foumeny 87 % / 91 % and the others 160-344 % "
        "median. 'resolved beds' counts the runs at or beyond the resolution the suite measured to resolve "
        "a bed (validation.resolution)."),
    BED_RANKING_TITLE: (
        "From the table above, per backend: the two correlations with the smallest median difference (Ergun "
        "apart, since it has no wall term) and Ergun's. The seed found Reichelt closest to its SPH (median "
        "26 %); the last column says whether each backend's permeabilities agree on that. Only the rows with "
        "resolved beds say what the correlations are worth; the others measure the backend's own error too."),
    BED_SWEEP_TITLE: (
        "Per seed bed, the three finest SPH runs (the paper tier's resolved sweep: "
        f"d_p >= {SPH_BED_THRESHOLD:g} h and two coarser levels at ratio 1.5), Celik et al.'s (2008) study of "
        "them, and the LBM's finest run on the same packing (spheres whole). The finest SPH runs are what the "
        "claim sph-beds-resolved-k-vs-lbm judges, against the LBM's limit; the Richardson values are where the "
        "SPH's own levels say it converges, to be read with their GCI. x finest: the finest run's pores in "
        "smoothing lengths, eps / (1 - eps) d_p / h, 3/2 of the "
        "hydraulic diameter over h: the seed's packings get denser as D/dp grows, so at a fixed d_p / h their "
        "pores hold fewer h, and at d_p = 15.4 h the SPH's excess over the LBM follows x rather than d_p / h; "
        "at 23.1 h the excesses are of the size of the LBM limits' bands and neither measure orders "
        "them (docs/2026-12-17-sph-bed-sweep.md). Rows appear only for beds with three SPH runs or more."),
    LBM_BED_STUDY_TITLE: (
        f"Per seed bed (the case packings, 2.2 d_p, spheres whole, {_LBM_BED_WALL_WORDS}), the LBM's levels in "
        "voxels per d_p as the lattice realised them, k at each, and the uncertainty of the finest: with four "
        "levels or more the least-squares procedure of Eca & Hoekstra (2014; validation.convergence."
        "least_squares_uncertainty: a power law fitted to all levels, its order kept in 0.5-2.1 with safety "
        "factor 1.25, else the better of p = 1 and 2 (and of h + h^2 below 0.5) with 3, each fit made plainly and "
        "with weights 1/h, the one "
        "of smaller scatter kept, the band widened by that scatter), with three Celik et "
        "al.'s (2008) fine-grid GCI. The claim lbm-beds-uncertainty counts a bed as bounded where its band is at "
        f"most {LBM_BED_MAX_UNCERTAINTY:.0%}, the accuracy the SPH bed threshold states."),
    BED_LBM_VERDICT_TITLE: (
        "Per correlation (Ergun and the wall-corrected ones, at each packing's porosity), the seed beds where its "
        "k lies within the band of the LBM's finest run (the table above: Eca & Hoekstra's least squares over the "
        "LBM's levels), and its k over the LBM's. 'holds': inside at every bed, so these runs do not tell it "
        "apart from the others that hold; 'fails': outside at every bed, ruled out by more than the LBM's "
        "uncertainty. A core share of the flow far above the core's share of the cross-section marks a channel "
        "that the packing leaves open along the axis, which no correlation knows of (docs/2026-12-17-lbm.md, "
        "\"An open axial channel at D/dp = 5.8\"). The band is the LBM's resolution uncertainty on the case "
        "packing alone; how far that packing stands from others of its D/dp is the next table's."),
    BED_PACKING_SCATTER_TITLE: (
        "Per seed bed, the LBM at 8 and 12 voxels per d_p on the case packing (seed 0) and on five more packings "
        "of the same D/dp and length from the same generator (validation.study.instances.packing_ensemble): k "
        "over Reichelt's k at each packing's porosity, its mean and sample standard deviation over the packings, "
        "and the case packing's distance from the mean; then Reichelt's k over the LBM's limit, for the case "
        "packing (its least-squares limit, the tables above) and as the mean over the packings with its standard "
        "error (reports.bed_packing_scatter: each packing's two-level Richardson value at p = 2, scaled "
        "by the case packing's ratio of its least-squares limit to its own two-level value; on nine packings "
        "within -2.9 to +2.4 % of their own four-level limits, an error the standard error leaves out: "
        "docs/2026-12-21-packing-scatter.md). A correlation gives "
        "the mean k of beds like these; one 2.2 d_p slice of 50-1300 spheres is one draw from them. The long beds "
        "(8.8 d_p, validation.study.instances.long_packing_ensemble, D/dp up to 7.5) have rows of their own; with "
        "two levels on every packing, their limits are the two-level values alone."),
    BED_SHARED_TITLE: (
        "Per packing that the LBM studied at four levels or more and the FEM or the resolved SPH "
        f"(d_p >= {SPH_BED_THRESHOLD:g} h) ran too: the LBM's finest k, the band that its least-squares study puts "
        "around it (the table above) and "
        "its limit; the finest FEM over the LBM's finest, and without its shrink (over 1 + "
        f"{FEM_SHRINK_EFFECT:g}: its 1 % shrunk spheres raise k by about {100 * FEM_SHRINK_EFFECT:.0f} %, "
        "docs/2026-12-13-fem-bed.md); the finest resolved SPH over the LBM's finest. 'inside': within the errors' "
        f"sizes added, the LBM's band plus {100 * FEM_MESH_ERROR:.0f} % for the FEM's mesh (a lower bound of its "
        f"error, k too low) or plus {100 * SPH_BED_STATED_ACCURACY:.0f} % for the SPH (the accuracy its resolution "
        "threshold states). The claims lbm-bed-k-vs-fem and sph-bed-k-vs-lbm judge the same pairs with their own "
        "tolerances, and sph-beds-resolved-k-vs-lbm the resolved SPH against the LBM's limit."),
    BED_STUDY_TITLE: (
        "D/dp = 5.2, 3.25 d_p long (validation.study.instances.BED_STUDY): the same 75 spheres at every SPH "
        "resolution, in the FEM mesh (spheres shrunk by 1 %, which raises k by about 11 %: "
        "docs/2026-12-13-fem-bed.md) and on the LBM's lattice (spheres whole, Bouzidi walls). The SPH's Richardson "
        "value and its GCI are from its three finest runs (Celik et al. 2008); the dense-array benchmark "
        "(benchmarks/sph_dense_array.py) says the SPH drag is recovered once d_p spans ~15 smoothing lengths. "
        "The LBM's limit is Eca & Hoekstra's least squares over its levels and its band that of its finest run "
        "(validation.study.claims.lbm_study.lbm_resolution_study)."),
}


def _bed_study_sentence(table: pd.DataFrame) -> str:
    """What the bed resolution study of this campaign says about the SPH points, from its runs:
    against the finest FEM and, where the LBM's study of the same spheres exists, against its limit."""
    sph, fem, _ = bed_study_runs(table)
    if sph.empty or fem.empty:
        return "This campaign has no SPH and FEM runs of the bed resolution study to read the SPH points with."
    k_fem = float(fem["permeability"].iloc[-1])
    ratio = sph["permeability"].to_numpy(float) / k_fem
    spans = sph["d_p_over_h"].to_numpy(float) if "d_p_over_h" in sph else np.full(len(sph), np.nan)
    parts = [f"{r:.2f} x at {n:g} across (d_p = {s:.1f} h)"
             for r, n, s in zip(ratio, sph["resolution"].to_numpy(float), spans)]
    sentence = (f"On the study bed's packing (D/dp = 5.2) the SPH k against the finest FEM "
                f"({fem['resolution'].iloc[-1]:g} elements per d_p) is " + ", ".join(parts) + ".")
    lbm = bed_study_lbm(table)
    if lbm is None:
        return sentence + " This campaign has no LBM study of the same spheres (four levels or more)."
    k_sph = float(sph["permeability"].iloc[-1])
    levels = f"{lbm.resolutions[0]:g}-{lbm.resolutions[-1]:g}"
    return (sentence + f" The LBM on the same spheres, whole ({levels} voxels per d_p), has the limit "
            f"{lbm.extrapolated:.4g} m^2 (p {lbm.order:.2f}; its finest {lbm.finest:.4g}, band {100 * lbm.band:.1f} %): "
            f"the finest SPH ({sph['resolution'].iloc[-1]:g} across) is {k_sph / lbm.finest:.3f} x the LBM's finest "
            f"and {k_sph / lbm.extrapolated:.3f} x its limit, the finest FEM {k_fem / lbm.finest:.3f} x and "
            f"{k_fem / lbm.extrapolated:.3f} x.")


def _bed_sweep_sentence(table: pd.DataFrame) -> str:
    """SPH against FEM on the same packing for each swept bed where both ran, from the table."""
    rows = finest_bed_runs(table)
    if rows.empty:
        return ""
    sph, fem = rows[rows["backend"] == "sph"], rows[rows["backend"] == "fem"]
    keys = ["param_diameter_ratio", "param_length_in_particle_diameters", "param_packing_seed"]
    both = sph.merge(fem, on=keys, suffixes=("_sph", "_fem"))
    if both.empty:
        return ""
    parts = []
    for _, row in both.sort_values("param_diameter_ratio").iterrows():
        span = row.get("d_p_over_h_sph", float("nan"))
        span_text = f", d_p = {span:.1f} h" if np.isfinite(span) else ""
        parts.append(f"D/dp = {row['param_diameter_ratio']:g}: {row['permeability_sph'] / row['permeability_fem']:.2f} x"
                     f"{span_text}")
    return " SPH k over the FEM's on the same packing, beds " + "; ".join(parts) + "."


def _bed_verdict_sentence(table: pd.DataFrame) -> str:
    """The correlations that hold and fail within the LBM's band, beside the seed's finding, from the table."""
    verdicts = bed_correlations_against_lbm(table)
    if verdicts is None:
        return " This campaign has no LBM resolution study of the seed beds to judge the correlations with."
    by_verdict = verdicts.groupby(verdicts["verdict"].where(verdicts["verdict"].isin(["holds", "fails"]), "some"))

    def names(kind: str) -> str:
        if kind not in by_verdict.groups:
            return "none"
        block = by_verdict.get_group(kind)
        if kind == "some":
            return ", ".join(f"{row['correlation']} ({row['verdict']}; outside at D/dp = {row['outside at D/dp']})"
                             for _, row in block.iterrows())
        return ", ".join(block["correlation"])

    seed = SEED_CORRELATION_DIFFERENCES
    seed_text = "; ".join(f"{name} median {median} %" for name, (_, median) in seed.items())
    return (f" In this campaign ({int(verdicts['beds'].max())} beds judged): within the band at every bed: "
            f"{names('holds')}; at some: {names('some')}; outside at every bed: {names('fails')}. The seed, "
            f"from its SPH: {seed_text}, the others {SEED_OTHERS_MEDIAN} %.{_core_flow_sentence(table)}")


#: A bed whose axial core (0.5 d_p) carries more than this many times its share of the cross-section's
#: flow is named as having an open axial channel.  On the paper tier's LBM runs the seven beds whose
#: spheres cross the axis carried 0.1-3.5 % of their flow there, at most their area share, and D/dp = 5.8,
#: whose packing leaves the axis open by 0.22 d_p, 15.0 % through 3.0 % of the section, five times it
#: (docs/2026-12-17-lbm.md, "An open axial channel at D/dp = 5.8"); two lies between.
CHANNEL_FLOW_FACTOR = 2.0


def _core_flow_sentence(table: pd.DataFrame) -> str:
    """The share of each seed bed's flow within 0.5 d_p of the axis, finest LBM run, from its radial profile,
    naming the beds with an open axial channel (CHANNEL_FLOW_FACTOR)."""
    from validation.claims import select_runs
    from validation.study.instances import paper_beds

    parts, channels = [], []
    for bed in paper_beds():
        runs = ok_runs(select_runs(table, bed, "lbm"))
        if "profile_velocity_ratio" not in runs:
            continue
        runs = runs[runs["profile_velocity_ratio"].notna()].sort_values("resolution")
        if runs.empty:
            continue
        finest = runs.iloc[-1]
        share = axial_core_flow_fraction(finest["profile_velocity_wall_distance_dp"],
                                                 finest["profile_velocity_ratio"], bed.diameter_ratio)
        area = (1.0 / bed.diameter_ratio) ** 2  # (0.5 d_p / (D / 2))^2
        parts.append(f"{bed.diameter_ratio:g}: {100 * share:.1f} % ({100 * area:.1f} %)")
        if share > CHANNEL_FLOW_FACTOR * area:
            channels.append(f"{bed.diameter_ratio:g}")
    if not parts:
        return ""
    flagged = ""
    if channels:
        flagged = (f" More than {CHANNEL_FLOW_FACTOR:g} times the core's share, an open axial channel, at D/dp = "
                   f"{', '.join(channels)}: there a correlation's verdict measures this packing as much as the "
                   "correlation (the packing scatter table sets it among others of its D/dp).")
    return (" The share of the flow within 0.5 d_p of the axis (reports.axial_core_flow_fraction, finest "
            "LBM run; the core's share of the cross-section in brackets), by D/dp: " + ", ".join(parts) + "."
            + flagged)


def _packing_scatter_sentence(table: pd.DataFrame) -> str:
    """The packings' scatter, the case packings' place in it and each correlation's k over the packings'
    mean limit, for the slices and then for the long beds, from the table (reports.packing_ensembles)."""
    from validation.study.instances import paper_beds

    ensembles = packing_ensembles(table)
    slices = set(paper_beds())
    return (_ensemble_sentence([e for e in ensembles if e["bed"] in slices], "In this campaign")
            + _ensemble_sentence([e for e in ensembles if e["bed"] not in slices], "On the long beds"))


def _ensemble_sentence(ensembles: list, opening: str) -> str:
    from validation.beds.correlations import WALL_CORRELATIONS

    reichelt = [(e["bed"], packing_scatter_numbers(e, "Reichelt"), e["limits"]) for e in ensembles]
    reichelt = [(bed, numbers, limits) for bed, numbers, limits in reichelt if numbers is not None]
    if not reichelt:
        return ""
    scatter = [100 * numbers["scatter"] for _, numbers, _ in reichelt]
    far = [f"{bed.diameter_ratio:g}" for bed, numbers, _ in reichelt if abs(numbers["case_distance"]) > 1.0]
    lengths = sorted({f"{bed.length_in_particle_diameters:g}" for bed, _, _ in reichelt})
    unscaled = sum(limits == "two levels" for _, _, limits in reichelt)
    parts = []
    for name in ("Ergun", *WALL_CORRELATIONS):
        means = [n["limit_ratio"] for n in (packing_scatter_numbers(e, name) for e in ensembles) if n is not None]
        if means:
            parts.append(f"{name} {min(means):.3f}-{max(means):.3f}")
    far_text = (f"more than one standard deviation from the mean at D/dp = {', '.join(far)}" if far else
                "within one standard deviation of the mean at every D/dp")
    limits_text = (f"; the limits of {unscaled} of them are two-level values alone, which ran up to 6 % high on the "
                   "slices where the order is below 2 (docs/2026-12-21-packing-scatter.md)" if unscaled else "")
    return (f" {opening} ({len(reichelt)} D/dp, {' and '.join(lengths)} d_p long{limits_text}): the packings scatter by "
            f"{min(scatter):.1f}-{max(scatter):.1f} % (one standard deviation of k / k_Reichelt), and the case packing "
            f"lies {far_text}. Each correlation's k over the packings' mean limit, its range over the D/dp: "
            + "; ".join(parts) + ".")


#: The captions that quote numbers, computed from the campaign table they describe.
BED_COMPUTED_CAPTIONS = {
    BED_PERMEABILITY_TITLE: lambda table: f"{BED_CAPTIONS[BED_PERMEABILITY_TITLE]} {_bed_study_sentence(table)}"
                                          f"{_bed_sweep_sentence(table)}",
    BED_STUDY_TITLE: lambda table: f"{BED_CAPTIONS[BED_STUDY_TITLE]} {_bed_study_sentence(table)}",
    BED_LBM_VERDICT_TITLE: lambda table: f"{BED_CAPTIONS[BED_LBM_VERDICT_TITLE]}{_bed_verdict_sentence(table)}",
    BED_PACKING_SCATTER_TITLE: lambda table: f"{BED_CAPTIONS[BED_PACKING_SCATTER_TITLE]}{_packing_scatter_sentence(table)}",
}
