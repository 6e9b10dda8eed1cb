"""Tables of the packed beds, from the tidy campaign table: the seed's correlation statistics
redone per backend, the resolution studies per bed, the backends against each other on a shared
packing, and the packing's scatter.

Each function takes the table and returns a :class:`pandas.DataFrame` (one row per bed or per
correlation, the columns named with their units), or ``None`` with nothing to tabulate; the report
(:mod:`reports.build`) renders them and :mod:`reports.bed_figures` draws from the same selections.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np
import pandas as pd

from reports.figures import ok_runs, resolved_mask
from validation.convergence import richardson_extrapolate
from validation.study.claims.lbm_study import realised_resolutions

__all__ = [
    "PACKING_ENSEMBLE_ORDER",
    "PACKING_SCATTER_MIN_PACKINGS",
    "SEED_CORRELATION_DIFFERENCES",
    "SEED_OTHERS_MEDIAN",
    "axial_core_flow_fraction",
    "bed_backends_on_shared_packings",
    "bed_correlation_ranking",
    "bed_correlation_table",
    "bed_correlations_against_lbm",
    "bed_packing_scatter",
    "bed_study_convergence",
    "bed_study_lbm",
    "bed_study_runs",
    "bed_sweep_convergence",
    "correlation_columns",
    "finest_bed_runs",
    "lbm_bed_convergence",
    "packing_ensembles",
    "packing_scatter_numbers",
    "pore_smoothing_lengths",
]


#: The seed's average and median relative differences |k_corr - k_SPH| / k_SPH [%] (its
#: Figure 7 discussion): Reichelt 50 / 26, Foumeny 87 / 91; "the remaining models ... 160 %
#: to 344 % median differences" (no per-model numbers given).
SEED_CORRELATION_DIFFERENCES = {
    "Reichelt": ("50", "26"),
    "Foumeny": ("87", "91"),
}
#: The seed's range of the remaining models' median differences [%].
SEED_OTHERS_MEDIAN = "160-344"
_SEED_OTHERS = ("-", f"{SEED_OTHERS_MEDIAN} (range of the others)")


def finest_bed_runs(table: pd.DataFrame) -> pd.DataFrame:
    """Successful packed-bed runs with a permeability, the finest resolution per D/dp and velocity."""
    ok = ok_runs(table)
    if ok.empty or "permeability" not in ok or "param_diameter_ratio" not in ok:
        return ok.iloc[0:0]
    rows = ok[(ok["case"] == "packed-bed") & ok["permeability"].notna()]
    if rows.empty:
        return rows
    rows = rows.sort_values("resolution")
    # the length is part of the packing (validation.study.instances.BED_STUDY): another bed
    keys = ["backend", "param_diameter_ratio", "param_superficial_velocity", "param_packing_seed",
            "param_length_in_particle_diameters"]
    keys = [k for k in keys if k in rows]
    return rows.groupby(keys, dropna=False).tail(1).sort_values("param_diameter_ratio")


def correlation_columns(rows: pd.DataFrame) -> dict[str, str]:
    """Wall correlation name -> its column in the bed records (those present)."""
    from validation.beds.correlations import WALL_CORRELATIONS, correlation_column

    return {name: correlation_column(name) for name in WALL_CORRELATIONS if correlation_column(name) in rows}


def bed_correlation_table(table: pd.DataFrame) -> pd.DataFrame | None:
    """Average and median |k_corr - k| / k [%] per correlation over the beds, beside the seed's.

    One block of rows per backend (``against``: the permeability the correlations are
    compared with, SPH first; per backend and bed length where the beds have more than one
    length), the finest run per bed; Ergun (at each packing's porosity)
    is a row of each. The resolution-study bed (validation.study.instances.BED_STUDY) is left
    out: it is another packing at the sweep's smallest D/dp, drawn in its own figure, and
    would count D/dp = 5.2 twice. None without bed runs.
    """
    from validation.claims import select_runs
    from validation.study.instances import BED_STUDY

    rows = finest_bed_runs(table)
    if rows.empty:
        return None
    study = pd.concat([select_runs(rows, BED_STUDY, backend) for backend in rows["backend"].unique()])
    rows = rows.drop(index=study.index)
    if rows.empty:
        return None
    records = []
    # beds of another length are other packings (the seed's 2.2 d_p slices pack differently from
    # long beds: docs/2026-12-17-lbm.md, "The bed length"): a block of their own
    lengths = (rows["param_length_in_particle_diameters"] if "param_length_in_particle_diameters" in rows
               else pd.Series(np.nan, index=rows.index))
    several = lengths.nunique(dropna=False) > 1
    blocks = sorted(rows.groupby([rows["backend"], lengths], dropna=False).groups.items(),
                    key=lambda item: (item[0][0] != "sph", item[0][0], item[0][1]))
    for (name, length), index in blocks:
        runs = rows.loc[index]
        backend = f"{name}, {length:g} d_p" if several else name
        k = runs["permeability"].to_numpy(float)
        low, high = runs["param_diameter_ratio"].min(), runs["param_diameter_ratio"].max()
        ratios = f"{low:g}" if low == high else f"{low:g}-{high:g}"
        columns = dict(correlation_columns(runs))
        if "ergun_permeability" in runs:
            columns = {"Ergun": "ergun_permeability", **columns}
        for name, column in columns.items():
            value = runs[column].to_numpy(float)
            diff = 100.0 * np.abs(value - k) / k
            diff = diff[np.isfinite(diff)]
            seed_avg, seed_median = SEED_CORRELATION_DIFFERENCES.get(name, _SEED_OTHERS if name != "Ergun"
                                                                     else ("-", "-"))
            records.append({"against": backend, "correlation": name, "beds": int(diff.size),
                            "resolved beds": int(resolved_mask(runs).sum()),
                            "D/dp": ratios,
                            # one decimal: the seed's columns are whole per cent
                            "average difference [%]": round(float(diff.mean()), 1) if diff.size else float("nan"),
                            "median difference [%]": round(float(np.median(diff)), 1) if diff.size else float("nan"),
                            "seed average [%]": seed_avg, "seed median [%]": seed_median})
    return pd.DataFrame(records)


def _named_median(row) -> str:
    return f"{row['correlation']} ({row['median difference [%]']:g} %)"


def bed_correlation_ranking(differences: pd.DataFrame) -> pd.DataFrame | None:
    """Which correlations hold for the beds, per backend: the two closest by median difference.

    ``differences`` is :func:`bed_correlation_table`'s table.  One row per backend: the
    beds and how many of them are resolved, the closest and the second closest correlation
    with their median |k_corr - k| / k [%], Ergun's, and whether the closest is the seed's
    (Reichelt, median 26 %, the smallest of the seed's statistics).  None for an empty table.

    >>> table = pd.DataFrame({"against": ["lbm"] * 3, "correlation": ["Ergun", "Reichelt", "Cheng"],
    ...                       "beds": [8] * 3, "resolved beds": [8] * 3,
    ...                       "median difference [%]": [22.0, 6.5, 9.0]})
    >>> row = bed_correlation_ranking(table).iloc[0]
    >>> row["closest"], row["second"], row["closest is the seed's"]
    ('Reichelt (6.5 %)', 'Cheng (9 %)', 'yes')
    """
    if differences is None or differences.empty:
        return None
    seed_best = min(SEED_CORRELATION_DIFFERENCES, key=lambda name: float(SEED_CORRELATION_DIFFERENCES[name][1]))
    records = []
    for backend, block in differences.groupby("against", sort=False):
        ranked = block[block["correlation"] != "Ergun"].sort_values("median difference [%]")
        if ranked.empty:
            continue
        ergun = block[block["correlation"] == "Ergun"]["median difference [%]"]
        records.append({
            "backend": backend, "beds": int(block["beds"].max()), "resolved beds": int(block["resolved beds"].max()),
            "closest": _named_median(ranked.iloc[0]),
            "second": _named_median(ranked.iloc[1]) if len(ranked) > 1 else "-",
            "Ergun median [%]": float(ergun.iloc[0]) if not ergun.empty else float("nan"),
            "closest is the seed's": "yes" if ranked.iloc[0]["correlation"] == seed_best else "no",
        })
    return pd.DataFrame(records) if records else None


def lbm_bed_convergence(table: pd.DataFrame) -> pd.DataFrame | None:
    """The LBM's resolution study per seed bed: its levels, k, and the uncertainty of the finest.

    One row per seed bed (validation.study.instances.paper_beds) with three LBM runs or more:
    the voxels per d_p the lattice realised, k at each, and
    :func:`validation.study.claims.lbm_study.lbm_resolution_study` (four or more runs: Eca & Hoekstra's
    least squares; three: the fine-grid GCI): the fitted order, the extrapolated k, the band
    around the finest run, and the finest over the extrapolated value.  None without such beds.

    >>> from validation.study.instances import paper_beds
    >>> rows = [{"case": "packed-bed", "backend": "lbm", "resolution": n, "status": "ok",
    ...          "permeability": 1e-12 * (1 + 10 / n**2),
    ...          **{f"param_{k}": v for k, v in paper_beds()[0].parameters().items()}} for n in (8, 12, 16, 24)]
    >>> row = lbm_bed_convergence(pd.DataFrame(rows)).iloc[0]
    >>> row["method"], round(float(row["order"]), 6), round(float(row["extrapolated [m^2]"]) * 1e12, 9)
    ('least squares', 2.0, 1.0)
    """
    from validation.study.claims.lbm_study import lbm_resolution_study
    from validation.study.instances import paper_beds

    records = []
    for bed in paper_beds():
        rows, study = lbm_resolution_study(table, bed, "permeability")
        if study is None:
            continue
        ok = ok_runs(rows)
        ok = ok[ok["permeability"].notna()].sort_values("resolution")
        realised = realised_resolutions(ok)
        extrapolated = study.extrapolated if study.extrapolated is not None else float("nan")
        records.append({
            "D/dp": bed.diameter_ratio,
            "voxels per d_p": " / ".join(f"{n:.4g}" for n in realised),
            "k [1e-12 m^2]": " / ".join(f"{k * 1e12:.5g}" for k in study.values),
            "method": study.method,
            "order": study.order if study.order is not None else float("nan"),
            "extrapolated [m^2]": extrapolated,
            "band [%]": 100.0 * study.band if study.band is not None else float("nan"),
            "finest / extrapolated": study.finest / extrapolated,
        })
    return pd.DataFrame(records) if records else None


def bed_correlations_against_lbm(table: pd.DataFrame) -> pd.DataFrame | None:
    """Which correlations hold for the seed beds within the LBM's own uncertainty.

    Per seed bed (validation.study.instances.paper_beds, the case packings) whose LBM
    resolution study gives a band (:func:`validation.study.claims.lbm_study.lbm_resolution_study`:
    four or more levels, Eca & Hoekstra's least squares; three, the fine-grid GCI), each
    correlation's k (Ergun and ``WALL_CORRELATIONS``, at the packing's porosity, from the
    finest run's record) is inside when :math:`|k_{corr} / k_{LBM} - 1|` is at most that
    band around the finest LBM k.  One row per correlation: the beds judged, how many are
    inside, the D/dp of those outside, the range of k_corr / k_LBM, and the verdict:
    "holds" (inside at every bed), "fails" (outside at every bed) or "n of N".  A correlation inside at every bed is not
    told apart from the others inside by these runs; one outside at every bed is ruled out
    by more than the LBM's uncertainty.  None without such beds.

    >>> from validation.study.instances import paper_beds
    >>> bed = paper_beds()[0]
    >>> rows = [{"case": "packed-bed", "backend": "lbm", "resolution": n, "status": "ok",
    ...          "permeability": 1e-12 * (1 + 10 / n**2), "ergun_permeability": 1.3e-12, "k_reichelt": 1.01e-12,
    ...          **{f"param_{k}": v for k, v in bed.parameters().items()}} for n in (8, 12, 16, 24)]
    >>> verdicts = bed_correlations_against_lbm(pd.DataFrame(rows)).set_index("correlation")["verdict"]
    >>> verdicts["Ergun"], verdicts["Reichelt"]
    ('fails', 'holds')
    """
    from validation.study.claims.lbm_study import lbm_resolution_study
    from validation.study.instances import paper_beds

    judged: dict[str, list[tuple[float, float, bool]]] = {}
    for bed in paper_beds():
        rows, study = lbm_resolution_study(table, bed, "permeability")
        if study is None or study.band is None:
            continue
        ok = ok_runs(rows)
        finest = ok[ok["permeability"].notna()].sort_values("resolution").iloc[-1]
        columns = {"Ergun": "ergun_permeability", **correlation_columns(ok)}
        for name, column in columns.items():
            value = float(finest.get(column, float("nan")))
            if np.isfinite(value):
                ratio = value / study.finest
                judged.setdefault(name, []).append((bed.diameter_ratio, ratio, abs(ratio - 1.0) <= study.band))
    if not judged:
        return None
    records = []
    for name, results in judged.items():
        ratios = np.array([ratio for _, ratio, _ in results])
        outside = [f"{ratio:g}" for ratio, _, within in results if not within]
        inside = len(results) - len(outside)
        verdict = "holds" if not outside else "fails" if inside == 0 else f"{inside} of {len(results)}"
        records.append({"correlation": name, "beds": len(results), "inside the LBM band": inside,
                        "outside at D/dp": ", ".join(outside) if 0 < len(outside) < len(results) else
                        ("all" if outside else "-"),
                        "k_corr / k_LBM": f"{ratios.min():.3f}-{ratios.max():.3f}", "verdict": verdict})
    return pd.DataFrame(records)


def bed_backends_on_shared_packings(table: pd.DataFrame) -> pd.DataFrame | None:
    """The FEM and the resolved SPH against the LBM's band, on each packing all of them ran.

    One row per bed (the seed beds and the resolution study's, validation.study.instances)
    with an LBM study of four levels or more (:func:`validation.study.claims.lbm_study.lbm_resolution_study`)
    and an FEM run or a resolved SPH run of the same case.  The LBM's finest k and its band
    (the exact k lies within finest x (1 +- band)), its limit, and over the finest: the finest
    FEM, the FEM without its shrink (over 1 + FEM_SHRINK_EFFECT) and the finest resolved SPH.
    "inside" where the ratio's distance from 1 is at most the sizes of the errors added: the
    LBM's band plus FEM_MESH_ERROR (the unshrunk FEM), or plus SPH_BED_STATED_ACCURACY (the
    SPH).  None without such packings.

    >>> from validation.study.instances import BED_STUDY
    >>> params = {f"param_{k}": v for k, v in BED_STUDY.parameters().items()}
    >>> rows = [{"case": "packed-bed", "backend": "lbm", "resolution": n, "status": "ok",
    ...          "permeability": 1e-12 * (1 + 3 / n**2), **params} for n in (12, 16, 24, 32)]
    >>> rows.append({"case": "packed-bed", "backend": "fem", "resolution": 6, "status": "ok",
    ...              "permeability": 1.11e-12, **params})
    >>> row = bed_backends_on_shared_packings(pd.DataFrame(rows)).iloc[0]
    >>> row["packing"], row["FEM unshrunk / LBM"], row["FEM inside"], row["SPH / LBM"]
    ('D/dp = 5.2, 3.25 d_p, seed 0', '0.997', 'yes', '')
    """
    from validation.claims import finest_ok, select_runs
    from validation.study.claims.lbm_study import lbm_resolution_study
    from validation.study.instances import (
        BED_STUDY,
        FEM_MESH_ERROR,
        FEM_SHRINK_EFFECT,
        SPH_BED_STATED_ACCURACY,
        paper_beds,
    )

    records = []
    for bed in (*paper_beds(), BED_STUDY):
        _, study = lbm_resolution_study(table, bed, "permeability", minimum=4)
        if study is None or study.band is None:
            continue
        _, fem = finest_ok(table, bed, "fem", "permeability")
        sph = ok_runs(select_runs(table, bed, "sph"))
        if "permeability" in sph:
            sph = sph[sph["permeability"].notna()]
        sph = sph[resolved_mask(sph)] if not sph.empty else sph
        if fem is None and sph.empty:
            continue
        record = {"packing": f"D/dp = {bed.diameter_ratio:g}, {bed.length_in_particle_diameters:g} d_p, "
                             f"seed {bed.packing_seed}",
                  "k_LBM finest [m^2]": study.finest, "LBM band [%]": round(100.0 * study.band, 1),
                  "k_LBM limit [m^2]": study.extrapolated if study.extrapolated is not None else float("nan"),
                  "FEM / LBM": "", "FEM unshrunk / LBM": "", "FEM inside": "", "SPH / LBM": "", "SPH inside": ""}
        if fem is not None:
            ratio = float(fem["permeability"]) / study.finest
            unshrunk = ratio / (1.0 + FEM_SHRINK_EFFECT)
            record.update({"FEM / LBM": f"{ratio:.3f} ({fem['resolution']:g} per d_p)",
                           "FEM unshrunk / LBM": f"{unshrunk:.3f}",
                           "FEM inside": "yes" if abs(unshrunk - 1.0) <= study.band + FEM_MESH_ERROR else "no"})
        if not sph.empty:
            finest = sph.sort_values("resolution").iloc[-1]
            ratio = float(finest["permeability"]) / study.finest
            record.update({"SPH / LBM": f"{ratio:.3f} ({finest['resolution']:g} across)",
                           "SPH inside": "yes" if abs(ratio - 1.0) <= study.band + SPH_BED_STATED_ACCURACY else "no"})
        records.append(record)
    return pd.DataFrame(records) if records else None


def pore_smoothing_lengths(porosity: float, particle_diameter_over_h: float) -> float:
    """The pores of a bed in SPH smoothing lengths: x = eps / (1 - eps) d_p / h.

    (2/3) eps / (1 - eps) d_p is a bed's hydraulic diameter (Bird, Stewart & Lightfoot,
    the length behind the Ergun equation), so x is 3/2 of it over h. The seed's packings get
    denser as D/dp grows, so at a fixed d_p / h their pores hold fewer h: at d_p = 15.4 h
    the SPH's excess over the LBM's limit on five seed beds falls with x (+26 to +14 %),
    where it spreads over 12 points against d_p / h; at 21.5-25 h the excesses (-1.4 to
    +6.3 %) are of the size of the LBM limits' bands and x does not order them
    (docs/2026-12-17-sph-bed-sweep.md, "What sets the excess" and after). NaN where either
    input is.

    >>> round(pore_smoothing_lengths(0.3762, 25.0), 2)  # the 11.6 case packing at 290 across
    15.08
    """
    if not (0.0 < porosity < 1.0) or not math.isfinite(particle_diameter_over_h):
        return float("nan")
    return porosity / (1.0 - porosity) * particle_diameter_over_h


def bed_sweep_convergence(table: pd.DataFrame) -> pd.DataFrame | None:
    """The SPH sweep's three finest levels per seed bed, against the LBM's finest on the same packing.

    One row per seed bed (validation.study.instances.paper_beds) with three or more SPH
    runs: their resolutions and k, Celik et al.'s study of the three finest
    (:func:`validation.convergence.convergence_study`: convergence type, observed order,
    Richardson value, fine-grid GCI), the finest run's pores in smoothing lengths,
    :func:`pore_smoothing_lengths`, and, where the LBM ran the bed, its finest k with the
    ratios of the finest SPH run and of the Richardson value to it.  None without such beds.

    >>> from validation.study.instances import paper_beds
    >>> rows = [{"case": "packed-bed", "backend": "sph", "resolution": n, "status": "ok",
    ...          "permeability": 1e-12 * (1 + 400 / n**2),
    ...          **{f"param_{k}": v for k, v in paper_beds()[0].parameters().items()}} for n in (40, 60, 90)]
    >>> row = bed_sweep_convergence(pd.DataFrame(rows)).iloc[0]
    >>> row["convergence"], round(float(row["order"]), 6), round(float(row["Richardson [m^2]"]) * 1e12, 9)
    ('monotonic', 2.0, 1.0)
    """
    from validation.claims import select_runs
    from validation.convergence import convergence_study, spacing_from_counts
    from validation.study.instances import paper_beds

    records = []
    for bed in paper_beds():
        runs = ok_runs(select_runs(table, bed, "sph"))
        if "permeability" not in runs:
            continue
        runs = runs[runs["permeability"].notna()].tail(3)
        if len(runs) < 3:
            continue
        n = runs["resolution"].to_numpy(float)
        k = runs["permeability"].to_numpy(float)
        finest = runs.iloc[-1]
        record = {"D/dp": bed.diameter_ratio, "SPH across": " / ".join(f"{v:g}" for v in n),
                  "k_SPH finest [m^2]": k[-1],
                  "x finest": pore_smoothing_lengths(float(finest.get("porosity", float("nan"))),
                                                     float(finest.get("d_p_over_h", float("nan"))))}
        try:
            study = convergence_study(spacing_from_counts(n, 1), k)
        except ValueError as error:
            record.update({"convergence": f"no study: {error}", "order": float("nan"),
                           "Richardson [m^2]": float("nan"), "GCI fine [%]": float("nan")})
        else:
            record.update({"convergence": study.convergence_type, "order": study.observed_order,
                           "Richardson [m^2]": study.extrapolated, "GCI fine [%]": 100.0 * study.gci_fine})
        lbm = ok_runs(select_runs(table, bed, "lbm"))
        k_lbm = (float(lbm["permeability"].dropna().iloc[-1]) if "permeability" in lbm and lbm["permeability"].notna().any()
                 else float("nan"))
        record.update({"k_LBM finest [m^2]": k_lbm, "SPH finest / LBM": k[-1] / k_lbm,
                       "Richardson / LBM": record["Richardson [m^2]"] / k_lbm})
        records.append(record)
    return pd.DataFrame(records) if records else None


#: The order at which each packing of the ensemble is extrapolated from its two levels
#: (:func:`bed_packing_scatter`): the case packings' four-level fits give 1.6-2.1
#: (docs/2026-12-17-lbm.md, "The paper tier's beds with Bouzidi walls").
PACKING_ENSEMBLE_ORDER = 2.0


#: Fewest packings of a D/dp for its row in :func:`bed_packing_scatter` (a standard deviation of
#: two says little).
PACKING_SCATTER_MIN_PACKINGS = 3


def _packing_ensemble_rows(table: pd.DataFrame, bed) -> pd.DataFrame:
    """Per packing of ``bed``'s ensemble (seed 0 and PACKING_ENSEMBLE_SEEDS) with LBM runs at both
    LBM_PACKING_ENSEMBLE_RESOLUTIONS: seed, porosity, realised voxels per d_p, k at each level, the
    two-level Richardson value, and the finer run's correlation columns."""
    from validation.claims import select_runs
    from validation.study.instances import LBM_PACKING_ENSEMBLE_RESOLUTIONS, PACKING_ENSEMBLE_SEEDS

    coarse_n, fine_n = LBM_PACKING_ENSEMBLE_RESOLUTIONS
    records = []
    for seed in (bed.packing_seed, *PACKING_ENSEMBLE_SEEDS):
        ok = ok_runs(select_runs(table, dataclasses.replace(bed, packing_seed=seed), "lbm"))
        if ok.empty or "permeability" not in ok:
            continue
        ok = ok[ok["permeability"].notna()]
        levels = {n: ok[np.isclose(ok["resolution"].astype(float), n)] for n in (coarse_n, fine_n)}
        if any(rows.empty for rows in levels.values()):
            continue
        coarse, fine = levels[coarse_n].iloc[-1], levels[fine_n].iloc[-1]
        n_c, n_f = (float(realised_resolutions(levels[n].iloc[-1:])[0]) for n in (coarse_n, fine_n))
        k_c, k_f = float(coarse["permeability"]), float(fine["permeability"])
        record = {"seed": seed, "porosity": float(fine.get("porosity", float("nan"))), "n_coarse": n_c, "n_fine": n_f,
                  "k_coarse": k_c, "k_fine": k_f,
                  "richardson": richardson_extrapolate([1.0 / n_c, 1.0 / n_f], [k_c, k_f], PACKING_ENSEMBLE_ORDER),
                  "Ergun": float(fine.get("ergun_permeability", float("nan")))}
        record.update({name: float(fine[column]) for name, column in correlation_columns(ok).items()})
        records.append(record)
    return pd.DataFrame(records)


def bed_packing_scatter(table: pd.DataFrame, correlation: str = "Reichelt") -> pd.DataFrame | None:
    """How far one packing stands from others of the same D/dp, by the LBM, against a correlation.

    Per seed bed (validation.study.instances.paper_beds, then the long beds of long_beds) with
    LBM runs at both LBM_PACKING_ENSEMBLE_RESOLUTIONS on at least PACKING_SCATTER_MIN_PACKINGS of its packings
    (the case packing, seed 0, and PACKING_ENSEMBLE_SEEDS): k / k_corr at the finer level for
    the case packing and over the packings (mean, sample standard deviation, and the case
    packing's distance from the mean in standard deviations); then k_corr over the LBM's limit.
    Each packing's limit is its two-level Richardson value
    (:func:`validation.convergence.richardson_extrapolate`, p = PACKING_ENSEMBLE_ORDER) times
    the case packing's ratio of its own least-squares limit (four levels or more,
    :func:`validation.study.claims.lbm_study.lbm_resolution_study`) to its two-level value, so that the
    case packing keeps its full study and the others share its correction; without such a
    study the two-level values stand alone.  The mean of k_corr / k over the packings is
    given with its standard error, sd / sqrt(n).  ``correlation``: "Ergun" or a name of
    ``WALL_CORRELATIONS``.  None without such beds.

    >>> from validation.study.instances import paper_beds
    >>> bed = paper_beds()[0]
    >>> rows = [{"case": "packed-bed", "backend": "lbm", "resolution": n, "status": "ok", "porosity": 0.42,
    ...          "permeability": 1e-12 * m * (1 + 10 / n**2), "ergun_permeability": 1.3e-12, "k_reichelt": 1e-12,
    ...          **{f"param_{k}": v for k, v in dataclasses.replace(bed, packing_seed=seed).parameters().items()}}
    ...         for seed, m in ((0, 1.0), (1, 1.1), (2, 0.9)) for n in (8, 12)]
    >>> row = bed_packing_scatter(pd.DataFrame(rows)).iloc[0]
    >>> int(row["packings"]), row["k / k_corr at 12, mean"], row["scatter (sd)"]
    (3, '1.069', '10.0 %')
    >>> row["k_corr / k limit, mean"]
    '1.007 +- 0.058'
    """
    from validation.study.instances import LBM_PACKING_ENSEMBLE_RESOLUTIONS

    fine_n = LBM_PACKING_ENSEMBLE_RESOLUTIONS[-1]
    def text(value, form):
        return "-" if not np.isfinite(value) else format(value, form)

    records = []
    for ensemble in packing_ensembles(table):
        numbers = packing_scatter_numbers(ensemble, correlation)
        if numbers is None:
            continue
        packings = ensemble["packings"]
        records.append({
            "D/dp": f"{ensemble['bed'].diameter_ratio:g}",
            "length [d_p]": f"{ensemble['bed'].length_in_particle_diameters:g}", "packings": len(packings),
            "porosity": f"{packings['porosity'].min():.4f}-{packings['porosity'].max():.4f}",
            f"k / k_corr at {fine_n:g}, case packing": text(numbers["case"], ".3f"),
            f"k / k_corr at {fine_n:g}, mean": f"{numbers['mean']:.3f}",
            "scatter (sd)": f"{100 * numbers['scatter']:.1f} %",
            "case packing from the mean": text(numbers["case_distance"], "+.2f") + (" sd" if np.isfinite(
                numbers["case_distance"]) else ""),
            "k_corr / k limit, case packing": text(numbers["case_limit_ratio"], ".3f"),
            "k_corr / k limit, mean": f"{numbers['limit_ratio']:.3f} +- {numbers['limit_ratio_error']:.3f}",
            "limits": ensemble["limits"]})
    return pd.DataFrame(records) if records else None


def packing_ensembles(table: pd.DataFrame) -> list[dict[str, Any]]:
    """Per seed bed, the slices (paper_beds) then the long beds (long_beds), with at least
    PACKING_SCATTER_MIN_PACKINGS packings run at both ensemble levels:
    ``bed``, ``packings`` (one row per packing: seed, porosity, k at both levels, the two-level value,
    ``limit`` [m^2] and the correlations' k) and ``limits`` (how the limits were found), as
    :func:`bed_packing_scatter` describes."""
    from validation.study.claims.lbm_study import lbm_resolution_study
    from validation.study.instances import long_beds, paper_beds

    ensembles = []
    for bed in (*paper_beds(), *long_beds()):
        packings = _packing_ensemble_rows(table, bed)
        if len(packings) < PACKING_SCATTER_MIN_PACKINGS:
            continue
        case = packings[packings["seed"] == bed.packing_seed]
        scale, how = 1.0, "two levels"
        _, study = lbm_resolution_study(table, bed, "permeability", minimum=4)
        if not case.empty and study is not None and study.method == "least squares":
            scale = study.extrapolated / float(case["richardson"].iloc[0])
            how = f"scaled by {scale:.3f}"
        ensembles.append({"bed": bed, "packings": packings.assign(limit=packings["richardson"] * scale),
                          "limits": how})
    return ensembles


def packing_scatter_numbers(ensemble: dict[str, Any], correlation: str) -> dict[str, float] | None:
    """One ensemble of :func:`packing_ensembles` against ``correlation``: k / k_corr at the finer level
    (``mean``, relative sample sd ``scatter``, the case packing's ``case`` and its ``case_distance`` in
    sd; NaN without the case packing), k_corr over the limit (``case_limit_ratio``, the mean
    ``limit_ratio`` and its standard error ``limit_ratio_error``). None if no packing has the
    correlation."""
    packings = ensemble["packings"]
    if correlation not in packings:
        return None
    at_fine = packings["k_fine"] / packings[correlation]
    limit_ratio = packings[correlation] / packings["limit"]
    mean, sd = float(at_fine.mean()), float(at_fine.std(ddof=1))
    numbers = {"mean": mean, "scatter": sd / mean, "case": float("nan"), "case_distance": float("nan"),
               "case_limit_ratio": float("nan"), "limit_ratio": float(limit_ratio.mean()),
               "limit_ratio_error": float(limit_ratio.std(ddof=1) / np.sqrt(len(packings)))}
    case = packings.index[packings["seed"] == ensemble["bed"].packing_seed]
    if len(case):
        numbers["case"] = float(at_fine[case[0]])
        numbers["case_distance"] = (numbers["case"] - mean) / sd if sd > 0 else float("nan")
        numbers["case_limit_ratio"] = float(limit_ratio[case[0]])
    return numbers


def bed_study_runs(table: pd.DataFrame) -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame]:
    """(SPH, FEM, LBM) successful runs of the bed resolution study (validation.study.instances.BED_STUDY),
    sorted by resolution; empty frames where there are none."""
    from validation.claims import select_runs
    from validation.study.instances import BED_STUDY

    runs = []
    for backend in ("sph", "fem", "lbm"):
        rows = select_runs(table, BED_STUDY, backend)
        if not rows.empty:
            rows = rows[(rows["status"] == "ok") & rows["permeability"].notna()] if "permeability" in rows \
                else rows.iloc[0:0]
        runs.append(rows)
    return runs[0], runs[1], runs[2]


def bed_study_lbm(table: pd.DataFrame):
    """The LBM's resolution study of the study bed's 75 spheres, whole
    (:func:`validation.study.claims.lbm_study.lbm_resolution_study` with four or more levels: Eca &
    Hoekstra's least squares); None with fewer levels or without an error estimate."""
    from validation.study.claims.lbm_study import lbm_resolution_study
    from validation.study.instances import BED_STUDY

    _, study = lbm_resolution_study(table, BED_STUDY, "permeability", minimum=4)
    return None if study is None or study.band is None else study


def bed_study_convergence(table: pd.DataFrame):
    """Celik et al.'s study (validation.convergence.convergence_study) of the SPH permeability of
    the bed resolution study, against the FEM's finest value on the same packing; None with
    fewer than three SPH resolutions or no FEM run."""
    from validation.convergence import convergence_study, spacing_from_counts

    sph, fem, _ = bed_study_runs(table)
    if len(sph) < 3 or fem.empty:
        return None
    return convergence_study(spacing_from_counts(sph["resolution"].to_numpy(float), 1),
                             sph["permeability"].to_numpy(float), float(fem["permeability"].iloc[-1]))


def axial_core_flow_fraction(wall_distance_dp, superficial_ratio, diameter_ratio: float,
                             core_radius_dp: float = 0.5) -> float:
    r"""Fraction of a bed's flow that passes within ``core_radius_dp`` d_p of the tube's axis.

    From a radial profile of the local superficial velocity over U (the records'
    ``profile_velocity_ratio`` on the annuli of :func:`validation.beds.profiles.radial_bins`,
    whose centres ``wall_distance_dp`` are in d_p from the wall, the first annulus starting on
    it): :math:`\sum_k (u_k / U) A_k / (\pi R^2)` over the annuli inside the core, the one
    that straddles its edge by the part of its area inside (R = D / 2 in d_p).  A packing that
    leaves a channel open along the axis shows as a core share of the flow far above its
    share of the area, :math:`(r_c / R)^2`.

    >>> round(axial_core_flow_fraction([0.25, 0.75, 1.25, 1.75, 2.25, 2.75], [1.0] * 6, 6.0), 6)  # plug flow
    0.027778
    """
    centres = np.asarray(wall_distance_dp, dtype=float)
    ratio = np.asarray(superficial_ratio, dtype=float)
    radius = 0.5 * float(diameter_ratio)
    edges = np.zeros(centres.size + 1)
    for k, centre in enumerate(centres):  # annuli abut: each centre is its edges' midpoint
        edges[k + 1] = 2.0 * centre - edges[k]
    outer = radius - edges[:-1]
    inner = np.maximum(radius - edges[1:], 0.0)
    inside = np.clip(np.minimum(outer, core_radius_dp) ** 2 - inner ** 2, 0.0, None)
    return float(np.nansum(ratio * inside) / radius**2)
