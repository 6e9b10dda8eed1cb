"""The two models of the type-1 wall particles, behind one interface (:class:`WallModel`).

A wall model owns the particles that stand in for the solids in the fluid's kernel sums:
which of them a fluid configuration needs, where they are, what mass, density, pressure,
velocity and viscous stress they carry, and the eq-30 repulsion that keeps moving fluid
particles off the walls. :class:`sph.solver.Simulation` picks one in its constructor
(``SPHParameters.wall_model``) and calls only this interface, so the scheme never asks
which model it runs with.

- :class:`MirrorWalls` ('mirror', the seed's): images of the fluid particles near a solid,
  reflected through its surface, moving with their parents; eq 30 acts from the type-2
  surface points.
- :class:`DummyWalls` ('dummy'): fixed particles on the fluid's lattice inside the solids,
  their velocity the opposite of the fluid's at their image
  (``SPHParameters.dummy_velocity``); eq 30 acts from the dummies.

The numba kernels they use live in :mod:`sph.walls`, whose docstring gives the models'
physics and why the dummies exist.

Every wall particle takes its values from one fluid particle, its *parent*
(``WallModel.parent``); wall particle m is particle ``n_fluid + m`` of the extended arrays
that the operators of :mod:`sph.operators` take.
"""

from abc import ABC, abstractmethod

import numpy as np
import scipy.sparse

from . import operators as ops
from .geometry import Domain
from .neighbours import neighbour_lists
from .walls import (
    dummy_image_interpolation,
    dummy_parents,
    dummy_wall_particles,
    mirror_pairs,
    mirror_stress,
    place_mirrors,
)


class WallModel(ABC):
    """Wall particles for a set of fluid particles, rebuilt with the neighbour lists.

    The per-wall-particle arrays (length ``count``) are those of the last :meth:`rebuild`
    (``parent``, ``solid``) and of the last :meth:`extend_positions` (``positions``,
    ``normals``, ``volume_ratio``): mirrors move with their parents, so their positions,
    reflection normals and volume ratios are recomputed for each fluid configuration, and
    :meth:`masses` and :meth:`stress` use those of the configuration last extended.
    """

    #: Upper bound of a wall particle's displacement over its parent's between two list
    #: builds: the neighbour-list skin is scaled by it (``Simulation`` rebuilds when a
    #: fluid particle has moved half the skin over this factor).
    skin_factor: float

    def __init__(self, domain: Domain):
        self.dim = domain.dim
        (self.lower, self.length, self.periodic, self.kind,
         self.solid_params) = domain.arrays()
        # until the first rebuild: no wall particles
        self.parent = np.zeros(0, dtype=np.int64)
        self.solid = np.zeros(0, dtype=np.int64)
        self.positions = np.empty((0, self.dim))
        self.normals = np.empty((0, self.dim))
        self.volume_ratio = np.empty(0)

    @property
    def count(self) -> int:
        """Number of wall particles in use."""
        return int(self.parent.size)

    @abstractmethod
    def rebuild(self, x_fluid: np.ndarray, band: float, skin: float) -> None:
        """Choose the wall particles that fluid particles at ``x_fluid`` (n, dim) [m] reach.

        ``band`` [m]: the neighbour cut-off (kernel support plus skin); the wall particles
        kept are all those that may lie within it of a fluid particle while the lists
        hold. ``skin`` [m]: the neighbour-list skin, for any list the model keeps of its
        own.
        """

    @abstractmethod
    def extend_positions(self, x_fluid: np.ndarray) -> np.ndarray:
        """Positions of the fluid then the wall particles, (n_fluid + count, dim) [m], contiguous.

        ``x_fluid`` must be within the skin of the positions of the last :meth:`rebuild`.
        """

    def extend_scalar(self, values: np.ndarray) -> np.ndarray:
        """A fluid field (n_fluid,) extended to the wall particles with their parents' values
        (density, pressure)."""
        return np.concatenate([values, values[self.parent]])

    def extend_velocity(self, v: np.ndarray) -> np.ndarray:
        """Fluid velocities (n_fluid, dim) [m/s] extended to the wall particles: the opposite
        of the parent's, so that the velocity vanishes on the surface (no slip)."""
        return np.concatenate([v, -v[self.parent]])

    def masses(self, n_fluid: int, mass: float) -> np.ndarray:
        """Masses [kg] of the ``n_fluid`` fluid particles (each ``mass``) and the wall particles
        (``mass`` times their volume ratio)."""
        return np.concatenate([np.full(n_fluid, mass), mass * self.volume_ratio])

    def stress(self, mu_grad: np.ndarray) -> np.ndarray:
        """Viscous stress [Pa] at the wall particles, (count, dim, dim), from mu times the
        fluid's velocity gradients (n_fluid, dim, dim): the parent's stress reflected through
        the wall particle's normal (:func:`sph.walls.mirror_stress`)."""
        tau = np.empty((self.parent.size, self.dim, self.dim))
        mirror_stress(mu_grad, self.parent, self.normals, tau)
        return tau

    @abstractmethod
    def repulsion(self, x_fluid: np.ndarray, pairs: tuple, strength: float) -> np.ndarray:
        """Eq-30 acceleration [m/s^2] of the fluid particles at ``x_fluid`` (n_fluid, dim).

        ``pairs`` is the step's :func:`sph.operators.half_list` over the extended
        positions; ``strength`` is epsilon [m^2/s^2].
        """

    #: Whether :meth:`keep_off_surface` moves particles (the relaxation then needs the
    #: lists at the relaxed positions).
    repels_from_surface: bool = False

    def keep_off_surface(self, x_fluid: np.ndarray) -> None:
        """Move fluid particles at ``x_fluid`` out of the eq-30 radius of the surface points,
        in place, where the model repels from them (see :meth:`Simulation.relax_particles`)."""


class MirrorWalls(WallModel):
    """The seed's type-1 mirror particles and the eq-30 repulsion from the type-2 points.

    ``surface_points`` (n, dim) [m]: the type-2 points (:func:`sph.walls.surface_points`);
    ``spacing`` L0 [m]; ``repulsion_radius`` [m]: the cut-off of eq 30.
    Without solids there are no mirrors and no repulsion.
    """

    def __init__(self, domain: Domain, surface_points: np.ndarray, spacing: float,
                 repulsion_radius: float):
        super().__init__(domain)
        # Mirrors behind a concave wall move by up to (R + d)/(R - d) times their parent.
        self.skin_factor = 2.0 if self.kind.size else 1.0
        self.surface_points = surface_points
        self.spacing = spacing
        self.repulsion_radius = repulsion_radius
        self.repels_from_surface = surface_points.shape[0] > 0
        # lists of the surface points within L0 + skin of each fluid particle: by rebuild
        self.surface_indptr = None
        self.surface_indices = None

    def rebuild(self, x_fluid: np.ndarray, band: float, skin: float) -> None:
        if self.kind.size:
            self.parent, self.solid = mirror_pairs(x_fluid, self.kind, self.solid_params,
                                                   self.length, self.periodic, band)
        else:
            self.parent = np.zeros(0, dtype=np.int64)
            self.solid = np.zeros(0, dtype=np.int64)
        nm = self.parent.size
        # placed by extend_positions, for each configuration
        self.positions = np.empty((nm, self.dim))
        self.normals = np.empty((nm, self.dim))
        self.volume_ratio = np.empty(nm)
        if self.surface_points.shape[0]:
            self.surface_indptr, self.surface_indices = neighbour_lists(
                self.surface_points, self.lower, self.length, self.periodic,
                self.spacing + skin, queries=x_fluid)

    def extend_positions(self, x_fluid: np.ndarray) -> np.ndarray:
        place_mirrors(x_fluid, self.parent, self.solid, self.kind, self.solid_params,
                      self.lower, self.length, self.periodic, self.positions, self.normals,
                      self.volume_ratio)
        return np.ascontiguousarray(np.concatenate([x_fluid, self.positions]))

    def repulsion(self, x_fluid: np.ndarray, pairs: tuple, strength: float) -> np.ndarray:
        return ops.repulsive_acceleration(x_fluid.shape[0], x_fluid, self.surface_points,
                                          self.surface_indptr, self.surface_indices,
                                          self.length, self.periodic, self.repulsion_radius,
                                          strength)

    def keep_off_surface(self, x_fluid: np.ndarray) -> None:
        if self.repels_from_surface:
            ops.keep_off_points(x_fluid.shape[0], x_fluid, self.surface_points,
                                self.surface_indptr, self.surface_indices, self.length,
                                self.periodic, self.repulsion_radius)


class DummyWalls(WallModel):
    """Fixed dummy particles on the fluid's lattice inside the solids (:mod:`sph.walls`).

    ``spacing`` L0 [m]; ``kernel`` (a :func:`sph.kernels.kernel_code`), ``h`` [m] and
    ``support`` [m] of the run; ``velocity``: 'nearest' (the opposite of the parent's
    velocity, the parent being the fluid particle nearest the dummy's image) or
    'interpolated' (the opposite of the Shepard interpolant of the fluid velocity at the
    image, ``velocity_map``). The dummies reach ``support`` + L0 / 2 deep into the solids:
    the support of a fluid particle up to half a spacing inside a solid, deeper being
    refused as a divergence (``Simulation._check``). Eq 30 acts between the fluid and the
    dummies with the seed's cut-off L0 (:func:`sph.operators.wall_particle_repulsion`).
    """

    def __init__(self, domain: Domain, spacing: float, kernel: int, h: float, support: float,
                 velocity: str = "nearest"):
        super().__init__(domain)
        if velocity not in ("nearest", "interpolated"):
            raise ValueError(f"velocity must be 'nearest' or 'interpolated', got {velocity!r}")
        # The dummies do not move: 1 would do. 2, the mirrors' factor, keeps the lists'
        # rebuild schedule, and so the summation order to the last bit, of the runs
        # validated before this class existed.
        self.skin_factor = 2.0 if self.kind.size else 1.0
        self.spacing = spacing
        self.kernel = kernel
        self.h = h
        self.support = support
        self.velocity = velocity
        (self.lattice_points, self.lattice_solid, self.lattice_normal,
         self.lattice_image) = dummy_wall_particles(domain, spacing, support + 0.5 * spacing)
        # 'interpolated': the (count, n_fluid) map from the fluid velocities to those at
        # the images of the dummies in use, by rebuild; None with 'nearest'
        self.velocity_map: scipy.sparse.csr_matrix | None = None

    def rebuild(self, x_fluid: np.ndarray, band: float, skin: float) -> None:
        parent = dummy_parents(x_fluid, self.lattice_points, self.lattice_image, self.lower,
                               self.length, self.periodic, band)
        used = np.flatnonzero(parent >= 0)
        self.parent = parent[used]
        self.solid = self.lattice_solid[used]
        if self.velocity == "interpolated":
            self.velocity_map = dummy_image_interpolation(
                x_fluid, self.lattice_image[used], self.parent, self.lower, self.length,
                self.periodic, self.kernel, self.h, self.support)
        # fixed: placed once per list; each carries one lattice cell's mass, rho0 L0^dim
        self.positions = self.lattice_points[used]
        self.normals = self.lattice_normal[used]
        self.volume_ratio = np.ones(used.size)

    def extend_positions(self, x_fluid: np.ndarray) -> np.ndarray:
        return np.ascontiguousarray(np.concatenate([x_fluid, self.positions]))

    def extend_velocity(self, v: np.ndarray) -> np.ndarray:
        if self.velocity_map is None:
            return super().extend_velocity(v)
        return np.concatenate([v, -(self.velocity_map @ v)])

    def repulsion(self, x_fluid: np.ndarray, pairs: tuple, strength: float) -> np.ndarray:
        return ops.wall_particle_repulsion(
            x_fluid.shape[0], np.concatenate([x_fluid, self.positions]), *pairs[:2],
            self.length, self.periodic, self.spacing, strength)


__all__ = ["WallModel", "MirrorWalls", "DummyWalls"]
