"""Voxel geometry for the lattice-Boltzmann solver: solid masks and link-wall distances.

Pure numpy/scipy (no lbmpy), so it can be tested and reused without a compiler.

Conventions (lattice units inside, the caller converts): the periodic box has
``shape`` cells of edge ``dx`` (m) with its lower corner at ``lower`` (m); cell
``j`` along an axis has its centre at ``lower + (j + 1/2) dx``.  The arrays here
cover the box plus one ghost layer on every side (ghosted index ``i = j + 1``),
which is the layout lbmpy's boundary handling uses (its index arrays count cells
from the ghost layer).

A :class:`Solids` is a union of solids in a fully periodic box:

* spheres (3D) or discs, i.e. cylinders along z (2D): ``centres`` (n, dim) and
  ``radii`` (n,), m; periodic images are taken into account;
* optionally a tube wall: fluid only at distance < ``tube_radius`` from the line
  through ``tube_centre`` along ``tube_axis`` (3D only);
* optionally plane walls: ``slabs`` is a sequence of ``(axis, low, high)``, fluid
  only where ``low < x_axis < high`` (m).  The first and last cells of the box
  across a plane wall or the tube must be solid (checked), so that no link reaches
  fluid through the periodic boundary and the ghost layer lbmpy fills periodically
  agrees with the geometry.

The link-wall distance q of a boundary link (fluid cell centre x_f, lattice
direction c, solid cell centre x_f + c) is the fraction of the link from x_f at
which the straight segment first enters the solid, 0 < q <= 1, from exact
geometry: ray-sphere (or ray-circle) intersection, ray-cylinder for the tube, ray-
plane for the slabs.  All vectorised over the links.
"""

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree


@dataclass(frozen=True)
class Solids:
    """A union of spheres (discs in 2D), an optional tube wall and plane walls (m).

    ``tube_axis`` is the index of the axis the tube runs along and ``tube_centre``
    the position of its axis in the other two coordinates (in increasing axis order).
    """

    centres: np.ndarray = None
    radii: np.ndarray = None
    tube_radius: float = None
    tube_axis: int = 2
    tube_centre: tuple = (0.0, 0.0)
    slabs: tuple = ()

    def sphere_arrays(self, dim):
        """Centres (n, dim) and radii (n,) as float arrays (n = 0 if none)."""
        if self.centres is None or len(self.centres) == 0:
            return np.zeros((0, dim)), np.zeros(0)
        centres = np.atleast_2d(np.asarray(self.centres, dtype=float))
        radii = np.broadcast_to(np.asarray(self.radii, dtype=float), (len(centres),))
        if centres.shape[1] != dim:
            raise ValueError(f"centres must have {dim} columns, got {centres.shape}")
        if np.any(radii <= 0):
            raise ValueError("radii must be > 0")
        return centres, np.array(radii)


def periodic_images(centres, radii, lower, size, margin):
    """Sphere centres and their periodic images that reach into the box +- margin.

    Returns (image_centres, image_radii, owner) with owner the index of the
    original sphere of each image.  Lengths in any consistent unit.

    >>> c, r, o = periodic_images(np.array([[0.1, 0.5]]), np.array([0.2]),
    ...                           np.zeros(2), np.ones(2), 0.0)
    >>> c.tolist(), o.tolist()
    ([[0.1, 0.5], [1.1, 0.5]], [0, 0])
    """
    dim = len(size)
    lower = np.asarray(lower, dtype=float)
    size = np.asarray(size, dtype=float)
    shifts = np.array(np.meshgrid(*[[0, -1, 1]] * dim, indexing="ij")).reshape(dim, -1).T
    out_c, out_r, out_o = [], [], []
    for shift in shifts:
        moved = centres + shift * size
        keep = np.all((moved + radii[:, None] > lower - margin)
                      & (moved - radii[:, None] < lower + size + margin), axis=1)
        out_c.append(moved[keep])
        out_r.append(radii[keep])
        out_o.append(np.nonzero(keep)[0])
    return np.concatenate(out_c), np.concatenate(out_r), np.concatenate(out_o)


def _ghosted_axes(lower, dx, shape):
    """Cell-centre coordinates along each axis for the ghosted grid (n + 2 cells)."""
    return [lower[k] + (np.arange(n + 2) - 0.5) * dx for k, n in enumerate(shape)]


@dataclass
class VoxelGeometry:
    """The voxelised solid on the ghosted grid, with what q needs.

    ``solid``: bool array (shape + 2 along every axis); ``label``: for each solid
    cell the index of one image sphere containing its centre (-1: not in a sphere,
    i.e. solid because of the tube or a slab); ``images``: (centres, radii) of the
    sphere images in lattice units relative to the ghosted origin, so that ghosted
    cell i has its centre at i - 1/2 ... see :func:`voxelise`.
    """

    solid: np.ndarray
    label: np.ndarray
    image_centres: np.ndarray
    image_radii: np.ndarray
    tube: tuple  # (axis, centre (2,), radius) in lattice units, or None
    slabs: tuple  # ((axis, low, high), ...) in lattice units

    @property
    def inner_solid(self):
        """The solid flag of the box cells (ghost layer dropped)."""
        return self.solid[(slice(1, -1),) * self.solid.ndim]


def voxelise(solids, lower, dx, shape):
    """Solid cells of the ghosted grid (cell centre inside a solid) and their labels.

    Parameters
    ----------
    solids : Solids
    lower : sequence of float
        Lower corner of the box, m.
    dx : float
        Cell edge, m.
    shape : sequence of int
        Cells of the box along each axis (2 or 3 axes).

    Returns
    -------
    VoxelGeometry
        In lattice units with the coordinate of ghosted cell index i equal to
        i - 1/2 (the box's lower corner at 0).

    The spheres are stamped one image at a time over their bounding boxes (a loop
    over images, vectorised over cells), which costs O(cells inside spheres).
    """
    dim = len(shape)
    lower = np.asarray(lower, dtype=float)
    shape = tuple(int(n) for n in shape)
    centres, radii = solids.sphere_arrays(dim)
    # lattice units, origin at the box's lower corner
    c_lu = (centres - lower) / dx
    r_lu = radii / dx
    img_c, img_r, _ = periodic_images(c_lu, r_lu, np.zeros(dim), np.asarray(shape, float), 2.0)
    ghosted = tuple(n + 2 for n in shape)
    solid = np.zeros(ghosted, dtype=bool)
    label = np.full(ghosted, -1, dtype=np.int32)
    for s, (centre, r) in enumerate(zip(img_c, img_r)):
        # ghosted index i has coordinate i - 1/2
        lo = np.maximum(np.floor(centre - r + 0.5).astype(int), 0)
        hi = np.minimum(np.ceil(centre + r + 0.5).astype(int) + 1, ghosted)
        if np.any(hi <= lo):
            continue
        axes = [np.arange(lo[k], hi[k]) - 0.5 - centre[k] for k in range(dim)]
        dist2 = sum(a.reshape((-1,) + (1,) * (dim - 1 - k))**2 for k, a in enumerate(axes))
        inside = dist2 < r * r
        window = tuple(slice(lo[k], hi[k]) for k in range(dim))
        solid[window] |= inside
        label[window][inside] = s
    tube = None
    coords = None
    if solids.tube_radius is not None:
        if dim != 3:
            raise ValueError("a tube wall needs a 3D box")
        others = [k for k in range(3) if k != solids.tube_axis]
        centre = (np.asarray(solids.tube_centre, float) - lower[others]) / dx
        radius = solids.tube_radius / dx
        coords = [np.arange(n) - 0.5 for n in ghosted]
        a = coords[others[0]].reshape([-1 if k == others[0] else 1 for k in range(3)])
        b = coords[others[1]].reshape([-1 if k == others[1] else 1 for k in range(3)])
        outside = (a - centre[0])**2 + (b - centre[1])**2 >= radius**2
        solid |= np.broadcast_to(outside, ghosted)
        tube = (solids.tube_axis, centre, radius)
        for k, c in zip(others, centre):
            if c - radius <= 0.5 or c + radius >= shape[k] - 0.5:
                raise ValueError("the first and last cells of the box across the tube must be "
                                 "solid (their centres outside the tube)")
    slabs = []
    for axis, low, high in solids.slabs:
        lo_lu, hi_lu = (low - lower[axis]) / dx, (high - lower[axis]) / dx
        if lo_lu <= 0.5 or hi_lu >= shape[axis] - 0.5:
            raise ValueError("the first and last cells of the box across a plane wall must be "
                             "solid (their centres beyond the walls)")
        x = (np.arange(ghosted[axis]) - 0.5).reshape([-1 if k == axis else 1 for k in range(dim)])
        solid |= np.broadcast_to((x <= lo_lu) | (x >= hi_lu), ghosted)
        slabs.append((axis, lo_lu, hi_lu))
    return VoxelGeometry(solid=solid, label=label, image_centres=img_c, image_radii=img_r,
                         tube=tube, slabs=tuple(slabs))


def _ray_sphere_entry(x, c, centre, radius):
    """Smallest t > 0 with |x + t c - centre| = radius for x outside; inf if none.

    x, c: (m, dim); centre: (m, dim); radius: (m,).  Vectorised."""
    d = x - centre
    a = np.einsum("ij,ij->i", c, c)
    b = np.einsum("ij,ij->i", c, d)
    g = np.einsum("ij,ij->i", d, d) - radius**2
    disc = b * b - a * g
    ok = disc >= 0.0
    t = np.full(len(x), np.inf)
    root = np.sqrt(np.where(ok, disc, 0.0))
    t_in = (-b - root) / a
    valid = ok & (t_in > 0.0)
    t[valid] = t_in[valid]
    return t


def link_wall_distances(geometry, cells, directions, stencil, n_candidates=4):
    """q in (0, 1] for boundary links, vectorised.

    Parameters
    ----------
    geometry : VoxelGeometry
    cells : array (m, dim) of int
        Ghosted indices of the fluid cells (as in lbmpy's index arrays).
    directions : array (m,) of int
        Stencil index of each link's direction (fluid cell -> solid cell).
    stencil : array (Q, dim) of int
        The lattice velocities.
    n_candidates : int
        Sphere images tried per link besides the one labelling the solid cell: the
        nearest to the link's midpoint (a KD-tree query); the first crossing of
        any of them, the tube and the slabs is taken.

    Returns
    -------
    array (m,)
        q, the fraction of the link from the fluid cell centre to the wall.

    Raises
    ------
    RuntimeError
        If a link into a solid cell crosses no wall (inconsistent geometry).
    """
    cells = np.asarray(cells)
    stencil = np.asarray(stencil)
    c = stencil[np.asarray(directions)].astype(float)
    x = cells.astype(float) - 0.5
    target = np.asarray(cells) + stencil[np.asarray(directions)]
    t = np.full(len(x), np.inf)
    n_images = len(geometry.image_radii)
    if n_images:
        owner = geometry.label[tuple(target.T)]
        in_sphere = owner >= 0
        if np.any(in_sphere):
            idx = owner[in_sphere]
            t[in_sphere] = _ray_sphere_entry(x[in_sphere], c[in_sphere],
                                             geometry.image_centres[idx],
                                             geometry.image_radii[idx])
        k = min(n_candidates, n_images)
        tree = cKDTree(geometry.image_centres)
        _, near = tree.query(x + 0.5 * c, k=k)
        near = near.reshape(len(x), k)
        for j in range(k):
            idx = near[:, j]
            t = np.minimum(t, _ray_sphere_entry(x, c, geometry.image_centres[idx],
                                                geometry.image_radii[idx]))
    if geometry.tube is not None:
        axis, centre, radius = geometry.tube
        others = [k for k in range(3) if k != axis]
        p = x[:, others] - centre
        v = c[:, others]
        a = np.einsum("ij,ij->i", v, v)
        b = np.einsum("ij,ij->i", v, p)
        g = np.einsum("ij,ij->i", p, p) - radius**2
        moving = a > 0
        with np.errstate(invalid="ignore", divide="ignore"):
            t_out = (-b + np.sqrt(np.maximum(b * b - a * g, 0.0))) / np.where(moving, a, 1.0)
        t = np.where(moving & (t_out > 0.0), np.minimum(t, t_out), t)
    for axis, low, high in geometry.slabs:
        v = c[:, axis]
        with np.errstate(invalid="ignore", divide="ignore"):
            t_hi = np.where(v > 0, (high - x[:, axis]) / np.where(v > 0, v, 1.0), np.inf)
            t_lo = np.where(v < 0, (low - x[:, axis]) / np.where(v < 0, v, 1.0), np.inf)
        t = np.minimum(t, np.where(t_hi > 0, t_hi, np.inf))
        t = np.minimum(t, np.where(t_lo > 0, t_lo, np.inf))
    if np.any(~np.isfinite(t)) or np.any(t > 1.0 + 1e-9):
        bad = int(np.sum(~np.isfinite(t) | (t > 1.0 + 1e-9)))
        raise RuntimeError(f"{bad} boundary links cross no wall within the link")
    # a cell centre exactly on the wall is solid (strict inside test); keep q > 0
    return np.clip(t, 1e-12, 1.0)


def hydraulic_diameter(solid):
    """4 x fluid volume / wetted area of a voxel solid, in cells (inf if no walls).

    The wetted area is counted as fluid-solid faces of the voxels (periodic), which
    overestimates a curved wall's area by up to ~1.5 (staircase); used only to guess
    the permeability and the viscous time, never in a result.
    """
    fluid = ~solid
    faces = 0
    for axis in range(solid.ndim):
        faces += np.count_nonzero(fluid & np.roll(solid, 1, axis=axis))
        faces += np.count_nonzero(fluid & np.roll(solid, -1, axis=axis))
    if faces == 0:
        return math.inf
    return 4.0 * np.count_nonzero(fluid) / faces


def count_boundary_links(ghosted_solid, stencil):
    """Number of links from a box fluid cell to a solid cell (ghosted solid mask)."""
    inner = (slice(1, -1),) * ghosted_solid.ndim
    fluid = ~ghosted_solid[inner]
    count = 0
    for c in np.asarray(stencil):
        if not np.any(c):
            continue
        neighbour = tuple(slice(1 + int(ck), ghosted_solid.shape[k] - 1 + int(ck))
                          for k, ck in enumerate(c))
        count += int(np.count_nonzero(fluid & ghosted_solid[neighbour]))
    return count
