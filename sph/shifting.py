"""Fickian particle shifting (Lind, Xu, Stansby & Rogers 2012, J. Comput. Phys. 231:1499).

dr_i = -D grad C_i with the particle concentration gradient
grad C_i = sum_j (m_j / rho_j) grad_i W_ij and D = A h |v|_max dt. The shift is capped at
``max_shift`` and the velocity is carried to the new position by a first-order Taylor
expansion, v_i += (grad v)_i . dr_i.

With ``anti_clumping`` = R > 0 each pair's term is weighted by 1 + R (W_ij / W(L0))^4, the
Monaghan (2000) anti-clumping factor that Lind et al. (2012) put in their shifting (R = 0.2,
n = 4): a pair closer than the lattice spacing L0 pushes itself apart harder than the plain
gradient does (``SPHParameters.shifting_anti_clumping``). R = 0 is the plain gradient.

The volumes m_j / rho_j are those of the step's density at r* (eq 15 at the predicted
positions): the shift is evaluated at r_{t+1}, which differs from r* by dt |v_{t+1} - v*| / 2,
and a fresh summation there would cost a whole extra pass per step (7 % of a 2D step) for
a change of second order in the shift.
"""

import numpy as np
from numba import njit, prange

from .kernels import kernel_shape, kernel_sigma
from .operators import kernel_gradient_factor, pair_separation


@njit(cache=True, parallel=True)
def shift_positions(n_fluid, x, v, mass, rho, ptr, idx, bounds, box_length, periodic, kernel,
                    h, diffusivity, max_shift, anti_clumping=0.0, spacing=1.0,
                    correct_velocity=True):
    """Shifted positions and velocities of the fluid particles (n_fluid, dim) each.

    The sums run over a :func:`sph.operators.half_list` (``ptr, idx, bounds``).
    ``anti_clumping`` is R and ``spacing`` the lattice spacing L0 of the weight above.
    ``correct_velocity`` False skips the Taylor correction and its velocity gradient (9 of
    the 12 products per pair in 3D): for shifting at rest, where it is zero.
    """
    dim = x.shape[1]
    sigma_h = kernel_sigma(kernel, h, dim) / h
    inv_h = 1.0 / h
    w_spacing = kernel_shape(kernel, spacing * inv_h, dim)
    nch = bounds.size - 1
    part_c = np.zeros((nch, n_fluid, dim))
    part_v = np.zeros((nch, n_fluid if correct_velocity else 0, dim, dim))
    for c in prange(nch):
        d = np.empty(3)
        for i in range(bounds[c], bounds[c + 1]):
            vi = mass[i] / rho[i]
            for p in range(ptr[i], ptr[i + 1]):
                j = idx[p]
                d[0], d[1], d[2], r2 = pair_separation(x, i, j, box_length, periodic)
                r = np.sqrt(r2)
                f = kernel_gradient_factor(kernel, r, inv_h, sigma_h, dim)
                fj = mass[j] / rho[j] * f
                fi = vi * f
                g = 1.0
                if anti_clumping > 0.0:
                    g += anti_clumping * (kernel_shape(kernel, r * inv_h, dim) / w_spacing) ** 4
                # grad C: antisymmetric in the pair; grad v: v_ij and x_ij both change sign
                for a in range(dim):
                    part_c[c, i, a] += g * fj * d[a]
                if j < n_fluid:
                    for a in range(dim):
                        part_c[c, j, a] -= g * fi * d[a]
                if correct_velocity:
                    for a in range(dim):
                        vij = v[i, a] - v[j, a]
                        for b in range(dim):
                            part_v[c, i, a, b] -= fj * vij * d[b]
                    if j < n_fluid:
                        for a in range(dim):
                            vij = v[i, a] - v[j, a]
                            for b in range(dim):
                                part_v[c, j, a, b] -= fi * vij * d[b]
    x_new = x[:n_fluid].copy()
    v_new = v[:n_fluid].copy()
    for i in prange(n_fluid):
        shift = np.empty(dim)
        norm = 0.0
        for a in range(dim):
            g = 0.0
            for c in range(nch):
                g += part_c[c, i, a]
            shift[a] = -diffusivity * g
            norm += shift[a] * shift[a]
        norm = np.sqrt(norm)
        scale = 1.0 if norm <= max_shift else max_shift / norm
        for a in range(dim):
            x_new[i, a] += scale * shift[a]
        if correct_velocity:
            for a in range(dim):
                for b in range(dim):
                    g = 0.0
                    for c in range(nch):
                        g += part_v[c, i, a, b]
                    v_new[i, a] += g * scale * shift[b]
    return x_new, v_new
