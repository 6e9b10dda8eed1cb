"""The incompressible SPH projection scheme of the seed paper (eqs 21-29).

Before the first step, with solids present, the lattice is relaxed at rest
(:meth:`Simulation.relax_particles`; ``SPHParameters.relax_initial_lattice``). Then one
step from t to t + dt:

1. density rho_t by summation (eq 15) and the viscous acceleration (eqs 17-18, or Morris);
2. predictor v* = v_t + (div tau / rho + g + f_rep) dt and r* = r_t + v* dt (eqs 21-22),
   where f_rep is the type-2 wall repulsion (eq 30);
3. density rho* at r* (eq 15), div v* (eq 28), the pressure Poisson equation
   -L(P) = -div v* / dt with the Shao-Lo Laplacian L (eqs 26-27) solved by BiCGSTAB;
4. correction v_{t+1} = v* - grad P / rho* dt (eqs 23-24, 16; or the difference form,
   ``SPHParameters.pressure_gradient``);
5. r_{t+1} = r_t + (v_t + v_{t+1}) dt / 2 (eq 29).
6. Fickian particle shifting (Lind et al. 2012; ``SPHParameters.shifting``, on by default):
   without it the particles cluster away from curved walls and the drag is far too low.
7. With ``target_superficial_velocity``, the uniform velocity that restores the flow rate,
   folded into the body force (:meth:`Simulation._hold_flow_rate`).

With ``SPHParameters.fixed_particles`` (creeping flow only) steps 5 and 6 and the eq-30
repulsion are skipped and r* = r: the particles stay where the initial relaxation put them.

The solids enter every kernel sum through the wall particles of a
:class:`~sph.wall_models.WallModel` (``SPHParameters.wall_model``: the seed's mirrors or
fixed dummies), which the scheme composes without knowing which one it has.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from . import operators as ops
from .arrays import max_displacement, max_row_norm, wrap_periodic
from .geometry import BALL, Ball, Domain, Tube, keep_off_solids, signed_distances
from .kernels import SUPPORT_RADIUS, kernel_code
from .neighbours import neighbour_lists
from .parameters import FluidProperties, SPHParameters, time_step_limits
from .ppe import PressureSolve, PressureSolveError, solve_pressure
from .shifting import shift_positions
from .wall_models import DummyWalls, MirrorWalls, WallModel
from .walls import surface_points

# Steps of motion the neighbour-list skin holds (see Simulation._rebuild).
SKIN_STEPS = 4.0


class SimulationDiverged(RuntimeError):
    """A run that cannot go on: NaN, a particle inside a solid, or the PPE not converging.

    ``step`` is the step that failed, ``reason`` says why, ``last_state`` is the
    :class:`State` at the end of the last good step.
    """

    def __init__(self, step: int, reason: str, last_state: State):
        super().__init__(f"step {step}: {reason}")
        self.step = step
        self.reason = reason
        self.last_state = last_state


@dataclass
class State:
    """Fluid particles at one time: positions, velocities, pressure, density (SI)."""

    time: float
    step: int
    positions: np.ndarray
    velocities: np.ndarray
    pressure: np.ndarray
    density: np.ndarray

    def copy(self) -> State:
        """A deep copy (the arrays copied)."""
        return State(self.time, self.step, self.positions.copy(), self.velocities.copy(),
                     self.pressure.copy(), self.density.copy())


@dataclass
class BodyForce:
    """Force of the fluid on one solid [N] (per unit depth in 2D), from the surface stresses."""

    solid: int
    pressure: np.ndarray
    viscous: np.ndarray

    @property
    def total(self) -> np.ndarray:
        """Pressure plus viscous force [N]."""
        return self.pressure + self.viscous


@dataclass
class History:
    """Quantities recorded during a run, one entry per recorded step."""

    time: list = field(default_factory=list)
    superficial_velocity: list = field(default_factory=list)
    kinetic_energy: list = field(default_factory=list)
    ppe_iterations: list = field(default_factory=list)
    ppe_residual: list = field(default_factory=list)
    body_acceleration: list = field(default_factory=list)

    def arrays(self) -> dict[str, np.ndarray]:
        """Each recorded quantity as an array, first axis the recorded steps."""
        return {k: np.asarray(v) for k, v in self.__dict__.items()}


@dataclass
class Result:
    """What a run returns: the final state, its history and derived quantities."""

    state: State
    history: History
    superficial_velocity: np.ndarray
    body_forces: list
    steps: int
    steady: bool
    wall_time_s: float
    time_step: float
    n_fluid: int
    mean_ppe_iterations: float
    body_acceleration: np.ndarray
    density: float
    viscosity: float
    cell_volume: float
    #: With :func:`sph.steady.steady_state`: |v_{n+1} - v_n| / |v_1 - v_0| of its last step
    #: (v_1 - v_0: the first step from rest); None for a time-stepped run.
    fixed_point_residual: float | None = None

    @property
    def mean_pressure_gradient(self) -> np.ndarray:
        """Equivalent mean pressure gradient [Pa/m]: body force per fluid volume, rho g.

        A flow driven by a body force rho g on the fluid has the same velocity field as one
        driven by a mean pressure gradient of magnitude rho g (pressure = periodic part
        minus rho g . x); this is the G of Darcy's law and of K = G L^3 / (6 pi mu a U).
        """
        return self.density * self.body_acceleration

    def write_vtk(self, path: str) -> None:
        """Write the particles and their fields as a VTK file (ParaView) through meshio."""
        from .io import write_particles_vtk

        write_particles_vtk(path, self.state)


class Simulation:
    """An ISPH run on a :class:`~sph.geometry.Domain`.

    body_acceleration: g [m/s^2] per axis (the driving body force per unit mass).
    velocity_scale: expected largest speed [m/s], which sets the repulsion strength of
        eq 30 (epsilon = velocity_scale^2) unless given in the parameters.
    initial_velocity: a function of the positions (n, dim) -> (n, dim), default rest.
    target_superficial_velocity: drive at a fixed flow rate instead of a fixed force [m/s].
        The body acceleration keeps its direction, ``body_acceleration`` is only its first
        value, and each step it is corrected so that the superficial velocity along it
        equals the target (see :meth:`_hold_flow_rate`); ``history.body_acceleration``
        records it, and steady state is judged on it.

    The wall particles are those of ``params.wall_model`` (``walls``, a
    :class:`~sph.wall_models.WallModel`); the type-2 surface points (``wall_points``,
    ``wall_area``, ``wall_solid``, ``wall_normal``) are the quadrature of the traction on
    the solids (:meth:`body_forces`) whatever the model.
    """

    def __init__(self, domain: Domain, fluid: FluidProperties, params: SPHParameters,
                 body_acceleration: Sequence[float] | np.ndarray,
                 velocity_scale: float | None = None,
                 initial_velocity: Callable[[np.ndarray], np.ndarray] | None = None,
                 target_superficial_velocity: float | None = None):
        if not isinstance(fluid, FluidProperties):
            raise TypeError("fluid must be a FluidProperties")
        if not isinstance(params, SPHParameters):
            raise TypeError("params must be an SPHParameters")
        self.domain = domain
        self.fluid = fluid
        self.params = params
        self.dim = domain.dim
        g = np.asarray(body_acceleration, dtype=float)
        if g.shape != (self.dim,):
            raise ValueError(f"body_acceleration must have {self.dim} components, got {g.shape}")
        self.g = g
        if target_superficial_velocity is not None:
            if not np.any(g):
                raise ValueError("target_superficial_velocity needs a non-zero body_acceleration "
                                 "to give the direction of the flow")
            if not target_superficial_velocity > 0:
                raise ValueError("target_superficial_velocity must be positive (m/s), got "
                                 f"{target_superficial_velocity}")
        self.target_superficial_velocity = target_superficial_velocity
        (self.lower, self.length, self.periodic, self.kind, self.solid_params) = domain.arrays()
        self._check_solids_fit()
        self.kernel = kernel_code(params.kernel)
        self.h = params.smoothing_length
        self.support = SUPPORT_RADIUS[self.kernel] * self.h
        self.base_skin = params.skin_over_h * self.h
        self.skin = self.base_skin
        self.eta = params.eta_over_h * self.h
        spacing = params.particle_spacing
        self.mass = fluid.density * spacing ** self.dim

        x = self._lattice()
        if x.shape[0] == 0:
            raise ValueError("the fluid domain is empty: no lattice point lies in the fluid")
        v = np.zeros_like(x) if initial_velocity is None else np.asarray(
            initial_velocity(x), dtype=float).reshape(x.shape)
        self.n_fluid = x.shape[0]
        if velocity_scale is None:
            velocity_scale = float(np.abs(v).max()) if np.any(v) else 0.0
        if not velocity_scale >= 0:
            raise ValueError(f"velocity_scale must be non-negative (m/s), got {velocity_scale}")
        self.velocity_scale = velocity_scale
        self.repulsion = (params.repulsion_strength if params.repulsion_strength is not None
                          else velocity_scale ** 2)

        nu = fluid.kinematic_viscosity
        limits = time_step_limits(self.h, nu, float(np.linalg.norm(g)), velocity_scale)
        self.time_step_limits = limits
        dt_max = min(limits.values())
        if params.time_step is None:
            self.dt = dt_max
        else:
            for name, lim in limits.items():
                if params.time_step > lim:
                    raise ValueError(
                        f"time_step {params.time_step:.3e} s exceeds the {name} limit "
                        f"{lim:.3e} s (see sph.parameters.time_step_limits)")
            self.dt = params.time_step

        self.wall_points, self.wall_area, self.wall_solid, self.wall_normal = surface_points(
            domain, spacing)
        self.walls: WallModel
        if params.wall_model == "dummy":
            self.walls = DummyWalls(domain, spacing, self.kernel, self.h, self.support,
                                    params.dummy_velocity)
        else:
            self.walls = MirrorWalls(domain, self.wall_points, spacing,
                                     params.repulsion_radius * spacing)
        self.state = State(0.0, 0, x, v, np.zeros(self.n_fluid), np.full(self.n_fluid, fluid.density))
        self.history = History()
        self.relaxation = None  # (iterations, last shift / h) of relax_particles, once run
        # Neighbour lists over the fluid and wall particles, by _rebuild before the first
        # operator is evaluated: rows for the fluid particles (CSR indptr, indices), each
        # pair once (pairs, sph.operators.half_list), the fluid particle each of the
        # extended particles takes its values from (parent_of), and the positions they
        # were built at (_list_positions; None: no list yet).
        self.indptr: np.ndarray | None = None
        self.indices: np.ndarray | None = None
        self.pairs: tuple | None = None
        self.parent_of: np.ndarray | None = None
        self._list_positions: np.ndarray | None = None
        # The PPE solves, by step: the matrix storage reused from step to step, and the
        # last two solutions (the starting guess, _pressure_guess; None before them).
        self._ppe_buffers: tuple | None = None
        self._last_ppe: PressureSolve | None = None
        self._previous_ppe: PressureSolve | None = None

    @property
    def dummy_walls(self) -> bool:
        """Whether the wall particles are fixed dummies (``SPHParameters.wall_model``) and
        there are solids for them to fill."""
        return isinstance(self.walls, DummyWalls) and self.kind.size > 0

    # -- set-up -----------------------------------------------------------------------
    def _check_solids_fit(self) -> None:
        for s in self.domain.solids:
            if isinstance(s, Ball):
                for a in range(self.dim):
                    if self.periodic[a] and 2 * s.radius > self.length[a]:
                        raise ValueError(
                            f"a ball of radius {s.radius:g} m does not fit the cell: its "
                            f"diameter exceeds the period length[{a}] = {self.length[a]:g} m")
            if isinstance(s, Tube):
                for a in range(3):
                    if a != s.axis and 2 * s.radius > self.length[a] * (1 + 1e-12):
                        raise ValueError(
                            f"a tube of radius {s.radius:g} m does not fit the box: its "
                            f"diameter exceeds length[{a}] = {self.length[a]:g} m")

    def _lattice(self) -> np.ndarray:
        """Cartesian lattice of spacing L0, kept where it lies in the fluid."""
        spacing = self.params.particle_spacing
        axes = []
        for a in range(self.dim):
            n = self.length[a] / spacing
            if abs(n - round(n)) > 1e-6 * n:
                raise ValueError(
                    f"length[{a}] = {self.length[a]:g} m must be a multiple of "
                    f"particle_spacing = {spacing:g} m")
            n = int(round(n))
            axes.append(self.lower[a] + (np.arange(n) + 0.5) * spacing)
        grid = np.meshgrid(*axes, indexing="ij")
        x = np.column_stack([g.ravel() for g in grid])
        if self.kind.size:
            phi, _ = signed_distances(x, self.kind, self.solid_params, self.length, self.periodic)
            x = x[phi >= (self.params.wall_gap - 1e-9) * spacing]
        return np.ascontiguousarray(x)

    # -- neighbour lists --------------------------------------------------------------
    def update_neighbour_lists(self, positions: np.ndarray | None = None) -> None:
        """Rebuild the neighbour lists and the wall particles for fluid particles at
        ``positions`` (n_fluid, dim) [m], default the state's, unless the lists already
        hold them (no particle moved half the skin since they were built)."""
        x = self.state.positions if positions is None else positions
        if self._needs_rebuild(x):
            self._rebuild(x)

    def summation_density(self, positions: np.ndarray | None = None) -> np.ndarray:
        """Summation density (eq 15) [kg/m^3] of the fluid particles at ``positions``
        (n_fluid, dim) [m], default the state's, with the wall particles of the run."""
        x = self.state.positions if positions is None else positions
        self.update_neighbour_lists(x)
        return self._density(self.walls.extend_positions(x), self._masses())

    def _needs_rebuild(self, *positions: np.ndarray) -> bool:
        if self._list_positions is None:
            return True
        limit = 0.5 * self.skin
        for x in positions:
            moved = max_displacement(x, self._list_positions, self.length, self.periodic)
            if moved * self.walls.skin_factor > limit:
                return True
        return False

    def _rebuild(self, x: np.ndarray, v: np.ndarray | None = None) -> None:
        # The skin must hold a few steps of motion (times the wall model's skin factor:
        # mirrors behind a concave wall move faster than their parents), else the list
        # would be rebuilt every step; creeping flows keep the base skin and rebuild rarely.
        if v is not None and v.size:
            step_motion = max_row_norm(v) * self.dt
            self.skin = max(self.base_skin,
                            SKIN_STEPS * self.walls.skin_factor * step_motion)
        self.walls.rebuild(x, self.support + self.skin, self.skin)
        x_all = self.walls.extend_positions(x)
        # Rows for the fluid particles only: no operator is evaluated at a wall particle.
        self.indptr, self.indices = neighbour_lists(x_all, self.lower, self.length,
                                                    self.periodic, self.support + self.skin,
                                                    n_self=self.n_fluid)
        # each pair once, for the operators that are symmetric sums (sph.operators.half_list)
        self.pairs = ops.half_list(self.n_fluid, self.indptr, self.indices)
        self.parent_of = np.concatenate([np.arange(self.n_fluid), self.walls.parent])
        self._list_positions = x.copy()

    def _masses(self) -> np.ndarray:
        return self.walls.masses(self.n_fluid, self.mass)

    # -- one step ---------------------------------------------------------------------
    def _density(self, x_all: np.ndarray, mass_all: np.ndarray) -> np.ndarray:
        return ops.density_summation(self.n_fluid, x_all, mass_all, *self.pairs, self.length,
                                     self.periodic, self.kernel, self.h)

    def _viscous_acceleration(self, x_all: np.ndarray, v: np.ndarray, rho: np.ndarray,
                              mass_all: np.ndarray) -> np.ndarray:
        v_all = self.walls.extend_velocity(v)
        rho_all = self.walls.extend_scalar(rho)
        mu = self.fluid.viscosity
        if self.params.viscous_model == "morris":
            return ops.morris_viscous_acceleration(
                self.n_fluid, x_all, v_all, mass_all, rho_all, *self.pairs, self.length,
                self.periodic, self.kernel, self.h, mu, self.eta)
        grad = ops.velocity_gradient(self.n_fluid, x_all, v_all, mass_all, rho_all, self.indptr,
                                     self.indices, self.length, self.periodic, self.kernel, self.h)
        mu_grad = mu * grad
        tau_fluid = mu_grad + np.transpose(mu_grad, (0, 2, 1))
        tau_all = np.concatenate([tau_fluid, self.walls.stress(mu_grad)])
        return ops.stress_divergence(self.n_fluid, x_all, tau_all, mass_all, rho_all, self.indptr,
                                     self.indices, self.length, self.periodic, self.kernel, self.h)

    def _repulsion(self, x: np.ndarray) -> np.ndarray | float:
        if self.wall_points.shape[0] == 0 or self.repulsion == 0.0:
            return 0.0
        return self.walls.repulsion(x, self.pairs, self.repulsion)

    def _wrap(self, x: np.ndarray) -> np.ndarray:
        return wrap_periodic(x, self.lower, self.length, self.periodic)

    def step(self) -> None:
        """Advance one time step; raises :class:`SimulationDiverged` on failure."""
        s = self.state
        dt = self.dt
        x, v = s.positions, s.velocities
        if self._needs_rebuild(x):
            self._rebuild(x, v)
        x_all = self.walls.extend_positions(x)
        mass_all = self._masses()
        rho = self._density(x_all, mass_all)
        fixed = self.params.fixed_particles
        # eq 30 keeps moving particles off the walls; on fixed ones it would only be a force
        acc = self._viscous_acceleration(x_all, v, rho, mass_all) + self.g
        if not fixed:
            acc = acc + self._repulsion(x)
        v_star = v + acc * dt
        if not np.all(np.isfinite(v_star)):
            raise SimulationDiverged(s.step + 1, "non-finite velocity in the predictor (eq 21)",
                                     s.copy())
        self._check_speed(v_star, s, "in the predictor (eq 21)")
        if fixed:  # r* = r: the lists, positions and density of the step's start hold
            x_star, xs_all, rho_star = x, x_all, rho
        else:
            x_star = self._wrap(x + v_star * dt)
            if self._needs_rebuild(x_star):
                self._rebuild(x_star, v_star)
            xs_all = self.walls.extend_positions(x_star)
            mass_all = self._masses()
            rho_star = self._density(xs_all, mass_all)
        rho_star_all = self.walls.extend_scalar(rho_star)
        row_ptr, row_end, cols, vals, div = ops.poisson_system(
            self.n_fluid, xs_all, self.walls.extend_velocity(v_star), mass_all, rho_star_all,
            self.parent_of, self.indptr, self.indices, self.length, self.periodic, self.kernel,
            self.h, self.eta, buffers=self._ppe_buffers)
        self._ppe_buffers = (cols, vals)
        try:
            sol = solve_pressure(row_ptr, cols, vals, -div / dt, self._pressure_guess(s),
                                 self.params.ppe_rtol, self.params.ppe_maxiter,
                                 self.params.preconditioner,
                                 rhs_scale=self._rhs_scale(v_star), row_end=row_end)
        except PressureSolveError as err:
            raise SimulationDiverged(s.step + 1, f"the pressure Poisson equation did not "
                                     f"converge: {err}", s.copy()) from err
        p = sol.pressure
        p = p - (p.min() if self.params.pressure_gauge == "non_negative" else p.mean())
        gradient = (ops.pressure_acceleration_difference
                    if self.params.pressure_gradient == "difference" else ops.pressure_acceleration)
        acc_p = gradient(self.n_fluid, xs_all, self.walls.extend_scalar(p), mass_all, rho_star_all,
                         *self.pairs, self.length, self.periodic, self.kernel, self.h)
        v_new = v_star + acc_p * dt
        x_new = x if fixed else self._wrap(x + 0.5 * (v + v_new) * dt)
        if self.params.shifting and not fixed:
            x_new, v_new = self._shift(x_new, v_new, rho_star)
        self._check(x_new, v_new, s)
        if self.target_superficial_velocity is not None:
            v_new = self._hold_flow_rate(v_new, rho_star)
        self.state = State(s.time + dt, s.step + 1, x_new, v_new, p, rho_star)
        self._previous_ppe = self._last_ppe
        self._last_ppe = sol

    def step_from(self, velocities: np.ndarray, body_acceleration: np.ndarray | None = None,
                  keep: bool = False, pressure_guess: np.ndarray | None = None) -> tuple[State, PressureSolve]:
        """One fixed-particle step from ``velocities`` (n_fluid, dim) [m/s] at the present
        positions, with ``body_acceleration`` [m/s^2] (default the run's) and the PPE started
        from ``pressure_guess`` [Pa] (a raw solution, default zero). Returns the new state and
        its pressure solve. The simulation's state, body force and pressure history are left
        as they were unless ``keep``.

        With fixed particles and the zero-mean gauge this step is affine in ``velocities``:
        the map whose fixed point :func:`sph.steady.steady_state` solves.
        """
        if not self.params.fixed_particles:
            raise ValueError("step_from needs SPHParameters.fixed_particles=True (a step then leaves "
                             "the particles where they are)")
        v = np.asarray(velocities, dtype=float)
        if v.shape != self.state.velocities.shape:
            raise ValueError(f"velocities must have shape {self.state.velocities.shape}, got {v.shape}")
        saved = (self.state, self.g, self._last_ppe, self._previous_ppe)
        s = self.state
        try:
            if body_acceleration is not None:
                self.g = np.asarray(body_acceleration, dtype=float)
            # step >= 1: held particles were checked against the solids at the first step
            guess = np.zeros(self.n_fluid) if pressure_guess is None else np.asarray(pressure_guess, dtype=float)
            self.state = State(s.time, max(s.step, 1), s.positions, v, guess, s.density)
            self._last_ppe = self._previous_ppe = None
            self.step()
            new, solve = self.state, self._last_ppe
        finally:
            self.state, self.g, self._last_ppe, self._previous_ppe = saved
        if keep:
            self.state = State(new.time, s.step + 1, new.positions, new.velocities, new.pressure, new.density)
            self._last_ppe, self._previous_ppe = solve, None
        return new, solve

    def _pressure_guess(self, s: State) -> np.ndarray:
        """Starting guess of the PPE: the raw solutions of the last two steps extrapolated
        linearly in time (the previous one alone on the first steps, or where the particle
        count changed). A pressure that evolves smoothly (a decaying vortex, a flow being
        set up) is then predicted to second order, not first; a steady one is unchanged."""
        last = self._last_ppe
        if last is None:
            return s.pressure
        previous = self._previous_ppe
        if previous is None or previous.pressure.shape != last.pressure.shape:
            return last.pressure
        return 2.0 * last.pressure - previous.pressure

    def _hold_flow_rate(self, v: np.ndarray, rho: np.ndarray) -> np.ndarray:
        """Add the uniform velocity that restores the target flow rate; fold it into g.

        A body force accelerates every fluid particle alike, so the increment Delta that
        brings the superficial velocity back to the target is a body acceleration
        Delta / dt applied over the step; it is added to g for the next steps (an integral
        controller with gain 1 / dt). For the mean flow, whose relaxation time k / nu
        (Darcy) is what makes a fixed-force run slow to settle, this is dead-beat: g takes
        its sustaining value after one step, and only the pore-scale modes, which decay
        faster, remain to be waited for.
        """
        direction = self.g / np.linalg.norm(self.g)
        volume = self.mass / rho
        current = float((volume @ v) @ direction) / self.domain.volume
        delta = (self.target_superficial_velocity - current) * self.domain.volume / volume.sum()
        self.g = self.g + (delta / self.dt) * direction
        return v + delta * direction

    def _rhs_scale(self, v_star: np.ndarray) -> float:
        speed = max_row_norm(v_star)
        return math.sqrt(self.n_fluid) * speed / (self.h * self.dt)

    def _shift(self, x: np.ndarray, v: np.ndarray, rho: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Fickian shifting of Lind et al. (2012): dr = -D grad C, D = A h |v|max dt.

        ``rho`` is the step's density at r* (see :mod:`sph.shifting` for why not at x).
        """
        if self._needs_rebuild(x):
            self._rebuild(x, v)
        x_all = self.walls.extend_positions(x)
        mass_all = self._masses()
        vmax = max_row_norm(v)
        diffusivity = self.params.shifting_coefficient * self.h * vmax * self.dt
        x_new, v_new = shift_positions(self.n_fluid, x_all, self.walls.extend_velocity(v), mass_all,
                                       self.walls.extend_scalar(rho), *self.pairs, self.length,
                                       self.periodic, self.kernel, self.h, diffusivity,
                                       0.2 * self.h, self.params.shifting_anti_clumping,
                                       self.params.particle_spacing)
        return self._wrap(x_new), v_new

    def _check(self, x: np.ndarray, v: np.ndarray, s: State) -> None:
        if not (np.all(np.isfinite(v)) and np.all(np.isfinite(x))):
            raise SimulationDiverged(s.step + 1, "non-finite velocity or position", s.copy())
        self._check_speed(v, s, "after the correction (eq 23)")
        # held particles never move: their distance to the solids is the first step's
        if self.kind.size and not (self.params.fixed_particles and s.step > 0):
            phi, which = signed_distances(x, self.kind, self.solid_params, self.length,
                                          self.periodic)
            worst = int(np.argmin(phi))
            if phi[worst] < -0.5 * self.params.particle_spacing:
                raise SimulationDiverged(
                    s.step + 1, f"fluid particle {worst} is {-phi[worst]:.3e} m inside solid "
                    f"{which[worst]} (more than half a particle spacing)", s.copy())

    def _check_speed(self, v: np.ndarray, s: State, where: str) -> None:
        """A particle crossing half a smoothing length in one step: the run has blown up."""
        speed = max_row_norm(v)
        if speed * self.dt > 0.5 * self.h:
            raise SimulationDiverged(
                s.step + 1, f"a particle moves {speed * self.dt / self.h:.2f} h in one step "
                f"{where} (speed {speed:.3e} m/s): twice the CFL limit 0.25 h / |v|",
                s.copy())

    # -- initial arrangement ----------------------------------------------------------
    def relax_particles(self, max_iterations: int = 400, tolerance: float = 2e-4,
                        diffusion_number: float = 0.5) -> tuple[int, float]:
        """Relax the initial lattice next to curved walls by Fickian shifting at rest.

        The lattice is cut at ``wall_gap`` L0 from the solids. At a plane wall whose
        lattice points sit at half spacings that is exact, but at a curved one the points
        cut away leave a shell about one spacing thick (half in the fluid, half among the
        mirrors) with no particle in it: the summation density of the first layer is
        0.75-0.81 rho0 on the seed's sphere cell, and the viscous coupling to the mirrors
        across the empty shell is too weak, which lowers the drag. Shifting without flow
        (dr = -D grad C with D = ``diffusion_number`` h^2 per iteration, each shift capped at
        0.05 h, the wall particles those of the wall model at each iteration, no particle
        inside the eq-30 radius of a surface point with mirror walls, none nearer than half
        ``wall_gap`` L0 to a solid) fills the shell. It stops when the largest shift falls
        below ``tolerance`` h. Measured on the sphere cell at n = 20: the
        first-layer density goes 0.81 -> 0.98 rho0 (the bulk 0.99 -> 0.98, the fluid
        volume being fixed), the largest shift is 7e-4 h after 50 iterations.

        Shifting at rest is the iterative particle packing used to start SPH runs in
        complex geometry (Colagrossi et al. 2012, Comput. Phys. Commun. 183:1641, relax
        particles by a pseudo-time evolution before the physical run); here the pseudo-time
        evolution is the solver's own shifting operator. Returns (iterations, largest
        shift / h of the last iteration). Call it before the first step.
        """
        if self.state.step != 0:
            raise RuntimeError("relax_particles must be called before the first step")
        if not max_iterations >= 1:
            raise ValueError(f"max_iterations must be at least 1, got {max_iterations}")
        if not tolerance > 0:
            raise ValueError(f"tolerance must be positive, got {tolerance}")
        if not 0 < diffusion_number <= 1:
            raise ValueError(f"diffusion_number must lie in (0, 1], got {diffusion_number}")
        x = self.state.positions
        rest = np.zeros_like(x)
        largest = 0.0
        it = 0
        for it in range(1, max_iterations + 1):
            if self._needs_rebuild(x):
                self._rebuild(x)
            x_all = self.walls.extend_positions(x)
            mass_all = self._masses()
            rho = self._density(x_all, mass_all)
            x_new, _ = shift_positions(self.n_fluid, x_all, self.walls.extend_velocity(rest), mass_all,
                                       self.walls.extend_scalar(rho), *self.pairs, self.length,
                                       self.periodic, self.kernel, self.h,
                                       diffusion_number * self.h ** 2, 0.05 * self.h,
                                       correct_velocity=False)
            # Out of the reach of eq 30: a relaxed particle inside the repulsion radius of a
            # surface point is thrown off at the first step (measured: 14 m/s^2 against a
            # driving 1e-3 m/s^2 on the n = 12 disc cell), and never nearer than half the
            # wall gap to a solid, so that no particle nearly coincides with its mirror.
            # (dummy walls: eq 30 acts from the dummies, L0 away on the lattice, not from
            # the surface points)
            if self.repulsion > 0.0 and self.walls.repels_from_surface:
                self.update_neighbour_lists(x_new)
                self.walls.keep_off_surface(x_new)
            keep_off_solids(x_new, self.kind, self.solid_params, self.length, self.periodic,
                            0.5 * self.params.wall_gap * self.params.particle_spacing)
            d = x_new - x
            largest = float(np.sqrt(np.max(np.sum(d * d, axis=1)))) / self.h
            x = self._wrap(x_new)
            if largest < tolerance:
                break
        self._check(x, self.state.velocities, self.state)
        if self._needs_rebuild(x):
            self._rebuild(x)
        x_all = self.walls.extend_positions(x)
        self.state = State(0.0, 0, x, self.state.velocities, self.state.pressure,
                           self._density(x_all, self._masses()))
        self.relaxation = (it, largest)
        return it, largest

    # -- diagnostics ------------------------------------------------------------------
    def superficial_velocity(self, cell_volume: float | None = None) -> np.ndarray:
        """Sum of (m/rho) v over the fluid divided by the cell volume [m/s], per axis."""
        s = self.state
        vol = self.mass / s.density
        cell_volume = self.domain.volume if cell_volume is None else cell_volume
        return (vol[:, None] * s.velocities).sum(axis=0) / cell_volume

    def kinetic_energy(self) -> float:
        """Kinetic energy of the fluid particles [J] (per unit depth in 2D)."""
        s = self.state
        return 0.5 * self.mass * float(np.sum(s.velocities ** 2))

    def body_forces(self) -> list[BodyForce]:
        """Force of the fluid on each solid, from the stresses at its type-2 surface points.

        sigma = -P I + tau is interpolated (Shepard-normalised, fluid and mirror particles)
        at each surface point; the force is the sum of sigma . n dA, n pointing into the
        fluid, split into its pressure and viscous parts as in the seed.
        """
        if self.wall_points.shape[0] == 0:
            return []
        s = self.state
        x = s.positions
        if self._needs_rebuild(x):
            self._rebuild(x)
        x_all = self.walls.extend_positions(x)
        mass_all = self._masses()
        rho_all = self.walls.extend_scalar(s.density)
        mu = self.fluid.viscosity
        grad = ops.velocity_gradient(self.n_fluid, x_all, self.walls.extend_velocity(s.velocities),
                                     mass_all, rho_all, self.indptr, self.indices, self.length,
                                     self.periodic, self.kernel, self.h)
        mu_grad = mu * grad
        tau = np.concatenate([mu_grad + np.transpose(mu_grad, (0, 2, 1)),
                              self.walls.stress(mu_grad)])
        values = np.column_stack([self.walls.extend_scalar(s.pressure), tau.reshape(len(tau), -1)])
        ptr, idx = neighbour_lists(x_all, self.lower, self.length, self.periodic, self.support,
                                   queries=self.wall_points)
        at_wall = ops.shepard_interpolate(self.wall_points, x_all, values, mass_all, rho_all,
                                          ptr, idx, self.length, self.periodic, self.kernel,
                                          self.h)
        pw = at_wall[:, 0]
        tw = at_wall[:, 1:].reshape(-1, self.dim, self.dim)
        dA = self.wall_area[:, None]
        f_p = -pw[:, None] * self.wall_normal * dA
        f_v = np.einsum("nab,nb->na", tw, self.wall_normal) * dA
        forces = []
        for k in range(self.kind.size):
            sel = self.wall_solid == k
            forces.append(BodyForce(k, f_p[sel].sum(axis=0), f_v[sel].sum(axis=0)))
        return forces

    def _record(self) -> None:
        h = self.history
        h.time.append(self.state.time)
        h.superficial_velocity.append(self.superficial_velocity())
        h.kinetic_energy.append(self.kinetic_energy())
        sol = self._last_ppe
        h.ppe_iterations.append(sol.iterations if sol else 0)
        h.ppe_residual.append(sol.relative_residual if sol else 0.0)
        h.body_acceleration.append(self.g.copy())

    # -- driver -----------------------------------------------------------------------
    def prepare(self) -> None:
        """Relax the initial lattice around the solids (once, before the first step) where
        ``SPHParameters.relax_initial_lattice`` asks for it; :meth:`run` and
        :func:`sph.steady.steady_state` call it, so a caller rarely needs to."""
        if (self.state.step == 0 and self.params.relax_initial_lattice and self.kind.size
                and self.relaxation is None):
            self.relaxation = self.relax_particles()

    def run(self, end_time: float | None = None, max_steps: int | None = None,
            steady_tolerance: float | None = None, steady_window: float | None = None,
            record_every: int = 1, progress: bool = True,
            callback: Callable[[Simulation], None] | None = None) -> Result:
        """Advance until ``end_time``, ``max_steps`` or a steady state, whichever comes first.

        Steady state is declared when the superficial velocity (the body acceleration, at
        a target flow rate) changes by less than
        ``steady_tolerance`` (relative) over each of the last two windows of
        ``steady_window`` seconds, and the geometric extrapolation of the last three
        window values (an exponential approach) lies within the tolerance too.
        ``callback(sim)`` is called after every recorded step.
        """
        if end_time is None and max_steps is None and steady_tolerance is None:
            raise ValueError("give end_time, max_steps or steady_tolerance")
        if steady_tolerance is not None:
            if not 0 < steady_tolerance < 1:
                raise ValueError(f"steady_tolerance must lie in (0, 1), got {steady_tolerance}")
            if steady_window is None or not steady_window > 0:
                raise ValueError("steady_window (s) must be positive with steady_tolerance")
        n_steps = math.inf
        if end_time is not None:
            n_steps = int(math.ceil((end_time - self.state.time) / self.dt - 1e-9))
        if max_steps is not None:
            n_steps = min(n_steps, max_steps)
        self.prepare()
        bar = None
        if progress:
            from tqdm.auto import tqdm

            bar = tqdm(total=None if n_steps == math.inf else n_steps, unit="step",
                       desc="ISPH", leave=False)
        t0 = time.perf_counter()
        steady = False
        if not self.history.time:
            self._record()
        taken = 0
        try:
            while taken < n_steps:
                self.step()
                taken += 1
                if taken % record_every == 0 or taken == n_steps:
                    self._record()
                    if callback is not None:
                        callback(self)
                    if bar is not None:
                        u = self.history.superficial_velocity[-1]
                        bar.set_postfix(U=f"{np.linalg.norm(u):.4e}",
                                        ppe_it=self.history.ppe_iterations[-1])
                if bar is not None:
                    bar.update(1)
                if steady_tolerance is not None and self._is_steady(steady_tolerance,
                                                                    steady_window):
                    steady = True
                    break
        finally:
            if bar is not None:
                bar.close()
        wall = time.perf_counter() - t0
        it = np.asarray(self.history.ppe_iterations[1:], dtype=float)
        return Result(
            state=self.state, history=self.history,
            superficial_velocity=self.superficial_velocity(), body_forces=self.body_forces(),
            steps=self.state.step, steady=steady, wall_time_s=wall, time_step=self.dt,
            n_fluid=self.n_fluid, mean_ppe_iterations=float(it.mean()) if it.size else 0.0,
            body_acceleration=self.g, density=self.fluid.density,
            viscosity=self.fluid.viscosity, cell_volume=self.domain.volume)

    def _is_steady(self, tol: float, window: float) -> bool:
        t = np.asarray(self.history.time)
        if t.size < 3 or t[-1] - t[0] < 2 * window:
            return False
        # the quantity that still moves: the flow rate, or the force that holds it fixed
        u = np.asarray(self.history.superficial_velocity if self.target_superficial_velocity
                       is None else self.history.body_acceleration)
        direction = self.g / np.linalg.norm(self.g) if np.any(self.g) else np.eye(self.dim)[0]
        q = u @ direction
        u2 = q[-1]
        u1 = np.interp(t[-1] - window, t, q)
        u0 = np.interp(t[-1] - 2 * window, t, q)
        scale = abs(u2)
        if scale == 0.0:
            return False
        d1, d2 = u1 - u0, u2 - u1
        if abs(d2) > tol * scale or abs(d1) > tol * scale:
            return False
        if d1 != 0.0:
            r = d2 / d1
            if 0.0 < r < 1.0 and abs(d2 * r / (1.0 - r)) > tol * scale:
                return False
        return True


__all__ = ["Simulation", "SimulationDiverged", "State", "Result", "BodyForce", "History",
           "BALL"]
