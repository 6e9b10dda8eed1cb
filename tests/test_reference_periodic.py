"""Tests of the periodic DOF map (reference.periodic) and of P^T A P on a known solution."""

import math

import numpy as np
import pytest
import scipy.sparse.linalg as spla
from hypothesis import given, settings
from hypothesis import strategies as st
from skfem import Basis, BilinearForm, ElementTriP2, LinearForm, asm
from skfem.helpers import dot, grad

from reference.meshes import plane_channel
from reference.periodic import basis_periodic_map, periodic_dof_map


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.floats(0.01, 0.99), st.floats(0.01, 0.99)),
                min_size=1, max_size=20, unique=True))
def test_boundary_copies_merge_and_interior_points_stay(points):
    """Each interior point stays its own DOF; its projections onto the left and
    right sides become one DOF, and the four corners become one."""
    interior = np.array(points).T
    left = np.vstack([np.zeros(interior.shape[1]), interior[1]])
    right = np.vstack([np.ones(interior.shape[1]), interior[1]])
    corners = np.array([[0.0, 1.0, 0.0, 1.0], [0.0, 0.0, 1.0, 1.0]])
    x = np.hstack([interior, left, right, corners])
    # drop accidental duplicates of y among the side points
    _, unique_y = np.unique(np.round(interior[1], 9), return_index=True)
    n = interior.shape[1]
    P = periodic_dof_map(x, np.zeros(x.shape[1], int), [0.0, 0.0], [1.0, 1.0],
                         [0, 1], 1e-9)
    columns = P.indices
    assert np.all(P.sum(axis=1) == 1)  # every DOF maps to exactly one reduced DOF
    assert np.array_equal(columns[n:2 * n], columns[2 * n:3 * n])  # left == right
    assert len(set(columns[3 * n:])) == 1  # the four corners are one DOF
    expected = len(np.unique(np.round(interior.T, 9), axis=0)) + unique_y.size + 1
    assert P.shape[1] == expected


def test_components_never_merge():
    x = np.array([[0.0, 1.0, 0.0, 1.0]])
    P = periodic_dof_map(x, np.array([0, 0, 1, 1]), [0.0], [1.0], [0], 1e-9)
    assert P.indices.tolist() == [0, 0, 1, 1]


def test_unmatched_faces_are_an_error():
    # a node on the right side with no partner on the left: not periodic
    x = np.array([[0.0, 0.5, 1.0, 1.0], [0.0, 0.5, 0.0, 0.3]])
    with pytest.raises(ValueError, match="do not match along axis 0"):
        periodic_dof_map(x, np.zeros(4, int), [0.0, 0.0], [1.0, 1.0], [0], 1e-9)


def test_bad_arguments():
    x = np.zeros((2, 3))
    with pytest.raises(ValueError, match="tolerance"):
        periodic_dof_map(x, np.zeros(3, int), [0, 0], [1, 1], [0], 0.0)
    with pytest.raises(ValueError, match="periodic_axes"):
        periodic_dof_map(x, np.zeros(3, int), [0, 0], [1, 1], [2], 1e-9)
    with pytest.raises(ValueError, match="components"):
        periodic_dof_map(x, np.zeros(2, int), [0, 0], [1, 1], [0], 1e-9)


def _periodic_poisson_error(mesh_size):
    geometry = plane_channel(1.0, mesh_size, length=1.0)
    basis = Basis(geometry.mesh, ElementTriP2())
    k = (2 * math.pi, math.pi)

    @LinearForm
    def load(v, w):
        x, y = w.x
        return (k[0]**2 + k[1]**2) * np.sin(k[0] * x) * np.sin(k[1] * y) * v

    @BilinearForm
    def laplace(u, v, w):
        return dot(grad(u), grad(v))

    A, b = asm(laplace, basis), asm(load, basis)
    P = basis_periodic_map(basis, geometry.lower, geometry.upper, (0,), 1e-9)
    wall = np.zeros(basis.N)
    wall[basis.get_dofs(geometry.wall_facets).flatten()] = 1
    free = P[:, (P.T @ wall) == 0]
    u = free @ spla.spsolve((free.T @ A @ free).tocsc(), free.T @ b)
    x, y = basis.doflocs
    return np.max(np.abs(u - np.sin(k[0] * x) * np.sin(k[1] * y)))


def test_periodic_poisson_with_known_solution():
    """-Laplace(u) = f on a channel periodic in x, u = 0 on the walls.

    u = sin(2 pi x / L) sin(pi y / H) is periodic in x, so P^T A P with the P2
    map must converge to it at the P2 rate, O(h^3) in the maximum norm (observed
    order reported; asserted >= 2.5 to allow the scatter of unstructured meshes).
    Without the map the ends would be natural (zero-flux) boundaries and the
    error would not go to zero.
    """
    errors = [_periodic_poisson_error(h) for h in (0.125, 0.0625)]
    order = math.log(errors[0] / errors[1]) / math.log(2.0)
    print(f"periodic Poisson: max errors {errors}, observed order {order:.2f}")
    assert errors[1] < 1e-3
    assert order >= 2.5
