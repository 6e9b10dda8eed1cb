"""The study's claims: what the suite asserts about the seed's cases, one function each.

Each claim function reads the campaign table and returns a :class:`validation.claims.Claim`
(the machinery is in :mod:`validation.claims`). The cases they read are the named instances
of :mod:`validation.study.instances`, the same objects the tiers run. By concept:

* :mod:`validation.study.claims.reference_cases`: the cases with a published or analytic
  answer (the seed's sphere cell, the sphere and cylinder arrays, the channels, the
  Taylor-Green vortex), for every backend;
* :mod:`validation.study.claims.beds`: the micro-packed beds (porosity, steadiness, the
  backends against each other and against the seed's Ergun reading);
* :mod:`validation.study.claims.lbm_study`: the LBM's resolution study of one case, which
  judges the LBM against a table and bounds its bed permeabilities.

This module lists the claims each tier's campaign is meant to evaluate
(:func:`claims_for_tier`), in the order the report shows them.
"""

from __future__ import annotations

from collections.abc import Callable

import pandas as pd

from validation.claims import Claim
from validation.study.claims.beds import (
    claim_bed_ergun_large_ratio,
    claim_bed_force_independence,
    claim_bed_porosity,
    claim_bed_sph_vs_fem,
    claim_bed_sph_vs_lbm,
    claim_bed_sph_vs_lbm_uncertainty,
    claim_beds_resolved_sph_vs_fem,
    claim_beds_resolved_sph_vs_lbm,
    claim_beds_steady,
    claim_lbm_bed_vs_fem,
    claim_lbm_beds_uncertainty,
)
from validation.study.claims.reference_cases import (
    claim_fem_duct_flow_rate,
    claim_fem_pipe_flow_rate,
    claim_fem_poiseuille_flow_rate,
    claim_fem_sphere_drag,
    claim_lbm_poiseuille_order,
    claim_lbm_sphere_drag,
    claim_sph_drag_follows_periodic_array,
    claim_sph_poiseuille_order,
    claim_sph_sphere_drag,
    claim_sph_sphere_matches_fem,
    claim_sph_sphere_order,
    claim_sph_taylor_green_decay,
    claim_sph_taylor_green_refines,
    claim_sph_taylor_green_stable,
    fem_cylinder_array_claim,
    fem_sphere_array_claim,
    lbm_cylinder_array_claim,
    lbm_sphere_array_claim,
)
from validation.study.instances import (
    CYLINDER_FRACTIONS,
    LBM_CYLINDER_FRACTIONS,
    PAPER_CYLINDER_FRACTIONS,
    PAPER_SPHERE_FRACTIONS,
)

__all__ = ["CLAIMS", "PAPER_BED_CLAIMS", "claims_for_tier", "paper_claims"]

#: The quick tier's claims.
CLAIMS: list[Callable[[pd.DataFrame], Claim]] = [
    claim_fem_sphere_drag,
    claim_sph_taylor_green_stable,
    *(fem_cylinder_array_claim(c) for c in CYLINDER_FRACTIONS),
    claim_fem_poiseuille_flow_rate,
    claim_fem_duct_flow_rate,
    claim_fem_pipe_flow_rate,
    claim_sph_poiseuille_order,
    claim_bed_force_independence,
    claim_bed_porosity,
    claim_lbm_sphere_drag,
    claim_lbm_poiseuille_order,
]

#: The paper tier's bed claims, after its table sweeps.
PAPER_BED_CLAIMS: list[Callable[[pd.DataFrame], Claim]] = [
    claim_lbm_bed_vs_fem,
    claim_lbm_beds_uncertainty,
    claim_beds_steady,
    claim_bed_ergun_large_ratio,
    claim_bed_sph_vs_fem,
    claim_bed_sph_vs_lbm,
    claim_bed_sph_vs_lbm_uncertainty,
    claim_beds_resolved_sph_vs_fem,
    claim_beds_resolved_sph_vs_lbm,
]


def paper_claims() -> list[Callable[[pd.DataFrame], Claim]]:
    """The paper tier's claims: the quick ones, then the paper tier's own.

    In order: the SPH in the seed's sphere cell (at the seed's resolution, its order, against
    the FEM, over the seed's Re sweep), the Taylor-Green accuracy and its convergence, the
    tables' sweeps (Zick & Homsy, Sangani & Acrivos; FEM and LBM) and the beds.
    """

    extra: list[Callable[[pd.DataFrame], Claim]] = []
    try:
        from reference.analytic import ZICK_HOMSY_SIMPLE_CUBIC
    except ImportError:
        table_K = {}
    else:
        table_K = dict(ZICK_HOMSY_SIMPLE_CUBIC)
    extra += [fem_sphere_array_claim(c, table_K[c]) for c in PAPER_SPHERE_FRACTIONS if c in table_K]
    extra += [fem_cylinder_array_claim(c) for c in PAPER_CYLINDER_FRACTIONS if c not in CYLINDER_FRACTIONS]
    extra += [lbm_sphere_array_claim(c, table_K[c]) for c in PAPER_SPHERE_FRACTIONS if c in table_K]
    extra += [lbm_cylinder_array_claim(c) for c in LBM_CYLINDER_FRACTIONS]
    seed_sphere = [claim_sph_sphere_drag, claim_sph_sphere_order, claim_sph_sphere_matches_fem,
                   claim_sph_drag_follows_periodic_array]
    taylor_green = [claim_sph_taylor_green_decay, claim_sph_taylor_green_refines]
    return [*CLAIMS, *seed_sphere, *taylor_green, *extra, *PAPER_BED_CLAIMS]


def claims_for_tier(tier: str) -> list[Callable[[pd.DataFrame], Claim]]:
    """The claims a tier's campaign is meant to evaluate (``quick`` or ``paper``)."""
    if tier == "quick":
        return list(CLAIMS)
    if tier == "paper":
        return paper_claims()
    raise ValueError(f"unknown tier {tier!r}; known tiers: quick, paper")
