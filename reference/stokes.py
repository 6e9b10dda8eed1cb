"""Steady Stokes flow, Taylor-Hood P2/P1, on periodic second-order meshes.

Equations (SI units), on the fluid domain with no-slip on its walls and periodic
velocity and pressure along the periodic axes:

    -mu Laplace(u) + grad(p) = f,    div(u) = 0,

with ``f`` a constant body force per unit volume, N/m^3 (equivalently a mean pressure
gradient -dp/dx = f with ``p`` the periodic part of the pressure).  The weak form
with the vector Laplacian (equivalent to the symmetric-gradient form for div u = 0
with these boundary conditions) is the symmetric saddle point system

    [ mu A   -B^T ] [u]   [F]
    [ -B      0   ] [p] = [0],

assembled with scikit-fem, reduced to the periodic DOFs (``P^T K P``, see
:mod:`reference.periodic`) and to the free velocity DOFs.  The pressure is fixed up
to a constant; the system is singular but consistent, and the pressure is returned
with zero mean.

Linear algebra: a sparse direct solve (2D), or MINRES with the block-diagonal
preconditioner diag(AMG(mu A), diag(M_p) / mu) (3D), the standard optimal
preconditioner for Stokes (Elman, Silvester & Wathen, *Finite Elements and Fast
Iterative Solvers*, 2nd ed., OUP 2014, sec. 4.2): pyamg smoothed aggregation on the
velocity block, one V-cycle per application; the pressure Schur complement
B (mu A)^-1 B^T is spectrally equivalent to M_p / mu.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pyamg
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from skfem import (
    Basis,
    BilinearForm,
    ElementTetP1,
    ElementTetP2,
    ElementTriP1,
    ElementTriP2,
    ElementVector,
    FacetBasis,
    Functional,
    LinearForm,
    asm,
)
from skfem.helpers import ddot, div, grad

from .mapping import affine_start_mapping
from .periodic import basis_periodic_map

if TYPE_CHECKING:
    from typing import Literal

    from numpy.typing import ArrayLike
    from skfem import Mesh

    from .meshes import PeriodicMesh


@BilinearForm
def _vector_laplace(u, v, w):
    return ddot(grad(u), grad(v))


@BilinearForm
def _divergence(u, q, w):
    return div(u) * q


@BilinearForm
def _mass(p, q, w):
    return p * q


@dataclass
class StokesSolution:
    """Velocity and pressure of a Stokes solve, with the bases to evaluate them.

    Attributes
    ----------
    velocity : ndarray
        P2 velocity coefficients on ``velocity_basis`` (all DOFs), m/s.
    pressure : ndarray
        P1 periodic pressure coefficients, zero mean over the fluid, Pa.
    iterations : int
        MINRES iterations (0 for a direct solve).
    residual : float
        Relative residual ||b - K x|| / ||b|| of the reduced system, in the
        dimensionless variables u / U0, p / P0 (see :func:`solve_stokes`).
    n_dofs : int
        Unknowns of the reduced (periodic, free) system.
    solve_time_s, assembly_time_s : float
        Wall times of the linear solve and of the assembly, s.
    """

    geometry: object
    viscosity: float
    body_force: np.ndarray
    velocity_basis: object
    pressure_basis: object
    velocity: np.ndarray
    pressure: np.ndarray
    iterations: int
    residual: float
    n_dofs: int
    assembly_time_s: float
    solve_time_s: float

    def fluid_volume(self) -> float:
        """Volume (3D) or area (2D) of the fluid mesh, m^3 or m^2."""
        return float(Functional(lambda w: 1.0 + 0.0 * w.x[0]).assemble(
            self.pressure_basis))

    def velocity_integral(self) -> np.ndarray:
        """Integral of each velocity component over the fluid, m^4/s (3D), m^3/s (2D)."""
        basis = self.velocity_basis
        u = basis.interpolate(self.velocity)
        return np.array([Functional(lambda w, i=i: w["u"][i]).assemble(basis, u=u)
                         for i in range(basis.mesh.dim())])

    def wall_force(self) -> tuple[np.ndarray, np.ndarray]:
        """Force of the fluid on the no-slip walls, split into its parts, N (3D), N/m (2D).

        F = int_walls sigma . n_s dS with n_s the normal out of the wall into the
        fluid (minus the mesh's outward normal n) and sigma = -p I + mu (grad u +
        grad u^T): pressure part int p n dS, viscous part
        -mu int (grad u + grad u^T) n dS.  ``p`` is the periodic pressure, so the
        mean-pressure-gradient (buoyancy-like) force f * V_solid is not included.

        Returns
        -------
        (pressure_force, viscous_force) : two ndarrays of length dim
        """
        geometry = self.geometry
        mapping = affine_start_mapping(geometry.mesh)
        facet_basis = FacetBasis(geometry.mesh, self.velocity_basis.elem,
                                 mapping=mapping, facets=geometry.wall_facets,
                                 intorder=4)
        pressure_basis = FacetBasis(geometry.mesh, self.pressure_basis.elem,
                                    mapping=mapping, facets=geometry.wall_facets,
                                    intorder=4)
        u = facet_basis.interpolate(self.velocity)
        p = pressure_basis.interpolate(self.pressure)
        dim = geometry.mesh.dim()
        mu = self.viscosity

        def pressure_part(i):
            return Functional(lambda w: w["p"] * w.n[i]).assemble(pressure_basis, p=p)

        def viscous_part(i):
            def integrand(w):
                g = w["u"].grad
                return -mu * sum((g[i, j] + g[j, i]) * w.n[j] for j in range(dim))
            return Functional(integrand).assemble(facet_basis, u=u)

        return (np.array([pressure_part(i) for i in range(dim)]),
                np.array([viscous_part(i) for i in range(dim)]))


def taylor_hood_bases(mesh: Mesh) -> tuple[Basis, Basis]:
    """P2 velocity and P1 pressure bases (isoparametric on a second-order mesh)."""
    if mesh.dim() == 3:
        velocity_element, pressure_element = ElementVector(ElementTetP2()), ElementTetP1()
    else:
        velocity_element, pressure_element = ElementVector(ElementTriP2()), ElementTriP1()
    # On straight elements every integrand here is a polynomial of degree 2; on the
    # curved ones near walls it is rational (the Jacobian varies), so use order 4,
    # scikit-fem's default for P2, rather than the minimum
    velocity_basis = Basis(mesh, velocity_element, intorder=4)
    pressure_basis = velocity_basis.with_element(pressure_element)
    return velocity_basis, pressure_basis


def solve_stokes(geometry: PeriodicMesh, viscosity: float, body_force: ArrayLike,
                 solver: Literal["auto", "direct", "minres"] = "auto", rtol: float = 1e-8,
                 maxiter: int = 1000) -> StokesSolution:
    """Solve steady Stokes flow on a :class:`reference.meshes.PeriodicMesh`.

    Parameters
    ----------
    geometry : PeriodicMesh
    viscosity : float
        Dynamic viscosity mu, Pa s (> 0).
    body_force : sequence of float, length dim
        Body force per unit volume f on the fluid, N/m^3.
    solver : {"auto", "direct", "minres"}
        "auto" is direct in 2D and MINRES in 3D.
    rtol : float
        MINRES relative residual tolerance (preconditioned norm), in (0, 1).  For
        the sphere array at h = L/14, 1e-8 changes K by 2e-10 relative from 1e-10
        (65 against 93 iterations) and leaves a true relative residual of 3e-5.
    maxiter : int
        MINRES iteration limit; reaching it raises RuntimeError.

    Returns
    -------
    StokesSolution
    """
    if not viscosity > 0.0:
        raise ValueError(f"viscosity must be > 0 Pa s, got {viscosity}")
    if solver not in ("auto", "direct", "minres"):
        raise ValueError(f"solver must be 'auto', 'direct' or 'minres', got {solver!r}")
    if not 0.0 < rtol < 1.0:
        raise ValueError(f"rtol must lie in (0, 1), got {rtol}")
    mesh = geometry.mesh
    dim = mesh.dim()
    body_force = np.asarray(body_force, dtype=float)
    if body_force.shape != (dim,) or not np.any(body_force != 0.0):
        raise ValueError(f"body_force must have {dim} components, not all zero, "
                         f"got {body_force}")
    if solver == "auto":
        solver = "direct" if dim == 2 else "minres"

    start = time.perf_counter()
    velocity_basis, pressure_basis = taylor_hood_bases(mesh)
    stiffness = asm(_vector_laplace, velocity_basis)
    divergence = asm(_divergence, velocity_basis, pressure_basis)
    pressure_mass = asm(_mass, pressure_basis)
    load = asm(LinearForm(lambda v, w: sum(body_force[i] * v[i] for i in range(dim))),
               velocity_basis)

    tolerance = 1e-6 * min(np.subtract(geometry.upper, geometry.lower))
    periodic_u = basis_periodic_map(velocity_basis, geometry.lower, geometry.upper,
                                    geometry.periodic_axes, tolerance)
    periodic_p = basis_periodic_map(pressure_basis, geometry.lower, geometry.upper,
                                    geometry.periodic_axes, tolerance)
    # a reduced velocity DOF is fixed when any of its periodic copies is on a wall
    wall = np.zeros(velocity_basis.N)
    wall[velocity_basis.get_dofs(geometry.wall_facets).flatten()] = 1.0
    fixed = (periodic_u.T @ wall) > 0.0
    free = periodic_u[:, ~fixed]  # maps free reduced velocity DOFs to all DOFs

    a_uu = (free.T @ (viscosity * stiffness) @ free).tocsr()
    b_pu = (periodic_p.T @ divergence @ free).tocsr()
    m_p = (periodic_p.T @ pressure_mass @ periodic_p).tocsr()
    # Solve for the dimensionless unknowns u / U0, p / P0 with U0 = |f| L^2 / mu,
    # P0 = |f| L (L the geometry's length scale): the two blocks of the scaled
    # system and its right-hand side are then all O(1) whatever the units, so the
    # MINRES stopping test and the reported residual do not depend on them.
    length = geometry.length_scale
    force_scale = float(np.max(np.abs(body_force)))
    velocity_scale = force_scale * length**2 / viscosity
    pressure_scale = force_scale * length
    system_scale = force_scale**2 * length**(dim + 2) / viscosity
    a_uu = a_uu * (velocity_scale**2 / system_scale)
    b_pu = b_pu * (velocity_scale * pressure_scale / system_scale)
    rhs = np.concatenate([free.T @ load * (velocity_scale / system_scale),
                          np.zeros(b_pu.shape[0])])
    system = sp.bmat([[a_uu, -b_pu.T], [-b_pu, None]], format="csr")
    assembly_time = time.perf_counter() - start

    start = time.perf_counter()
    n_u = a_uu.shape[0]
    if solver == "direct":
        # pin one pressure DOF to remove the constant null space, then re-centre
        keep = np.ones(system.shape[0], dtype=bool)
        keep[n_u] = False
        solution = np.zeros(system.shape[0])
        solution[keep] = spla.spsolve(system[keep][:, keep].tocsc(), rhs[keep])
        iterations = 0
    else:
        # Schur complement of the scaled system ~ P0^2 M_p / mu, in units of
        # system_scale: M_p / L^dim
        solution, iterations = _minres_block_preconditioned(
            system, rhs, a_uu, m_p / length**dim, rtol, maxiter)
    residual = float(np.linalg.norm(rhs - system @ solution) / np.linalg.norm(rhs))
    solve_time = time.perf_counter() - start

    velocity = free @ solution[:n_u] * velocity_scale
    pressure = periodic_p @ solution[n_u:] * pressure_scale
    ones = np.ones(pressure_basis.N)
    pressure -= (ones @ pressure_mass @ pressure) / (ones @ pressure_mass @ ones)
    return StokesSolution(geometry=geometry, viscosity=float(viscosity),
                          body_force=body_force, velocity_basis=velocity_basis,
                          pressure_basis=pressure_basis, velocity=velocity,
                          pressure=pressure, iterations=int(iterations),
                          residual=residual, n_dofs=int(system.shape[0]),
                          assembly_time_s=assembly_time, solve_time_s=solve_time)


def _minres_block_preconditioned(system, rhs, a_uu, schur_approximation, rtol,
                                 maxiter):
    """MINRES on the saddle point system with diag(AMG(A_uu), diag(S)), where S is
    the pressure mass matrix scaled as the Schur complement (M_p / mu)."""
    # The vector Laplacian does not couple the components, so the strength graph
    # separates them and the default near-null space (constants) is the right one.
    amg = pyamg.smoothed_aggregation_solver(a_uu, max_coarse=500)
    velocity_cycle = amg.aspreconditioner(cycle="V")
    pressure_scale = 1.0 / schur_approximation.diagonal()
    n_u = a_uu.shape[0]

    def apply(r):
        return np.concatenate([velocity_cycle @ r[:n_u], pressure_scale * r[n_u:]])

    preconditioner = spla.LinearOperator(system.shape, matvec=apply, dtype=float)
    count = [0]

    def callback(_):
        count[0] += 1

    solution, info = spla.minres(system, rhs, M=preconditioner, rtol=rtol,
                                 maxiter=maxiter, callback=callback)
    if info > 0:
        raise RuntimeError(f"MINRES did not reach rtol = {rtol} in {maxiter} "
                           f"iterations (system of {system.shape[0]} unknowns)")
    if info < 0:
        raise RuntimeError(f"MINRES failed with scipy info = {info}")
    return solution, count[0]
