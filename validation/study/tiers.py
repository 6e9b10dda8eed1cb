"""The campaign tiers of the study: which runs each tier makes, and nothing else.

A tier is a list of :class:`validation.campaign.TierEntry` (cases x backends x resolutions);
:func:`tier_specs` expands it into the :class:`validation.campaign.RunSpec` that
:func:`validation.campaign.run_campaign` runs, in the order of the entries, without
duplicates.  The cases and their resolutions are defined once, in
:mod:`validation.study.instances`; this module only chooses among them.

``quick``
    CI, the default test run and the default report: every backend on cheap cases, each
    run seconds to tens of seconds on 2 cores; for the LBM one coarse bed, one sphere array
    and the steady channel.
``paper``
    The quick tier plus the seed's resolutions and sweeps, the reference-table studies and
    the packed beds on all three backends (hours on 2 cores).

The measured cost of each tier is in the README's tier table and the dated notes in
``docs/``, not here.  An unknown name is refused with the known ones:

>>> specs = tier_specs("quick")
>>> len(specs) == len(set(specs)) and {s.backend for s in specs} >= {"sph", "fem", "lbm"}
True
>>> tier_specs("nightly")
Traceback (most recent call last):
...
ValueError: unknown tier 'nightly'; known tiers: quick, paper
"""

from __future__ import annotations

from validation.campaign import RunSpec, TierEntry, specs_from_entries
from validation.cases import CylinderArray, Pipe, PlanePoiseuille, RectangularDuct, SphereArray, TaylorGreen
from validation.study.instances import (
    BED_STUDY,
    BED_STUDY_FEM_RESOLUTIONS,
    BED_STUDY_LBM_RESOLUTIONS,
    BED_STUDY_RESOLUTIONS,
    CYLINDER_FRACTIONS,
    FEM_BED_SWEEP_RATIOS,
    LBM_BED_RESOLUTIONS,
    LBM_CHANNEL_RESOLUTIONS,
    LBM_CYLINDER_STUDIES,
    LBM_LONG_BED_RESOLUTIONS,
    LBM_PACKING_ENSEMBLE_RESOLUTIONS,
    LBM_QUICK_BED_RESOLUTION,
    LBM_SPHERE_RESOLUTIONS,
    LBM_SPHERE_STUDIES,
    LINEARITY_BED,
    PAPER_CYLINDER_FRACTIONS,
    PAPER_SPHERE_FRACTIONS,
    QUICK_BED,
    QUICK_BED_RESOLUTION,
    SEED_BED_RESOLUTION,
    SEED_SPH_RESOLUTION,
    SEED_SPHERE,
    STEADY_CHANNEL,
    long_beds,
    long_packing_ensemble,
    packing_ensemble,
    paper_beds,
    seed_re_sweep,
    sph_bed_sweep_resolutions,
)

__all__ = ["TIERS", "paper_tier", "quick_tier", "tier_specs"]


def quick_tier() -> list[TierEntry]:
    """CI and the default report: every backend on cheap cases, each at resolutions whose runs take
    seconds to tens of seconds on 2 cores (the measured times: the README's tier table)."""
    return [
        # Convergence of the FEM drag in the seed's cell.
        TierEntry((SEED_SPHERE,), ("fem",), (8.0, 12.0, 16.0, 20.0)),
        # SPH in the same cell, coarse (one point of the seed's Figure 3; its study, up to the
        # seed's 32 across, is in the paper tier).
        TierEntry((SEED_SPHERE,), ("sph",), (12.0,)),
        # Taylor-Green to t = 2 (SPH, with shifting): stability.
        TierEntry((TaylorGreen(),), ("sph",), (25.0, 50.0)),
        # Square arrays of cylinders against Sangani & Acrivos.
        TierEntry(tuple(CylinderArray(solid_fraction=c) for c in CYLINDER_FRACTIONS), ("fem",), (8.0, 16.0, 32.0)),
        # Channels against their analytic solutions.
        # P2 velocity is exact for the parabola: one FEM run, no convergence study.
        TierEntry((PlanePoiseuille(),), ("fem",), (8.0,)),
        TierEntry((PlanePoiseuille(),), ("sph",), (8.0, 16.0, 32.0)),
        TierEntry((RectangularDuct(), Pipe()), ("fem",), (2.0, 3.0, 4.0)),
        # One coarse bed (D/dp = 5.2, 24 SPH particles across D, the beds' parameters): the
        # bed pipeline end to end (validation.adapters.sph_bed); the pores are not resolved at
        # this resolution (benchmarks/sph_bed.py).
        TierEntry((QUICK_BED, LINEARITY_BED), ("sph",), (QUICK_BED_RESOLUTION,)),
        # The lattice Boltzmann: the seed's cell at three resolutions, the steady plane
        # channel (second order), and the quick bed's packing, coarse.
        TierEntry((SEED_SPHERE,), ("lbm",), LBM_SPHERE_RESOLUTIONS),
        TierEntry((STEADY_CHANNEL,), ("lbm",), LBM_CHANNEL_RESOLUTIONS),
        TierEntry((QUICK_BED,), ("lbm",), (LBM_QUICK_BED_RESOLUTION,)),
    ]


def paper_tier() -> list[TierEntry]:
    """The seed's resolutions and sweeps (hours), on top of the quick tier."""
    seed_re = seed_re_sweep()
    return [
        *quick_tier(),
        # Convergence of the SPH drag in the seed's cell, up to its 32 particles across.
        TierEntry((SEED_SPHERE,), ("sph",), (12.0, 16.0, 24.0, SEED_SPH_RESOLUTION)),
        # Taylor-Green accuracy and its convergence.
        TierEntry((TaylorGreen(),), ("sph",), (25.0, 50.0, 100.0)),
        TierEntry(tuple(CylinderArray(solid_fraction=c) for c in CYLINDER_FRACTIONS), ("sph",), (20.0, 40.0, 80.0)),
        # The seed's Fig. 3: SPH at its resolution (32 particles across the cell), FEM at its default.
        TierEntry(seed_re, ("sph",), (SEED_SPH_RESOLUTION,)),
        TierEntry(seed_re[:1], ("fem",), (24.0,)),
        # Zick & Homsy's table, FEM.
        TierEntry(tuple(SphereArray(solid_fraction=c) for c in PAPER_SPHERE_FRACTIONS), ("fem",),
                  (12.0, 16.0, 20.0, 24.0)),
        # Sangani & Acrivos' table, FEM.
        TierEntry(tuple(CylinderArray(solid_fraction=c) for c in PAPER_CYLINDER_FRACTIONS), ("fem",),
                  (16.0, 32.0, 64.0)),
        # Channels: SPH refinement beyond the quick tier.
        TierEntry((PlanePoiseuille(),), ("sph",), (8.0, 16.0, 32.0, 64.0)),
        # (the SPH backend declares the pipe but no rectangular duct: validation.adapters.sph)
        TierEntry((Pipe(),), ("sph",), (8.0, 16.0, 32.0)),
        # The seed's micro-packed beds (SPH at the seed's L0 = 6.25 um, 32 across D), at the
        # bed runs' velocity BED_SUPERFICIAL_VELOCITY; the bed claims read these.
        TierEntry(paper_beds(), ("sph",), (SEED_BED_RESOLUTION,)),
        # The second backend on the same packing (validation.beds.geometry.case_packing) at
        # the seed's smallest D/dp: FEM at h = d_p / 3, / 4, / 5 (k against mesh size and
        # shrink: docs/2026-12-13-fem-bed.md).
        TierEntry((QUICK_BED,), ("fem",), (3.0, 4.0, 5.0)),
        # and on the packings of FEM_BED_SWEEP_RATIOS at 3 elements per d_p (validation.study.instances):
        # a second estimate of k beside the SPH at the seed's resolution.
        TierEntry(tuple(b for b in paper_beds() if b.diameter_ratio in FEM_BED_SWEEP_RATIOS), ("fem",), (3.0,)),
        # The resolved SPH sweep: every seed bed at the bed threshold (SPH_BED_THRESHOLD) and two coarser levels
        # (ratio 1.5), one body force each, for the observed order and GCI per bed
        # (validation.study.instances.sph_bed_sweep_resolutions).
        *(TierEntry((bed,), ("sph",), sph_bed_sweep_resolutions(bed)) for bed in paper_beds()),
        # The resolution study of the SPH bed permeability on one packing, with the FEM on
        # the same packing (validation.study.claims.beds.claim_bed_sph_vs_fem).
        TierEntry((BED_STUDY,), ("sph",), BED_STUDY_RESOLUTIONS),
        TierEntry((BED_STUDY,), ("fem",), BED_STUDY_FEM_RESOLUTIONS),
        # and the LBM on the same 75 spheres, whole: the reference without the FEM's shrink
        # (validation.study.claims.beds: claim_bed_sph_vs_lbm, claim_lbm_bed_vs_fem)
        TierEntry((BED_STUDY,), ("lbm",), BED_STUDY_LBM_RESOLUTIONS),
        # The lattice Boltzmann on Zick & Homsy's table and on every seed bed (the FEM's
        # packing, spheres not shrunk), with the quick bed beside the FEM's 3-5 per d_p.
        *(TierEntry(tuple(SphereArray(solid_fraction=c) for c in fractions), ("lbm",), resolutions)
          for fractions, resolutions in LBM_SPHERE_STUDIES),
        # and on Sangani & Acrivos' square cylinder arrays (validation.study.claims.lbm_study.lbm_table_claim)
        *(TierEntry(tuple(CylinderArray(solid_fraction=c) for c in fractions), ("lbm",), resolutions)
          for fractions, resolutions in LBM_CYLINDER_STUDIES),
        TierEntry((QUICK_BED,), ("lbm",), LBM_BED_RESOLUTIONS),
        TierEntry(paper_beds(), ("lbm",), LBM_BED_RESOLUTIONS),
        # and on long beds of the same eight D/dp: what the seed's 2.2 d_p slice does to k
        # (validation.study.instances.LONG_BED_LENGTH; the report's correlation table gives them a block)
        TierEntry(long_beds(), ("lbm",), LBM_LONG_BED_RESOLUTIONS),
        # and on five more packings of each seed ratio, beside the case packing: the packing's scatter
        # against the LBM's band (reports.bed_tables.bed_packing_scatter)
        TierEntry(packing_ensemble(), ("lbm",), LBM_PACKING_ENSEMBLE_RESOLUTIONS),
        # and on as many packings of the long beds up to D/dp = 7.5, where the slices' period moves k the most
        # (validation.study.instances.LONG_PACKING_ENSEMBLE_MAX_RATIO)
        TierEntry(long_packing_ensemble(), ("lbm",), LBM_PACKING_ENSEMBLE_RESOLUTIONS),
    ]


TIERS = {"quick": quick_tier, "paper": paper_tier}


def tier_specs(name: str) -> list[RunSpec]:
    """The run specs of the tier called ``name`` (``quick`` or ``paper``)."""
    try:
        entries = TIERS[name]()
    except KeyError:
        raise ValueError(f"unknown tier {name!r}; known tiers: {', '.join(TIERS)}") from None
    return specs_from_entries(entries)
