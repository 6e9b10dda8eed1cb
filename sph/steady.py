"""The steady state of a creeping-flow ISPH run, solved for instead of waited for.

With fixed particles (``SPHParameters.fixed_particles``: no convective term, no shifting,
no repulsion) and the zero-mean pressure gauge, one step of the projection scheme is
affine in the velocity of the step's start,

    v_{n+1} = G(v_n) = A v_n + c,

c being the first step from rest. Time stepping is the fixed-point iteration of G and
needs as many steps as its slowest mode takes to decay. :func:`steady_state` accelerates
the same iteration by Anderson mixing (Anderson 1965, J. ACM 12, 547; in the form of
Walker & Ni 2011, SIAM J. Numer. Anal. 49, 1715): each new iterate is the combination of
the last ``memory`` + 1 step outputs whose residuals f = G(v) - v combine to the smallest
norm. For a linear map this is GMRES on (I - A) v = c in disguise (Walker & Ni, section
4), so it needs about as few steps; unlike GMRES it needs no exact products, and that is
what makes it cheap here:

* The PPE of a step from the mixed iterate starts from the same combination of the
  steps' pressures. The pressure is affine in the step's start, so that guess is off only
  by the pressure of the mixed residual, which shrinks as the iteration converges.
* A step's pressure need not be solved to the run's tolerance (1e-8 by default): the
  steps use ``iteration_ppe_rtol`` (default 1e-6). The permeability does not notice (the
  study bed at 64 across: 2.400683e-12 against 2.400678e-12 with every step at 1e-8),
  while finishing at the run's tolerance, i.e. iterating on until a 1e-8 step's residual
  passes too, took 43 steps against 31 at 64 across for the same k to 3e-6.

Measured on the study bed (D/dp = 5.2, 64 across, one thread, quiet, side by side): 120
time steps and 245 s against 30 Anderson steps and 63 s for the same permeability (to
2e-5); GMRES with exact products (scipy) took 21 steps of ~6 x the PPE iterations; with
its products loosened to 1e-6 it stalled. At D/dp = 15.1 (522,707 particles, two threads)
40 steps against 145 (docs/2026-12-17-sph-bed-sweep.md, "Steady state by acceleration").

Written here rather than taken from ``scipy.optimize.anderson`` because the mixing
weights must also mix the pressure guesses, which scipy's solver does not expose.

Stopping test: |G(v) - v| < ``rtol`` |c|, one step changing the velocity by less than
``rtol`` times the first step from rest. ``Result.fixed_point_residual`` is that ratio at
the last step; ``steady`` is whether it is below ``rtol`` (False when ``max_steps`` ran
out first).
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np

from .solver import Result, Simulation

#: Relative tolerance on |G(v) - v| / |first step from rest|. At 1e-4 the permeability of
#: the study bed (40 / 64 across) agrees with time stepping's to 1e-5 / 3e-5.
DEFAULT_RTOL = 1e-4
#: Earlier steps mixed into each iterate (memory: 2 x dim + 1 vectors of n_fluid per step kept).
DEFAULT_MEMORY = 20
#: PPE tolerance of the steps (never tighter than the run's own ppe_rtol).
ITERATION_PPE_RTOL = 1e-6
#: Steps after which the solve gives up and reports ``steady = False``.
DEFAULT_MAX_STEPS = 400


def _check_linear(sim: Simulation) -> None:
    if not sim.params.fixed_particles:
        raise ValueError("steady_state needs SPHParameters.fixed_particles=True: only then is a step "
                         "affine in the velocity")
    if sim.params.pressure_gauge != "zero_mean":
        raise ValueError(f"steady_state needs pressure_gauge='zero_mean' (got {sim.params.pressure_gauge!r}): "
                         "'non_negative' subtracts the minimum, which is not linear")
    if sim.target_superficial_velocity is not None:
        raise ValueError("steady_state drives at a fixed body force; target_superficial_velocity must be None")


def _mixing(differences: np.ndarray, residual: np.ndarray) -> np.ndarray:
    """gamma minimising |residual - differences^T gamma| (rows: residual differences).

    Through the small Gram matrix, whose cost is one pass over the rows; its
    pseudo-inverse drops the directions that lost their information (near-parallel
    rows), which is what keeps the mixing stable.
    """
    gram = differences @ differences.T
    return np.linalg.pinv(gram, rcond=1e-12, hermitian=True) @ (differences @ residual)


def steady_state(sim: Simulation, rtol: float = DEFAULT_RTOL, memory: int = DEFAULT_MEMORY,
                 max_steps: int = DEFAULT_MAX_STEPS, iteration_ppe_rtol: float | None = ITERATION_PPE_RTOL,
                 progress: bool = True) -> Result:
    """Solve for the steady state of the fixed-particle run ``sim``; leave it in ``sim``.

    ``rtol`` in (0, 1): the stopping test of the module docstring. ``memory`` >= 0: the
    earlier steps mixed in (0 is plain time stepping with the previous pressure as the
    guess). ``max_steps`` >= 2: every step counted, the last included.
    ``iteration_ppe_rtol``: the PPE tolerance of every step (None: the run's own
    ``ppe_rtol``; never tighter than it).
    Returns a :class:`sph.solver.Result` whose ``state`` is the last step's (velocity and
    pressure), ``steps`` counts every step, ``mean_ppe_iterations`` is over them and
    ``fixed_point_residual`` is the last step's residual. The state's ``time`` is not a
    physical time: a steady state has none.

    >>> import sph.setups
    >>> sim = sph.setups.plane_channel(12, fixed_particles=True, wall_model="dummy")
    >>> result = steady_state(sim, progress=False)
    >>> result.steady, result.fixed_point_residual < 1e-4, result.steps < 30
    (True, True, True)
    """
    _check_linear(sim)
    if not 0 < rtol < 1:
        raise ValueError(f"rtol must lie in (0, 1), got {rtol}")
    if memory < 0 or max_steps < 2:
        raise ValueError(f"memory must be >= 0 and max_steps >= 2, got {memory} and {max_steps}")
    if iteration_ppe_rtol is not None and not 0 < iteration_ppe_rtol < 1:
        raise ValueError(f"iteration_ppe_rtol must lie in (0, 1), got {iteration_ppe_rtol}")
    sim.prepare()
    if not sim.history.time:
        sim._record()
    run_params = sim.params
    loose = (run_params if iteration_ppe_rtol is None
             else dataclasses.replace(run_params, ppe_rtol=max(iteration_ppe_rtol, run_params.ppe_rtol)))
    start = time.perf_counter()
    shape = sim.state.velocities.shape
    iterations: list[int] = []
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=max_steps, unit="step", desc="ISPH steady (Anderson)", leave=False)

    def step(v: np.ndarray, guess: np.ndarray | None):
        sim.params = loose
        try:  # each step is kept, so the last one is the state returned
            new, solve = sim.step_from(v.reshape(shape), pressure_guess=guess, keep=True)
        finally:
            sim.params = run_params
        iterations.append(solve.iterations)
        if bar is not None:
            bar.update(1)
        return new.velocities.ravel(), solve.pressure

    try:
        x = np.zeros(int(np.prod(shape)))
        g, p = step(x, None)
        f = g - x
        scale = float(np.linalg.norm(f))
        if not scale > 0:
            raise ValueError("the first step from rest does not move the fluid: no body force to solve for")
        # the last `memory` differences of residuals, outputs and pressures, one row each,
        # written in turn into preallocated rows (the mixing does not depend on their order)
        d_f = np.empty((memory, f.size))
        d_g = np.empty((memory, f.size))
        d_p = np.empty((memory, p.size))
        kept = 0
        residual = 1.0
        while len(iterations) < max_steps:
            if kept:
                gamma = _mixing(d_f[:kept], f)
                x = g - gamma @ d_g[:kept]
                guess = p - gamma @ d_p[:kept]
            else:
                x, guess = g, p
            g_new, p_new = step(x, guess)
            f_new = g_new - x
            if memory:
                row = (len(iterations) - 2) % memory
                np.subtract(f_new, f, out=d_f[row])
                np.subtract(g_new, g, out=d_g[row])
                np.subtract(p_new, p, out=d_p[row])
                kept = min(kept + 1, memory)
            g, p, f = g_new, p_new, f_new
            residual = float(np.linalg.norm(f)) / scale
            if bar is not None:
                bar.set_postfix(residual=f"{residual:.2e}")
            if residual < rtol:
                break
    finally:
        if bar is not None:
            bar.close()
    wall = time.perf_counter() - start
    sim._record()
    return Result(
        state=sim.state, history=sim.history, superficial_velocity=sim.superficial_velocity(),
        body_forces=sim.body_forces(), steps=len(iterations), steady=residual < rtol, wall_time_s=wall,
        time_step=sim.dt, n_fluid=sim.n_fluid, mean_ppe_iterations=float(np.mean(iterations)),
        body_acceleration=sim.g, density=sim.fluid.density, viscosity=sim.fluid.viscosity,
        cell_volume=sim.domain.volume, fixed_point_residual=residual)


__all__ = ["steady_state", "DEFAULT_RTOL", "DEFAULT_MEMORY", "DEFAULT_MAX_STEPS", "ITERATION_PPE_RTOL"]
