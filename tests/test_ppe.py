"""The PPE solver: the numba BiCGSTAB against a direct solve of the same singular system."""

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from sph.ppe import PressureSolveError, compact_csr, solve_pressure


def neumann_laplacian(n, seed, zeros_per_row=2):
    """A random connected, non-symmetric matrix whose rows sum to zero (like minus the
    Shao-Lo Laplacian with mirror walls), in poisson_system's layout: the diagonal first,
    then the off-diagonal entries, with explicit zeros mixed in."""
    rng = np.random.default_rng(seed)
    row_ptr, cols, vals = [0], [], []
    for i in range(n):
        neighbours = sorted({(i + 1) % n, (i - 1) % n, *rng.integers(0, n, 3).tolist()} - {i})
        weights = rng.uniform(0.5, 2.0, len(neighbours))
        cols += [i, *neighbours, *rng.integers(0, n, zeros_per_row).tolist()]
        vals += [weights.sum(), *(-weights), *([0.0] * zeros_per_row)]
        row_ptr.append(len(cols))
    return np.array(row_ptr), np.array(cols), np.array(vals, dtype=float)


@settings(max_examples=20, deadline=None)
@given(n=st.integers(5, 60), seed=st.integers(0, 2**31 - 1))
def test_compact_csr_keeps_the_matrix_and_the_diagonal_first(n, seed):
    row_ptr, cols, vals = neumann_laplacian(n, seed)
    full = sp.csr_matrix((vals, cols, row_ptr), shape=(n, n))
    new_ptr, new_cols, new_vals = compact_csr(row_ptr, cols, vals)
    compact = sp.csr_matrix((new_vals, new_cols, new_ptr), shape=(n, n))
    assert abs(full - compact).max() == 0.0
    assert np.count_nonzero(new_vals[1:] == 0.0) <= n  # only diagonals may be zero
    assert np.array_equal(new_cols[new_ptr[:-1]], np.arange(n))


@pytest.mark.parametrize("preconditioner", ["jacobi", "none", "ilu"])
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_bicgstab_solves_the_singular_system(preconditioner, seed):
    n = 200
    row_ptr, cols, vals = neumann_laplacian(n, seed)
    a = sp.csr_matrix((vals, cols, row_ptr), shape=(n, n)).toarray()
    rhs = np.random.default_rng(seed).normal(size=n)
    sol = solve_pressure(row_ptr, cols, vals, rhs, np.zeros(n), 1e-10, 2000, preconditioner)
    # the reference: a dense solve of the same rank-one augmented system
    alpha = np.mean(np.diag(a))
    exact = np.linalg.solve(a + alpha / n, rhs - rhs.mean())
    assert sol.iterations > 0
    assert sol.relative_residual <= 1e-10
    assert np.allclose(sol.pressure, exact, rtol=0, atol=1e-7 * np.abs(exact).max())
    # and what the caller relies on: A p differs from b by a constant only
    defect = a @ sol.pressure - rhs
    assert np.ptp(defect) < 1e-7 * np.abs(rhs).max()


def test_warm_start_at_the_solution_needs_no_iteration():
    n = 100
    row_ptr, cols, vals = neumann_laplacian(n, 7)
    rhs = np.random.default_rng(7).normal(size=n)
    first = solve_pressure(row_ptr, cols, vals, rhs, np.zeros(n), 1e-10, 2000)
    again = solve_pressure(row_ptr, cols, vals, rhs, first.pressure, 1e-9, 2000)
    assert again.iterations == 0


def test_too_few_iterations_raise():
    n = 300
    row_ptr, cols, vals = neumann_laplacian(n, 11)
    rhs = np.random.default_rng(11).normal(size=n)
    with pytest.raises(PressureSolveError, match="BiCGSTAB"):
        solve_pressure(row_ptr, cols, vals, rhs, np.zeros(n), 1e-12, 2)


def test_slotted_rows_solve_like_plain_csr():
    """poisson_system's layout: each row a slot with unused space at its end."""
    n = 150
    row_ptr, cols, vals = neumann_laplacian(n, 5, zeros_per_row=0)
    rhs = np.random.default_rng(5).normal(size=n)
    plain = solve_pressure(row_ptr, cols, vals, rhs, np.zeros(n), 1e-10, 2000)
    # the same rows, each followed by three slots of garbage that row_end excludes
    lengths = np.diff(row_ptr)
    slot_ptr = np.concatenate([[0], np.cumsum(lengths + 3)])
    slot_cols = np.full(slot_ptr[-1], n + 10**6)  # out of range: must never be read
    slot_vals = np.full(slot_ptr[-1], np.nan)
    for i in range(n):
        slot_cols[slot_ptr[i]:slot_ptr[i] + lengths[i]] = cols[row_ptr[i]:row_ptr[i + 1]]
        slot_vals[slot_ptr[i]:slot_ptr[i] + lengths[i]] = vals[row_ptr[i]:row_ptr[i + 1]]
    row_end = slot_ptr[:-1] + lengths
    for preconditioner in ("jacobi", "ilu"):
        slotted = solve_pressure(slot_ptr, slot_cols, slot_vals, rhs, np.zeros(n), 1e-10, 2000,
                                 preconditioner, row_end=row_end)
        assert np.allclose(slotted.pressure, plain.pressure, rtol=0, atol=1e-8)
