"""Flow through a micro-packed bed on the ISPH solver: permeability, Darcy fit, radial profiles.

The seed (Navvab Kashani et al., section "Micro-packed bed", Table 2, Figures 5-8) runs
SPH through a periodic slice of the bed (tube wall and spheres solid, periodic along
the axis, body-force driven to steady state), plots the pressure drop per length
against the superficial velocity (Figure 5), takes the permeability from the slope
through the origin (Darcy, seed eq. 1: k = mu U / (dP/L); Figure 6), compares it with
the wall-corrected correlations (Figure 7) and shows porosity and axial velocity
against the distance from the wall (Figure 8).

:func:`run_packed_bed` does the same for a :class:`~validation.cases.PackedBed` case,
one plain function per step:

* :func:`bed_packing` -- the packing (generated, or the case's CSV) and the length of the
  periodic slice, a multiple of the SPH particle spacing;
* :func:`steady_run` -- one SPH run at one body force to steady state;
* :func:`darcy_fit` -- dP/L = (mu / k) U through the origin, with R^2;
* :func:`radial_bins` -- a particle field averaged over coaxial annuli, against the
  distance from the wall;
* :func:`tube_superficial_velocity` -- the solver's box-averaged velocity rescaled to
  the tube cross-section.

SI units throughout; distances from the wall are returned in particle diameters.

Measured (2-core machine shared with other jobs, sph/ of 2026-12-13 ~04:00 UTC, whose
drag on curved bodies is known to be too low)
--------------------------------------------------------------------------------
Quick-tier bed, D/dp = 5.2, 16 particles across D, U = 1e-4 m/s (``python -m validation
run packed-bed --param diameter_ratio=5.2 --param superficial_velocity=1e-4 --backend
sph --resolution 16 --json``): 98 spheres, slice 4.23 dp (13 spacings; the case's 2.2 dp
is below the neighbour search's minimum period at this resolution), 725 SPH particles,
dt = 4.4e-5 s, 280 steps (120 calibration + 4 x 40, capped: none steady to 1e-3), 36-76 s
(load-dependent).
Packing porosity 0.428 (Foumeny 0.416); SPH sum(m/rho) / V_tube = 0.527 (the summation
density is low in the narrow pores); Darcy R^2 = 0.99994-0.99997; k = 2.48-2.55e-11 m^2
against Ergun's 2.37e-12 m^2 at that porosity: 10.5-10.8 x Ergun, the flow ~10 x too fast
(the kernel support 3 h = 70 um spans ~2 particle diameters here, and the solver's
known low drag). The superficial velocity rises to its plateau in ~5 steps and then
drifts by ~1 % per 25 steps as the particles rearrange, which is why the 1e-3 steady
criterion is not met within the caps.

Quick-tier bed at 24 across with the dummy walls (BED_SPH_PARAMETERS below; same command
with ``--resolution 24``, sph/ of bed-stability ddfaf67, 1 thread, load ~4 on 2 cores):
66 spheres, slice 2.82 dp (13 spacings), 2425 particles, dt = 1.95e-5 s; calibration 65
steps and 4 x 50 steps, all five runs steady to 1e-3; 176 s, 0.36 GB. Porosity 0.422,
SPH sum(m/rho) / V_tube = 0.412; Darcy R^2 = 0.999999; k = 1.47e-11 m^2 against Ergun's
2.23e-12 m^2: 6.6 x Ergun (the flow still too fast, see above); after merging main's
a5e438c (numba BiCGSTAB, lattice relaxation: a no-op with dummy walls, one pass of
1e-15 h): k = 1.475e-11 m^2, the same 265 steps, 81 s. At 32 across (same
command, ``--resolution 32``): 52 spheres (another packing: slice 2.27 dp = 14 spacings),
4991 particles, dt = 1.10e-5 s; calibration 65 steps and 55 + 3 x 55 steps, all steady;
370 s (load 5-7), 0.32 GB. Porosity 0.436, SPH 0.443; R^2 = 0.999999; k = 9.95e-12 m^2
against Ergun's 2.58e-12 m^2: 3.9 x Ergun, falling with resolution (16: 10.5 x with
the mirrors, 24: 6.6 x, 32: 3.9 x). The paper tier's D/dp = 10.4 at 32 across (which
diverged with the mirrors by step 28, and at step 165 of the calibration at U = 1e-4
m/s): 417 spheres, slice 4.23 dp (13 spacings), 4149 particles; calibration 60 steps
and 4 x 55 steps, all steady; 204 s; porosity 0.392, SPH 0.397; R^2 = 0.999997;
k = 7.14e-12 m^2 against Ergun's 4.00e-13 m^2: 17.8 x Ergun (d_p = 3.1 L0 is less than
the kernel support's radius 4.5 L0: stable now, but far from resolved).

Stability (measured 2026-12-13, 1 thread; D/dp = 5.2, packing seed 0, body force of the
calibration run unless said). Mechanism: with the seed's mirror walls and the previous
bed parameters (wall_gap 0.1, repulsion radius 0.1 L0) the bed at 24 across (2011
particles, g = 1.12 m/s^2) diverges at step 21. Instrumenting each step (fastest
particle, its distance to each solid, its summation density and neighbours, each
acceleration term) shows the fastest particles in pockets 0.15-0.35 L0 from two to four
solids at once (0.23 L0 from the tube and 0.35 L0 from a sphere; 0.16-0.95 L0 from four
spheres), 250-570 of their 330-690 neighbours mirrors, densities 371-675 kg/m^3 (t = 0:
min 371, mean 732): mirrors copy only the fluid that exists, so a solid is filled only as
deep as the pore in front of it is wide, and the support (3 h = 4.5 L0, the spheres'
radius is 2.3 L0) stays mostly empty. Their speed grows 1.4 x per step in a fixed
direction (not the sign-alternating explicit viscous instability), viscous and pressure
terms together; the eq-30 repulsion is zero until the last step, and shifting off
changes nothing. On the velocity field of step 8, positions frozen, one projection (the
PPE of eqs 26-28, then eq 16) multiplies the largest speed by 5.1 (twice: 25.7) instead
of leaving it unchanged; with rho0 in every division 3.5, with difference-form divergence
and gradient 1.15; the viscous predictor multiplies it by 0.34 at dt and 0.67 at dt/2:
hence ~1.4 per step, and dt/2 diverges sooner (step 11). So the incomplete support turns
the projection into an amplifier, which no floor on rho or bound on eq 30 repairs, and
in pores narrower than the support mirrors cannot fill it. At the solver's defaults
(wall_gap 0.5) fewer pores are filled and it is worse (step 4 at n = 32, densities
115-165 kg/m^3).

Fix, as an option of the solver (``SPHParameters.wall_model = "dummy"``; the default stays
the seed's mirrors): fixed dummy particles on the fluid's lattice inside the solids, to
the depth of the support, each carrying the mirror values of the seed (parent's density
and pressure, opposite velocity) from the fluid particle nearest its image. With
wall_gap 0 the lattice is split between fluid and dummies: every particle starts at
1000.1 kg/m^3, and the frozen projection at step 8 multiplies the largest speed by 1.04
(twice: 1.15; at n = 16, step 40: 0.986), which the viscous predictor's 0.34 per step
outweighs. Eq 30 acts between the fluid and the dummies with the seed's cut-off L0:
surface points L0 apart with a cut-off of 0.1 L0 cover ~3 % of a surface, and without a
closed barrier particles on the
upstream faces of the spheres, held only by the viscous term against the body force
(pressure term 0.2 m/s^2 against g = 10.4 m/s^2), enter them at 0.003 L0 per step (n = 16,
calibration of U = 1e-3 m/s: 0.26 L0 deep by step 99; with the dummies' eq 30: 0.09 L0,
not growing). A cap on eq 30 was tried and dropped: it did not keep the surface-point
repulsion with wall_gap 0 from throwing a particle 33 h at step 1 (327 h uncapped, n = 16,
U = 1e-3 m/s), and with the dummies no particle comes close enough for it to act.
Measured with BED_SPH_PARAMETERS: n = 24, g = 1.12 m/s^2: 60 steps, maximum speed 0.11 x
the velocity scale from step ~25 on, density >= 999 kg/m^3; n = 24 at 10 x that force
(calibration of U = 1e-3 m/s): 300 steps, maximum speed 0.11 x the velocity scale,
deepest particle 0.08 L0 in a solid, minimum density falling slowly (991 kg/m^3 at step
49, 949 at step 299); n = 32 (4991 particles, g = 0.97 m/s^2): 80 steps, 0.078 x the
velocity scale from step ~20 on, density >= 999 kg/m^3, deepest 0.001 L0 (the mirrors
diverged by step 4 at the solver's defaults); n = 16 at U = 1e-3 m/s' calibration:
100 steps, deepest 0.09 L0, density >= 963 (the mirrors lost a particle by step 7-22).
At the case's U = 1e-3 m/s itself (n = 24, g = 70.9 m/s^2, tests/test_sph_bed_walls.py)
the run is stable but the density spreads by ~0.1 % per step (0.938-1.055 rho0 at step
60), particles reach 0.17 L0 into solids and U drifts from 1.03e-3 to 0.81e-3 m/s by
step 60, so the tiers keep BED_SUPERFICIAL_VELOCITY = 1e-4 m/s (validation/campaign.py)
until that drift is understood.

Fixed particles (``SPHParameters.fixed_particles``, in BED_SPH_PARAMETERS since
2026-12-14). The drift above, and the D/dp = 15.1 bed whose Darcy fit had R^2 = 0.46 at
32 across (U fell by 6 % over 350 steps while the summation-density spread grew from
0.18 % to 0.72 % of rho0), come from the particles moving through a flow that should be
steady; a steady Stokes flow does not depend on where the particles sit, so the beds are
run with the particles held where the initial relaxation leaves them. Measured on the
resolution-study bed (validation.campaign.BED_STUDY, D/dp = 5.2, 75 spheres, U = 1e-4
m/s; four steady runs each, 1 thread): k = 1.5003e-11 / 1.0014e-11 / 6.933e-12 m^2 at
24 / 32 / 40 across, against 1.499e-11 / 1.002e-11 / 6.94e-12 with moving particles
(0.1 % apart at most: at 1e-4 m/s the moving beds had not drifted yet); D/dp = 15.1 at 32
across: R^2 = 0.99999999999 and k = 6.771e-12 m^2 (426 s against 955 s moving); at the
case velocity 1e-3 m/s, n = 24, U is constant to 5 digits from step 20 on
(tests/test_sph_bed_walls.py).

Resolution (2026-12-14). With h = 1.5 L0 and the dummies carrying their nearest fluid
particle's velocity, the study bed's k was 7.8 / 5.2 / 3.6 / 2.6 x the FEM's (1.928e-12
m^2) at 24 / 32 / 40 / 48 across, not yet in the asymptotic range. The same scheme in
a simple cubic array at c = 0.45, whose drag is known (benchmarks/sph_dense_array.py),
lost the same share of its drag at the same sphere sizes in L0 and showed what sets it:
K / K_ZH at 8 and 16 particles per cell is 0.389 / 0.894 with h = 1.5 L0, 0.501 / 0.969
with 1.2 L0 and 0.589 / 1.009 with 1.0 L0 (dummy velocities interpolated), and 1.5 L0 at
12 per cell gives 0.597, i.e. the drag follows the pore size over h, not over L0: a
smaller h at the same L0 resolves the pores as well as a finer lattice, at a third of
the neighbours per particle instead of 3.4 times the particles. And a dummy that takes
the velocity of the fluid particle nearest its image puts the no-slip surface up to
L0 / 2 off the geometric one; interpolating the velocity at the image
(``dummy_velocity = "interpolated"``) raised K / K_ZH at 16 / 24 per cell from 0.854 /
0.935 to 0.894 / 0.984 (h = 1.5 L0). The quintic kernel is stable down to h = L0
(sph.parameters.STABLE_H_OVER_SPACING; PySPH's default for it). With both, the study
bed (1 or 2 threads, four steady velocities each, R^2 > 0.9999999): k = 8.105e-12 /
5.628e-12 / 3.101e-12 / 2.401e-12 m^2 at 24 / 32 / 48 / 64 across, 4.20 / 2.92 / 1.61 /
1.25 x the FEM, in 19 / 41 / 153 / 603 s (n = 64: 55,847 particles). Of the two changes
h is the one that counts in the bed: at 32 across k = 5.597e-12 (h = L0, nearest),
5.628e-12 (h = L0, interpolated), 1.0014e-11 (1.5 L0, nearest), 9.987e-12 (1.5 L0,
interpolated). In the array the drag below d / h ~ 13 also depends on where the lattice
sits on the spheres (0.59-0.99 of K_ZH at 8-13 per cell, odd and even counts apart), and
from there on it lies within 0.94-1.03; a random bed averages over those placements, so
it needs d_p / h >~ 15 (~80 across at D/dp = 5.2) for an error of a few per cent. At
D/dp = 15.1, 32 across (d_p = 2.1 h; 1,305 spheres, 4,033 particles): stable, R^2 =
0.99999999999, k = 3.317e-12 m^2, 424 s; far from resolved.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from validation.cases import PackedBed

__all__ = [
    "BedGeometry",
    "bed_packing",
    "body_accelerations",
    "darcy_fit",
    "minimum_periodic_cells",
    "radial_bins",
    "run_packed_bed",
    "steady_run",
    "tube_superficial_velocity",
]

#: Relative change of the superficial velocity over a window below which a run is steady
#: (the value of validation.sph_runs.STEADY_TOLERANCE).
STEADY_TOLERANCE = 1e-3

#: Fractions of the case's superficial velocity at which the bed is run (Darcy regime:
#: Stokes flow is linear, so U spans 0.25x ... 1x of the case's velocity).
VELOCITY_FRACTIONS = (0.25, 0.5, 0.75, 1.0)

#: The calibration run is aimed (with Ergun) at this fraction of the smallest target
#: velocity. SPH flow through these beds is currently ~10 x faster than Ergun (see the
#: notes above), and an overshoot is what destabilises the solver, while an undershoot
#: costs nothing (the calibration point is not fitted).
CALIBRATION_FRACTION = 0.1

#: Smallest steady-state window in time steps. The Darcy relaxation time k/nu of these
#: beds (~1e-6 s) is below one viscous time step (~1e-5 ... 1e-4 s), so the window is
#: set by the solver's own relaxation over a few steps; 25 steps measured enough for
#: the coarse D/dp = 5.2 bed (see run_packed_bed's notes).
MIN_WINDOW_STEPS = 25

#: Cap on the simulated time of one velocity, in windows.
MAX_WINDOWS = 40

#: Below this many particles across D a bed run is a smoke-level run of the pipeline (the
#: kernel support 3 h spans more than a particle diameter): its steps are capped so that
#: the quick tier's bed takes about 2-3 minutes here (first velocity from rest, then the
#: re-aimed ones from the scaled previous state); the record says whether each run was
#: steady (``steady_per_velocity``).
COARSE_RESOLUTION = 24
COARSE_STEP_CAPS = (120, 40)


def step_caps(n_across: int) -> tuple[int | None, int | None]:
    """(first velocity, later velocities) step caps: COARSE_STEP_CAPS below
    COARSE_RESOLUTION, else None (MAX_WINDOWS windows)."""
    return COARSE_STEP_CAPS if n_across < COARSE_RESOLUTION else (None, None)

#: SPH parameters for beds (``SPHParameters`` keywords). ``wall_model`` "dummy": fixed
#: wall particles filling the solids to the depth of the kernel support (the seed's
#: mirrors leave the support of a particle in a narrow pore mostly empty and the scheme
#: then diverges: see "Stability" above). ``wall_gap`` 0: the whole lattice is used,
#: fluid where it lies in the fluid, dummies where it lies in a solid, so every particle
#: starts with the summation density rho0 (measured: 1000.1 kg/m^3 for all particles at
#: D/dp = 5.2, n = 24) and no particle closer than L0 to a dummy, where eq 30 (cut-off
#: L0) starts to act. ``fixed_particles``: Eulerian steps (the bed flows are creeping,
#: Re_p ~ 4e-3): see "Fixed particles" above. ``h_over_spacing`` 1.0 and
#: ``dummy_velocity`` "interpolated": see "Resolution" above.
BED_SPH_PARAMETERS = {"wall_model": "dummy", "wall_gap": 0.0, "fixed_particles": True,
                      "h_over_spacing": 1.0, "dummy_velocity": "interpolated"}


def tube_superficial_velocity(box_superficial_velocity, tube_diameter: float):
    """Superficial velocity over the tube cross-section [m/s] from the solver's box value.

    ``sph.solver.Result.superficial_velocity`` is sum (m/rho) v over the BOX volume
    D x D x L; the flow rate over the tube cross-section pi D^2 / 4 is that times
    D^2 / (pi D^2 / 4) = 4 / pi.

    >>> round(float(tube_superficial_velocity(1.0, 2e-4)), 12)
    1.273239544735
    """
    box_area = tube_diameter * tube_diameter
    tube_area = 0.25 * math.pi * tube_diameter * tube_diameter
    return np.asarray(box_superficial_velocity, dtype=float) * (box_area / tube_area)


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


@dataclass(frozen=True)
class BedGeometry:
    """A packing ready for SPH: spheres (x, y, z, r) with the axis at x = y = D/2 [m].

    ``length`` is the periodic slice, a multiple of ``spacing`` (D / particles across);
    ``packing`` the :class:`validation.packing.Packing` (axis at x = y = 0).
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
    from validation.packing import packing_from_csv, random_packing

    diameter = case.bed_diameter
    spacing = diameter / n_across
    if case.sphere_centres_csv:
        packing = packing_from_csv(case.sphere_centres_csv)
        if not math.isclose(packing.tube_diameter, diameter, rel_tol=1e-9):
            raise ValueError(f"sphere_centres_csv tube diameter {packing.tube_diameter:g} m differs from "
                             f"bed_diameter = {diameter:g} m")
        cells = packing.length / spacing
        if abs(cells - round(cells)) > 1e-6 * cells:
            raise ValueError(f"the CSV bed length {packing.length:g} m is not a multiple of the particle "
                             f"spacing D / resolution = {spacing:g} m; choose a resolution that divides it")
        if round(cells) < minimum_periodic_cells():
            raise ValueError(f"the CSV bed length {packing.length:g} m is under {minimum_periodic_cells()} "
                             f"particle spacings ({spacing:g} m); use a finer resolution")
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


def body_accelerations(case: PackedBed, permeability_estimate: float,
                       fractions=VELOCITY_FRACTIONS) -> np.ndarray:
    """Body accelerations g [m/s^2] expected to give U = fraction x case.superficial_velocity.

    From Darcy's law with the estimated permeability: rho g = mu U / k.
    """
    u = np.asarray(fractions, dtype=float) * case.superficial_velocity
    return case.viscosity * u / (permeability_estimate * case.density)


def steady_run(geometry: BedGeometry, case: PackedBed, n_across: int, body_acceleration: float,
               min_window: float, velocity_scale: float, initial_state=None, max_windows: int = MAX_WINDOWS,
               max_steps: int | None = None):
    """One SPH run of the bed at ``body_acceleration`` [m/s^2] along z to steady state.

    Steady-state window (``sph.Simulation.run``): max(``min_window`` [s],
    MIN_WINDOW_STEPS time steps); the run stops when steady (STEADY_TOLERANCE) or after
    ``max_windows`` windows (or ``max_steps``).
    ``initial_state``: a :class:`sph.solver.State` to start from (positions, velocities,
    pressure, density; its particle count must match), e.g. the previous velocity's
    steady state scaled by the force ratio. Returns (simulation, result).
    """
    import sph.setups
    from sph.solver import State

    sim = sph.setups.tube_segment(n_across, geometry.tube_diameter, geometry.length, spheres=geometry.spheres,
                                  density=case.density, viscosity=case.viscosity,
                                  body_acceleration=float(body_acceleration), velocity_scale=velocity_scale,
                                  **BED_SPH_PARAMETERS)
    if initial_state is not None:
        if initial_state.positions.shape != sim.state.positions.shape:
            raise ValueError("initial_state has a different particle count from this bed's lattice")
        sim.state = State(0.0, 0, initial_state.positions.copy(), initial_state.velocities.copy(),
                          initial_state.pressure.copy(), initial_state.density.copy())
    window = max(min_window, MIN_WINDOW_STEPS * sim.dt)
    try:
        result = sim.run(end_time=max_windows * window, max_steps=max_steps, steady_tolerance=STEADY_TOLERANCE,
                         steady_window=window, record_every=5, progress=False)
    except Exception as error:  # SimulationDiverged or the neighbour search refusing a blown-up skin
        raise RuntimeError(
            f"bed D/dp = {case.diameter_ratio:g}, {n_across} across, g = {body_acceleration:.4g} m/s^2: the SPH run "
            f"stopped at step {sim.state.step + 1}: {type(error).__name__}: {error}") from error
    return sim, result


def darcy_fit(superficial_velocity, pressure_gradient, viscosity: float) -> dict[str, float]:
    """Least-squares line dP/L = s U through the origin; permeability k = mu / s (seed eq. 1).

    s = sum(U G) / sum(U^2). R^2 = 1 - sum (G - s U)^2 / sum (G - mean G)^2 (the centred
    total sum of squares, the stricter of the two conventions for a fit through the
    origin). Returns slope [Pa s/m^2], permeability [m^2], r2.

    >>> fit = darcy_fit([1.0, 2.0], [2.0, 4.0], 1e-3)
    >>> fit["slope"], fit["permeability"], fit["r2"]
    (2.0, 0.0005, 1.0)
    """
    u = np.asarray(superficial_velocity, dtype=float)
    g = np.asarray(pressure_gradient, dtype=float)
    if u.shape != g.shape or u.size < 2:
        raise ValueError("need at least two (velocity, pressure gradient) pairs of the same length")
    if not (np.all(np.isfinite(u)) and np.all(np.isfinite(g))):
        raise ValueError("velocities and pressure gradients must be finite")
    slope = float(np.dot(u, g) / np.dot(u, u))
    residual = float(np.sum((g - slope * u) ** 2))
    total = float(np.sum((g - g.mean()) ** 2))
    r2 = 1.0 - residual / total if total > 0 else (1.0 if residual == 0 else 0.0)
    return {"slope": slope, "permeability": viscosity / slope, "r2": r2}


def radial_bins(positions, values, volumes, tube_diameter: float, bin_width: float,
                axis_xy=None) -> dict[str, np.ndarray]:
    """Average a particle field over coaxial annuli of the tube (axis along z).

    Annulus k spans wall distances [k w, (k + 1) w) (the last one ends on the axis).
    For each annulus: ``mean`` = sum V_i f_i / sum V_i (volume-weighted mean over the
    fluid, e.g. the interstitial velocity), ``fraction`` = sum V_i / V_annulus (per unit
    length of the slice: pass volumes per unit length, or divide afterwards) and
    ``density`` = sum V_i f_i / V_annulus (e.g. the local superficial velocity).
    ``axis_xy``: the axis position, default (D/2, D/2). Empty annuli give NaN means.
    Returns ``distance`` (annulus centres, m), ``mean``, ``fraction``, ``density``, ``count``.
    """
    x = np.asarray(positions, dtype=float)
    f = np.asarray(values, dtype=float)
    vol = np.broadcast_to(np.asarray(volumes, dtype=float), f.shape)
    radius = 0.5 * tube_diameter
    cx, cy = (radius, radius) if axis_xy is None else axis_xy
    if not 0 < bin_width <= radius:
        raise ValueError(f"bin_width must lie in (0, D/2 = {radius:g}] m, got {bin_width}")
    wall = radius - np.hypot(x[:, 0] - cx, x[:, 1] - cy)
    edges = np.arange(0.0, radius, bin_width)
    if radius - edges[-1] < 1e-9 * radius:
        edges = edges[:-1]
    edges = np.append(edges, radius)
    index = np.clip(np.searchsorted(edges, wall, side="right") - 1, 0, edges.size - 2)
    m = edges.size - 1
    vol_sum = np.bincount(index, weights=vol, minlength=m)
    val_sum = np.bincount(index, weights=vol * f, minlength=m)
    count = np.bincount(index, minlength=m)
    outer, inner = radius - edges[:-1], radius - edges[1:]
    area = math.pi * (outer ** 2 - inner ** 2)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(vol_sum > 0, val_sum / np.where(vol_sum > 0, vol_sum, 1.0), np.nan)
    return {"distance": 0.5 * (edges[:-1] + edges[1:]), "mean": mean, "fraction": vol_sum / area,
            "density": val_sum / area, "count": count}


def _correlations(porosity: float, dp: float, diameter: float) -> dict[str, float | None]:
    from validation.correlations import WALL_CORRELATIONS, permeability_ergun

    values: dict[str, float | None] = {"ergun_permeability": float(permeability_ergun(porosity, dp))}
    for name, f in WALL_CORRELATIONS.items():
        try:
            values[f"k_{_slug(name)}"] = float(f(porosity, dp, diameter))
        except ValueError:  # out of a correlation's declared range: no value, not a crash
            values[f"k_{_slug(name)}"] = None
    return values


def _slug(name: str) -> str:
    """'Di Felice & Gibilaro' -> 'di_felice_gibilaro' (column names of the campaign table)."""
    return "_".join(name.lower().replace("&", " ").replace("-", " ").split())


def run_packed_bed(case: PackedBed, resolution: float, max_steps_per_velocity: int | None = None,
                   fractions=VELOCITY_FRACTIONS) -> dict[str, Any]:
    """SPH through the bed at len(fractions) >= 2 body forces, Darcy fit, radial profiles.

    ``resolution``: SPH particles across the tube diameter D. Steps:

    1. :func:`bed_packing`; its porosity eps gives the Ergun estimate k_est (seed eq. 2).
    2. A calibration run from rest at rho g = mu c U_1 / k_est (U_1 the smallest target,
       fractions x case.superficial_velocity, c = CALIBRATION_FRACTION;
       :func:`body_accelerations`) gives k_1 =
       mu U / (rho g). Then one run per target at rho g_i = mu U_i / k_1, in increasing
       order, each from the previous state with velocities and pressure scaled by the
       force ratio (Stokes flow is linear), so that later runs start near their steady
       state and the measured U_i span the targets even when SPH is far from Ergun.
       Steady window: max(2 k_est / nu, MIN_WINDOW_STEPS time steps); step caps:
       :func:`step_caps`. The calibration point is recorded, not fitted.
    3. U_i: the tube superficial velocity (:func:`tube_superficial_velocity`); dP/L_i =
       rho g_i; :func:`darcy_fit` gives k and R^2.
    4. Radial profiles: porosity of the packing (exact, ``radial_porosity_profile``), SPH
       fluid fraction sum(m/rho)/V_annulus and the local superficial axial velocity over U
       (:func:`radial_bins`, bin = one particle spacing) at the fastest run.

    Returns porosity (of the packing), sph_porosity (sum m/rho over the tube volume),
    permeability, darcy_r2, pressure_gradient (at the case's velocity, from the fit),
    ergun_permeability, k_<correlation> for each wall correlation, the per-velocity
    lists, the profiles (distances in particle diameters), wall_time_s, iterations.
    ``max_steps_per_velocity`` caps the steps of each run (tests).
    """
    from validation.packing import radial_porosity_profile
    from validation.correlations import permeability_ergun

    start = time.perf_counter()
    n = int(round(resolution))
    if len(fractions) < 2:
        raise ValueError("need at least two velocities for a Darcy fit")
    geometry = bed_packing(case, n)
    packing = geometry.packing
    dp = packing.mean_particle_diameter
    porosity = packing.porosity()
    k_est = permeability_ergun(porosity, dp)
    nu = case.viscosity / case.density
    # interstitial velocity U / eps, times 3 for the fastest pores: the repulsion scale
    velocity_scale = 3.0 * case.superficial_velocity * max(fractions) / porosity

    first_cap, next_cap = step_caps(n) if max_steps_per_velocity is None else (max_steps_per_velocity,) * 2
    min_window = 2.0 * k_est / nu
    targets = np.sort(np.asarray(fractions, dtype=float)) * case.superficial_velocity
    # calibration run from rest, aimed with Ergun below the smallest target velocity
    g = float(body_accelerations(case, k_est, CALIBRATION_FRACTION * targets[:1] / case.superficial_velocity)[0])
    sim, result = steady_run(geometry, case, n, g, min_window, velocity_scale, None, max_steps=first_cap)
    u_first = float(tube_superficial_velocity(result.superficial_velocity[2], geometry.tube_diameter))
    if not u_first > 0:
        raise RuntimeError(f"the calibration run gave a superficial velocity {u_first:g} m/s <= 0")
    k_first = case.viscosity * u_first / (case.density * g)
    calibration = {"calibration_velocity": u_first, "calibration_pressure_gradient": case.density * g,
                   "calibration_steps": int(result.steps), "calibration_steady": bool(result.steady)}
    velocities, gradients, steps, steady = [], [], [], []
    state, previous_g = result.state, g
    for target in targets:
        # re-aimed with the calibration permeability, rho g = mu U / k_first, starting from
        # the previous state scaled by the force ratio (Stokes flow is linear)
        g = float(case.viscosity * target / (k_first * case.density))
        ratio = g / previous_g
        state = state.copy()
        state.velocities *= ratio
        state.pressure *= ratio
        sim, result = steady_run(geometry, case, n, g, min_window, velocity_scale, state, max_steps=next_cap)
        state, previous_g = result.state, g
        velocities.append(float(tube_superficial_velocity(result.superficial_velocity[2], geometry.tube_diameter)))
        gradients.append(float(result.mean_pressure_gradient[2]))
        steps.append(int(result.steps))
        steady.append(bool(result.steady))
    fit = darcy_fit(velocities, gradients, case.viscosity)

    s = result.state
    volume = sim.mass / s.density
    tube_volume = 0.25 * math.pi * geometry.tube_diameter ** 2 * geometry.length
    sph_porosity = float(volume.sum() / tube_volume)
    u_fast = velocities[-1]
    bins = radial_bins(s.positions, s.velocities[:, 2], volume / geometry.length, geometry.tube_diameter,
                       geometry.spacing)
    wall_eps, eps_profile = radial_porosity_profile(packing, bin_width=dp / 10.0)

    record: dict[str, Any] = {
        "porosity": float(porosity),
        "sph_porosity": sph_porosity,
        "permeability": float(fit["permeability"]),
        "darcy_r2": float(fit["r2"]),
        "darcy_slope": float(fit["slope"]),
        "pressure_gradient": float(fit["slope"] * case.superficial_velocity),
        "superficial_velocity": case.superficial_velocity,
        **_correlations(porosity, dp, geometry.tube_diameter),
        "particle_diameter": float(dp),
        "diameter_ratio_packing": float(packing.d_ratio),
        "n_spheres": int(packing.n_spheres),
        "bed_length": float(geometry.length),
        "bed_length_dp": float(geometry.length / dp),
        "bed_length_note": geometry.length_note,
        "darcy_velocity": velocities,
        "darcy_pressure_gradient": gradients,
        "steps_per_velocity": steps,
        **calibration,
        "steady_per_velocity": steady,
        "all_steady": bool(all(steady)),
        "steady_window_s": float(max(min_window, MIN_WINDOW_STEPS * result.time_step)),
        "profile_porosity_wall_distance_dp": (wall_eps / dp).tolist(),
        "profile_porosity": eps_profile.tolist(),
        "profile_velocity_wall_distance_dp": (bins["distance"] / dp).tolist(),
        "profile_velocity_ratio": (bins["density"] / u_fast).tolist(),
        "profile_interstitial_velocity_ratio": (bins["mean"] / u_fast).tolist(),
        "profile_sph_porosity": bins["fraction"].tolist(),
        "n_particles": int(result.n_fluid),
        "time_step": float(result.time_step),
        "mean_ppe_iterations": float(result.mean_ppe_iterations),
        "iterations": int(sum(steps) + calibration["calibration_steps"]),
        "wall_time_s": time.perf_counter() - start,
    }
    return record
