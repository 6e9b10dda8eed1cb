"""The periodic slice of a packed bed that a run sees: its packing and its length.

A packing is generated for the length of the slice, so the slice length is part of the
packing: :func:`bed_packing` rounds the case's length to a multiple of a particle
spacing (the SPH lattice's; the FEM meshes the same packing) and generates the spheres
for that length, or reads them from the case's CSV file.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from validation.beds.packing import packing_from_csv, random_packing
from validation.cases import PackedBed

__all__ = ["BedGeometry", "SEED_PACKING_RESOLUTION", "bed_packing", "case_packing", "check_csv_slice", "minimum_periodic_cells"]

#: Particles across the bed diameter of the seed's beds: L0 = 6.25 um in D = 200 um
#: (Navvab Kashani et al., Table 2). The SPH backend's default for a bed, and the lattice
#: whose spacing the FEM's slice of the same bed is rounded to.
SEED_PACKING_RESOLUTION = 32.0


def minimum_periodic_cells(h_over_spacing: float = 1.5) -> int:
    """Fewest particle spacings along the periodic axis for the minimum image convention.

    The neighbour search needs the period to exceed twice the cut-off, 3 h + skin; the
    solver's skin adapts to the particle motion and reached ~0.8 h in bed runs (measured
    at D/dp = 5.2, n = 16, where 11 spacings, the pipe's margin, failed), so one h is
    allowed for it: 2 (3 + 1) h / L0 + 1.

    >>> minimum_periodic_cells()
    13
    """
    return int(math.ceil(2 * (3.0 + 1.0) * h_over_spacing + 1))


def check_csv_slice(length: float, spacing: float) -> None:
    """Raise ValueError unless a CSV bed of period ``length`` fits a lattice of ``spacing`` [m].

    Its length is its own (the spheres were measured in it), so it must be a whole number
    of spacings, at least :func:`minimum_periodic_cells`; both name the resolution.
    """
    cells = length / spacing
    if abs(cells - round(cells)) > 1e-6 * cells:
        raise ValueError(f"resolution: the CSV bed length {length:g} m is not a multiple of the particle "
                         f"spacing D / resolution = {spacing:g} m; choose a resolution that divides it")
    if round(cells) < minimum_periodic_cells():
        raise ValueError(f"resolution: the CSV bed length {length:g} m is under {minimum_periodic_cells()} "
                         f"particle spacings ({spacing:g} m); use a finer resolution")


@dataclass(frozen=True)
class BedGeometry:
    """A packing ready for SPH: spheres (x, y, z, r) with the axis at x = y = D/2 [m].

    ``length`` is the periodic slice, a multiple of ``spacing`` (D / particles across);
    ``packing`` the :class:`validation.beds.packing.Packing` (axis at x = y = 0).
    """

    packing: Any
    spheres: np.ndarray
    tube_diameter: float
    length: float
    spacing: float
    length_note: str


def bed_packing(case: PackedBed, n_across: int) -> BedGeometry:
    """The case's packing and a periodic length that is a multiple of the particle spacing.

    Generated packing: L = max(round(L_case / s), minimum_periodic_cells()) s with
    L_case = case.length_in_particle_diameters * d_p and s = D / n_across; the packing is
    generated at that length (so its period is exactly the SPH period). The length note
    says how far L is from the case's. A CSV packing (case.sphere_centres_csv) keeps its
    own length, which must then be a multiple of s (ValueError otherwise).
    """
    diameter = case.bed_diameter
    spacing = diameter / n_across
    if case.sphere_centres_csv:
        packing = packing_from_csv(case.sphere_centres_csv)
        if not math.isclose(packing.tube_diameter, diameter, rel_tol=1e-9):
            raise ValueError(f"sphere_centres_csv tube diameter {packing.tube_diameter:g} m differs from "
                             f"bed_diameter = {diameter:g} m")
        check_csv_slice(packing.length, spacing)
        length = packing.length
        note = f"CSV bed, length {length / packing.mean_particle_diameter:.3g} dp"
    else:
        dp = case.particle_diameter
        wanted = case.length_in_particle_diameters * dp
        cells = max(int(round(wanted / spacing)), minimum_periodic_cells())
        length = cells * spacing
        note = (f"length {length / dp:.3g} dp = {cells} spacings (case: {case.length_in_particle_diameters:g} dp; "
                f"rounded to the spacing, at least {minimum_periodic_cells()} spacings for the neighbour search)")
        packing = random_packing(case.diameter_ratio, dp, length, case.packing_seed)
    half = 0.5 * diameter
    spheres = np.column_stack([packing.centres[:, 0] + half, packing.centres[:, 1] + half,
                               packing.centres[:, 2], packing.radii])
    return BedGeometry(packing, spheres, diameter, length, spacing, note)


def case_packing(case: PackedBed, packing_resolution: float = SEED_PACKING_RESOLUTION) -> tuple[Any, str]:
    """The packing a mesh or a lattice of ``case`` is built on, and a note saying which.

    The FEM and the LBM see the same spheres: a CSV bed as it is (its own length; a mesh or
    a lattice has no particle spacing to round to), a generated bed as :func:`bed_packing`
    at ``packing_resolution`` SPH particles across D, i.e. the packing and slice length of
    that SPH run (SPH's default for a bed, the seed's 32 across).
    """
    if case.sphere_centres_csv:
        packing = packing_from_csv(case.sphere_centres_csv)
        if not math.isclose(packing.tube_diameter, case.bed_diameter, rel_tol=1e-9):
            raise ValueError(f"sphere_centres_csv tube diameter {packing.tube_diameter:g} m differs from "
                             f"bed_diameter = {case.bed_diameter:g} m")
        return packing, f"CSV bed, length {packing.length / packing.mean_particle_diameter:.3g} dp"
    geometry = bed_packing(case, int(round(packing_resolution)))
    return geometry.packing, f"the SPH packing at {packing_resolution:g} across D: {geometry.length_note}"
