"""The walls' kernel on the CPU: lbmpy's boundary links as one gather-scatter over flat offsets.

lbmpy finds the links from fluid to solid cells and their wall distances q (its boundary
handling's index list, filled by :func:`reference.lbm.solver.solve_lbm`'s callback), and
its generated kernel applies the wall rule link by link, computing four PDF addresses from
a 24-byte record per link.  On a bed that kernel is 40 % of a step with Bouzidi walls (the
D/d_p = 5.2 case packing at 24 voxels per d_p, 621,998 links, one thread: 17.5 ms against
24.7 ms for the stream-collide kernel; docs/2026-12-17-lbm.md, "The walls' kernel in numba").
Here the same links and the same rule become, once, three flat offsets and two weights per
link, sorted by the PDF written, and each step is one loop in numba.

The rule is lbmpy's ``NoSlipLinearBouzidi`` (Bouzidi, Firdaouss and Lallemand 2001, linear),
written into the PDF of the solid cell that the fluid cell pulls in the next stream:

* q >= 1/2: f_ib(x_f) = f_i(x_f) / (2 q) + (2 q - 1) / (2 q) f_ib(x_f),
* 0 < q < 1/2: f_ib(x_f) = 2 q f_i(x_f) + (1 - 2 q) f_i(x_f - c_i),
* otherwise f_i(x_f) (half-way bounce-back; lbmpy's ``NoSlip`` is this with q = 1/2),

with ib the direction opposite i and the PDFs on the right those after collision.  The
weights sum to one, so the rule holds as well for lbmpy's zero-centred PDFs (f - w, w_i =
w_ib).  Every link writes a different PDF, of a solid cell, and reads PDFs of fluid cells
only (the solver sets q = 1/2 where x_f - c_i is solid), so the links are independent: the
order of the loop, and its threads, change nothing.  The weights are computed once, so a
PDF may differ from lbmpy's kernel in its last bit.
"""

from __future__ import annotations

import numba
import numpy as np
from numba import njit, prange

__all__ = ["FlatWalls", "flat_walls", "use_flat_walls", "wall_weights"]


def wall_weights(q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(weight of f_i(x_f), weight of the second PDF, whether the second is f_i(x_f - c_i)) per link.

    The second PDF is f_ib(x_f) where q >= 1/2 and f_i(x_f - c_i) where 0 < q < 1/2; q <= 0
    is lbmpy's "no distance given", plain bounce-back.

    >>> first, second, behind = wall_weights(np.array([0.5, 0.25, 1.0, -1.0]))
    >>> first.tolist(), second.tolist(), behind.tolist()
    ([1.0, 0.5, 0.5, 1.0], [0.0, 0.5, 0.5, 0.0], [False, True, False, False])
    """
    q = np.asarray(q, dtype=float)
    far = q >= 0.5
    near = (q > 0.0) & ~far
    first = np.ones_like(q)
    second = np.zeros_like(q)
    first[far] = 0.5 / q[far]
    second[far] = 1.0 - first[far]
    first[near] = 2.0 * q[near]
    second[near] = 1.0 - first[near]
    return first, second, near


class FlatWalls:
    """The links of one block as flat element offsets into its PDF array, and their weights.

    ``written``, ``first`` and ``second``: element offsets from the array's first element
    (int64, sorted by ``written``); ``first_weight``, ``second_weight``: float64.  The offsets
    hold for every array of the same shape and strides (lbmpy's source and temporary PDF
    fields, which swap every step).
    """

    def __init__(self, written, first, second, first_weight, second_weight, shape, strides):
        order = np.argsort(written, kind="stable")
        self.written = np.ascontiguousarray(written[order], dtype=np.int64)
        self.first = np.ascontiguousarray(first[order], dtype=np.int64)
        self.second = np.ascontiguousarray(second[order], dtype=np.int64)
        self.first_weight = np.ascontiguousarray(first_weight[order], dtype=np.float64)
        self.second_weight = np.ascontiguousarray(second_weight[order], dtype=np.float64)
        self.shape, self.strides = tuple(shape), tuple(strides)
        self.span = 1 + sum((n - 1) * s for n, s in zip(self.shape, _element_strides(self.strides)))

    @property
    def n_links(self) -> int:
        return int(self.written.size)

    def flat_view(self, pdfs: np.ndarray) -> np.ndarray:
        """A 1-D view of ``pdfs`` from its first element over every element it spans (padding too)."""
        if pdfs.dtype != np.float64 or pdfs.shape != self.shape or pdfs.strides != self.strides:
            raise ValueError(f"PDF array {pdfs.dtype} {pdfs.shape} {pdfs.strides} is not the one the links were "
                             f"laid out for (float64 {self.shape} {self.strides})")
        if not pdfs.flags.writeable:
            raise ValueError("the PDF array is read-only")
        return np.lib.stride_tricks.as_strided(pdfs, shape=(self.span,), strides=(8,), writeable=True)

    def apply(self, pdfs: np.ndarray) -> None:
        """Write every link's PDF in ``pdfs`` (in place), from the post-collision PDFs there."""
        self.apply_flat(self.flat_view(pdfs))

    def apply_flat(self, flat: np.ndarray) -> None:
        """:meth:`apply` on a view from :meth:`flat_view`, made once per array, not per step."""
        _apply_links(flat, self.written, self.first, self.second, self.first_weight, self.second_weight)


def _element_strides(strides) -> np.ndarray:
    """Byte strides of a float64 array in elements; ValueError where one is not a whole element."""
    strides = np.asarray(strides, dtype=np.int64)
    if np.any(strides % 8):
        raise ValueError(f"the PDF array must have whole-element strides, got {tuple(strides)}")
    return strides // 8


@njit(cache=True, parallel=True)
def _apply_links(pdfs, written, first, second, first_weight, second_weight):
    # the links write distinct PDFs and read none that another writes (module docstring)
    for k in prange(written.size):
        pdfs[written[k]] = first_weight[k] * pdfs[first[k]] + second_weight[k] * pdfs[second[k]]


def flat_walls(index: np.ndarray, stencil: np.ndarray, inverse: np.ndarray, pdfs: np.ndarray,
               q: np.ndarray | None = None) -> FlatWalls:
    """The links of lbmpy's index list ``index`` (fields x, y[, z], dir[, q]) on the PDF array ``pdfs``.

    ``index`` is in the array's cell coordinates (ghost layers included), ``dir`` the
    direction from the fluid cell to the solid one; ``stencil`` (Q, dim) the lattice
    velocities and ``inverse`` (Q,) each direction's opposite; ``pdfs`` the array, its last
    axis the Q directions.  ``q`` overrides the index list's wall distances (None: its
    ``q`` field, or 1/2 everywhere without one, lbmpy's ``NoSlip``).  Raises ValueError when
    a link would read a PDF another link writes (the links would not be independent).

    >>> pdfs = np.zeros((4, 3, 3))  # a 2D row on D2Q9-like three directions: rest, +x, -x
    >>> index = np.array([(1, 1, 1, 0.25)], dtype=[("x", "<i4"), ("y", "<i4"), ("dir", "<i4"), ("q", "<f8")])
    >>> walls = flat_walls(index, np.array([[0, 0], [1, 0], [-1, 0]]), np.array([0, 2, 1]), pdfs)
    >>> pdfs[1, 1, 1], pdfs[0, 1, 1] = 4.0, 2.0  # f_+x at the fluid cell and behind it
    >>> walls.apply(pdfs); float(pdfs[2, 1, 2])  # f_-x in the solid cell: 2 q 4 + (1 - 2 q) 2
    3.0
    """
    stencil = np.asarray(stencil, dtype=np.int64)
    dim = stencil.shape[1]
    cells = np.stack([index[a].astype(np.int64) for a in "xyz"[:dim]], axis=1)
    direction = index["dir"].astype(np.int64)
    if q is None:
        q = index["q"] if "q" in (index.dtype.names or ()) else np.full(len(index), 0.5)
    if pdfs.dtype != np.float64:
        raise ValueError(f"the PDF array must be float64, got {pdfs.dtype}")
    element = _element_strides(pdfs.strides)
    first_weight, second_weight, behind = wall_weights(q)

    def offset(at, directions):
        return at @ element[:dim] + directions * element[dim]

    velocity = stencil[direction]
    opposite = np.asarray(inverse, dtype=np.int64)[direction]
    written = offset(cells + velocity, opposite)
    first = offset(cells, direction)
    second = np.where(behind, offset(cells - velocity, direction), offset(cells, opposite))
    if np.unique(written).size != written.size or np.isin(np.concatenate([first, second]), written).any():
        raise ValueError("some wall link reads a PDF that another writes, or two write the same PDF: "
                         "the links are not independent")
    return FlatWalls(written, first, second, first_weight, second_weight, pdfs.shape, pdfs.strides)


class _FlatWallsHandling:
    """lbmpy's boundary handling with its kernel calls replaced by :class:`FlatWalls` (the rest delegated).

    A ``LatticeBoltzmannStep`` calls its boundary handling in two places: ``add_fixed_steps``
    when it builds a time loop (once per PDF array, which swap between the loop's two steps)
    and ``__call__`` for a single step; both are here, and both pass the array that is the
    source at that point, as lbmpy's own do.
    """

    def __init__(self, handling, walls, n_threads):
        self._handling = handling
        self._walls = walls  # per block of the data handling, the FlatWalls of each boundary object
        self._threads = max(1, min(int(n_threads), numba.config.NUMBA_NUM_THREADS))

    def __getattr__(self, name):
        return getattr(self._handling, name)

    def _apply(self, links, flat):
        # the solver's thread count, not whatever numba's pool was last set to
        previous = numba.get_num_threads()
        if previous == self._threads:
            links.apply_flat(flat)
            return
        numba.set_num_threads(self._threads)
        try:
            links.apply_flat(flat)
        finally:
            numba.set_num_threads(previous)

    def _calls(self):
        # the arrays' checks and flat views once per time loop, not once per step
        handling = self._handling
        for block, walls in zip(handling._data_handling.iterate(), self._walls):
            pdfs = block[handling._field_name]
            for links in walls:
                yield self._apply, {"links": links, "flat": links.flat_view(pdfs)}

    def __call__(self, **_):
        for apply, arguments in self._calls():
            apply(**arguments)

    def add_fixed_steps(self, fixed_loop, **_):
        for apply, arguments in self._calls():
            fixed_loop.add_call(apply, arguments)


def use_flat_walls(step, n_threads: int = 1) -> int:
    """Make the lbmpy ``step`` (CPU, boundaries already set) apply its walls through :class:`FlatWalls`,
    on ``n_threads`` numba threads (at most NUMBA_NUM_THREADS).

    Only for lbmpy's ``NoSlip`` and ``NoSlipLinearBouzidi`` (the rules of the module
    docstring); returns the number of links.  Raises ValueError for any other boundary
    object, and where the links are not independent (:func:`flat_walls`).
    """
    from lbmpy.boundaries import NoSlip, NoSlipLinearBouzidi

    handling = step.boundary_handling
    handling.prepare()
    stencil = np.array(step.method.stencil, dtype=np.int64)
    inverse = np.array([int(np.flatnonzero((stencil == -c).all(axis=1))[0]) for c in stencil])
    walls = []
    for block in handling._data_handling.iterate():
        pdfs = block[handling._field_name]
        links = []
        for boundary, index in block[handling._index_array_name].boundary_object_to_index_list.items():
            if type(boundary) not in (NoSlip, NoSlipLinearBouzidi):
                raise ValueError(f"flat walls apply NoSlip and NoSlipLinearBouzidi only, not {type(boundary).__name__}")
            q = None if isinstance(boundary, NoSlipLinearBouzidi) else np.full(len(index), 0.5)
            links.append(flat_walls(index, stencil, inverse, pdfs, q))
        walls.append(links)
    step._boundary_handling = _FlatWallsHandling(handling, walls, n_threads)
    return sum(links.n_links for block in walls for links in block)
