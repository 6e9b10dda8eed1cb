"""The study's named cases and sweeps: each defined once, imported by the tiers, claims and figures.

The seed is the SPH study of micro-packed beds by Navvab Kashani, Elekaei, Zivkovic, Zhang
and Biggs (cited in ``CITATION.cff``). Claims match runs on exact case parameters, so a case instance written out
twice could drift and turn a claim into "not evaluated" without a word: every instance the
tiers run and the claims and figures read is here.
"""

from __future__ import annotations

import dataclasses
import math

from validation.adapters.sph import BED_RESOLVED_D_P_OVER_H as SPH_BED_THRESHOLD
from validation.adapters.sph import BED_STATED_ACCURACY as SPH_BED_STATED_ACCURACY
from validation.adapters.sph import RUNNERS as SPH_RUNNERS
from validation.cases import PackedBed, PlanePoiseuille, SphereArray

__all__ = [
    "LINEARITY_BED",
    "SPH_BED_SWEEP_LEVELS",
    "sph_bed_sweep_resolutions",
    "BED_STUDY",
    "BED_STUDY_FEM_RESOLUTIONS",
    "BED_STUDY_LBM_RESOLUTIONS",
    "BED_STUDY_RESOLUTIONS",
    "BED_SUPERFICIAL_VELOCITY",
    "CYLINDER_FRACTIONS",
    "FEM_BED_SWEEP_RATIOS",
    "FEM_MESH_ERROR",
    "FEM_SHRINK_EFFECT",
    "LBM_BED_RESOLUTIONS",
    "LBM_LONG_BED_RESOLUTIONS",
    "LONG_BED_LENGTH",
    "LONG_PACKING_ENSEMBLE_MAX_RATIO",
    "LBM_PACKING_ENSEMBLE_RESOLUTIONS",
    "PACKING_ENSEMBLE_SEEDS",
    "LBM_CHANNEL_RESOLUTIONS",
    "LBM_CYLINDER_FRACTIONS",
    "LBM_CYLINDER_STUDIES",
    "LBM_SPHERE_STUDIES",
    "LBM_QUICK_BED_RESOLUTION",
    "LBM_SPHERE_RESOLUTIONS",
    "PAPER_CYLINDER_FRACTIONS",
    "PAPER_SPHERE_FRACTIONS",
    "QUICK_BED",
    "QUICK_BED_RESOLUTION",
    "SEED_BED_RESOLUTION",
    "SEED_DIAMETER_RATIOS",
    "SEED_FIGURE3_RE",
    "SEED_SPHERE",
    "SEED_SPH_RESOLUTION",
    "SPH_BED_STATED_ACCURACY",
    "SPH_BED_THRESHOLD",
    "STEADY_CHANNEL",
    "long_beds",
    "long_packing_ensemble",
    "packing_ensemble",
    "paper_beds",
    "paper_bed",
    "seed_re_sweep",
]

#: The seed's Table 1 cell: a sphere of d = 100 um in a periodic 200 um cube, c = pi/48, at Re = 0.01.
SEED_SPHERE = SphereArray(solid_fraction=math.pi / 48.0, re=0.01)
#: Particles across the 200 um cell at the seed's L0 = 6.25 um (Table 1).
SEED_SPH_RESOLUTION = SPH_RUNNERS[SphereArray].seed_resolution
#: Particles across the bed diameter D = 200 um at the seed's L0 = 6.25 um (Table 2).
SEED_BED_RESOLUTION = SPH_RUNNERS[PackedBed].seed_resolution

#: Square arrays of cylinders of the quick tier (dilute to moderately dense).
CYLINDER_FRACTIONS = (0.05, 0.1, 0.2)

#: The seed's Figure 3: C_d of a sphere in a periodic cell against Re (Table 1 cell).
SEED_FIGURE3_RE = (0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0)


# Solid fractions of Zick & Homsy's (1982) simple-cubic table and of Sangani & Acrivos'
# (1982) square-array table (as transcribed in reference.analytic), below touching.
PAPER_SPHERE_FRACTIONS = (0.027, 0.064, 0.125, 0.216, 0.343, 0.45)
PAPER_CYLINDER_FRACTIONS = (0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6)
# Bed-to-particle diameter ratios of the seed's micro-packed beds.
SEED_DIAMETER_RATIOS = (5.2, 5.8, 6.6, 7.5, 10.4, 11.6, 13.1, 15.1)
# Superficial velocity of the bed runs [m/s]: Darcy regime (Re_p ~ 4e-3 at D/dp = 5.2) and
# slow enough for the ISPH solver in the pores (docs/2026-12-13-sph-bed-runs.md: at 2.5e-3 m/s the
# n = 16 bed lost a particle within 13 steps; at 1e-4 m/s it ran stably).
BED_SUPERFICIAL_VELOCITY = 1e-4
# The quick tier's bed: the seed's smallest D/dp, coarse (24 across D; at 16 across the
# mirror walls of the seed did not hold, see docs/2026-12-13-sph-bed-runs.md). It is the seed
# sweep's D/dp = 5.2 bed (paper_beds()[0]): the same case, so its FEM and LBM runs serve both.
QUICK_BED = PackedBed(diameter_ratio=5.2, superficial_velocity=BED_SUPERFICIAL_VELOCITY)
# The same bed at two body forces: the one check that the SPH bed is linear in the force
# (claim sph-bed-force-independence), on which the one-force runs of every other bed rest.
LINEARITY_BED = PackedBed(diameter_ratio=5.2, superficial_velocity=BED_SUPERFICIAL_VELOCITY, body_forces=2)
QUICK_BED_RESOLUTION = 24.0
# The SPH resolution study of one bed : D/dp = 5.2 at 24 to 128 particles across D (64: 55,847 particles,
# 128: 445,713, 30 minutes and 3.2 GB on one thread; docs/2026-12-13-sph-bed-runs.md, "Resolution", and
# docs/2026-12-17-sph-bed-sweep.md, "The study bed beyond 80 across"). 96-128 are where the SPH's k meets
# the LBM's on these spheres (claim sph-bed-k-vs-lbm-within-uncertainty); 80 (d_p = 15.4 h) set the bed
# threshold of before, against the FEM (the threshold now: validation.adapters.sph.BED_RESOLVED_D_P_OVER_H).
# The packing is the case's (validation.beds.geometry.case_packing) and the SPH fits its spacing to the
# slice; 3.25 dp = 125 um is a whole number of spacings D / n at every level (0.625 n) and at least the 13
# spacings the neighbour search needs at 24, so every level runs exactly the resolution it names, on one
# box (75 spheres).
BED_STUDY = PackedBed(diameter_ratio=5.2, superficial_velocity=BED_SUPERFICIAL_VELOCITY,
                      length_in_particle_diameters=3.25)
BED_STUDY_RESOLUTIONS = (24.0, 32.0, 40.0, 48.0, 64.0, 80.0, 96.0, 112.0, 128.0)
# The FEM beside it, elements per d_p (docs/2026-12-13-fem-bed.md: the mesh has no asymptotic range at
# the contacts, so the finest mesh that fits the machine is the reference).
BED_STUDY_FEM_RESOLUTIONS = (3.0, 4.0, 5.0, 6.0)


# The seed's beds beyond 5.2 that the paper tier also runs with the FEM (see paper_tier).
# Measured 2026-12-15 at 3 elements per d_p: 5.8 in 2.8 min (47,000 elements; its packing has
# a sphere pole 1e-10 m from a periodic plane, which reference.meshes.packed_tube moves the
# plane off), 6.6 in 6.5 min (82,000); 7.5 meshed for 23 min and then failed in the inverse
# isoparametric map of a curved element (reference.mapping); the larger ratios' slices
# (4-6 d_p long, to hold 13 SPH spacings) need 0.3-0.9 million elements, beyond this
# machine's memory.
FEM_BED_SWEEP_RATIOS = (5.8, 6.6)


#: The plane channel at a time its start-up transient has decayed to round-off: the case
#: steady solvers (FEM, LBM) answer, the Morris series being the steady parabola there.
STEADY_CHANNEL = PlanePoiseuille(time=5.0)

#: Voxels per diameter of the lattice-Boltzmann resolution studies: the quick tier's sphere
#: cell and the paper tier's beds (docs/2026-12-17-lbm.md: K -3.5 / -1.5 / -0.8 % at 8 / 12 / 16,
#: the mean over four lattice positions).
LBM_SPHERE_RESOLUTIONS = (8.0, 12.0, 16.0)
#: Voxels per diameter of the LBM studies against Zick & Homsy and Sangani & Acrivos, by solid
#: fraction: five or six levels each, for the least-squares uncertainty of
#: validation.study.claims.lbm_study.lbm_table_claim (the drag of each level the mean over
#: validation.adapters.lbm.ARRAY_LATTICE_POSITIONS places on the lattice).  Dense arrays finer,
#: because their gaps are narrow (a sphere array at c = 0.45 has a gap of 0.05 d, under one voxel
#: at 16 per diameter: K -4.4 % there, -1.1 % at 32) and their cells small (c = 0.45 at 32: 34^3
#: cells); dilute ones coarser, because their cells are large and slow to settle (spheres at
#: c = 0.027 and 16 per diameter: 33,000 steps; cylinders at c = 0.05 and 64 per diameter did
#: not settle in 200,000).  Measured: docs/2026-12-17-lbm.md, "The array tables", "Lattice positions".
LBM_SPHERE_STUDIES = (((0.027, 0.064), (8.0, 9.0, 10.0, 12.0, 14.0)),
                      ((0.125, 0.216), (12.0, 14.0, 16.0, 19.0, 22.0, 26.0)),
                      ((0.343, 0.45), (19.0, 22.0, 26.0, 32.0, 38.0)))
#: The densest cylinder array (c = 0.6, a gap of 0.14 d) starts at 32 per diameter: at 16 its gap
#: is 2.3 voxels and the mean over four lattice positions scatters by 7 %, so that the levels
#: 16-64 gave a least-squares band of 6.5 %, above the 5 % cap; 32-128 give 0.70 %
#: (docs/2026-12-17-lbm.md, "The densest cylinder array").
LBM_CYLINDER_STUDIES = (((0.05, 0.1), (8.0, 11.0, 16.0, 22.0, 32.0)),
                        ((0.2, 0.3, 0.4, 0.5), (16.0, 22.0, 32.0, 45.0, 64.0)),
                        ((0.6,), (32.0, 45.0, 64.0, 90.0, 128.0)))
LBM_CYLINDER_FRACTIONS = tuple(c for fractions, _ in LBM_CYLINDER_STUDIES for c in fractions)
LBM_CHANNEL_RESOLUTIONS = (8.0, 16.0, 32.0)
LBM_QUICK_BED_RESOLUTION = 8.0
#: Every seed bed at each: four levels, for the least-squares uncertainty of the claim
#: lbm-beds-uncertainty (validation.study.claims.beds).  The case packings are 2.2 d_p long, so 15.1 at
#: 24 per d_p is 7.1 million cells, steady by Anderson mixing in 2625 steps, 12.7 min on two threads
#: here (docs/2026-12-17-lbm.md, "D/d_p = 15.1 at 24 voxels per d_p", "Four levels per bed").  A fifth
#: at 32 brings seven of the eight bands under the claim's 5 % (6.6 stays above), but 15.1 there takes
#: 18.8 GB and two hours on one core: the tier would pass its 2 hours and a 24 GB machine's two workers
#: (docs/2026-12-17-lbm.md, "The fifth level at D/d_p = 5.8 and 15.1"; benchmarks/lbm_bed_levels.py).
LBM_BED_RESOLUTIONS = (8.0, 12.0, 16.0, 24.0)
#: How much the FEM's 1 % sphere shrink (validation.adapters.fem.FEM_BED_SHRINK) raises a bed's k over
#: the touching bed's, relative: +11 %, from k at shrinks of 0.5, 1 and 2 % extrapolated to none on the
#: D/dp = 5.2 packing (docs/2026-12-13-fem-bed.md, "The mesh and the shrink").
FEM_SHRINK_EFFECT = 0.11
#: The FEM bed mesh's error, relative, as a lower bound (k too low: the gaps near the contacts keep
#: adding flow as the mesh refines; docs/2026-12-13-fem-bed.md): the size the comparisons add for it.
FEM_MESH_ERROR = 0.02
#: Voxels per d_p of the LBM on the bed resolution study (BED_STUDY), beside its SPH and FEM: four
#: levels for the least-squares band, 12 to 32.  At 8 this lattice's porosity is 0.006 above the
#: packing's (0.4371 against 0.4310, about 6 % in k at d ln k / d eps = 3 / eps + 2 / (1 - eps)), and
#: the fit over 8-24 falls back to p = 2 with a band of 14.8 %; over 12-32 it fits p = 1.96 with 3.1 %.
#: 3.25 d_p is a whole number of voxels at each level (cost and memory: docs/2026-12-17-lbm.md, "The bed
#: resolution study's 75 spheres").
BED_STUDY_LBM_RESOLUTIONS = (12.0, 16.0, 24.0, 32.0)
#: The length of a long bed, in particle diameters: the longest of the bed-length study
#: (benchmarks/bed_length.py), where porosity and k have stopped changing with the period to
#: within the scatter between packing seeds (docs/2026-12-17-lbm.md, "The bed length").  The
#: seed's 2.2 d_p slices differ from it by -15 % to +31 % in k at equal resolution.
LONG_BED_LENGTH = 8.8
#: Voxels per d_p of the LBM on the long beds: 8.8 d_p costs four slices, so two levels.
LBM_LONG_BED_RESOLUTIONS = (8.0, 12.0)


def long_beds() -> tuple[PackedBed, ...]:
    """The seed's eight D/dp as long beds (LONG_BED_LENGTH), at BED_SUPERFICIAL_VELOCITY.

    >>> [bed.length_in_particle_diameters for bed in long_beds()][:2]
    [8.8, 8.8]
    """
    return tuple(PackedBed(diameter_ratio=r, superficial_velocity=BED_SUPERFICIAL_VELOCITY,
                           length_in_particle_diameters=LONG_BED_LENGTH) for r in SEED_DIAMETER_RATIOS)


def paper_beds() -> tuple[PackedBed, ...]:
    """The seed's eight beds (D/dp = SEED_DIAMETER_RATIOS), at BED_SUPERFICIAL_VELOCITY."""
    return tuple(PackedBed(diameter_ratio=r, superficial_velocity=BED_SUPERFICIAL_VELOCITY)
                 for r in SEED_DIAMETER_RATIOS)


#: Packing seeds beside each case packing (seed 0) for the packing scatter: how far one 2.2 d_p
#: slice stands from others of the same D/dp.  Measured at 12 voxels per d_p, k / k_Reichelt
#: scatters between packings by one standard deviation of 8.8 / 7.3 / 6.8 / 5.5 / 4.2 % at
#: D/dp = 5.2 / 5.8 / 6.6 / 7.5 / 10.4 (ten seeds, forty at 5.8), about 60 % / sqrt(spheres in the
#: slice), more than the LBM's own bands up to 7.5 (docs/2026-12-21-packing-scatter.md); six
#: packings give the mean to 1-4 % (its standard error).
PACKING_ENSEMBLE_SEEDS = (1, 2, 3, 4, 5)
#: Voxels per d_p of the ensemble's LBM runs: two levels, so that each packing has its own
#: two-level Richardson value (reports.bed_tables.bed_packing_scatter).
LBM_PACKING_ENSEMBLE_RESOLUTIONS = (8.0, 12.0)


def packing_ensemble() -> tuple[PackedBed, ...]:
    """The seed beds of :func:`paper_beds` on the other packings of PACKING_ENSEMBLE_SEEDS.

    >>> beds = packing_ensemble()
    >>> len(beds), beds[0].diameter_ratio, beds[0].packing_seed
    (40, 5.2, 1)
    """
    return tuple(dataclasses.replace(bed, packing_seed=seed) for bed in paper_beds() for seed in PACKING_ENSEMBLE_SEEDS)


#: The largest D/dp whose long bed (long_beds) the ensemble repeats on PACKING_ENSEMBLE_SEEDS: up
#: to 7.5 the slices' ensemble finds Reichelt 6-17 % low, and six long packings each moved that by
#: 3.5-10 % (docs/2026-12-21-packing-scatter.md, "Long beds move the small ratios"); beyond, the
#: slices agree with Reichelt within 3.2 % and a long bed is four times a slice's cells (its cost:
#: docs/2026-12-21-packing-scatter.md, "The long beds' ensemble in the tier").
LONG_PACKING_ENSEMBLE_MAX_RATIO = 7.5


def long_packing_ensemble() -> tuple[PackedBed, ...]:
    """The long beds of :func:`long_beds` up to LONG_PACKING_ENSEMBLE_MAX_RATIO on PACKING_ENSEMBLE_SEEDS.

    >>> beds = long_packing_ensemble()
    >>> len(beds), beds[-1].diameter_ratio, beds[-1].length_in_particle_diameters, beds[-1].packing_seed
    (20, 7.5, 8.8, 5)
    """
    return tuple(dataclasses.replace(bed, packing_seed=seed) for bed in long_beds()
                 if bed.diameter_ratio <= LONG_PACKING_ENSEMBLE_MAX_RATIO for seed in PACKING_ENSEMBLE_SEEDS)


def paper_bed(diameter_ratio: float) -> PackedBed:
    """The seed bed of :func:`paper_beds` at ``diameter_ratio``; ValueError naming the seed's ratios otherwise.

    >>> paper_bed(15.1).diameter_ratio
    15.1
    """
    for bed in paper_beds():
        if bed.diameter_ratio == diameter_ratio:
            return bed
    raise ValueError(f"diameter_ratio must be one of the seed's {list(SEED_DIAMETER_RATIOS)}, got {diameter_ratio}")


#: Levels of the resolved SPH sweep over the seed's beds, as fractions of the resolution that
#: reaches the bed threshold SPH_BED_THRESHOLD (validation.adapters.sph.BED_RESOLVED_D_P_OVER_H): a
#: refinement ratio of 1.5 between levels, so that three levels give an observed order and a GCI
#: (validation.convergence) with the finest at the threshold.
SPH_BED_SWEEP_LEVELS = (1.0 / 2.25, 1.0 / 1.5, 1.0)


def sph_bed_sweep_resolutions(case: PackedBed) -> tuple[float, ...]:
    """SPH particles across D of the resolved sweep's levels for ``case`` (:data:`SPH_BED_SWEEP_LEVELS`).

    >>> sph_bed_sweep_resolutions(PackedBed(diameter_ratio=5.2))
    (54.0, 81.0, 121.0)
    >>> sph_bed_sweep_resolutions(PackedBed(diameter_ratio=15.1))
    (156.0, 233.0, 349.0)
    """
    top = SPH_RUNNERS[PackedBed].resolution.resolution_for(case)
    return tuple(float(math.ceil(level * top - 1e-9)) for level in SPH_BED_SWEEP_LEVELS)


def seed_re_sweep() -> tuple[SphereArray, ...]:
    """The seed's Figure 3 sweep: :data:`SEED_SPHERE`'s cell at each Re of :data:`SEED_FIGURE3_RE`."""
    return tuple(SphereArray(solid_fraction=SEED_SPHERE.solid_fraction, re=re) for re in SEED_FIGURE3_RE)
