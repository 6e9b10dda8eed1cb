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

What was measured on the way to these parameters (stability, the wall models, fixed
particles, the smoothing length, the resolution the beds need) is in
``docs/2026-12-13-sph-bed-runs.md``; the resolution study itself is a tier of the campaign
(:data:`validation.study.instances.BED_STUDY`).
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from validation.adapters.fields import save_fields
from validation.beds.correlations import bed_correlations, permeability_ergun
from validation.beds.darcy import darcy_fit
from validation.beds.geometry import BedGeometry, bed_packing
from validation.beds.packing import radial_porosity_profile
from validation.beds.profiles import radial_bins
from validation.cases import PackedBed

__all__ = [
    "BED_SPH_PARAMETERS",
    "body_accelerations",
    "run_packed_bed",
    "steady_run",
    "tube_superficial_velocity",
]

#: Relative change of the superficial velocity over a window below which a run is steady
#: (every steady SPH run of the backend, beds and the other cases alike).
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
    save_fields(result, "sph-packed-bed")  # the fastest run's particles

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
        **bed_correlations(porosity, dp, geometry.tube_diameter),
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
