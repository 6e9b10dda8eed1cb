"""Physical and numerical parameters of an ISPH run, validated on construction."""

import math
from dataclasses import dataclass, field

from .kernels import kernel_code

#: h / L0 the solver accepts, per kernel. Below the lower bound the kernel support spans
#: fewer than three particle spacings and the summations of eqs 15-18 lose consistency;
#: above the upper bound the cost grows as (h/L0)^dim with no gain in accuracy. The seed
#: uses 1.4 (Table 2) and 1.5 (text of section 2).
STABLE_H_OVER_SPACING = {"quintic": (1.0, 2.0), "wendland_c2": (1.5, 3.0)}


@dataclass(frozen=True)
class FluidProperties:
    """A Newtonian fluid: ``density`` [kg/m^3], dynamic ``viscosity`` [Pa s]."""

    density: float = 1000.0
    viscosity: float = 1.0e-3

    def __post_init__(self):
        if not self.density > 0:
            raise ValueError(f"density must be positive (kg/m^3), got {self.density}")
        if not self.viscosity > 0:
            raise ValueError(f"viscosity must be positive (Pa s), got {self.viscosity}")

    @property
    def kinematic_viscosity(self):
        return self.viscosity / self.density


@dataclass(frozen=True)
class SPHParameters:
    """Numerical parameters of the projection scheme.

    particle_spacing: L0, the initial lattice spacing [m].
    h_over_spacing: smoothing length over L0 (seed: 1.5, Table 2: 1.4).
    kernel: 'quintic' (seed eq 20) or 'wendland_c2'.
    viscous_model: 'morris' (Morris, Fox & Zhu 1997, the default) or 'stress' (the seed's
        eqs 17-18). Measured on start-up plane Poiseuille with mirror walls (n = 20 across
        the channel): 'morris' stays within 1.5 % of the series, while 'stress' grows an
        odd-even mode in the first wall layers (first layer 12x the series at t = 0.5 s).
    eta_over_h: the regularisation eta of eq 27, in units of h (seed: 0.1).
    time_step: dt [s]; None takes the largest stable one (``time_step_limits``).
    ppe_rtol, ppe_maxiter: BiCGSTAB tolerance (relative to the right-hand side) and cap.
    preconditioner: 'jacobi', 'ilu' or 'none' for the pressure Poisson equation.
    repulsion_strength: epsilon of eq 30 [m^2/s^2]; None takes the square of the
        velocity scale given to the run (``velocity_scale``).
    repulsion_radius: cut-off of eq 30 in units of L0. The seed uses L0 itself; our lattice
        starts the first fluid layer half a spacing off the wall (``wall_gap``), and with
        a cut-off of L0 eq 30 would throw that layer off the wall at t = 0 (a force of
        ~4000 epsilon / L0). The default, 0.5, makes the force act only on particles that
        come closer to the wall than they started.
    shifting: Fickian particle shifting (Lind et al. 2012), on by default. The projection
        enforces div v = 0 only, so in any flow whose streamlines are not straight lines the
        particles drift into clusters and voids and the density errors grow unchecked.
        Measured on the square array of cylinders (c = 0.1, n = 40 across the cell):
        without shifting the particles leave the disc's surface, the mean density rises
        ~4 % and F/(mu U) = 14.4 against Sangani-Acrivos 24.81 (-42 %; n = 20-24 blow
        up); with it 24.25 (-2.3 %), converging at about order 1.5 (-6.5 % at n = 20).
        On a uniform lattice (plane Poiseuille) the shift is zero to round-off: the
        Poiseuille errors are identical with and without it.
    shifting_coefficient: A of Lind et al. (D = A h |v|_max dt). Stronger shifting reorders
        the particles faster: cylinder array c = 0.1, F/(mu U) error at n = 20/24/40 is
        -6.5/-4.8/-2.3 % with A = 2 and -4.8/-2.9/-1.6 % with A = 6; Table 1 sphere at
        n = 16, K at t = 0.05 s (still rising): 1.82 unshifted, 2.31 (A = 2), 2.49 (A = 6),
        against 2.8419 (all without ``relax_initial_lattice``, which does more: 2.599 at
        A = 2, steady). The default stays at 2 (the walls cases were validated with it);
        on Taylor-Green A = 6 is needed to keep the lattice from clumping (see
        ``pressure_gradient``), and A = 10 is unstable there (KE/exact 0.26 at t = 2,
        nx = 50: D = 2.5 h^2 per step).
    shifting_anti_clumping: R of the anti-clumping weight 1 + R (W_ij / W(L0))^4 on each
        pair of the shifting's concentration gradient during the run (Lind et al. 2012 use
        R = 0.2; ``sph.shifting``; ``relax_particles`` keeps the plain gradient). 0 (the
        default) is the plain gradient, with which the walls cases were validated.
        Measured on Taylor-Green (difference gradient, A = 6, KE/exact at t = 0.5 / 1 / 2):
        R = 0: nx = 25 0.88/0.85/0.86, nx = 50 0.92/0.90/0.91, nx = 100 0.98/0.98/0.99;
        R = 0.2: nx = 25 0.89/0.87/0.89, nx = 50 0.95/0.94/0.95, nx = 100 0.99/0.99/1.00.
        Without it some pairs of particles come closer than 0.1 L0 near the stagnation
        points (1 % of the particles at nx = 50, t = 0.6), and neither the pressure nor the
        plain shifting, both proportional to grad W, which vanishes at r = 0, part them.
    pressure_gauge: which of the pressures that solve the PPE (all walls and periodic
        boundaries are Neumann: it is defined up to a constant) the step uses: 'zero_mean'
        or 'non_negative' (shifted so that its minimum is zero). The symmetric gradient of
        eq 16 depends on the constant: where pressures are negative the pair force is
        attractive and lets particles clump (tensile instability). Measured on Taylor-Green
        (nx = 50, Re = 100, with shifting): 'zero_mean' loses 14 % of the kinetic energy by
        t = 1 and then bursts or blows up; 'non_negative' is stable to t = 2 but loses 35 %.
        The difference form (``pressure_gradient``) does not depend on the gauge at all.
    pressure_gradient: the form of -grad P / rho in the correction (eq 23). 'symmetric' (the
        default, the seed's eq 16): -sum_j m_j (P_j/rho_j^2 + P_i/rho_i^2) grad_i W_ij.
        'difference': -(1/rho_i) sum_j (m_j/rho_j) (P_j - P_i) grad_i W_ij, which no constant
        in P changes (the two gauges give identical runs), so it adds no background-pressure
        pair force. Measured on Taylor-Green (Re = 100, shifting, kinetic energy over
        exp(-16 pi^2 t / Re) at t = 0.5 / 1 / 2; see tests/test_sph_taylor_green.py):
        symmetric, non-negative gauge, A = 2: nx = 25 0.81/0.78/0.79, nx = 50 0.83/0.76/0.65
        (the particles clump near the stagnation points: summation-density std 0.6 at t = 1,
        the energy jumps once near t = 1.3); symmetric, non-negative, A = 6: nx = 25
        0.85/0.82/0.83, nx = 50 0.87/0.83/0.84; difference, A = 2: nx = 50 0.91/0.85/0.80
        (clumps, jumps by 30 %); difference, A = 6: nx = 25 0.88/0.85/0.86, nx = 50
        0.92/0.90/0.91, nx = 100 0.98/0.98/0.99, monotone, the error falling with
        resolution (with ``shifting_anti_clumping`` = 0.2 as well: nx = 50 0.95/0.94/0.95).
        What is left at nx = 25-50 depends mostly on dt (A = 6, halving it: nx = 25
        0.93/0.92/0.95, nx = 50 0.94/0.93/0.95): the projection removes
        (dt^2 / 2) |grad P / rho|^2 per step (energy budget measured per stage of the
        step). The walls, sphere and bed cases keep 'symmetric' (validated with it).
    wall_gap: lattice points closer than this many L0 to a solid are not filled.
    wall_model: the type-1 wall particles. 'mirror' (the default, the seed's): images of
        the fluid particles near a solid, reflected through its surface. 'dummy': fixed
        particles on the fluid's lattice inside the solids, down to the depth of the
        kernel support, carrying the values of the fluid particle nearest their image
        (``sph.walls``). On a plane wall whose lattice is aligned with it the two are the
        same at t = 0; in pores narrower than the kernel support the mirrors leave the
        support mostly empty and the scheme blows up (measured in validation/bed_runs.py),
        the dummies fill it. With dummies the eq-30 repulsion acts between the fluid and
        the dummies with the seed's cut-off L0 (``operators.wall_particle_repulsion``;
        ``repulsion_radius`` is then unused).
    relax_initial_lattice: before the first step of a run with solids, relax the lattice
        by shifting at rest (:meth:`sph.solver.Simulation.relax_particles`), which fills
        the empty shell the lattice cut leaves at curved walls. Measured on the cylinder
        array (c = 0.1, n = 20): F/(mu U) error -6.5 % -> -2.7 % and steady state in 605
        steps instead of 1860 (the slow drift was the arrangement settling). At plane walls
        and without solids the lattice is already relaxed and it stops after one pass.
    fixed_particles: Eulerian steps for creeping flow: the particles stay where
        ``relax_particles`` left them and only velocity and pressure evolve (eqs 21-28;
        no position update, eq 29, no shifting, and no eq 30 repulsion, whose only job is
        to keep moving particles off the walls). The convective term that moving
        particles carry, (v . grad) v, is then left out: an O(Re) error, for flows with
        Re << 1 only (a steady Stokes flow does not depend on where the particles sit, so
        a fixed arrangement changes nothing but the drift). Why: in a bed at D/dp = 15.1
        (32 across) the moving particles' summation-density spread grew from 0.18 % to
        0.72 % of rho0 over 350 steps and U fell by 6 % with it, and neither shifting (D =
        A h |v|max dt is ~4e-4 A h^2 per step in such a flow) nor a density-invariant PPE
        source held it (see the issue notes); Lind & Stansby (2016, J. Comput. Phys. 326)
        use fixed particles in the same way. Off by default (the seed's Lagrangian scheme).
    dummy_velocity: what a dummy wall particle's velocity is the opposite of: 'nearest',
        the fluid particle nearest its image through the surface (the seed's mirror rule),
        or 'interpolated', the kernel (Shepard) interpolant of the fluid velocity at the
        image point (``sph.walls.dummy_image_interpolation``), which puts the no-slip
        surface where the geometry has it instead of up to L0 / 2 off.
    skin_over_h: Verlet-list skin in units of h.
    """

    particle_spacing: float
    h_over_spacing: float = 1.5
    kernel: str = "quintic"
    viscous_model: str = "morris"
    eta_over_h: float = 0.1
    time_step: float | None = None
    ppe_rtol: float = 1.0e-8
    ppe_maxiter: int = 2000
    preconditioner: str = "jacobi"  # Taylor-Green nx = 100: ILU (spilu each step) 22x slower
    repulsion_strength: float | None = None
    repulsion_radius: float = 0.5
    shifting: bool = True
    shifting_coefficient: float = 2.0
    shifting_anti_clumping: float = 0.0
    wall_gap: float = 0.5
    wall_model: str = "mirror"
    relax_initial_lattice: bool = True
    pressure_gauge: str = "zero_mean"
    pressure_gradient: str = "symmetric"
    fixed_particles: bool = False
    dummy_velocity: str = "nearest"
    skin_over_h: float = 0.1
    extra: dict = field(default_factory=dict, compare=False, hash=False)

    def __post_init__(self):
        if not self.particle_spacing > 0:
            raise ValueError(f"particle_spacing must be positive (m), got {self.particle_spacing}")
        kernel_code(self.kernel)
        lo, hi = STABLE_H_OVER_SPACING[self.kernel]
        if not lo <= self.h_over_spacing <= hi:
            raise ValueError(
                f"h_over_spacing must lie in [{lo}, {hi}] for the {self.kernel} kernel, "
                f"got {self.h_over_spacing}"
            )
        if self.viscous_model not in ("stress", "morris"):
            raise ValueError(f"viscous_model must be 'stress' or 'morris', got {self.viscous_model!r}")
        if not 0 < self.eta_over_h <= 1:
            raise ValueError(f"eta_over_h must lie in (0, 1], got {self.eta_over_h}")
        if self.time_step is not None and not self.time_step > 0:
            raise ValueError(f"time_step must be positive (s), got {self.time_step}")
        if not 0 < self.ppe_rtol < 1:
            raise ValueError(f"ppe_rtol must lie in (0, 1), got {self.ppe_rtol}")
        if self.preconditioner not in ("jacobi", "ilu", "none"):
            raise ValueError(
                f"preconditioner must be 'jacobi', 'ilu' or 'none', got {self.preconditioner!r}")
        if self.pressure_gauge not in ("zero_mean", "non_negative"):
            raise ValueError(f"pressure_gauge must be 'zero_mean' or 'non_negative', got {self.pressure_gauge!r}")
        if not self.shifting_anti_clumping >= 0:
            raise ValueError("shifting_anti_clumping must be non-negative, got "
                             f"{self.shifting_anti_clumping}")
        if self.pressure_gradient not in ("symmetric", "difference"):
            raise ValueError("pressure_gradient must be 'symmetric' or 'difference', got "
                             f"{self.pressure_gradient!r}")
        if self.wall_model not in ("mirror", "dummy"):
            raise ValueError(f"wall_model must be 'mirror' or 'dummy', got {self.wall_model!r}")
        if self.dummy_velocity not in ("nearest", "interpolated"):
            raise ValueError(f"dummy_velocity must be 'nearest' or 'interpolated', got {self.dummy_velocity!r}")
        if not 0 <= self.wall_gap < 1:
            raise ValueError(f"wall_gap must lie in [0, 1) (units of L0), got {self.wall_gap}")
        if not 0 < self.repulsion_radius <= 1:
            raise ValueError(f"repulsion_radius must lie in (0, 1] (units of L0), got {self.repulsion_radius}")
        if not 0 < self.skin_over_h <= 1:
            raise ValueError(f"skin_over_h must lie in (0, 1], got {self.skin_over_h}")

    @property
    def smoothing_length(self):
        return self.h_over_spacing * self.particle_spacing


def time_step_limits(smoothing_length, kinematic_viscosity, body_acceleration, max_speed=0.0):
    """Stable explicit time steps [s], by name.

    viscous: 0.125 h^2 / nu (Morris, Fox & Zhu 1997, eq 10);
    force: 0.25 sqrt(h / |g|) (Monaghan 1992; Morris et al. 1997, eq 11);
    cfl: 0.25 h / |v|_max (Courant condition on the particle motion; ISPH has no sound speed).

    >>> lim = time_step_limits(1e-5, 1e-6, 0.0)
    >>> round(lim["viscous"], 9), lim["force"], lim["cfl"]
    (1.25e-05, inf, inf)
    """
    h = smoothing_length
    limits = {"viscous": 0.125 * h * h / kinematic_viscosity}
    limits["force"] = 0.25 * math.sqrt(h / body_acceleration) if body_acceleration > 0 else math.inf
    limits["cfl"] = 0.25 * h / max_speed if max_speed > 0 else math.inf
    return limits
