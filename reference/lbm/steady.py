"""When a lattice-Boltzmann run has reached its steady state, from its flow-rate history.

A run from rest approaches its steady flow rate Q through decaying modes.  In a packed bed
the approach is not one exponential: on the D/d_p = 5.2 bed (8 voxels per d_p, half-way
walls, omega 1.50) the change of Q over successive equal intervals shrank by about the same
factor, 0.75-0.81, whether the interval was 40 or 1280 steps, i.e. a tail close to a power
law t^-a with a ~ 0.5 (a spread of slow modes), and Q was still 1e-5 short of its limit
where the earlier test (one change and one ratio of changes, an exponential assumed) had
stopped (docs/2026-12-17-lbm.md, "The steady-state test").

:class:`SteadyStateMonitor` therefore compares the run with itself in logarithmic time.
At a check at step t it takes the change of Q over the second half of the run, d2 = Q(t) -
Q(t/2), and over the quarter before, d1 = Q(t/2) - Q(t/4).  A tail t^-a gives d2 / d1 = rho
= 2^-a at every t, and the change still to come is d2 rho / (1 - rho) exactly (a geometric
series over doublings of t); an exponential gives a rho that falls with t, and the same
sum overestimates what is left.  The same sum over the run's last two quarters, [t/2,
3t/4] and [3t/4, t], is exact for an exponential and low for a power law; the larger of the
two is the change taken to be still to come.  Both are needed: on the D/d_p = 5.2 bed the
first alone stopped at step 280, where the fast start-up made d1 large and rho 0.04, while
4.6e-5 of Q was still to come (the tail's per-check ratio there was already 0.77).  The run
is steady when that change is below the tolerance, provided that

* Q moved monotonically over [t/4, t] (each half's range no wider than its net change,
  give or take the floor below): an overshoot followed by a creep of the other sign, or a
  wave of the lattice fluid, is not a tail that can be summed;
* the changes have one sign and both ratios are <= ``max_ratio`` (0.9: a tail t^-a with
  a <= 0.15 is too slow for the sum to be trusted, and the run goes on until ``max_steps``);
* the decay is not slowing down: neither ratio exceeds its value at the last check before
  3t/4 by more than ``ratio_slack`` (a slower mode surfacing; the 5.2 bed at step 280);

or when Q stayed within ``noise_fraction`` x tolerance over the whole second half (the
floor: at steady state to round-off the changes have no sign).

The checks are ``interval`` steps apart at first and t / 32 apart later, so checking costs
a bounded share of the run at any length.  What no sampled test sees: a mode whose period
is a multiple of the check interval (aliasing), or a mode slower than the run so far.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numba import njit, prange

__all__ = ["SteadyStateMonitor", "SteadyDecision", "AndersonMixing"]


@dataclass(frozen=True)
class SteadyDecision:
    """What to do after a check: ``steady`` (stop), else run ``interval`` more steps.

    ``change`` is the relative change of Q over the last check; ``ratio`` rho = d2 / d1 and
    ``remaining`` the summed relative change still to come (None where the history is
    too short or not monotone).
    """

    steady: bool
    interval: int
    change: float
    ratio: float | None
    remaining: float | None


@dataclass
class SteadyStateMonitor:
    """Steady-state test of a run from its flow rate, in logarithmic time.

    Parameters
    ----------
    tolerance : float
        Relative change of Q still to come that is allowed, in (0, 0.1).
    interval : int
        First check interval, steps (>= 1); later checks are ``step // 32`` apart when
        that is larger.
    max_ratio : float
        Largest d2 / d1 accepted, in [0.5, 0.95].
    noise_fraction : float
        The floor, as a fraction of the tolerance: a range of Q over the last half of
        the run below ``noise_fraction`` x tolerance x |Q| is steady, and so much
        wiggle is allowed in the monotonicity test.
    ratio_slack : float
        How much either ratio may exceed its value at 3t/4 before the decay counts as
        slowing down.

    A tail Q = 1 - (1 + t / 100)^-1 (a = 1, rho = 1/2) stops soon after 1 - Q falls below
    the tolerance, 1e-3, at step 99,900:

    >>> monitor = SteadyStateMonitor(tolerance=1e-3, interval=20)
    >>> step, decision = 0, None
    >>> while decision is None or not decision.steady:
    ...     step += decision.interval if decision else 20
    ...     decision = monitor.add(step, 1.0 - 1.0 / (1.0 + step / 100.0))
    >>> step, round(decision.ratio, 3), round((1.0 - monitor.flows[-1]) / 1e-3, 3)
    (103295, 0.502, 0.967)
    """

    tolerance: float
    interval: int
    max_ratio: float = 0.9
    noise_fraction: float = 0.05
    ratio_slack: float = 0.02
    steps: list = field(default_factory=list)
    flows: list = field(default_factory=list)
    _ratio_steps: list = field(default_factory=list, repr=False)
    _ratios: list = field(default_factory=list, repr=False)

    def __post_init__(self):
        if not 0.0 < self.tolerance < 0.1:
            raise ValueError(f"tolerance must be in (0, 0.1), got {self.tolerance}")
        if int(self.interval) < 1:
            raise ValueError(f"interval must be a whole number of steps >= 1, got {self.interval}")
        if not 0.5 <= self.max_ratio <= 0.95:
            raise ValueError(f"max_ratio must be in [0.5, 0.95], got {self.max_ratio}")
        self.interval = int(self.interval)
        self._first_interval = self.interval

    def add(self, step: int, flow: float) -> SteadyDecision:
        """Record Q at ``step`` and decide (steps must increase)."""
        if not math.isfinite(flow):
            raise ValueError(f"flow rate {flow} at step {step} is not finite")
        if self.steps and step <= self.steps[-1]:
            raise ValueError(f"step {step} is not after the last check, {self.steps[-1]}")
        self.steps.append(int(step))
        self.flows.append(float(flow))
        self.interval = max(self._first_interval, int(step) // 32)
        scale = abs(flow)
        if len(self.flows) < 2 or scale == 0.0:
            return SteadyDecision(False, self.interval, math.inf, None, None)
        change = float(abs(self.flows[-1] - self.flows[-2]) / scale)
        steps = np.asarray(self.steps, dtype=float)
        flows = np.asarray(self.flows)
        if steps[0] > step / 4.0 or np.count_nonzero(steps >= step / 4.0) < 8:
            # too early for three points a factor of two apart
            return SteadyDecision(False, self.interval, change, None, None)
        q_three_quarters, q_half, q_quarter = np.interp([0.75 * step, step / 2.0, step / 4.0], steps, flows)
        d2, d1 = flow - q_half, q_half - q_quarter
        slack = self.noise_fraction * self.tolerance * scale
        second = flows[steps >= step / 2.0]
        first = flows[(steps >= step / 4.0) & (steps <= step / 2.0)]
        if np.ptp(second) < slack:
            return SteadyDecision(True, self.interval, change, None, 0.0)
        monotone = (np.ptp(second) <= abs(d2) + slack and np.ptp(first) <= abs(d1) + slack
                    and d1 * d2 > 0.0)
        if not monotone:
            return SteadyDecision(False, self.interval, change, None, None)
        ratio = float(d2 / d1)
        last, before = flow - q_three_quarters, q_three_quarters - q_half
        linear_ratio = float(last / before) if last * before > 0.0 else math.inf
        if ratio > self.max_ratio or linear_ratio > self.max_ratio:
            return self._decide(step, False, change, ratio, linear_ratio, None)
        # a decay that is slowing down (a slower mode surfacing) is not yet the tail
        earlier = [r for s_, r in zip(self._ratio_steps, self._ratios) if s_ <= 0.75 * step]
        slowing = bool(earlier) and (ratio > earlier[-1][0] + self.ratio_slack
                                     or linear_ratio > earlier[-1][1] + self.ratio_slack)
        remaining = max(abs(d2) * ratio / (1.0 - ratio), abs(last) * linear_ratio / (1.0 - linear_ratio))
        remaining = float(remaining / scale)
        steady = remaining < self.tolerance and bool(earlier) and not slowing
        return self._decide(step, steady, change, ratio, linear_ratio, remaining)

    def _decide(self, step, steady, change, ratio, linear_ratio, remaining):
        self._ratio_steps.append(step)
        self._ratios.append((ratio, linear_ratio))
        return SteadyDecision(bool(steady), self.interval, change, ratio, remaining)


class AndersonMixing:
    """Anderson mixing of a fixed-point iteration x -> G(x) (Anderson 1965, J. ACM 12, 547),
    in the form of Walker & Ni (2011, SIAM J. Numer. Anal. 49, 1715, "type II").

    Each call takes an iterate x and its image g = G(x) and returns the next iterate: the
    combination of the last ``memory`` + 1 images whose residuals f = g - x combine to
    the smallest norm. For an affine G this is GMRES on (I - A) x = c in disguise (Walker
    & Ni, section 4): the slow modes that make plain iteration long are the ones it removes.

    ``size`` is the length of the state vectors and ``residual_size`` that of the residual
    the mixing minimises (default ``size``: g - x itself; the LBM passes the density and
    momentum of g - x per cell, what the flow rate depends on: 4 numbers of the 19 PDFs);
    the history is ``memory`` rows of each, written in turn into preallocated arrays
    (the mixing does not depend on their order).  ``image_dtype`` is that of the history of
    images (the residuals' is double): single precision halves the largest array, and the
    fixed point does not move with it, since at x = G(x) the residual, hence gamma, is zero
    and the next iterate is G(x) itself, in double; the rounding of the history only
    perturbs the iterates on the way, by about 6e-8 of a correction.
    Written here rather than taken from ``scipy.optimize.anderson``: that solver decides
    convergence on the residual itself and runs its own line search, i.e. extra images,
    each a stretch of lattice steps; here the caller decides when to stop. The SPH has
    its own (``sph.steady``, which also mixes pressure guesses): the reference solvers
    import nothing from the SPH they check.

    A linear map with one slow mode (eigenvalue 0.999) is solved in four images (the first
    only starts the history), where plain iteration would need ~30,000 for the same
    residual:

    >>> a = np.diag([0.999, 0.5, 0.1]); c = np.ones(3)
    >>> mixing, x = AndersonMixing(3, memory=3), np.zeros(3)
    >>> for _ in range(4):
    ...     x = mixing.next(x, a @ x + c)
    >>> bool(np.linalg.norm(a @ x + c - x) < 1e-10), mixing.images
    (True, 4)
    """

    def __init__(self, size: int, memory: int, residual_size: int | None = None, image_dtype=np.float64):
        if int(size) < 1 or int(memory) < 1:
            raise ValueError(f"size and memory must be >= 1, got {size} and {memory}")
        image_dtype = np.dtype(image_dtype)
        if image_dtype not in (np.dtype(np.float32), np.dtype(np.float64)):
            raise ValueError(f"image_dtype must be float32 or float64, got {image_dtype}")
        self.memory = int(memory)
        self._d_f = np.empty((self.memory, int(size if residual_size is None else residual_size)))
        self._d_g = np.empty((self.memory, int(size)), dtype=image_dtype)
        self._f = None
        self._g = None
        self._kept = 0
        #: images G(x) taken so far
        self.images = 0

    def next(self, x: np.ndarray, g: np.ndarray, residual: np.ndarray | None = None) -> np.ndarray:
        """The next iterate from the iterate ``x`` and its image ``g`` (both kept unchanged).

        ``residual``: the vector whose norm the mixing minimises, default g - x; any linear
        function of g - x (of ``residual_size``) may stand for it, to weigh what matters.
        """
        f = g - x if residual is None else np.asarray(residual, dtype=float)
        if self._f is not None:
            row = (self.images - 1) % self.memory
            np.subtract(f, self._f, out=self._d_f[row])
            np.subtract(g, self._g, out=self._d_g[row])
            self._kept = min(self._kept + 1, self.memory)
        self._f, self._g = f, g.copy()
        self.images += 1
        if not self._kept:
            return self._g.copy()
        d_f = self._d_f[:self._kept]
        # the small Gram matrix: one pass over the rows; its pseudo-inverse drops the
        # directions that lost their information (near-parallel rows)
        gram = d_f @ d_f.T
        gamma = np.linalg.pinv(gram, rcond=1e-12, hermitian=True) @ (d_f @ f)
        # not self._g - gamma @ history: with a single-precision history numpy would first cast
        # all of it to double, a temporary as large as the saving; the loop sums each element's
        # combination in double, for either precision
        mixed = self._g.copy()
        _subtract_combination(mixed, gamma, self._d_g[:self._kept])
        return mixed


@njit(cache=True, parallel=True)
def _subtract_combination(out, gamma, rows):
    """out -= gamma @ rows, summed in double per element, rows of any float type."""
    for i in prange(out.size):
        total = 0.0
        for j in range(gamma.size):
            total += gamma[j] * rows[j, i]
        out[i] -= total
