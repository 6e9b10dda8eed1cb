"""Solution of the pressure Poisson equation (seed eq 26) with BiCGSTAB.

Mirror walls and periodic boundaries give homogeneous Neumann conditions everywhere, so
the pressure is defined up to a constant: the matrix of minus the Shao-Lo Laplacian has
the constants in its null space (its rows sum to zero). We remove it explicitly by a
rank-one augmentation, solving (A + alpha 1 1^T / n) p = b - mean(b): the augmented
matrix is non-singular when the null space is spanned by the constants, and its solution
satisfies A p = b - c 1 for the one constant c that makes the system consistent (c =
mean(b) and mean(p) = 0 when A is symmetric; mirror masses at curved walls make it
slightly not). Only pressure differences enter the momentum equation, so the caller
fixes the gauge afterwards.

With the Jacobi preconditioner (or none) BiCGSTAB runs in numba (:func:`_bicgstab`) on the
slotted rows of :func:`sph.operators.poisson_system` as they are:
scipy's ``bicgstab`` drives a serial ``csr_matvec`` from Python, which took 27 % of a 2D
Taylor-Green step (nx = 100), and its per-iteration vector updates are separate numpy
passes; here the matrix-vector products and the updates are fused, parallel loops. The
ILU preconditioner stays on scipy (``spilu``), kept for comparison only: it was measured
22 x slower than Jacobi per step on the same case. pyamg was measured too (smoothed
aggregation as the preconditioner of scipy's bicgstab, one thread, the PPE of a 2D
Taylor-Green step at nx = 100 and of the 3D sphere cell at n = 16): it cuts the
iterations from 26 to 4 and from 9 to 5, but its setup, needed afresh as the particles
move, costs 65 and 300 ms against 20 and 45 ms for the whole Jacobi solve, and even with
the hierarchy reused over steps its solve alone (22 and 115 ms) is no faster. Jacobi is
the default by that measurement.
"""

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numba import njit, prange


class PressureSolveError(RuntimeError):
    """BiCGSTAB did not reach its tolerance."""


@dataclass
class PressureSolve:
    """Outcome of one PPE solve: the raw (zero-mean, before any gauge shift) pressure [Pa],
    the BiCGSTAB iterations taken and the final residual relative to the right-hand side."""

    pressure: np.ndarray
    iterations: int
    relative_residual: float


@njit(cache=True, parallel=True)
def _row_counts(row_ptr, row_end, vals, counts):
    for i in prange(counts.size):
        c = 0
        for k in range(row_ptr[i], row_end[i]):
            if vals[k] != 0.0 or k == row_ptr[i]:
                c += 1
        counts[i] = c


@njit(cache=True, parallel=True)
def _compact_fill(row_ptr, row_end, cols, vals, new_ptr, new_cols, new_vals):
    for i in prange(new_ptr.size - 1):
        q = new_ptr[i]
        for k in range(row_ptr[i], row_end[i]):
            if vals[k] != 0.0 or k == row_ptr[i]:
                new_cols[q] = cols[k]
                new_vals[q] = vals[k]
                q += 1


def compact_csr(row_ptr: np.ndarray, cols: np.ndarray, vals: np.ndarray,
                row_end: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Plain CSR without explicit zeros (each row's first entry, the diagonal, kept).

    ``row_end`` given: row i is ``cols[row_ptr[i]:row_end[i]]``, the slotted layout of
    :func:`sph.operators.poisson_system`; scipy's ILU needs the plain one.
    """
    n = row_ptr.size - 1
    row_end = row_ptr[1:] if row_end is None else row_end
    counts = np.empty(n, dtype=np.int64)
    _row_counts(row_ptr, row_end, vals, counts)
    new_ptr = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(counts, out=new_ptr[1:])
    new_cols = np.empty(new_ptr[-1], dtype=cols.dtype)
    new_vals = np.empty(new_ptr[-1])
    _compact_fill(row_ptr, row_end, cols, vals, new_ptr, new_cols, new_vals)
    return new_ptr, new_cols, new_vals


@njit(cache=True, parallel=True)
def _augmented_matvec(row_ptr, row_end, cols, vals, constant, p, out, w):
    """out = A p + constant, the constant being shift * sum(p) of the augmentation (summed
    by the caller in the loop that made p); returns (w . out, out . out)."""
    wo = 0.0
    oo = 0.0
    for i in prange(p.size):
        s = constant
        for k in range(row_ptr[i], row_end[i]):
            s += vals[k] * p[cols[k]]
        out[i] = s
        wo += w[i] * s
        oo += s * s
    return wo, oo


@njit(cache=True, parallel=True)
def _bicgstab(row_ptr, row_end, cols, vals, shift, inv_diag, b, x, atol, maxiter):
    """Jacobi-preconditioned BiCGSTAB (van der Vorst 1992; Saad 2003, Alg. 7.7 with
    right preconditioning) on (A + shift 1 1^T) x = b, x updated in place.

    Five parallel loops per iteration (two of them the products), each vector update
    fused with the sums the next step needs: at two threads the synchronisation of the
    loops, not the arithmetic, limited the solve (see sph/__init__.py).
    Returns (iterations, residual norm); iterations = -1 on a breakdown.
    """
    n = b.size
    r = np.empty(n)
    total = 0.0
    for i in prange(n):
        total += x[i]
    _augmented_matvec(row_ptr, row_end, cols, vals, shift * total, x, r, b)
    rr = 0.0
    for i in prange(n):
        r[i] = b[i] - r[i]
        rr += r[i] * r[i]
    if np.sqrt(rr) <= atol:
        return 0, np.sqrt(rr)
    r_hat = r.copy()
    p = np.zeros(n)
    v = np.zeros(n)
    p_hat = np.empty(n)
    s_hat = np.empty(n)
    t = np.empty(n)
    rho_old = 1.0
    alpha = 1.0
    omega = 1.0
    rho = rr  # r_hat . r with r_hat = r
    for it in range(1, maxiter + 1):
        if rho == 0.0 or omega == 0.0:
            return -1, np.sqrt(rr)
        beta = (rho / rho_old) * (alpha / omega)
        total = 0.0
        for i in prange(n):
            p[i] = r[i] + beta * (p[i] - omega * v[i])
            p_hat[i] = inv_diag[i] * p[i]
            total += p_hat[i]
        rv, _ = _augmented_matvec(row_ptr, row_end, cols, vals, shift * total, p_hat, v,
                                  r_hat)
        if rv == 0.0:
            return -1, np.sqrt(rr)
        alpha = rho / rv
        ss = 0.0
        total = 0.0
        for i in prange(n):
            r[i] -= alpha * v[i]  # r now holds s
            s_hat[i] = inv_diag[i] * r[i]
            ss += r[i] * r[i]
            total += s_hat[i]
        if np.sqrt(ss) <= atol:
            for i in prange(n):
                x[i] += alpha * p_hat[i]
            return it, np.sqrt(ss)
        ts, tt = _augmented_matvec(row_ptr, row_end, cols, vals, shift * total, s_hat, t, r)
        omega = ts / tt if tt > 0.0 else 0.0
        rr = 0.0
        rho_new = 0.0
        for i in prange(n):
            x[i] += alpha * p_hat[i] + omega * s_hat[i]
            r[i] -= omega * t[i]
            rr += r[i] * r[i]
            rho_new += r_hat[i] * r[i]
        if np.sqrt(rr) <= atol:
            return it, np.sqrt(rr)
        rho_old = rho
        rho = rho_new
    return maxiter + 1, np.sqrt(rr)


def solve_pressure(row_ptr: np.ndarray, cols: np.ndarray, vals: np.ndarray, rhs: np.ndarray,
                   x0: np.ndarray, rtol: float, maxiter: int, preconditioner: str = "jacobi",
                   rhs_scale: float = 0.0, row_end: np.ndarray | None = None) -> PressureSolve:
    """Solve the singular PPE for the zero-mean pressure; see the module docstring.

    ``row_ptr, cols, vals`` are CSR arrays with each row's diagonal entry first (the
    layout of :func:`sph.operators.poisson_system`); with ``row_end`` row i is
    ``cols[row_ptr[i]:row_end[i]]``, else ``row_ptr[i + 1]`` ends it.
    Converged when the residual is below ``rtol`` times the larger of |b| and
    ``rhs_scale``, the size |b| would have if the divergence were of order |v| / h:
    a right-hand side that is round-off (uniform flow) then needs no iterations.
    ``x0`` is the starting guess, best the previous step's ``PressureSolve.pressure``
    (the raw solution, before any gauge shift: a shifted one costs iterations).
    """
    n = rhs.size
    b = rhs - rhs.mean()
    bnorm = max(float(np.linalg.norm(b)), rhs_scale)
    if bnorm == 0.0:
        return PressureSolve(np.zeros(n), 0, 0.0)
    row_end = row_ptr[1:] if row_end is None else row_end
    diag = vals[row_ptr[:-1]]
    alpha = float(np.mean(diag)) if n else 1.0
    shift = alpha / n
    x = np.array(x0, dtype=float)
    if preconditioner == "ilu":
        return _solve_ilu(*compact_csr(row_ptr, cols, vals, row_end), shift, b, x, rtol, bnorm,
                          maxiter)
    inv = 1.0 / (diag + shift) if preconditioner == "jacobi" else np.ones(n)
    iterations, residual = _bicgstab(row_ptr, row_end, cols, vals, shift, inv, b, x,
                                     rtol * bnorm, maxiter)
    relative = residual / bnorm
    if not 0 <= iterations <= maxiter or not np.isfinite(relative):
        reason = "breakdown" if iterations < 0 else f"{maxiter} iterations"
        raise PressureSolveError(
            f"BiCGSTAB stopped ({reason}) with relative residual {relative:.3e} "
            f"(tolerance {rtol:.1e})")
    return PressureSolve(x, iterations, relative)


def _solve_ilu(row_ptr, cols, vals, shift, b, x0, rtol, bnorm, maxiter):
    n = b.size
    a = sp.csr_matrix((vals, cols, row_ptr), shape=(n, n))

    def matvec(p):
        return a @ p + shift * p.sum()

    op = spla.LinearOperator((n, n), matvec=matvec, dtype=float)
    # The augmentation only shifts the diagonal slightly; ILU of A plus that shift.
    ilu = spla.spilu((a + sp.diags(np.full(n, shift))).tocsc(), drop_tol=1e-4, fill_factor=5)
    m = spla.LinearOperator((n, n), matvec=ilu.solve, dtype=float)
    iterations = 0

    def count(_):
        nonlocal iterations
        iterations += 1

    p, info = spla.bicgstab(op, b, x0=x0, rtol=0.0, atol=rtol * bnorm, maxiter=maxiter, M=m,
                            callback=count)
    residual = float(np.linalg.norm(matvec(p) - b) / bnorm)
    if info != 0 or not np.isfinite(residual):
        raise PressureSolveError(
            f"BiCGSTAB stopped after {iterations} iterations with relative residual "
            f"{residual:.3e} (tolerance {rtol:.1e}, info {info})")
    return PressureSolve(p, iterations, residual)
