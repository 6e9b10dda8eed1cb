"""An isoparametric mapping whose inverse starts Newton from the straight element.

scikit-fem's ``MappingIsoparametric.invF`` starts Newton's method at the reference
point (0.5, 0.5[, 0.5]) and clips every iterate to the unit box.  On curved
second-order tetrahedra at a sphere that start can leave the iterate stuck on a
corner of the box that lies outside the reference simplex ("Newton iteration didn't
converge"), which stops ``FacetBasis`` on the curved walls.  Starting instead from
the inverse of the affine map through the element's vertices puts the first iterate
within the curvature of the element of the answer, where Newton converges
quadratically; iterates are not clipped (they converge to points of the closed
reference simplex).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from skfem.mapping import MappingIsoparametric

if TYPE_CHECKING:
    from skfem import Mesh


class MappingIsoparametricAffineStart(MappingIsoparametric):
    """``MappingIsoparametric`` with an affine first guess in :meth:`invF`."""

    def invF(self, x: np.ndarray, tind: np.ndarray | None = None, newton_max_iters: int = 50,
             newton_tol: float = 1e-12) -> np.ndarray:
        """Reference coordinates X of the global points ``x`` (m) on the elements ``tind``.

        ``x`` and the result have shape (dim, len(tind), n_points); ``tind`` defaults to
        every element.  Newton stops when the largest step is below ``newton_tol`` times
        1 + max |X| of the affine first guess (reference coordinates, dimensionless) and
        raises RuntimeError if it has not after ``newton_max_iters`` steps.
        """
        mesh = self.mesh
        if tind is None:
            tind = np.arange(mesh.t.shape[1])
        vertices = mesh.p[:, mesh.t[:, tind]]  # (dim, dim + 1, n_elements)
        origin = vertices[:, 0, :]
        # columns of the affine Jacobian: edges from vertex 0 to vertices 1..dim
        jacobian = np.moveaxis(vertices[:, 1:, :] - origin[:, None, :], -1, 0)
        offset = np.moveaxis(x - origin[:, :, None], 1, 0)  # (n_el, dim, n_points)
        X = np.moveaxis(np.linalg.solve(jacobian, offset), 0, 1)
        scale = 1.0 + np.abs(X).max()
        for _ in range(newton_max_iters):
            dX = np.einsum("ijkl,jkl->ikl", self.invDF(X, tind), x - self.F(X, tind))
            X = X + dX
            if np.abs(dX).max() < newton_tol * scale:
                return X
        raise RuntimeError(f"inverse isoparametric map: Newton did not converge to "
                           f"{newton_tol} in {newton_max_iters} iterations")


def affine_start_mapping(mesh: Mesh) -> MappingIsoparametricAffineStart:
    """The mapping of a second-order scikit-fem mesh, with the robust inverse."""
    return MappingIsoparametricAffineStart(mesh, mesh.elem(), mesh.bndelem)
