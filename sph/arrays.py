"""One-pass reductions and updates over the particle arrays (numba, parallel).

numpy evaluates the largest speed max_i |v_i| in three passes with two temporaries
(v * v, the row sums, the maximum), serially; a step takes about a dozen such passes (the
CFL checks, the PPE's right-hand-side scale, the shifting's speed, the neighbour-list
skin test, the periodic wrap). On the 2D Taylor-Green vortex at nx = 100 they were ~4 % of
a step on two threads and did not use the second one (cProfile, 2026-12-17:
benchmarks/taylor_green.py). Each function here is one parallel pass.
"""

import numpy as np
from numba import njit, prange


@njit(cache=True, parallel=True)
def max_row_norm(v: np.ndarray) -> float:
    """max_i |v_i| over the rows of ``v`` (n, dim); inf if any entry is not finite.

    >>> float(max_row_norm(np.array([[3.0, 4.0], [1.0, 0.0]])))
    5.0
    >>> float(max_row_norm(np.array([[np.nan, 0.0]])))
    inf
    """
    best = 0.0
    for i in prange(v.shape[0]):
        s = 0.0
        for a in range(v.shape[1]):
            s += v[i, a] * v[i, a]
        if not s < np.inf:  # NaN compares false: a non-finite row counts as infinitely fast
            s = np.inf
        best = max(best, s)
    return np.sqrt(best)


@njit(cache=True, parallel=True)
def max_displacement(x: np.ndarray, reference: np.ndarray, length: np.ndarray, periodic: np.ndarray) -> float:
    """max_i |x_i - reference_i| [m], the minimum image taken along the periodic axes.

    >>> x = np.array([[0.95, 0.5]]); ref = np.array([[0.05, 0.4]])
    >>> round(float(max_displacement(x, ref, np.array([1.0, 1.0]), np.array([True, False]))), 12)
    0.141421356237
    """
    best = 0.0
    for i in prange(x.shape[0]):
        s = 0.0
        for a in range(x.shape[1]):
            d = x[i, a] - reference[i, a]
            if periodic[a]:
                d -= length[a] * np.round(d / length[a])
            s += d * d
        best = max(best, s)
    return np.sqrt(best)


@njit(cache=True, parallel=True)
def wrap_periodic(x: np.ndarray, lower: np.ndarray, length: np.ndarray, periodic: np.ndarray) -> np.ndarray:
    """Put ``x`` (n, dim) back into [lower, lower + length) along the periodic axes, in place.

    >>> x = np.array([[1.25, 1.25], [-0.25, 0.5]])
    >>> wrap_periodic(x, np.zeros(2), np.ones(2), np.array([True, False])).tolist()
    [[0.25, 1.25], [0.75, 0.5]]
    """
    for i in prange(x.shape[0]):
        for a in range(x.shape[1]):
            if periodic[a]:
                x[i, a] = lower[a] + np.mod(x[i, a] - lower[a], length[a])
    return x


__all__ = ["max_row_norm", "max_displacement", "wrap_periodic"]
