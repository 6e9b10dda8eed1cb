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

    def __post_init__(self) -> None:
        if not self.density > 0:
            raise ValueError(f"density must be positive (kg/m^3), got {self.density}")
        if not self.viscosity > 0:
            raise ValueError(f"viscosity must be positive (Pa s), got {self.viscosity}")

    @property
    def kinematic_viscosity(self) -> float:
        """nu = mu / rho [m^2/s]."""
        return self.viscosity / self.density


@dataclass(frozen=True)
class SPHParameters:
    """Numerical parameters of the projection scheme; validated on construction.

    Lengths are in metres, times in seconds. Why each default is what it is (the
    measurements that chose them) is in docs/2026-12-17-sph-parameters-history.md.

    particle_spacing: L0 [m], the spacing of the initial lattice; > 0.
    h_over_spacing: the smoothing length h over L0, within
        ``STABLE_H_OVER_SPACING[kernel]`` (seed: 1.5; its Table 2: 1.4).
    kernel: 'quintic' (seed eq 20) or 'wendland_c2'.
    viscous_model: 'morris' (Morris, Fox & Zhu 1997; the default) or 'stress' (the seed's
        eqs 17-18, the divergence of the interpolated stress).
    eta_over_h: the regularisation eta of eq 27 in units of h, in (0, 1] (seed: 0.1).
    time_step: dt [s] > 0; None takes the largest stable one (:func:`time_step_limits`);
        a larger one than those limits is refused by the solver.
    ppe_rtol: BiCGSTAB tolerance, relative to the right-hand side, in (0, 1).
    ppe_maxiter: BiCGSTAB iteration cap; not converging is a divergence of the run.
    preconditioner: 'jacobi' (the default), 'ilu' or 'none', for the PPE.
    repulsion_strength: epsilon of eq 30 [m^2/s^2]; None takes the square of the run's
        ``velocity_scale``.
    repulsion_radius: cut-off of the eq-30 repulsion from the surface points, in units of
        L0, in (0, 1] (seed: 1; default 0.5, the first layer's distance at ``wall_gap``
        0.5). Mirror walls only: with dummies eq 30 acts from the dummies with cut-off L0.
    shifting: Fickian particle shifting (Lind et al. 2012, :mod:`sph.shifting`) after each
        step; on by default (without it the particles cluster in any flow whose
        streamlines are curved). No effect with ``fixed_particles``.
    shifting_coefficient: A of Lind et al.: D = A h |v|_max dt (default 2; Taylor-Green
        needs about 6).
    shifting_anti_clumping: R >= 0 of the anti-clumping weight 1 + R (W_ij / W(L0))^4 on
        each pair of the shifting's concentration gradient during the run; 0 (the default)
        is the plain gradient (Lind et al. use 0.2). ``relax_particles`` ignores it.
    pressure_gauge: the constant of the PPE solution (all boundaries are Neumann):
        'zero_mean' or 'non_negative' (minimum zero). Matters only with the 'symmetric'
        gradient, where negative pressures attract particles (tensile instability).
    pressure_gradient: the form of -grad P / rho in the correction (eq 23): 'symmetric'
        (the default, the seed's eq 16), -sum_j m_j (P_j/rho_j^2 + P_i/rho_i^2) grad_i W_ij,
        or 'difference', -(1/rho_i) sum_j (m_j/rho_j) (P_j - P_i) grad_i W_ij, which no
        constant in P changes.
    wall_gap: lattice points closer than this many L0 to a solid are not filled; in [0, 1).
    wall_model: the type-1 wall particles (:mod:`sph.wall_models`): 'mirror' (the default,
        the seed's), images of the fluid particles near a solid reflected through its
        surface; or 'dummy', fixed particles on the fluid's lattice inside the solids, down
        to the depth of the kernel support, carrying the values of the fluid at their
        image. Dummies are needed in pores narrower than the kernel support, where the
        mirrors leave the support mostly empty.
    relax_initial_lattice: before the first step of a run with solids, relax the lattice
        by shifting at rest (:meth:`sph.solver.Simulation.relax_particles`); on by default.
    fixed_particles: Eulerian steps for creeping flow: the particles stay where
        ``relax_particles`` left them and only velocity and pressure evolve (eqs 21-28; no
        position update, eq 29, no shifting, no eq-30 repulsion). The convective term is
        then left out: valid for Re << 1 only (an O(Re) error). Off by default (the seed's
        Lagrangian scheme).
    dummy_velocity: with dummy walls, what a dummy's velocity is the opposite of:
        'nearest' (the default), the fluid particle nearest its image through the surface;
        or 'interpolated', the Shepard interpolant of the fluid velocity at the image
        (:func:`sph.walls.dummy_image_interpolation`), which puts the no-slip surface
        where the geometry has it.
    skin_over_h: the smallest Verlet-list skin in units of h, in (0, 1].
    extra: free-form annotations, not used by the solver and not compared.
    """

    particle_spacing: float
    h_over_spacing: float = 1.5
    kernel: str = "quintic"
    viscous_model: str = "morris"
    eta_over_h: float = 0.1
    time_step: float | None = None
    ppe_rtol: float = 1.0e-8
    ppe_maxiter: int = 2000
    preconditioner: str = "jacobi"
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

    def __post_init__(self) -> None:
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
    def smoothing_length(self) -> float:
        """h [m]: ``h_over_spacing`` times ``particle_spacing``."""
        return self.h_over_spacing * self.particle_spacing


def time_step_limits(smoothing_length: float, kinematic_viscosity: float, body_acceleration: float,
                     max_speed: float = 0.0) -> dict[str, float]:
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
