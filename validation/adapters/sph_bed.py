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

* :func:`validation.beds.geometry.sph_bed_geometry` -- the case's packing on an SPH
  lattice fitted to its period;
* :func:`steady_run` -- one SPH run at one body force to steady state (accelerated,
  :mod:`sph.steady`, or by time stepping: STEADY_SOLVER);
* :func:`validation.beds.darcy.darcy_fit` -- dP/L = (mu / k) U through the origin, with
  R^2, where the case asks for more than one force;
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
from validation.adapters.progress import show_progress
from validation.beds.correlations import bed_correlations, permeability_ergun
from validation.beds.darcy import darcy_fit
from validation.beds.geometry import BedGeometry, sph_bed_geometry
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

#: The first run is aimed (with Ergun) at this fraction of the case's superficial velocity.
#: SPH flow through an under-resolved bed is ~10 x faster than Ergun (docs/2026-12-13-sph-bed-runs.md),
#: and an overshoot is what destabilises the solver, while an undershoot costs nothing: the
#: flow is linear in the force, so k does not depend on where the run lands.
CALIBRATION_FRACTION = 0.1

#: Smallest steady-state window in time steps. The Darcy relaxation time k/nu of these
#: beds (~1e-6 s) is below one viscous time step (~1e-5 ... 1e-4 s), so the window is
#: set by the solver's own relaxation over a few steps; 25 steps measured enough for
#: the coarse D/dp = 5.2 bed (docs/2026-12-13-sph-bed-runs.md).
MIN_WINDOW_STEPS = 25

#: Cap on the simulated time of one run, in windows.
MAX_WINDOWS = 40

#: How a bed run reaches its steady state. "anderson": :func:`sph.steady.steady_state`, the
#: fixed-particle steps accelerated by Anderson mixing; the same discrete steady state (k
#: within 3e-5 of the time-stepped one), on the study bed at 64 across in 30 steps and 63 s
#: against 120 steps and 245 s, side by side (docs/2026-12-17-sph-bed-sweep.md, "Steady state by
#: acceleration"). "time-stepping": :meth:`sph.solver.Simulation.run` until U changes by
#: less than STEADY_TOLERANCE per window.
STEADY_SOLVERS = ("anderson", "time-stepping")
STEADY_SOLVER = "anderson"

#: Below this many particles across D a bed run is a smoke-level run of the pipeline (the
#: kernel support 3 h spans more than a particle diameter): its steps are capped (first
#: run from rest, then the re-aimed ones from the scaled previous state); the record
#: says whether each run was steady (``steady_per_velocity``).
COARSE_RESOLUTION = 24
COARSE_STEP_CAPS = (120, 40)


def step_caps(n_across: float) -> tuple[int | None, int | None]:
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


def tube_superficial_velocity(box_superficial_velocity, tube_diameter: float, box_side: float | None = None):
    """Superficial velocity over the tube cross-section [m/s] from the solver's box value.

    ``sph.solver.Result.superficial_velocity`` is sum (m/rho) v over the BOX volume
    B x B x L (B = ``box_side``, default D); the flow rate over the tube cross-section
    pi D^2 / 4 is that times B^2 / (pi D^2 / 4).

    >>> round(float(tube_superficial_velocity(1.0, 2e-4)), 12)
    1.273239544735
    """
    side = tube_diameter if box_side is None else box_side
    tube_area = 0.25 * math.pi * tube_diameter * tube_diameter
    return np.asarray(box_superficial_velocity, dtype=float) * (side * side / tube_area)


def body_accelerations(case: PackedBed, permeability_estimate: float, fractions) -> np.ndarray:
    """Body accelerations g [m/s^2] expected to give U = fraction x case.superficial_velocity.

    From Darcy's law with the estimated permeability: rho g = mu U / k.
    """
    u = np.asarray(fractions, dtype=float) * case.superficial_velocity
    return case.viscosity * u / (permeability_estimate * case.density)


def target_fractions(body_forces: int) -> np.ndarray:
    """Fractions of the case's U at which the runs after the first are aimed: i / (N - 1), i = 1 ... N - 1.

    >>> target_fractions(5).tolist()
    [0.25, 0.5, 0.75, 1.0]
    >>> target_fractions(1).tolist()
    []
    """
    if body_forces < 1:
        raise ValueError(f"body_forces must be >= 1, got {body_forces}")
    return np.arange(1, body_forces) / max(body_forces - 1, 1)


def steady_run(geometry: BedGeometry, case: PackedBed, body_acceleration: float, min_window: float,
               velocity_scale: float, initial_state=None, max_windows: int = MAX_WINDOWS,
               max_steps: int | None = None, solver: str = STEADY_SOLVER):
    """One SPH run of the bed at ``body_acceleration`` [m/s^2] along z to steady state.

    The lattice is ``geometry.lattice``. ``solver`` (STEADY_SOLVERS): "anderson" solves
    for the steady state from rest (``sph.steady.steady_state``, at most ``max_steps``
    steps, default its own cap); "time-stepping" steps with the steady-state window
    max(``min_window`` [s], MIN_WINDOW_STEPS time steps) and stops when steady
    (STEADY_TOLERANCE) or after ``max_windows`` windows (or ``max_steps``), from
    ``initial_state`` if given: a :class:`sph.solver.State` (positions, velocities,
    pressure, density; its particle count must match), e.g. the previous run's steady
    state scaled by the force ratio. Returns (simulation, result).
    """
    import sph.setups
    from sph.solver import State
    from sph.steady import DEFAULT_MAX_STEPS, steady_state

    if solver not in STEADY_SOLVERS:
        raise ValueError(f"solver must be one of {STEADY_SOLVERS}, got {solver!r}")
    if solver == "anderson" and initial_state is not None:
        raise ValueError("the accelerated solve starts from rest; initial_state is for solver='time-stepping'")

    across = geometry.lattice.particles_across(geometry.tube_diameter)
    sim = sph.setups.tube_segment(across, geometry.tube_diameter, geometry.length, spheres=geometry.spheres,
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
        if solver == "anderson":
            result = steady_state(sim, max_steps=DEFAULT_MAX_STEPS if max_steps is None else max(max_steps, 2),
                                  progress=show_progress())
        else:
            result = sim.run(end_time=max_windows * window, max_steps=max_steps,
                             steady_tolerance=STEADY_TOLERANCE, steady_window=window, record_every=5,
                             progress=show_progress())
    except Exception as error:  # SimulationDiverged or the neighbour search refusing a blown-up skin
        raise RuntimeError(
            f"bed D/dp = {case.diameter_ratio:g}, {across:.4g} across, g = {body_acceleration:.4g} m/s^2: the SPH "
            f"run stopped at step {sim.state.step + 1}: {type(error).__name__}: {error}") from error
    return sim, result


def run_packed_bed(case: PackedBed, resolution: float, max_steps_per_velocity: int | None = None,
                   solver: str = STEADY_SOLVER) -> dict[str, Any]:
    """SPH through the bed at ``case.body_forces`` body forces: permeability, radial profiles.

    ``resolution``: SPH particles across the tube diameter D asked for; the lattice is
    fitted to the case's packing (:func:`validation.beds.geometry.sph_bed_geometry`) and
    realises ``particles_across`` (within half a spacing over the box). Steps:

    1. The case's packing; its porosity eps gives the Ergun estimate k_est (seed eq. 2).
    2. A first run from rest at rho g_1 = mu c U / k_est (c = CALIBRATION_FRACTION)
       gives k_1 = mu U_1 / (rho g_1). With fixed particles and no convective term
       (``BED_SPH_PARAMETERS``) the discrete problem is linear in the force, so k_1 is
       the bed's permeability and one run is enough (``body_forces`` = 1).
    3. With ``body_forces`` = N > 1, N - 1 more runs at rho g_i = mu U_i / k_1 aimed at
       U_i = i / (N - 1) U (:func:`target_fractions`), in increasing order, each from rest
       (Anderson) or from the previous state with velocities and pressure scaled by the
       force ratio (time stepping); k is then
       the slope of the Darcy fit dP/L = (mu / k) U through the origin over all N runs
       (:func:`validation.beds.darcy.darcy_fit`, seed Fig. 5), and
       ``force_dependence`` = max_i |k_i / k - 1| says how far from linear the scheme is:
       it can fail where something in it is not linear in the force (the wall
       repulsion, a clipped pressure) or a run was not steady; ``force_ratio`` is k of
       the last run over k of the first.
    Steady window (time stepping): max(2 k_est / nu, MIN_WINDOW_STEPS time steps); step
    (or accelerated step) caps below COARSE_RESOLUTION: COARSE_STEP_CAPS.
    4. Radial profiles: porosity of the packing (exact, ``radial_porosity_profile``), SPH
       fluid fraction sum(m/rho)/V_annulus and the local superficial axial velocity over U
       (:func:`radial_bins`, bin = one particle spacing) at the last run.

    Returns porosity (of the packing), sph_porosity (sum m/rho over the tube volume),
    permeability, pressure_gradient (at the case's velocity), ergun_permeability,
    k_<correlation> for each wall correlation, the per-run lists (``darcy_velocity``,
    ``darcy_pressure_gradient``, ``steps_per_velocity``, ``steady_per_velocity``),
    ``all_steady``, with N > 1 darcy_r2, force_dependence and force_ratio, the profiles (distances in
    particle diameters), wall_time_s and its parts (``geometry_wall_s``: the packing and
    the lattice; ``setup_wall_s``: the simulations' set-up and the lattice relaxation;
    ``solve_wall_s``: the steps), iterations. ``max_steps_per_velocity`` caps the
    steps of each run (tests). ``solver``: how each run reaches its steady state
    (STEADY_SOLVERS; with "anderson" every force is solved from rest and the record's
    ``fixed_point_residual_per_velocity`` gives each solve's last residual, None for
    time-stepped runs).
    """
    start = time.perf_counter()
    geometry = sph_bed_geometry(case, resolution)
    geometry_wall = time.perf_counter() - start
    packing, lattice = geometry.packing, geometry.lattice
    dp = packing.mean_particle_diameter
    porosity = packing.porosity()
    k_est = permeability_ergun(porosity, dp)
    nu = case.viscosity / case.density
    # interstitial velocity U / eps, times 3 for the fastest pores: the repulsion scale
    velocity_scale = 3.0 * case.superficial_velocity / porosity
    across = lattice.particles_across(geometry.tube_diameter)

    first_cap, next_cap = (step_caps(resolution) if max_steps_per_velocity is None
                           else (max_steps_per_velocity, max_steps_per_velocity))
    min_window = 2.0 * k_est / nu

    def superficial(result) -> float:
        return float(tube_superficial_velocity(result.superficial_velocity[2], geometry.tube_diameter,
                                               lattice.box_side))

    g = float(body_accelerations(case, k_est, [CALIBRATION_FRACTION])[0])
    run_start = time.perf_counter()
    sim, result = steady_run(geometry, case, g, min_window, velocity_scale, None, max_steps=first_cap,
                             solver=solver)
    first_velocity = superficial(result)
    if not first_velocity > 0:
        raise RuntimeError(f"the first run gave a superficial velocity {first_velocity:g} m/s <= 0")
    k_first = case.viscosity * first_velocity / (case.density * g)
    velocities, gradients = [first_velocity], [case.density * g]
    steps, steady = [int(result.steps)], [bool(result.steady)]
    residuals = [result.fixed_point_residual]
    solve_wall = [float(result.wall_time_s)]
    run_wall = time.perf_counter() - run_start
    state, previous_g = result.state, g
    for fraction in target_fractions(case.body_forces):
        g = float(case.viscosity * fraction * case.superficial_velocity / (k_first * case.density))
        if solver == "anderson":  # from rest: each force solved on its own
            state = None
        else:
            ratio = g / previous_g
            state = state.copy()
            state.velocities *= ratio
            state.pressure *= ratio
        run_start = time.perf_counter()
        sim, result = steady_run(geometry, case, g, min_window, velocity_scale, state, max_steps=next_cap,
                                 solver=solver)
        run_wall += time.perf_counter() - run_start
        solve_wall.append(float(result.wall_time_s))
        state, previous_g = result.state, g
        velocities.append(superficial(result))
        gradients.append(case.density * g)
        steps.append(int(result.steps))
        steady.append(bool(result.steady))
        residuals.append(result.fixed_point_residual)
    save_fields(result, "sph-packed-bed")  # the last run's particles

    record: dict[str, Any] = {}
    if len(velocities) > 1:
        fit = darcy_fit(velocities, gradients, case.viscosity)
        permeability = float(fit["permeability"])
        each = case.viscosity * np.asarray(velocities) / np.asarray(gradients)
        record.update(darcy_r2=float(fit["r2"]), darcy_slope=float(fit["slope"]),
                      force_dependence=float(np.max(np.abs(each / permeability - 1.0))),
                      force_ratio=float(each[-1] / each[0]))
    else:
        permeability = k_first

    s = result.state
    volume = sim.mass / s.density
    tube_volume = 0.25 * math.pi * geometry.tube_diameter ** 2 * geometry.length
    sph_porosity = float(volume.sum() / tube_volume)
    u_last = velocities[-1]
    bins = radial_bins(s.positions, s.velocities[:, 2], volume / geometry.length, geometry.tube_diameter,
                       geometry.spacing, axis_xy=geometry.axis_xy)
    wall_eps, eps_profile = radial_porosity_profile(packing, bin_width=dp / 10.0)

    record.update({
        "porosity": float(porosity),
        "sph_porosity": sph_porosity,
        "permeability": permeability,
        "pressure_gradient": float(case.viscosity * case.superficial_velocity / permeability),
        "superficial_velocity": case.superficial_velocity,
        **bed_correlations(porosity, dp, geometry.tube_diameter),
        "particle_diameter": float(dp),
        "diameter_ratio_packing": float(packing.d_ratio),
        "n_spheres": int(packing.n_spheres),
        "bed_length": float(packing.length),
        "bed_length_dp": float(packing.length / dp),
        "bed_length_note": geometry.note,
        "lattice_particles_across": float(across),
        "sph_periods": int(lattice.periods),
        "darcy_velocity": velocities,
        "darcy_pressure_gradient": gradients,
        "steps_per_velocity": steps,
        "steady_per_velocity": steady,
        "all_steady": bool(all(steady)),
        "steady_solver": solver,
        "fixed_point_residual_per_velocity": residuals,
        "steady_window_s": float(max(min_window, MIN_WINDOW_STEPS * result.time_step)),
        "profile_porosity_wall_distance_dp": (wall_eps / dp).tolist(),
        "profile_porosity": eps_profile.tolist(),
        "profile_velocity_wall_distance_dp": (bins["distance"] / dp).tolist(),
        "profile_velocity_ratio": (bins["density"] / u_last).tolist(),
        "profile_interstitial_velocity_ratio": (bins["mean"] / u_last).tolist(),
        "profile_sph_porosity": bins["fraction"].tolist(),
        "n_particles": int(result.n_fluid),
        "time_step": float(result.time_step),
        "mean_ppe_iterations": float(result.mean_ppe_iterations),
        "iterations": int(sum(steps)),
        "geometry_wall_s": geometry_wall,
        "setup_wall_s": run_wall - sum(solve_wall),
        "solve_wall_s": sum(solve_wall),
        "wall_time_s": time.perf_counter() - start,
    })
    return record
