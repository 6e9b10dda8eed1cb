"""The steady state of a creeping-flow ISPH run, solved for instead of waited for.

With fixed particles (``SPHParameters.fixed_particles``: no convective term, no shifting,
no repulsion) and the zero-mean pressure gauge, one step of the projection scheme is
affine in the velocity of the step's start,

    v_{n+1} = A v_n + c,

where c = v_1 is the first step from rest (the body force through the predictor and the
projection) and A is the step of the unforced problem (viscous predictor, then the
projection). Time stepping is the fixed-point iteration of this map, and its steady state
is the solution of

    (I - A) v = c,

which restarted GMRES (Saad & Schultz 1986, SIAM J. Sci. Stat. Comput. 7, 856;
``scipy.sparse.linalg.gmres``) solves without forming A: each product is one step
(:meth:`sph.solver.Simulation.step_from`). It is the same discrete steady state that time
stepping approaches, so the permeability does not depend on the choice beyond the two
stopping tests. Why it is faster: the steps needed grow with the slowest decay time of the
map over dt (the Darcy relaxation k / nu of the mean flow, the viscous decay of the largest
pore), while a Krylov method needs about the square root of that condition number. Each
product's pressure solve starts from zero, not from the last two steps' extrapolation, and
takes 4-6 times the iterations of a time step; the products are 6-7 times fewer (measured
on the study bed: docs/2026-12-17-sph-bed-sweep.md, "Steady state by GMRES"). The
products need the run's full PPE tolerance: with it loosened to 1e-6 GMRES stalls above
1e-4, since the map it sees is then not linear to that accuracy.

Stopping test: GMRES stops when its residual, |c - (I - A) v| = |step(v) - v|, falls
below ``rtol`` |c|, i.e. when one step from v changes it by less than ``rtol`` times the
first step from rest. The result's ``fixed_point_residual`` is that ratio recomputed by
one more step from the solution (not GMRES's own recurrence estimate); ``steady`` is
whether it is below ``rtol``.
"""

from __future__ import annotations

import time

import numpy as np
import scipy.sparse.linalg as spla

from .solver import Result, Simulation

#: GMRES relative tolerance on |step(v) - v| / |first step from rest|. At 1e-4 the
#: permeability of the study bed (40 across) agrees with the time-stepped steady state to
#: 1.3e-6 and the velocity field to 9e-5 (docs/2026-12-17-sph-bed-sweep.md).
DEFAULT_RTOL = 1e-4
#: Krylov vectors kept between restarts: memory restart x 8 B x (n_fluid x dim).
DEFAULT_RESTART = 40
#: Products (steps) after which the solve gives up and reports ``steady = False``.
DEFAULT_MAX_PRODUCTS = 400


def _check_linear(sim: Simulation) -> None:
    if not sim.params.fixed_particles:
        raise ValueError("steady_state needs SPHParameters.fixed_particles=True: only then is a step "
                         "affine in the velocity")
    if sim.params.pressure_gauge != "zero_mean":
        raise ValueError(f"steady_state needs pressure_gauge='zero_mean' (got {sim.params.pressure_gauge!r}): "
                         "'non_negative' subtracts the minimum, which is not linear")
    if sim.target_superficial_velocity is not None:
        raise ValueError("steady_state drives at a fixed body force; target_superficial_velocity must be None")


def steady_state(sim: Simulation, rtol: float = DEFAULT_RTOL, restart: int = DEFAULT_RESTART,
                 max_products: int = DEFAULT_MAX_PRODUCTS, progress: bool = True) -> Result:
    """Solve for the steady state of the fixed-particle run ``sim`` by GMRES; leave it in ``sim``.

    ``rtol`` in (0, 1): the stopping test of the module docstring. ``restart`` >= 1:
    Krylov vectors kept. ``max_products`` >= 2: steps allowed to GMRES (a restart cycle
    takes ``restart`` + 1: its last recomputes the true residual). Returns a
    :class:`sph.solver.Result` whose ``state`` is one step past the GMRES solution (its
    pressure is that step's), ``steps`` counts every step taken (the first from rest, the
    products, the check), ``mean_ppe_iterations`` is over those steps and
    ``fixed_point_residual`` is the recomputed residual. The state's ``time`` is not a
    physical time: a steady state has none.

    >>> import sph.setups
    >>> sim = sph.setups.plane_channel(12, fixed_particles=True, wall_model="dummy")
    >>> result = steady_state(sim, progress=False)
    >>> result.steady, result.fixed_point_residual < 1e-4, result.steps < 20
    (True, True, True)
    """
    _check_linear(sim)
    if not 0 < rtol < 1:
        raise ValueError(f"rtol must lie in (0, 1), got {rtol}")
    if restart < 1 or max_products < 2:
        raise ValueError(f"restart must be >= 1 and max_products >= 2, got {restart} and {max_products}")
    sim.prepare()
    if not sim.history.time:
        sim._record()
    start = time.perf_counter()
    shape = sim.state.velocities.shape
    unforced = np.zeros_like(sim.g)
    iterations: list[int] = []

    first, solve = sim.step_from(np.zeros(shape))
    iterations.append(solve.iterations)
    c = first.velocities.ravel()
    c_norm = float(np.linalg.norm(c))
    if not c_norm > 0:
        raise ValueError("the first step from rest does not move the fluid: no body force to solve for")
    # A product is evaluated on x scaled to the first step's largest speed, so that a unit
    # Krylov vector never trips the solver's CFL check; A is linear, so the scale divides out.
    speed = float(np.max(np.abs(c)))

    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=max_products, unit="product", desc="ISPH GMRES", leave=False)

    def product(x: np.ndarray) -> np.ndarray:
        top = float(np.max(np.abs(x)))
        if top == 0.0:
            return np.zeros_like(x)
        scale = speed / top
        new, solve = sim.step_from((scale * x).reshape(shape), unforced)
        iterations.append(solve.iterations)
        if bar is not None:
            bar.update(1)
        return x - new.velocities.ravel() / scale

    def report(residual: float) -> None:
        if bar is not None:
            bar.set_postfix(residual=f"{residual:.2e}")

    operator = spla.LinearOperator((c.size, c.size), matvec=product, dtype=float)
    # scipy's maxiter counts restart cycles, and each cycle ends with one product that
    # recomputes the true residual: a cycle costs restart + 1 products
    restart = min(restart, max_products - 1)
    try:
        x, _ = spla.gmres(operator, c, rtol=rtol, atol=0.0, restart=restart,
                          maxiter=max_products // (restart + 1), callback=report,
                          callback_type="pr_norm")
    finally:
        if bar is not None:
            bar.close()
    final, solve = sim.step_from(x.reshape(shape), keep=True)
    iterations.append(solve.iterations)
    residual = float(np.linalg.norm(final.velocities.ravel() - x)) / c_norm
    wall = time.perf_counter() - start
    sim._record()
    return Result(
        state=sim.state, history=sim.history, superficial_velocity=sim.superficial_velocity(),
        body_forces=sim.body_forces(), steps=len(iterations), steady=residual < rtol, wall_time_s=wall,
        time_step=sim.dt, n_fluid=sim.n_fluid, mean_ppe_iterations=float(np.mean(iterations)),
        body_acceleration=sim.g, density=sim.fluid.density, viscosity=sim.fluid.viscosity,
        cell_volume=sim.domain.volume, fixed_point_residual=residual)


__all__ = ["steady_state", "DEFAULT_RTOL", "DEFAULT_RESTART", "DEFAULT_MAX_PRODUCTS"]
