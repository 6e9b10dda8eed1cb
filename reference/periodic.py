"""Periodic degree-of-freedom maps for scikit-fem bases on meshes with matching faces.

scikit-fem has periodic meshes only for discontinuous first-order elements
(``MeshTri1DG`` and friends), not for tetrahedra or for second-order geometry.  So the
mesh generator (gmsh, ``setPeriodic``) produces faces whose nodes coincide after a
translation by the period, and here the degrees of freedom are matched by their
coordinates modulo the period.  The result is a sparse 0/1 matrix ``P`` of shape
``(n_dofs, n_reduced)`` with exactly one 1 per row: a periodic field is ``u = P @ u_r``
and the periodic system is ``P.T @ A @ P``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree
from skfem import ElementVector

if TYPE_CHECKING:
    from collections.abc import Sequence

    from numpy.typing import ArrayLike
    from skfem import Basis


def periodic_dof_map(dof_locations: ArrayLike, components: ArrayLike, lower: ArrayLike,
                     upper: ArrayLike, periodic_axes: Sequence[int],
                     tolerance: float) -> sp.csr_matrix:
    """Sparse map from the periodic (reduced) DOFs to all DOFs.

    Two DOFs are the same periodic DOF when they belong to the same field component
    and their coordinates agree, to ``tolerance``, after every coordinate along a
    periodic axis that equals ``upper[axis]`` is moved to ``lower[axis]``.  Points on
    edges and corners of a box match in chains (up to 8 DOFs in 3D); a graph of
    matching pairs and its connected components joins them.

    Parameters
    ----------
    dof_locations : ndarray, shape (dim, n_dofs)
        Coordinates of the DOFs, m (``basis.doflocs``).
    components : ndarray of int, shape (n_dofs,)
        Field component of each DOF (0 for a scalar field).
    lower, upper : sequence of float, length dim
        Corners of the periodic box, m.
    periodic_axes : sequence of int
        Axes along which the field is periodic.
    tolerance : float
        Distance below which two wrapped points are the same, m (> 0).

    Returns
    -------
    scipy.sparse.csr_matrix, shape (n_dofs, n_reduced)
        ``P[i, j] = 1`` when DOF ``i`` is periodic DOF ``j``; the reduced DOFs are
        numbered in the order of their first appearance.

    Examples
    --------
    Four nodes on [0, 1]: the ends are one periodic node.

    >>> x = np.array([[0.0, 0.25, 0.75, 1.0]])
    >>> P = periodic_dof_map(x, np.zeros(4, int), [0.0], [1.0], [0], 1e-9)
    >>> P.toarray().astype(int).tolist()
    [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 0, 0]]
    """
    x = np.array(dof_locations, dtype=float, copy=True)
    if x.ndim != 2:
        raise ValueError("dof_locations must have shape (dim, n_dofs)")
    dim, n_dofs = x.shape
    components = np.asarray(components)
    if components.shape != (n_dofs,):
        raise ValueError(f"components must have shape ({n_dofs},), "
                         f"got {components.shape}")
    if not tolerance > 0.0:
        raise ValueError(f"tolerance must be > 0, got {tolerance}")
    lower = np.asarray(lower, dtype=float)
    upper = np.asarray(upper, dtype=float)
    sides = []
    for axis in periodic_axes:
        if not 0 <= axis < dim:
            raise ValueError(f"periodic_axes must lie in [0, {dim - 1}], got {axis}")
        on_upper = np.abs(x[axis] - upper[axis]) < tolerance
        on_lower = np.abs(x[axis] - lower[axis]) < tolerance
        sides.append((axis, on_lower, on_upper))
        x[axis, on_upper] = lower[axis]
    # Separate the components by a shift far larger than the box, so that a single
    # k-d tree only ever pairs DOFs of the same component.
    span = float(np.max(upper - lower))
    x[0] += components * 10.0 * (span + 1.0)
    pairs = cKDTree(x.T).query_pairs(tolerance, output_type="ndarray")
    graph = sp.coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])),
                          shape=(n_dofs, n_dofs))
    _, labels = connected_components(graph, directed=False)
    # Faces that do not match node for node would leave DOFs of the upper side
    # unpaired: the field would silently be free there instead of periodic.
    for axis, on_lower, on_upper in sides:
        unpaired = ~np.isin(labels[on_upper], labels[on_lower])
        if np.any(unpaired):
            raise ValueError(f"periodic faces do not match along axis {axis}: "
                             f"{int(unpaired.sum())} DOFs on the upper side have no "
                             f"partner on the lower side within {tolerance:g}")
    # renumber the labels by first appearance, so that unmatched DOFs keep their order
    _, first = np.unique(labels, return_index=True)
    order = np.argsort(first)
    renumber = np.empty_like(order)
    renumber[order] = np.arange(order.size)
    columns = renumber[labels]
    return sp.csr_matrix((np.ones(n_dofs), (np.arange(n_dofs), columns)),
                         shape=(n_dofs, order.size))


def basis_periodic_map(basis: Basis, lower: ArrayLike, upper: ArrayLike,
                       periodic_axes: Sequence[int], tolerance: float) -> sp.csr_matrix:
    """:func:`periodic_dof_map` for a scikit-fem basis (scalar or ``ElementVector``).

    The component of each DOF comes from ``basis.split_indices()`` for a vector
    element, so that DOFs of different velocity components never merge.  ``lower``,
    ``upper`` (m), ``periodic_axes`` and ``tolerance`` (m, > 0) as there; returns the
    sparse (n_dofs, n_reduced) map.
    """
    n_dofs = basis.N
    components = np.zeros(n_dofs, dtype=int)
    if isinstance(basis.elem, ElementVector):
        for component, indices in enumerate(basis.split_indices()):
            components[indices] = component
    return periodic_dof_map(basis.doflocs, components, lower, upper,
                            periodic_axes, tolerance)
