"""The LBM's resolution study of one case, and the claim that judges a table inside its band.

:func:`lbm_resolution_study` reads a case's LBM levels from the campaign table and estimates
the numerical uncertainty of the finest (Eca & Hoekstra's least squares from four levels,
Celik et al.'s fine-grid GCI from three); :func:`lbm_table_claim` holds a published value to
that band. The array claims (:mod:`validation.study.claims.reference_cases`), the beds' bound
(claim lbm-beds-uncertainty, :mod:`validation.study.claims.beds`) and the report's bed tables
use the same study.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd

from validation.cases import Case
from validation.claims import Claim, judge, missing, run_labels, select_runs, why_missing
from validation.convergence import convergence_study, grid_convergence_index, least_squares_uncertainty

__all__ = ["LBM_ARRAY_MAX_GCI", "LBM_NOTE", "lbm_resolution_study", "lbm_table_claim", "LBMStudy",
           "realised_resolutions"]

#: Where the LBM's measurements are written up (the claims' sources cite it).
LBM_NOTE = "docs/2026-12-17-lbm.md"


#: The largest uncertainty (least-squares or fine-grid GCI, relative) at which an LBM array study
#: counts as converged enough to judge its table comparison: the seed cell's Bouzidi error at 8
#: voxels per diameter (1.7 % centred, 3.5 % as the mean over lattice positions:
#: docs/2026-12-17-lbm.md), the coarsest level the studies use, rounded up; a wider band would
#: pass against almost any table.
LBM_ARRAY_MAX_GCI = 0.05


def realised_resolutions(rows: pd.DataFrame) -> np.ndarray:
    """Per LBM run of ``rows``, the voxels per length scale the lattice realised, else the resolution asked for.

    A box fitted to whole voxels realises a resolution near the one asked for
    (``lattice_voxels_per_diameter`` in the record); a record without it, or without a value,
    gives the one asked for.

    >>> realised_resolutions(pd.DataFrame({"resolution": [8.0, 12.0], "lattice_voxels_per_diameter": [8.18, None]}))
    array([ 8.18, 12.  ])
    """
    if "lattice_voxels_per_diameter" not in rows:
        return rows["resolution"].to_numpy(float)
    return rows["lattice_voxels_per_diameter"].fillna(rows["resolution"]).to_numpy(float)


@dataclasses.dataclass(frozen=True)
class LBMStudy:
    """An LBM resolution study of one case: its successful runs and the uncertainty of the finest.

    ``resolutions`` are those asked for, coarse to fine, and ``values`` the quantity at each;
    ``band`` is the relative numerical uncertainty of the finest value (None where the runs
    give no estimate, ``what`` then saying why), ``method`` how it was found: four or more
    runs, the least-squares uncertainty of Eca & Hoekstra (2014); three, the fine-grid GCI
    of Celik et al. (2008).  ``extrapolated`` and ``order`` are those of the estimate.
    """

    resolutions: tuple[float, ...]
    values: tuple[float, ...]
    band: float | None
    method: str
    what: str
    extrapolated: float | None = None
    order: float | None = None

    @property
    def finest(self) -> float:
        return self.values[-1]


def lbm_resolution_study(table: pd.DataFrame, case: Case, quantity: str,
                         minimum: int = 3) -> tuple[pd.DataFrame, LBMStudy | None]:
    """(all LBM rows of ``case``, the study of its successful runs) from the campaign table.

    The spacing is 1 / ``lattice_voxels_per_diameter``, the resolution the lattice realised
    (the one asked for where a record lacks it).  The study is None with fewer than
    ``minimum`` (at least 3) successful runs carrying ``quantity``.

    >>> from validation.cases import SphereArray
    >>> case = SphereArray(solid_fraction=0.125)
    >>> rows = [{"case": case.cli_name, "backend": "lbm", "resolution": n, "status": "ok",
    ...          "K": 4.0 * (1 - 2 / n**2), **{f"param_{k}": v for k, v in case.parameters().items()}}
    ...         for n in (8, 12, 16, 24)]
    >>> _, study = lbm_resolution_study(pd.DataFrame(rows), case, "K")
    >>> study.method, round(study.order, 6), round(study.extrapolated, 9)
    ('least squares', 2.0, 4.0)
    """
    rows = select_runs(table, case, "lbm")
    ok = rows[rows["status"] == "ok"] if not rows.empty else rows
    if quantity not in ok or ok[quantity].notna().sum() < max(3, minimum):
        return rows, None
    ok = ok[ok[quantity].notna()].sort_values("resolution")
    h = 1.0 / realised_resolutions(ok)
    values = ok[quantity].to_numpy(float)
    resolutions = tuple(float(r) for r in ok["resolution"])
    kept = {"resolutions": resolutions, "values": tuple(float(v) for v in values)}
    try:
        if len(values) >= 4:
            fit = least_squares_uncertainty(h, values)
            kind = f"{fit.fit}, weighted" if fit.weighted else fit.fit
            return rows, LBMStudy(**kept, band=float(fit.relative_uncertainty), method="least squares",
                                  what=(f"least squares over {len(values)} runs ({kind}, p {fit.order:.2f}, "
                                        f"extrapolated {fit.extrapolated:.5g}, sigma {fit.sigma:.2g})"),
                                  extrapolated=float(fit.extrapolated), order=float(fit.order))
        band = float(grid_convergence_index(h[-3:], values[-3:]))
        three = convergence_study(h[-3:], values[-3:])
        return rows, LBMStudy(**kept, band=band, method="GCI", what="GCI_fine of the three finest",
                              extrapolated=float(three.extrapolated), order=float(three.observed_order))
    except ValueError as error:
        listed = ", ".join(f"{r:g}" for r in resolutions)
        return rows, LBMStudy(**kept, band=None, method="none",
                              what=f"no error estimate from resolutions {listed}: {error}")


def lbm_table_claim(table: pd.DataFrame, name: str, statement: str, case: Case, quantity: str,
                    table_value: float, rounding: float) -> Claim:
    """The LBM's finest value against a published table, within the LBM's own error estimate.

    The tolerance is not chosen: it is the LBM's own numerical uncertainty of its finest
    run plus the table's rounding (relative), from :func:`lbm_resolution_study`: with four
    or more runs of ``case`` the least-squares uncertainty of Eca & Hoekstra (2014) over all
    of them (:func:`validation.convergence.least_squares_uncertainty`), which takes the
    scatter of the runs about their power law into account; with three, the fine-grid
    convergence index (Celik et al. 2008, F_s = 1.25,
    :func:`validation.convergence.grid_convergence_index`).  The claim says that the table
    lies inside the band the LBM's own resolution study puts around its finest value.  It
    fails where that band misses the table (converging to another value, or an error
    estimate too small) and, so that a wide band cannot pass by itself, where the study
    gives no estimate or one above LBM_ARRAY_MAX_GCI.
    """
    source = (f"the LBM's numerical uncertainty of its finest run (four or more runs: least squares, Eca & Hoekstra "
              f"2014; three: the fine-grid GCI, Celik et al. 2008) plus the table's rounding {rounding:.2g}; at most "
              f"{LBM_ARRAY_MAX_GCI:g} ({LBM_NOTE})")
    rows, study = lbm_resolution_study(table, case, quantity)
    read = {"quantity": quantity, "runs": run_labels(rows)}
    if study is None:
        return missing(name, statement, LBM_ARRAY_MAX_GCI, source,
                       why_missing(rows, "lbm", f"{case.cli_name} at 3 or more resolutions"), **read)
    resolutions = ", ".join(f"{r:g}" for r in study.resolutions)
    if study.band is None:
        failed = study.what
    elif study.band > LBM_ARRAY_MAX_GCI:
        failed = f"uncertainty {study.band:.3g} ({study.what}) above {LBM_ARRAY_MAX_GCI:g} at resolutions {resolutions}"
    else:
        failed = None
    if failed is not None:
        # judged, and failed: a study without a usable error band says nothing about the table
        return dataclasses.replace(judge(name, statement, study.finest, table_value, 0.0, source, note=failed, **read),
                                   passed=False)
    return judge(name, statement, study.finest, table_value, study.band + rounding, source,
                 note=f"resolutions {resolutions}: uncertainty {study.band:.3g} ({study.what}), error of the finest "
                      f"{study.finest / table_value - 1.0:+.3g}", **read)
