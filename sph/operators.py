"""SPH operators of the seed paper as numba loops over a CSR neighbour list.

Each function is one discrete operator, evaluated for the fluid particles ``0 .. n_fluid-1``
over neighbours that may be fluid or mirror particles (indices ``>= n_fluid``). Arrays are
flat: positions ``x`` (n, dim), velocities ``v`` (n, dim), ``mass``, ``rho``, ``pressure`` (n,).
Equation numbers refer to the seed paper (Navvab Kashani et al.).

The pair loops evaluate every pair of the list, those in the skin beyond the support
included: the kernel shapes are zero there without a branch (:mod:`sph.kernels`), and a
rejection test, unpredictable from pair to pair, cost more than the pairs it skipped
(measured on the density summation: 2D Taylor-Green with a skin of 0.7 h, 5.3 against
7.8 ns per pair). Only the PPE fill, which stores one matrix entry per pair, skips them.
"""

import numpy as np
from numba import njit, prange

from .kernels import SUPPORT_RADII, kernel_shape, kernel_shape_dq, kernel_sigma
from .neighbours import minimum_image


@njit(cache=True, inline="always")
def pair_separation(x, i, j, box_length, periodic):
    """x_i - x_j (minimum image) as three components, unused ones zero, and its square.

    Unrolled over the axes rather than looping over ``dim``: the loop and its scratch
    array cost a third of the density summation (measured, 3D sphere cell).
    """
    dim = x.shape[1]
    d0 = minimum_image(x[i, 0] - x[j, 0], box_length[0], periodic[0])
    d1 = 0.0
    d2 = 0.0
    if dim > 1:
        d1 = minimum_image(x[i, 1] - x[j, 1], box_length[1], periodic[1])
    if dim > 2:
        d2 = minimum_image(x[i, 2] - x[j, 2], box_length[2], periodic[2])
    return d0, d1, d2, d0 * d0 + d1 * d1 + d2 * d2


@njit(cache=True, inline="always")
def kernel_gradient_factor(kernel, r, inv_h, sigma_h, dim):
    """(dW/dr) / r, so that grad_i W_ij = factor * (x_i - x_j); sigma_h = sigma / h.

    Zero for r = 0 (dW/dr vanishes there; the guard keeps 0/0 out) and beyond the support.
    """
    return sigma_h * kernel_shape_dq(kernel, r * inv_h, dim) / max(r, 1e-300)


@njit(cache=True, parallel=True)
def _forward_counts(n_fluid, indptr, indices, counts):
    for i in prange(n_fluid):
        c = 0
        for p in range(indptr[i], indptr[i + 1]):
            if indices[p] > i:
                c += 1
        counts[i] = c


@njit(cache=True, parallel=True)
def _forward_fill(n_fluid, indptr, indices, ptr, idx):
    for i in prange(n_fluid):
        q = ptr[i]
        for p in range(indptr[i], indptr[i + 1]):
            if indices[p] > i:
                idx[q] = indices[p]
                q += 1


def half_list(n_fluid: int, indptr: np.ndarray, indices: np.ndarray,
              chunks: int | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The pairs of a neighbour list once each, for the operators that are sums over pairs.

    Row i keeps its neighbours j > i: each fluid-fluid pair once, and every wall (mirror or
    dummy, j >= n_fluid) neighbour, which only the fluid particle receives. Returns
    (ptr, idx, bounds): CSR arrays and ``chunks + 1`` row boundaries that split the pairs
    into equal parts, one per thread (default: numba's thread count). The symmetric
    operators below walk a chunk each, add the pair's share to both particles in a
    private copy of the result, and sum the copies: half the kernel evaluations and
    gathers of the full list, without atomics (measured on the 3D sphere cell: the density
    summation 1.5-1.8x faster, 1 and 2 threads).

    >>> ptr, idx, bounds = half_list(2, np.array([0, 2, 3]), np.array([1, 2, 0]), chunks=1)
    >>> idx.tolist(), bounds.tolist()
    ([1, 2], [0, 2])
    """
    import numba

    chunks = numba.get_num_threads() if chunks is None else int(chunks)
    if chunks < 1:
        raise ValueError(f"chunks must be at least 1, got {chunks}")
    counts = np.empty(n_fluid, dtype=np.int64)
    _forward_counts(n_fluid, indptr, indices, counts)
    ptr = np.zeros(n_fluid + 1, dtype=np.int64)
    np.cumsum(counts, out=ptr[1:])
    idx = np.empty(ptr[-1], dtype=indices.dtype)
    _forward_fill(n_fluid, indptr, indices, ptr, idx)
    # rows are split where the running pair count crosses each equal share
    bounds = np.searchsorted(ptr, np.linspace(0, ptr[-1], chunks + 1)).astype(np.int64)
    bounds[0], bounds[-1] = 0, n_fluid
    return ptr, idx, np.maximum.accumulate(bounds)


@njit(cache=True, inline="always")
def _chunk_sum(part, i):
    s = 0.0
    for c in range(part.shape[0]):
        s += part[c, i]
    return s


@njit(cache=True, parallel=True)
def density_summation(n_fluid, x, mass, ptr, idx, bounds, box_length, periodic, kernel, h):
    """rho_i = sum_j m_j W(r_ij, h) (eq 15), the particle's own contribution included.

    Over a :func:`half_list` (``ptr, idx, bounds``), as the other symmetric sums below.
    """
    dim = x.shape[1]
    sigma = kernel_sigma(kernel, h, dim)
    inv_h = 1.0 / h
    w0 = kernel_shape(kernel, 0.0, dim)
    part = np.zeros((bounds.size - 1, n_fluid))
    for c in prange(bounds.size - 1):
        for i in range(bounds[c], bounds[c + 1]):
            s = 0.0
            for p in range(ptr[i], ptr[i + 1]):
                j = idx[p]
                _, _, _, r2 = pair_separation(x, i, j, box_length, periodic)
                w = kernel_shape(kernel, np.sqrt(r2) * inv_h, dim)
                s += mass[j] * w
                if j < n_fluid:
                    part[c, j] += mass[i] * w
            part[c, i] += s
    rho = np.empty(n_fluid)
    for i in prange(n_fluid):
        rho[i] = sigma * (_chunk_sum(part, i) + mass[i] * w0)
    return rho


@njit(cache=True, parallel=True)
def velocity_gradient(n_fluid, x, v, mass, rho, indptr, indices, box_length, periodic,
                      kernel, h):
    """grad_v[i, a, b] = dv_a/dx_b = -sum_j (m_j/rho_j) v_ij,a dW_ij/dx_i,b (the sums of eq 18).

    The stress of eq 18 is then tau = mu (grad_v + grad_v^T); the seed writes it with a
    leading minus and v_ij = v_i - v_j, which gives the same sign (a viscous, not an
    anti-viscous, stress): eq 14's minus sign is a slip of the seed.
    """
    dim = x.shape[1]
    sigma_h = kernel_sigma(kernel, h, dim) / h
    inv_h = 1.0 / h
    grad = np.zeros((n_fluid, dim, dim))
    for i in prange(n_fluid):
        d = np.empty(3)
        for p in range(indptr[i], indptr[i + 1]):
            j = indices[p]
            d[0], d[1], d[2], r2 = pair_separation(x, i, j, box_length, periodic)
            f = mass[j] / rho[j] * kernel_gradient_factor(kernel, np.sqrt(r2), inv_h, sigma_h, dim)
            for a in range(dim):
                fv = f * (v[i, a] - v[j, a])
                for b in range(dim):
                    grad[i, a, b] -= fv * d[b]
    return grad


@njit(cache=True, parallel=True)
def stress_divergence(n_fluid, x, tau, mass, rho, indptr, indices, box_length, periodic,
                      kernel, h):
    """(1/rho_i) (div tau)_i = sum_j m_j (tau_j/rho_j^2 + tau_i/rho_i^2) . grad_i W_ij (eq 17)."""
    dim = x.shape[1]
    sigma_h = kernel_sigma(kernel, h, dim) / h
    inv_h = 1.0 / h
    acc = np.zeros((n_fluid, dim))
    for i in prange(n_fluid):
        d = np.empty(3)
        ri = 1.0 / (rho[i] * rho[i])
        for p in range(indptr[i], indptr[i + 1]):
            j = indices[p]
            d[0], d[1], d[2], r2 = pair_separation(x, i, j, box_length, periodic)
            f = mass[j] * kernel_gradient_factor(kernel, np.sqrt(r2), inv_h, sigma_h, dim)
            rj = 1.0 / (rho[j] * rho[j])
            for a in range(dim):
                s = 0.0
                for b in range(dim):
                    s += (tau[j, a, b] * rj + tau[i, a, b] * ri) * d[b]
                acc[i, a] += f * s
    return acc


@njit(cache=True, parallel=True)
def morris_viscous_acceleration(n_fluid, x, v, mass, rho, ptr, idx, bounds, box_length,
                                periodic, kernel, h, viscosity, eta):
    """Viscous acceleration of Morris, Fox & Zhu (1997, eq 8), the alternative to eqs 17-18:

    sum_j m_j (mu_i + mu_j) r_ij . grad_i W_ij / (rho_i rho_j (r_ij^2 + eta^2)) v_ij,
    over a :func:`half_list`.
    """
    dim = x.shape[1]
    sigma_h = kernel_sigma(kernel, h, dim) / h
    inv_h = 1.0 / h
    eta2 = eta * eta
    part = np.zeros((bounds.size - 1, n_fluid, dim))
    for c in prange(bounds.size - 1):
        for i in range(bounds[c], bounds[c + 1]):
            for p in range(ptr[i], ptr[i + 1]):
                j = idx[p]
                _, _, _, r2 = pair_separation(x, i, j, box_length, periodic)
                # r_ij . grad_i W = r dW/dr; the pair factor is symmetric in i and j
                k = 2.0 * viscosity * r2 * kernel_gradient_factor(kernel, np.sqrt(r2), inv_h,
                                                                  sigma_h, dim)
                k /= rho[i] * rho[j] * (r2 + eta2)
                kj = mass[j] * k
                for a in range(dim):
                    part[c, i, a] += kj * (v[i, a] - v[j, a])
                if j < n_fluid:
                    ki = mass[i] * k
                    for a in range(dim):
                        part[c, j, a] -= ki * (v[i, a] - v[j, a])
    acc = np.empty((n_fluid, dim))
    for i in prange(n_fluid):
        for a in range(dim):
            acc[i, a] = _chunk_sum(part[:, :, a], i)
    return acc


@njit(cache=True, parallel=True)
def velocity_divergence(n_fluid, x, v, mass, rho, indptr, indices, box_length, periodic,
                        kernel, h):
    """(div v)_i = rho_i sum_j m_j (v_j/rho_j^2 + v_i/rho_i^2) . grad_i W_ij (eq 28)."""
    dim = x.shape[1]
    sigma_h = kernel_sigma(kernel, h, dim) / h
    inv_h = 1.0 / h
    div = np.zeros(n_fluid)
    for i in prange(n_fluid):
        d = np.empty(3)
        s = 0.0
        ri = 1.0 / (rho[i] * rho[i])
        for p in range(indptr[i], indptr[i + 1]):
            j = indices[p]
            d[0], d[1], d[2], r2 = pair_separation(x, i, j, box_length, periodic)
            f = mass[j] * kernel_gradient_factor(kernel, np.sqrt(r2), inv_h, sigma_h, dim)
            rj = 1.0 / (rho[j] * rho[j])
            for a in range(dim):
                s += f * (v[j, a] * rj + v[i, a] * ri) * d[a]
        div[i] = rho[i] * s
    return div


@njit(cache=True, parallel=True)
def pressure_acceleration(n_fluid, x, pressure, mass, rho, ptr, idx, bounds, box_length,
                          periodic, kernel, h, difference=False):
    """-(1/rho_i) grad P_i over a :func:`half_list`, in one of two forms.

    Symmetric (eq 16): -sum_j m_j (P_j/rho_j^2 + P_i/rho_i^2) grad_i W_ij, which conserves
    momentum pair by pair. ``difference``: -(1/rho_i) sum_j (m_j/rho_j) (P_j - P_i) grad_i W_ij
    (``SPHParameters.pressure_gradient = 'difference'``), unchanged by a constant added to
    P, so it carries no background-pressure force between particles.
    """
    dim = x.shape[1]
    sigma_h = kernel_sigma(kernel, h, dim) / h
    inv_h = 1.0 / h
    # grad_j W_ji = -grad_i W_ij: j receives the opposite of i's share in the symmetric
    # form; in the difference form P_j - P_i changes sign too
    sign_j = -1.0 if difference else 1.0
    part = np.zeros((bounds.size - 1, n_fluid, dim))
    for c in prange(bounds.size - 1):
        d = np.empty(3)
        for i in range(bounds[c], bounds[c + 1]):
            pi = pressure[i] / (rho[i] * rho[i])
            for p in range(ptr[i], ptr[i + 1]):
                j = idx[p]
                d[0], d[1], d[2], r2 = pair_separation(x, i, j, box_length, periodic)
                f = kernel_gradient_factor(kernel, np.sqrt(r2), inv_h, sigma_h, dim)
                if difference:
                    k = f * (pressure[j] - pressure[i]) / (rho[i] * rho[j])
                else:
                    k = f * (pressure[j] / (rho[j] * rho[j]) + pi)
                kj = mass[j] * k
                for a in range(dim):
                    part[c, i, a] -= kj * d[a]
                if j < n_fluid:
                    ki = sign_j * mass[i] * k
                    for a in range(dim):
                        part[c, j, a] += ki * d[a]
    acc = np.empty((n_fluid, dim))
    for i in prange(n_fluid):
        for a in range(dim):
            acc[i, a] = _chunk_sum(part[:, :, a], i)
    return acc


def pressure_acceleration_difference(n_fluid: int, x: np.ndarray, pressure: np.ndarray,
                                     mass: np.ndarray, rho: np.ndarray, ptr: np.ndarray,
                                     idx: np.ndarray, bounds: np.ndarray,
                                     box_length: np.ndarray, periodic: np.ndarray, kernel: int,
                                     h: float) -> np.ndarray:
    """:func:`pressure_acceleration` in its difference form."""
    return pressure_acceleration(n_fluid, x, pressure, mass, rho, ptr, idx, bounds, box_length,
                                 periodic, kernel, h, True)


@njit(cache=True, parallel=True)
def _poisson_fill(n_fluid, x, v, mass, rho, parent_of, indptr, indices, box_length, periodic,
                  kernel, h, eta, cols, vals, row_end, div):
    dim = x.shape[1]
    sigma_h = kernel_sigma(kernel, h, dim) / h
    cut = SUPPORT_RADII[kernel] * h
    cut2 = cut * cut
    inv_h = 1.0 / h
    eta2 = eta * eta
    for i in prange(n_fluid):
        d = np.empty(3)
        first = indptr[i] + i  # row i's slot: the diagonal, then at most one entry per neighbour
        q = first
        cols[q] = i
        diag = 0.0
        s = 0.0
        ri = 1.0 / (rho[i] * rho[i])
        for p in range(indptr[i], indptr[i + 1]):
            j = indices[p]
            d[0], d[1], d[2], r2 = pair_separation(x, i, j, box_length, periodic)
            if r2 >= cut2 or r2 == 0.0:
                continue  # a stored zero would cost every matrix-vector product
            f = mass[j] * kernel_gradient_factor(kernel, np.sqrt(r2), inv_h, sigma_h, dim)
            rj = 1.0 / (rho[j] * rho[j])
            for a in range(dim):
                s += f * (v[j, a] * rj + v[i, a] * ri) * d[a]
            col = parent_of[j]
            if col == i:
                continue  # a particle's own mirror: (P_i - P_i) contributes nothing
            rr = rho[i] + rho[j]
            # minus the Shao-Lo coefficient, so that the matrix is positive semi-definite
            c = -8.0 * f * r2 / (rr * rr * (r2 + eta2))
            q += 1
            cols[q] = col
            vals[q] = -c
            diag += c
        vals[first] = diag
        row_end[i] = q + 1
        div[i] = rho[i] * s


def poisson_system(n_fluid: int, x: np.ndarray, v: np.ndarray, mass: np.ndarray, rho: np.ndarray,
                   parent_of: np.ndarray, indptr: np.ndarray, indices: np.ndarray,
                   box_length: np.ndarray, periodic: np.ndarray, kernel: int, h: float,
                   eta: float, buffers: tuple[np.ndarray, np.ndarray] | None = None
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Matrix of minus the Shao & Lo (2003) Laplacian (eq 27) and div v (eq 28), one pass.

    Returns (row_ptr, row_end, cols, vals, div): the matrix over the fluid pressures with
    row i in ``cols[row_ptr[i]:row_end[i]]``, its diagonal first, and the divergence of
    ``v`` at the fluid particles. Row i is sum_j c_ij (P_i - P_j) with
    c_ij = -m_j 8/(rho_i + rho_j)^2 r_ij . grad_i W_ij / (r_ij^2 + eta^2) >= 0. A mirror
    particle carries its parent's pressure, so its coefficient goes to the parent's column
    (``parent_of`` maps every particle to the fluid particle whose pressure it carries; a
    fluid particle maps to itself): the homogeneous Neumann condition of mirror walls.
    Each row gets a slot as long as its neighbour list (plus the diagonal), so the pass
    needs no counting pass before it; pairs outside the support and a particle's own
    mirror leave the end of the slot unused rather than stored as zeros. Rows sum to
    zero: the constant pressure is in the null space, and the caller deals with it.
    ``buffers``, the (cols, vals) of an earlier call, are reused when at least as long:
    in 3D the matrix takes ~100 MB, and allocating it afresh each step page-faults.
    """
    row_ptr = indptr[:n_fluid + 1] + np.arange(n_fluid + 1)
    if buffers is not None and buffers[0].size >= row_ptr[-1]:
        cols, vals = buffers
    else:
        # 32-bit columns: the products stream the matrix, and 4 of its 16 bytes per entry
        # were never needed (fewer than 2^31 particles)
        cols = np.empty(row_ptr[-1], dtype=np.int32)
        vals = np.empty(row_ptr[-1])
    row_end = np.empty(n_fluid, dtype=np.int64)
    div = np.empty(n_fluid)
    _poisson_fill(n_fluid, x, v, mass, rho, parent_of, indptr, indices, box_length, periodic,
                  kernel, h, eta, cols, vals, row_end, div)
    return row_ptr, row_end, cols, vals, div


def pressure_poisson_matrix(n_fluid: int, x: np.ndarray, mass: np.ndarray, rho: np.ndarray,
                            parent_of: np.ndarray, indptr: np.ndarray, indices: np.ndarray,
                            box_length: np.ndarray, periodic: np.ndarray, kernel: int, h: float,
                            eta: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Plain CSR arrays (row_ptr, cols, vals) of minus the Shao-Lo Laplacian alone."""
    from .ppe import compact_csr

    v = np.zeros_like(x)
    row_ptr, row_end, cols, vals, _ = poisson_system(
        n_fluid, x, v, mass, rho, parent_of, indptr, indices, box_length, periodic, kernel,
        h, eta)
    return compact_csr(row_ptr, cols, vals, row_end)


@njit(cache=True, inline="always")
def _eq30_factor(r2, cutoff, strength):
    """Eq 30 as a factor of x_ij: strength [(c/r)^12 - (c/r)^4] / r^2 for 0 < r < c, else 0
    (zero at r = c, so the force is continuous at the cut-off)."""
    if r2 == 0.0 or r2 >= cutoff * cutoff:
        return 0.0
    s2 = cutoff * cutoff / r2
    return strength * (s2 ** 6 - s2 * s2) / r2


@njit(cache=True, parallel=True)
def repulsive_acceleration(n_fluid, x, wall_points, indptr, indices, box_length, periodic,
                           spacing, strength):
    """Acceleration from the fixed type-2 surface particles (eq 30, per unit mass).

    strength [(L0/r)^12 - (L0/r)^4] x_ij / r^2 for r <= L0 (``spacing``), zero beyond;
    ``indptr``/``indices`` list the wall points near each fluid particle.
    """
    dim = x.shape[1]
    acc = np.zeros((n_fluid, dim))
    for i in prange(n_fluid):
        for p in range(indptr[i], indptr[i + 1]):
            j = indices[p]
            r2 = 0.0
            d = np.empty(dim)
            for a in range(dim):
                d[a] = minimum_image(x[i, a] - wall_points[j, a], box_length[a], periodic[a])
                r2 += d[a] * d[a]
            mag = _eq30_factor(r2, spacing, strength)
            for a in range(dim):
                acc[i, a] += mag * d[a]
    return acc


@njit(cache=True, parallel=True)
def keep_off_points(n_fluid, x, wall_points, indptr, indices, box_length, periodic, radius):
    """Move each fluid particle radially out of the ``radius`` of every wall point listed
    for it, in place: where eq 30 (:func:`repulsive_acceleration`) is idle."""
    dim = x.shape[1]
    for i in prange(n_fluid):
        d = np.empty(dim)
        for p in range(indptr[i], indptr[i + 1]):
            j = indices[p]
            r2 = 0.0
            for a in range(dim):
                d[a] = minimum_image(x[i, a] - wall_points[j, a], box_length[a], periodic[a])
                r2 += d[a] * d[a]
            if r2 == 0.0 or r2 >= radius * radius:
                continue
            r = np.sqrt(r2)
            for a in range(dim):
                x[i, a] += (radius - r) * d[a] / r


@njit(cache=True, parallel=True)
def wall_particle_repulsion(n_fluid, x, indptr, indices, box_length, periodic, spacing,
                            strength):
    """Eq 30 between each fluid particle and the wall particles (indices >= n_fluid) of its
    neighbour list: strength [(L0/r)^12 - (L0/r)^4] x_ij / r^2 for r < L0 (``spacing``).

    For fixed dummy walls on the fluid's lattice (``SPHParameters.wall_model``): at t = 0
    no fluid particle is closer than L0 to a dummy, so the force is zero until a particle
    comes closer to the wall than to its lattice neighbours, and the dummies, L0 apart
    with a cut-off of L0, close the surface, where surface points L0 apart with a
    cut-off of 0.1 L0 (the beds' ``repulsion_radius``) cover ~3 % of it.
    """
    dim = x.shape[1]
    acc = np.zeros((n_fluid, dim))
    for i in prange(n_fluid):
        d = np.empty(3)
        for p in range(indptr[i], indptr[i + 1]):
            j = indices[p]
            if j < n_fluid:
                continue
            d[0], d[1], d[2], r2 = pair_separation(x, i, j, box_length, periodic)
            mag = _eq30_factor(r2, spacing, strength)
            for a in range(dim):
                acc[i, a] += mag * d[a]
    return acc


@njit(cache=True, parallel=True)
def shepard_interpolate(queries, x, values, mass, rho, indptr, indices, box_length, periodic,
                        kernel, h):
    """Shepard-normalised SPH interpolation of ``values`` (n, m) at the query points."""
    nq = queries.shape[0]
    dim = x.shape[1]
    sigma = kernel_sigma(kernel, h, dim)
    inv_h = 1.0 / h
    m = values.shape[1]
    out = np.zeros((nq, m))
    for i in prange(nq):
        wsum = 0.0
        for p in range(indptr[i], indptr[i + 1]):
            j = indices[p]
            r2 = 0.0
            for a in range(dim):  # queries and x differ: pair_separation takes one array
                d = minimum_image(queries[i, a] - x[j, a], box_length[a], periodic[a])
                r2 += d * d
            w = mass[j] / rho[j] * sigma * kernel_shape(kernel, np.sqrt(r2) * inv_h, dim)
            wsum += w
            for c in range(m):
                out[i, c] += w * values[j, c]
        if wsum > 0.0:
            for c in range(m):
                out[i, c] /= wsum
    return out
