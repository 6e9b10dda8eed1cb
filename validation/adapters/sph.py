"""The ``sph`` backend: each case on the ISPH solver of ``sph/``, case -> simulation -> quantities.

Resolution is the number of particles across the case's length scale: the cell side
(sphere and cylinder arrays), the channel height, the pipe diameter, the side of the
Taylor-Green box. The seed's Table 1 resolution, L0 = 6.25 um in a 200 um cell, is 32.

Steady cases are run until the superficial velocity settles (``sph.Simulation.run``
with a steady-state tolerance), over windows set by the slowest viscous relaxation of
the geometry, never for a fixed number of steps; the sphere cell holds its flow rate
instead and waits for the driving force to settle (:func:`run_sphere_array`).
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from validation.adapters.availability import missing_modules
from validation.adapters.fields import save_fields
from validation.adapters.progress import show_progress
from validation.adapters.resources import check_memory, check_steps, largest_fitting_resolution
from validation.adapters.sph_bed import BED_SPH_PARAMETERS, STEADY_TOLERANCE, run_packed_bed
from validation.beds.geometry import SEED_PACKING_RESOLUTION, sph_lattice
from validation.beds.porosity import mean_porosity_foumeny
from validation.cases import Case, CylinderArray, PackedBed, Pipe, PlanePoiseuille, SphereArray, TaylorGreen
from validation.resolution import Resolution, Runner, itself


def _sph():
    # lazily, so that the harness and the CLI work while sph/ is broken (validation.backends)
    import sph.setups

    return sph


def _common(result, start) -> dict[str, Any]:
    return {"iterations": int(result.steps), "wall_time_s": time.perf_counter() - start,
            "n_particles": int(result.n_fluid), "time_step": float(result.time_step),
            "mean_ppe_iterations": float(result.mean_ppe_iterations),
            "steady": bool(result.steady), "simulated_time": float(result.state.time)}


def _relaxation_time(permeability, kinematic_viscosity):
    """Time scale k / nu of the approach of a porous-medium flow to its steady state [s].

    The mean flow of a Darcy medium under a suddenly applied force obeys, to leading
    order, dU/dt = g - (nu / k) U, so it settles as exp(-nu t / k).
    """
    return permeability / kinematic_viscosity


def run_sphere_array(case: SphereArray, resolution: float) -> dict[str, Any]:
    from reference.analytic import sphere_array_drag_zick_homsy

    sph = _sph()
    n = int(round(resolution))
    expected_k = sphere_array_drag_zick_homsy(case.solid_fraction)
    sim = sph.setups.sphere_in_periodic_cell(
        n, cell_length=case.cell_length, sphere_diameter=case.sphere_diameter, reynolds=case.re,
        density=case.density, viscosity=case.viscosity, expected_drag_factor=expected_k,
        hold_flow_rate=True)
    a = case.sphere_radius
    permeability = 2 * a * a / (9 * case.solid_fraction * expected_k)
    tau = _relaxation_time(permeability, case.viscosity / case.density)
    start = time.perf_counter()
    # The flow rate is held (the case's Re exactly) and the force that holds it is judged
    # for steadiness: the mean flow's k / nu relaxation is gone, and what remains are the
    # pore-scale modes, which decay faster, hence windows of tau / 2. Measured at n = 16:
    # K = 2.5985 after 150 steps (2.2 tau) against 2.5990 after 865 steps (12.7 tau) with
    # the force fixed and windows of 2 tau.
    result = sim.run(end_time=30 * tau, steady_tolerance=STEADY_TOLERANCE, steady_window=0.5 * tau,
                     record_every=5, progress=show_progress())
    save_fields(result, "sph-sphere-array")
    u = float(result.superficial_velocity[0])
    g = float(result.mean_pressure_gradient[0])
    k_measured = g * case.cell_length ** 3 / (6 * math.pi * case.viscosity * a * u)
    force = result.body_forces[0]
    re_measured = case.density * u * case.sphere_diameter / case.viscosity
    return {
        "K": k_measured,
        "superficial_velocity": u,
        "pressure_gradient": g,
        "drag_pressure": float(force.pressure[0]),
        "drag_viscous": float(force.viscous[0]),
        "drag_total_traction": float(force.total[0]),
        "drag_coefficient": 24.0 * k_measured / re_measured,
        "re_measured": re_measured,
        "permeability": u * case.viscosity / g,
        **_common(result, start),
    }


def run_cylinder_array(case: CylinderArray, resolution: float) -> dict[str, Any]:
    from reference.analytic import cylinder_array_drag_sangani_acrivos

    sph = _sph()
    n = int(round(resolution))
    expected = cylinder_array_drag_sangani_acrivos(case.solid_fraction)
    length = case.cell_length
    speed = case.superficial_velocity
    g = expected * case.viscosity * speed / length ** 2 / case.density
    domain = sph.geometry.Domain((0.0, 0.0), (length, length), (True, True),
                                 (sph.geometry.Ball((0.5 * length, 0.5 * length),
                                                    0.5 * case.cylinder_diameter),))
    sim = sph.solver.Simulation(domain, sph.parameters.FluidProperties(case.density, case.viscosity),
                                sph.parameters.SPHParameters(length / n), (g, 0.0),
                                velocity_scale=3 * speed)
    tau = _relaxation_time(length ** 2 / expected, case.viscosity / case.density)
    start = time.perf_counter()
    result = sim.run(end_time=60 * tau, steady_tolerance=STEADY_TOLERANCE, steady_window=2 * tau,
                     record_every=5, progress=show_progress())
    save_fields(result, "sph-cylinder-array")
    u = float(result.superficial_velocity[0])
    grad = float(result.mean_pressure_gradient[0])
    force = result.body_forces[0]
    return {
        "F_over_mu_U": grad * length ** 2 / (case.viscosity * u),
        "superficial_velocity": u,
        "pressure_gradient": grad,
        "drag_pressure": float(force.pressure[0]),
        "drag_viscous": float(force.viscous[0]),
        "permeability": u * case.viscosity / grad,
        **_common(result, start),
    }


def run_plane_poiseuille(case: PlanePoiseuille, resolution: float) -> dict[str, Any]:
    from reference.analytic import poiseuille_plane_startup

    sph = _sph()
    n = int(round(resolution))
    sim = sph.setups.plane_channel(n, case.channel_height, case.body_force, case.density,
                                   case.viscosity, dim=2)
    start = time.perf_counter()
    result = sim.run(end_time=case.time, progress=show_progress())
    save_fields(result, "sph-plane-poiseuille")
    s = result.state
    y, u = s.positions[:, 1], s.velocities[:, 0]
    exact = poiseuille_plane_startup(y, s.time, case.channel_height, case.body_force,
                                     case.kinematic_viscosity)
    # the lattice keeps each particle layer at its height: average along the flow
    layers = np.round(y / (case.channel_height / n) - 0.5).astype(int)
    position = np.array([y[layers == k].mean() for k in np.unique(layers)])
    profile = np.array([u[layers == k].mean() for k in np.unique(layers)])
    period = sim.domain.length[0]
    volume = sim.mass / s.density
    return {
        "flow_rate": float((volume * u).sum() / period),
        "max_velocity": float(u.max()),
        # max |u_i - u(y_i, t)| over the particles / max u(y, t), as the FEM record
        "velocity_error": float(np.abs(u - exact).max() / np.abs(exact).max()),
        "profile_position": position.tolist(),
        "profile_velocity": profile.tolist(),
        **_common(result, start),
    }


def run_pipe(case: Pipe, resolution: float) -> dict[str, Any]:
    from reference.analytic import pipe_flow_rate

    sph = _sph()
    n = int(round(resolution))
    radius = 0.5 * case.diameter
    spacing = case.diameter / n
    cells = int(math.ceil(2 * 3.0 * 1.5 * 1.1 + 1))  # period > twice the neighbour cut-off
    g = case.pressure_gradient / case.density
    peak = case.pressure_gradient * radius ** 2 / (4 * case.viscosity)
    sim = sph.setups.tube_segment(n, case.diameter, cells * spacing, (), case.density, case.viscosity,
                                  body_acceleration=g, velocity_scale=peak)
    tau = radius ** 2 / (5.78 * case.viscosity / case.density)  # slowest mode, j_0,1^2 = 5.78
    start = time.perf_counter()
    result = sim.run(end_time=30 * tau, steady_tolerance=STEADY_TOLERANCE, steady_window=tau,
                     record_every=5, progress=show_progress())
    save_fields(result, "sph-pipe")
    s = result.state
    r = np.hypot(s.positions[:, 0] - radius, s.positions[:, 1] - radius)
    w = s.velocities[:, 2]
    exact = case.pressure_gradient * (radius ** 2 - r ** 2) / (4 * case.viscosity)
    length = sim.domain.length[2]
    q = float((sim.mass / s.density * w).sum() / length)
    q_exact = pipe_flow_rate(radius, case.pressure_gradient, case.viscosity)
    order = np.argsort(r)
    return {
        "flow_rate": q,
        "flow_rate_error": q / q_exact - 1.0,
        "max_velocity": float(w.max()),
        "velocity_error": float(np.abs(w - exact).max() / peak),
        "profile_position": r[order].tolist(),
        "profile_velocity": w[order].tolist(),
        **_common(result, start),
    }


def run_taylor_green(case: TaylorGreen, resolution: float) -> dict[str, Any]:
    sph = _sph()
    n = int(round(resolution))
    # shifting and a non-negative pressure: the only combination measured stable to t = 2
    # (sph.parameters.SPHParameters.pressure_gauge)
    sim = sph.setups.taylor_green(n, case.re, case.box_length, case.velocity_amplitude,
                                  case.density, shifting=True, pressure_gauge="non_negative")
    start = time.perf_counter()
    ke0 = sim.kinetic_energy()
    result = sim.run(end_time=case.end_time, record_every=5, progress=show_progress())
    save_fields(result, "sph-taylor-green")
    t = np.asarray(result.history.time)
    ke = np.asarray(result.history.kinetic_energy)
    # velocity decays as exp(b t): b is half the slope of ln KE (least squares through t = 0)
    b = 0.5 * float(np.sum(t * np.log(ke / ke0)) / np.sum(t * t))
    b_exact = sph.setups.taylor_green_decay_rate(case.re, case.box_length, case.velocity_amplitude)
    x, v = result.state.positions, result.state.velocities
    k = 2 * math.pi / case.box_length
    amp = case.velocity_amplitude * math.exp(b_exact * result.state.time)
    exact_u = -amp * np.cos(k * x[:, 0]) * np.sin(k * x[:, 1])
    exact_v = amp * np.sin(k * x[:, 0]) * np.cos(k * x[:, 1])
    err = np.sqrt((v[:, 0] - exact_u) ** 2 + (v[:, 1] - exact_v) ** 2).max() / amp
    return {
        "decay_rate": b,
        "decay_rate_exact": b_exact,
        "kinetic_energy_ratio": float(ke[-1] / ke0),
        "velocity_error": float(err),
        **_common(result, start),
    }


#: The seed's resolution of its two cases: L0 = 6.25 um in the 200 um cell (Table 1) and
#: across the 200 um tube (Table 2), the lattice its bed slices are rounded to.
SEED_RESOLUTION = SEED_PACKING_RESOLUTION

#: The packed bed's resolution threshold, particle diameters over the smoothing length, from
#: which the SPH's k lies within BED_STATED_ACCURACY of the LBM's limit on the same spheres on
#: every seed bed (what was measured, and where: the PackedBed Resolution below). The claims,
#: tiers and captions that speak of "resolved SPH" read it from here.
BED_RESOLVED_D_P_OVER_H = 23.1
#: The accuracy, relative, that the bed threshold states against its reference.
BED_STATED_ACCURACY = 0.05

#: How each case runs on this backend, when a run is resolved and what the seed used:
#: the one table the backend's ``cases`` and default resolutions come from.
RUNNERS: dict[type, Runner] = {
    SphereArray: Runner(
        run_sphere_array,
        Resolution("sphere_diameter_over_h", lambda case: case.sphere_diameter / case.cell_length / _h_over_spacing(case),
                   10.6, "5 % of the periodic-array K (Zick & Homsy)",
                   "claim sph-sphere-array-K (paper tier): within 5 % at the seed's 32 across, d = 10.7 h"),
        seed_resolution=SEED_RESOLUTION),
    CylinderArray: Runner(run_cylinder_array, fallback_resolution=40.0),
    PlanePoiseuille: Runner(run_plane_poiseuille, fallback_resolution=32.0),
    Pipe: Runner(run_pipe, fallback_resolution=16.0),
    TaylorGreen: Runner(
        run_taylor_green,
        Resolution("particles_across", itself, 100.0, "5 % on the decay rate",
                   "claim sph-taylor-green-decay-rate (paper tier): within 5 % at 100 across"),
        fallback_resolution=50.0),
    PackedBed: Runner(
        run_packed_bed,
        Resolution("d_p_over_h", lambda case: 1.0 / (case.diameter_ratio * _h_over_spacing(case)),
                   BED_RESOLVED_D_P_OVER_H,
                   f"{100 * BED_STATED_ACCURACY:.0f} % of the LBM's limit on the same packing (spheres whole): -0.9 "
                   "to +4.6 % on the eight seed beds' case packings at this threshold, whose limits carry bands of "
                   "1.4-5.4 % (claims sph-beds-resolved-k-vs-lbm and sph-bed-k-vs-lbm say by how much on a "
                   "campaign's runs); at d_p = 15.4 h 13-31 % high",
                   "the SPH on the eight seed beds' case packings at d_p = 23.1-23.3 h against the LBM's limits on "
                   "the same packings (docs/2026-12-17-sph-bed-sweep.md, 'The eight seed beds at d_p = 23.1 h'; the "
                   "limits: docs/2026-12-17-lbm.md, 'The fifth level at D/d_p = 5.8 and 15.1' and the sections it "
                   "names); until 2026-12-25 15.38, from the bed resolution study against the FEM "
                   "(docs/2026-12-13-sph-bed-runs.md, 'Resolution')"),
        seed_resolution=SEED_RESOLUTION),
}


# --- what a run needs, known before it starts ------------------------------------------

#: Cases whose box is periodic along every axis at the resolution's own length (one
#: cell): the neighbour search needs the period to exceed twice its cut-off.
_PERIODIC_CELLS = (SphereArray, CylinderArray, TaylorGreen)

#: The fewest particles across that any SPH setup takes (``sph.setups``).
MIN_RESOLUTION = 4

#: Spacings along the periodic axis of the channel and pipe setups (``sph.setups``,
#: ``run_pipe``): their period is set in spacings, not by the case.
_CHANNEL_PERIOD_CELLS = 12
_PIPE_PERIOD_CELLS = 11

#: Peak memory of a run = SPH_BASE_BYTES + points x (SPH_BYTES_PER_POINT +
#: SPH_BYTES_PER_NEIGHBOUR x neighbours per point). The base is the interpreter with
#: numpy, scipy and numba's compiled kernels (measured 0.20 GB); per point, the particle
#: arrays, and per neighbour the neighbour lists and pair quantities. Measured here,
#: 2026-12-17, as the growth of the peak RSS (``resource.getrusage``) over 3 steps after a
#: warm-up run in the same process: Taylor-Green at 300 across (90,000 points, 68
#: neighbours within 3 h + skin at h = 1.5 L0) +286 MB, 3.18 kB per point; the sphere
#: cell at 32 across (32,768 points, 421 neighbours) +373 MB, 11.4 kB per point. The two
#: give 1.6 kB + 23.3 B per neighbour; rounded up by about 20 % (see
#: validation.adapters.fem on why up). A packed bed's points are its particles, not its
#: box (:func:`bed_particles`): its fluid particles with their neighbours, its fixed
#: dummies at SPH_BYTES_PER_POINT alone, since the neighbour lists have rows for the fluid
#: only (sph.solver). On the eight bed runs of docs/2026-12-17-sph-bed-sweep.md, 0.40 to 1.76
#: million fluid particles (3.2-13.5 GB peak) this gives 1.05-1.13 x the measured peak,
#: where counting the box gave 2.4-2.7 x (docs/2026-12-25-sph-bed-memory.md).
SPH_BASE_BYTES = 0.25e9
SPH_BYTES_PER_POINT = 2000.0
SPH_BYTES_PER_NEIGHBOUR = 28.0


def _h_over_spacing(case: Case) -> float:
    from sph.parameters import SPHParameters  # lazily, as every sph import here

    return BED_SPH_PARAMETERS["h_over_spacing"] if isinstance(case, PackedBed) else SPHParameters.h_over_spacing


def _cutoff_over_spacing(case: Case) -> float:
    """Neighbour cut-off (kernel support 3 h plus the Verlet skin) over the spacing at the start of a run."""
    from sph.parameters import SPHParameters

    return _support_over_spacing(case) + SPHParameters.skin_over_h * _h_over_spacing(case)


def _support_over_spacing(case: Case) -> float:
    """The quintic kernel's support, 3 h, over the spacing."""
    return 3.0 * _h_over_spacing(case)


def minimum_resolution(case: Case) -> int:
    """Fewest particles across that the SPH backend runs ``case`` at.

    One periodic cell (sphere and cylinder arrays, Taylor-Green) must be longer than
    twice the neighbour cut-off (minimum image): n > 2 (3 + skin) h / L0, i.e. 10 at
    h = 1.5 L0. Channels, pipes and beds set their periodic length in spacings
    themselves, and take :data:`MIN_RESOLUTION`.
    """
    if isinstance(case, _PERIODIC_CELLS):
        return max(MIN_RESOLUTION, math.floor(2.0 * _cutoff_over_spacing(case)) + 1)
    return MIN_RESOLUTION


def lattice_points(case: Case, n: int) -> float:
    """Lattice points of the SPH box at ``n`` particles across: fluid, wall and solid alike.

    Solid-wall bands (mirror or dummy particles) add one kernel support on each side of
    a walled axis. An upper bound: particles inside the solids are counted. A packed bed,
    whose solids are most of its box, is counted by its particles instead: :func:`bed_particles`.
    """
    band = 2 * math.ceil(_cutoff_over_spacing(case))
    if isinstance(case, (SphereArray,)):
        return float(n) * n * n
    if isinstance(case, (CylinderArray, TaylorGreen)):
        return float(n) * n
    if isinstance(case, PlanePoiseuille):
        return float(max(_CHANNEL_PERIOD_CELLS, band + 1)) * (n + band)
    if isinstance(case, Pipe):
        return float(n + band) * (n + band) * _PIPE_PERIOD_CELLS
    if isinstance(case, PackedBed):
        raise ValueError("a packed bed is counted by its particles: bed_particles")
    raise ValueError(f"the sph backend does not run case {case.cli_name!r}")


def bed_particles(case: PackedBed, n: int) -> tuple[float, float]:
    """(fluid, dummy) particles of the SPH run of bed ``case`` at ``n`` across, estimated without its packing.

    The box holds the tube over :func:`validation.beds.geometry.sph_lattice`'s cells along;
    the fluid is Foumeny's mean porosity (seed eq 7) of the tube, and the spheres, as many
    as fill the rest, d_p wide. The dummies (``sph.wall_models.DummyWalls``) fill the solids
    to the kernel support plus half a spacing, b = (3 h + L0 / 2): a shell of that depth in
    each sphere (the whole sphere where it is thinner) and an annulus outside the tube. The
    shells are counted as if no two spheres touched, and the packing itself is not built
    (that takes 15 s at D/d_p = 15.1, and a resolution search asks for dozens of estimates).
    Against the particles that the case packings make at 32-349 across (D/d_p = 5.2-15.1,
    docs/2026-12-25-sph-bed-memory.md): the fluid -7 / +8 %, as Foumeny's porosity differs
    from the packings' (0.4158 against 0.4397 at 5.2, 0.3895 against 0.3594 at 15.1), and
    the dummies -5 / +3 %.

    >>> from validation.study.instances import paper_bed
    >>> fluid, dummies = bed_particles(paper_bed(11.6), 290)  # the run made 1,367,986 and 1,593,931
    >>> round(fluid / 1e6, 3), round(dummies / 1e6, 3)
    (1.426, 1.561)
    """
    # the lattice sph_bed_geometry fits to the case's slice
    lattice = sph_lattice(case.length_in_particle_diameters * case.particle_diameter, case.bed_diameter, n)
    spacing = lattice.spacing
    along = float(lattice.cells_along)
    tube_radius = 0.5 * case.bed_diameter / spacing  # in spacings, as every length below
    sphere_radius = 0.5 * case.particle_diameter / spacing
    porosity = mean_porosity_foumeny(case.diameter_ratio)
    tube = math.pi * tube_radius**2 * along
    band = _support_over_spacing(case) + 0.5
    spheres = (1.0 - porosity) * tube / (4.0 / 3.0 * math.pi * sphere_radius**3)
    shell = 4.0 / 3.0 * math.pi * (sphere_radius**3 - max(sphere_radius - band, 0.0) ** 3)
    annulus = math.pi * ((tube_radius + band) ** 2 - tube_radius**2) * along
    return porosity * tube, spheres * shell + annulus


def estimate_steps(case: Case, resolution: float) -> float | None:
    """Fewest time steps the SPH run of a time-dependent case takes: end time / the viscous limit.

    The plane-Poiseuille start-up and Taylor-Green run to the case's own time, with a
    step of at most 0.125 h^2 / nu (``sph.parameters.time_step_limits``), so the count
    grows as the resolution squared times the time; the steady cases stop on their own
    time scale and are bounded by their memory. None for those.
    """
    if isinstance(case, PlanePoiseuille):
        length, end_time = case.channel_height, case.time
    elif isinstance(case, TaylorGreen):
        length, end_time = case.box_length, case.end_time
    else:
        return None
    from sph.parameters import time_step_limits

    h = _h_over_spacing(case) * length / float(resolution)
    step = time_step_limits(h, case.kinematic_viscosity, 0.0)["viscous"]
    return end_time / step if step > 0 else math.inf  # h^2 underflows at absurd resolutions


def estimate_memory_bytes(case: Case, resolution: float) -> float:
    """Estimated peak memory [bytes] of the SPH run of ``case`` at ``resolution``.

    See :data:`SPH_BASE_BYTES`; neighbours per point: the volume (area in 2D) of the
    cut-off sphere in spacings. The points are :func:`lattice_points`, a bed's its
    particles (:func:`bed_particles`).

    >>> from validation.study.instances import paper_bed
    >>> round(estimate_memory_bytes(paper_bed(11.6), 290) / 1e9, 2)  # the run's peak: 10.29 GB
    11.21
    """
    n = int(resolution)
    cutoff = _cutoff_over_spacing(case)
    neighbours = math.pi * cutoff**2 if case.dimension == 2 else 4.0 / 3.0 * math.pi * cutoff**3
    per_fluid_point = SPH_BYTES_PER_POINT + SPH_BYTES_PER_NEIGHBOUR * neighbours
    if isinstance(case, PackedBed):
        fluid, dummies = bed_particles(case, n)
        return SPH_BASE_BYTES + fluid * per_fluid_point + dummies * SPH_BYTES_PER_POINT
    return SPH_BASE_BYTES + lattice_points(case, n) * per_fluid_point


class SPHBackend:
    """Adapter of the ISPH solver of ``sph/``.

    Resolution: particles across the characteristic length of the case (cell side,
    channel height, pipe diameter, Taylor-Green box side, bed diameter). The default is
    the resolution from which the suite has measured the answer to be within its stated
    accuracy (:data:`RUNNERS`; for a bed it depends on D/d_p: d_p must span 15.4
    smoothing lengths); the seed's, L0 = 6.25 um in a 200 um cell or tube (32 across;
    Navvab Kashani et al., Tables 1-2), is :meth:`seed_resolution`. Every record says
    whether its run is resolved (:func:`validation.resolution.accuracy_record`).
    """

    name = "sph"
    cases: frozenset[type] = frozenset(RUNNERS)

    def default_resolution(self, case: Case) -> float:
        return RUNNERS[type(case)].default_resolution(case)

    def seed_resolution(self, case: Case) -> float | None:
        """The seed paper's resolution of ``case``, or None where it ran no such case."""
        return RUNNERS[type(case)].seed_resolution

    def accuracy(self, case: Case, resolution: float) -> dict[str, Any]:
        """Whether ``resolution`` resolves ``case`` here, and by what measure."""
        return RUNNERS[type(case)].accuracy(case, resolution)

    def unavailable_reason(self) -> str | None:
        return missing_modules("sph", "sph.setups")

    def resolution_range(self, case: Case) -> tuple[float, float]:
        """(fewest, most) particles across for ``case``: :func:`minimum_resolution`, and the
        largest resolution whose memory estimate fits this machine and whose step count
        (:func:`estimate_steps`) is allowed."""
        low = minimum_resolution(case)
        return low, largest_fitting_resolution(lambda n: estimate_memory_bytes(case, n), low,
                                               lambda n: estimate_steps(case, n))

    def check(self, case: Case, resolution: float) -> float:
        """Refuse what this backend cannot run (ValueError naming ``resolution``); return the memory estimate.

        The resolution is a particle count: a non-integral one is refused rather than
        rounded (the record would show 8.4 for the run at 8, and 8.4 and 8 would be two
        cache entries of one run). Then :func:`minimum_resolution` and the memory
        (:func:`estimate_memory_bytes`).
        """
        if type(case) not in RUNNERS:
            raise ValueError(f"the sph backend does not run case {case.cli_name!r}")
        if not (isinstance(resolution, (int, float)) and math.isfinite(resolution)
                and float(resolution).is_integer()):
            raise ValueError(f"resolution = {resolution!r}: the sph resolution is a number of particles across, "
                             "an integer")
        low = minimum_resolution(case)
        if resolution < low:
            raise ValueError(f"resolution = {resolution:g} is too coarse for {case.cli_name} on sph: allowed "
                             f"resolution >= {low} particles across")
        what = f"sph {case.cli_name} at resolution {resolution:g}"
        check_steps(estimate_steps(case, resolution), what)
        return check_memory(estimate_memory_bytes(case, resolution), what)

    def run(self, case: Case, resolution: float) -> dict[str, Any]:
        self.check(case, resolution)
        return {**RUNNERS[type(case)].run(case, resolution), **self.accuracy(case, resolution)}
