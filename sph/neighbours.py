"""Neighbour search: a cell-linked list giving a compressed (CSR) Verlet list.

Periodicity is the minimum image along any subset of the axes of an axis-aligned box.
The list is built with a cut-off of the kernel support plus a skin, so it stays valid
until some particle has moved by half the skin; creeping flows move a particle by a tiny
fraction of h per step, so one list serves many steps.

Why not scipy.spatial.cKDTree: it supports periodic boxes only when every axis is
periodic (``boxsize``), and channels and beds need periodicity along some axes only.
"""

import math

import numba
import numpy as np
from numba import njit, prange


@njit(cache=True, inline="always")
def minimum_image(dx, length, periodic):
    """Wrap one displacement component into [-L/2, L/2] along a periodic axis.

    Positions are kept inside the box, so |dx| < L and one conditional shift suffices
    (cheaper in the pair loops than a floor division).
    """
    if periodic:
        if dx > 0.5 * length:
            return dx - length
        if dx < -0.5 * length:
            return dx + length
    return dx


@njit(cache=True)
def _cell_grid(positions, box_lo, box_length, periodic, cutoff):
    """Cell counts, origin and size per axis; the grid covers all points."""
    n, dim = positions.shape
    ncell = np.ones(dim, dtype=np.int64)
    origin = np.empty(dim)
    size = np.empty(dim)
    for a in range(dim):
        if periodic[a]:
            origin[a] = box_lo[a]
            extent = box_length[a]
        else:
            lo = positions[0, a]
            hi = positions[0, a]
            for i in range(n):
                lo = min(lo, positions[i, a])
                hi = max(hi, positions[i, a])
            origin[a] = lo
            extent = max(hi - lo, 1e-300)
        k = int(np.floor(extent / cutoff))
        # Fewer than three cells on a periodic axis would visit one cell twice.
        if periodic[a] and k < 3:
            k = 1
        ncell[a] = max(k, 1)
        size[a] = extent / ncell[a]
    return ncell, origin, size


@njit(cache=True)
def _cell_of(x, origin, size, ncell, periodic, dim):
    idx = np.empty(dim, dtype=np.int64)
    for a in range(dim):
        c = int(np.floor((x[a] - origin[a]) / size[a]))
        if periodic[a]:
            c = c % ncell[a]
        else:
            c = min(max(c, 0), ncell[a] - 1)
        idx[a] = c
    return idx


@njit(cache=True)
def _flat(idx, ncell, dim):
    f = 0
    for a in range(dim):
        f = f * ncell[a] + idx[a]
    return f


@njit(cache=True)
def _bin_points(positions, origin, size, ncell, periodic):
    """Points sorted by cell: (cell_start, cell_points)."""
    n, dim = positions.shape
    total = 1
    for a in range(dim):
        total *= ncell[a]
    cell_id = np.empty(n, dtype=np.int64)
    for i in range(n):
        cell_id[i] = _flat(_cell_of(positions[i], origin, size, ncell, periodic, dim), ncell, dim)
    count = np.zeros(total + 1, dtype=np.int64)
    for i in range(n):
        count[cell_id[i] + 1] += 1
    for c in range(total):
        count[c + 1] += count[c]
    fill = count[:-1].copy()
    order = np.empty(n, dtype=np.int64)
    for i in range(n):
        order[fill[cell_id[i]]] = i
        fill[cell_id[i]] += 1
    return count, order


@njit(cache=True)
def _stencil(dim, ncell, periodic):
    """Offsets of the neighbouring cells (-1, 0, 1 per axis, collapsed where one cell)."""
    span = np.empty(dim, dtype=np.int64)
    for a in range(dim):
        span[a] = 1 if ncell[a] == 1 else 3
    m = 1
    for a in range(dim):
        m *= span[a]
    offs = np.empty((m, dim), dtype=np.int64)
    for k in range(m):
        r = k
        for a in range(dim - 1, -1, -1):
            s = r % span[a]
            r //= span[a]
            offs[k, a] = 0 if span[a] == 1 else s - 1
    return offs


@njit(cache=True, parallel=True)
def _query(queries, points, box_length, periodic, cutoff, origin, size, ncell, cell_start,
           cell_points, exclude_self, bounds, capacity):
    """One pass over the candidates of the cells around each query, rows split in chunks.

    Each chunk of queries (``bounds``) writes its neighbours, row after row, into its own
    row of ``buffer`` (``capacity`` entries); the caller concatenates them. The candidate
    index is stored before the distance test and kept by advancing the write position by
    the test's outcome: no branch on a test that is unpredictable from candidate to
    candidate, and no second pass to count the rows first. Against the count-then-fill
    query this replaced, identical lists in 0.45-0.5 of the time on one thread and
    0.45-0.6 on two (2D Taylor-Green lattice nx = 100, 3.65e5 entries; 24^3 periodic
    lattice, 6.7e6 entries). A chunk that could run out of room stops and reports it
    (``used`` = -1).
    """
    nq, dim = queries.shape
    offs = _stencil(dim, ncell, periodic)
    cut2 = cutoff * cutoff
    most = 0
    for f in range(cell_start.size - 1):
        most = max(most, cell_start[f + 1] - cell_start[f])
    most *= offs.shape[0]  # candidates of one query at most
    counts = np.zeros(nq, dtype=np.int64)
    nch = bounds.size - 1
    buffer = np.empty((nch, capacity), dtype=np.int64)
    used = np.zeros(nch, dtype=np.int64)
    for c in prange(nch):
        home = np.empty(dim, dtype=np.int64)
        cell = np.empty(dim, dtype=np.int64)
        out = buffer[c]
        q = 0
        for i in range(bounds[c], bounds[c + 1]):
            if q + most > capacity:
                q = -1
                break
            start = q
            for a in range(dim):
                k = int(np.floor((queries[i, a] - origin[a]) / size[a]))
                home[a] = k % ncell[a] if periodic[a] else min(max(k, 0), ncell[a] - 1)
            for s in range(offs.shape[0]):
                skip = False
                for a in range(dim):
                    k = home[a] + offs[s, a]
                    if periodic[a]:
                        k = k % ncell[a]
                    elif k < 0 or k >= ncell[a]:
                        skip = True
                    cell[a] = k
                if skip:
                    continue
                f = _flat(cell, ncell, dim)
                for p in range(cell_start[f], cell_start[f + 1]):
                    j = cell_points[p]
                    r2 = 0.0
                    for a in range(dim):
                        d = minimum_image(queries[i, a] - points[j, a], box_length[a],
                                          periodic[a])
                        r2 += d * d
                    out[q] = j
                    q += (r2 < cut2) & ((not exclude_self) | (j != i))
            counts[i] = q - start
        used[c] = q
    return counts, buffer, used


@njit(cache=True, parallel=True)
def _candidate_bound(queries, periodic, origin, size, ncell, cell_start, bounds):
    """Per chunk of queries, the number of candidates its rows visit: room that cannot
    run out (the fallback of an estimate that did)."""
    nq, dim = queries.shape
    offs = _stencil(dim, ncell, periodic)
    nch = bounds.size - 1
    need = np.zeros(nch, dtype=np.int64)
    for c in prange(nch):
        cell = np.empty(dim, dtype=np.int64)
        total = 0
        for i in range(bounds[c], bounds[c + 1]):
            for s in range(offs.shape[0]):
                skip = False
                for a in range(dim):
                    k = int(np.floor((queries[i, a] - origin[a]) / size[a]))
                    k = k % ncell[a] if periodic[a] else min(max(k, 0), ncell[a] - 1)
                    k += offs[s, a]
                    if periodic[a]:
                        k = k % ncell[a]
                    elif k < 0 or k >= ncell[a]:
                        skip = True
                    cell[a] = k
                if not skip:
                    f = _flat(cell, ncell, dim)
                    total += cell_start[f + 1] - cell_start[f]
        need[c] = total
    return need


@njit(cache=True, parallel=True)
def _gather_chunks(buffer, used, bounds, indptr, indices):
    for c in prange(bounds.size - 1):
        start = indptr[bounds[c]]
        for k in range(used[c]):
            indices[start + k] = buffer[c, k]


def neighbour_lists(points: np.ndarray, box_lo: np.ndarray, box_length: np.ndarray,
                    periodic: np.ndarray, cutoff: float, queries: np.ndarray | None = None,
                    n_self: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """All points within ``cutoff`` of each query point, as CSR arrays (indptr, indices).

    ``points`` and ``queries`` are (n, dim) arrays; without ``queries`` the points query
    themselves (only the first ``n_self`` of them, if given) and a point is not its own
    neighbour. ``periodic`` is a boolean per axis;
    along a periodic axis ``box_length`` is the period and ``box_lo`` the origin, and the
    minimum image convention requires ``box_length > 2 cutoff``.

    >>> pts = np.array([[0.05, 0.5], [0.95, 0.5], [0.5, 0.5]])
    >>> ptr, idx = neighbour_lists(pts, np.zeros(2), np.ones(2), np.array([True, False]), 0.2)
    >>> [sorted(idx[ptr[i]:ptr[i + 1]].tolist()) for i in range(3)]
    [[1], [0], []]
    """
    points = np.ascontiguousarray(points, dtype=np.float64)
    box_lo = np.asarray(box_lo, dtype=np.float64)
    box_length = np.asarray(box_length, dtype=np.float64)
    periodic = np.asarray(periodic, dtype=np.bool_)
    if cutoff <= 0:
        raise ValueError(f"cutoff must be positive, got {cutoff}")
    for a in range(points.shape[1]):
        if periodic[a] and not box_length[a] > 2 * cutoff:
            raise ValueError(
                f"box_length[{a}] = {box_length[a]:g} must exceed twice the cut-off "
                f"({2 * cutoff:g}) along a periodic axis (minimum image convention)"
            )
    exclude_self = queries is None
    if queries is None:
        queries = points if n_self is None else points[:n_self]
    else:
        queries = np.ascontiguousarray(queries, dtype=np.float64)
    both = np.concatenate([points, queries]) if not exclude_self else points
    ncell, origin, size = _cell_grid(both, box_lo, box_length, periodic, cutoff)
    cell_start, cell_points = _bin_points(points, origin, size, ncell, periodic)
    nq, dim = queries.shape
    chunks = max(1, min(numba.get_num_threads(), nq))
    bounds = np.linspace(0, nq, chunks + 1).astype(np.int64)
    # room for each chunk: its queries' expected neighbours (the cut-off sphere's share of
    # the stencil's volume, times the mean occupancy of the cells around) with a margin;
    # a chunk that still runs short has the whole query redone with room for every
    # candidate (measured: 2 of 33 queries of the 3D sphere cell, those of the surface
    # points, whose occupancy is far from the mean)
    stencil_cells = float(np.prod(np.where(ncell == 1, 1, 3)))
    ball = math.pi ** (dim / 2) / math.gamma(dim / 2 + 1) * cutoff ** dim
    stencil_volume = stencil_cells * float(np.prod(size))  # 0 for points on a plane
    share = min(1.0, ball / stencil_volume) if stencil_volume > 0.0 else 1.0
    mean_candidates = points.shape[0] / float(np.prod(ncell)) * stencil_cells
    capacity = int(1.5 * share * mean_candidates * (nq / chunks + 1)) + 64
    args = (queries, points, box_length, periodic, cutoff, origin, size, ncell, cell_start,
            cell_points, exclude_self, bounds)
    counts, buffer, used = _query(*args, capacity)
    if used.min() < 0:
        most = int(np.diff(cell_start).max(initial=0)) * int(stencil_cells)
        need = _candidate_bound(queries, periodic, origin, size, ncell, cell_start, bounds)
        counts, buffer, used = _query(*args, int(need.max(initial=0)) + most)
    indptr = np.zeros(nq + 1, dtype=np.int64)
    np.cumsum(counts, out=indptr[1:])
    indices = np.empty(indptr[-1], dtype=np.int64)
    _gather_chunks(buffer, used, bounds, indptr, indices)
    return indptr, indices
