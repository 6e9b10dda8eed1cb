"""Stokes flow through a periodic slice of a packed bed: permeability on a gmsh mesh.

:func:`solve_packed_tube` meshes a cylindrical tube minus a set of spheres
(:func:`reference.meshes.packed_tube`, spheres shrunk by ``shrink`` so that contacts
become gaps), solves steady Stokes flow driven by a uniform body force density f
along the axis (:func:`reference.stokes.solve_stokes`; the same flow as a mean
pressure gradient dP/L = f) and returns Darcy's permeability

    k = mu U / f,      U = (1 / (pi R^2 L)) int_fluid u_z dV,

U the superficial velocity over the tube cross-section (Darcy's law as in the seed,
eq. 1).  Stokes flow is linear in f, so one solve gives k; there is no Darcy fit
(and no R^2) to make.

Checks carried in the result: the fluid volume of the mesh against the exact one of
the shrunk spheres (geometry error of the curved and straightened elements), and
the traction on all walls (spheres and tube) against the force balance f V_fluid
(the fluid's momentum balance over a periodic slice: the walls take all the driving).

Contacts and mesh size
----------------------
The packings of the harness (``validation.beds.packing``) are jammed: neighbouring spheres are
~1e-7 m apart (2.6e-6 d_p) and some ~0.1 % d_p off the wall, gaps no mesh resolves.
So the spheres are shrunk about their centres (``shrink``, default 1 %), which opens
gaps of ~2 shrink r between neighbours and ~shrink r at the wall, and changes the
solid: the exact porosity of the shrunk bed is reported beside the packing's.  The
mesh is refined towards the near-contacts (``contact_size``; otherwise about 10 % of
the curved elements there invert and are straightened, and the unresolved gaps block
flow), see :func:`reference.meshes.packed_tube`.

What was measured on the seed's D/dp = 5.2 bed (k against the mesh size, the contact size
and the shrink; no asymptotic range in the mesh, about +11 % from the default 1 % shrink) is
in ``docs/2026-12-13-fem-bed.md``.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING

import numpy as np

from .cases import write_vtk
from .meshes import DEFAULT_SHRINK, packed_tube
from .stokes import solve_stokes

if TYPE_CHECKING:
    import os

    from numpy.typing import ArrayLike


@dataclass(kw_only=True)
class PackedTubeResult:
    """Stokes flow through a periodic slice of a packed tube (axis z), SI units.

    ``porosity_exact``: void fraction of the tube minus the shrunk spheres (exact);
    ``porosity_mesh``: fluid volume of the mesh over pi R^2 L.  ``drag_spheres`` and
    ``drag_tube_wall``: z-traction of the fluid on the spheres and on the tube wall,
    N; their sum ``drag_total_traction`` should equal ``drag_body_force`` = f
    V_fluid (mesh) to the discretisation error.  ``smallest_sphere_gap`` /
    ``smallest_wall_gap``: narrowest gaps after shrinking, m.  ``n_straightened``:
    curved elements made straight (:func:`reference.meshes.packed_tube`).  ``z_shift``:
    how far along z (m, modulo L) the slice's origin was moved off a sphere's pole
    (:func:`reference.meshes.periodic_plane_shift`); the solution is in those coordinates.
    """

    tube_radius: float
    length: float
    n_spheres: int
    particle_diameter: float
    shrink: float
    mesh_size: float
    viscosity: float
    body_force_density: float
    superficial_velocity: float
    permeability: float
    porosity_exact: float
    porosity_mesh: float
    drag_spheres: float
    drag_tube_wall: float
    drag_total_traction: float
    drag_body_force: float
    smallest_sphere_gap: float
    smallest_wall_gap: float
    n_straightened: int
    n_dofs: int
    n_elements: int
    iterations: int
    residual: float
    mesh_time_s: float
    wall_time_s: float
    z_shift: float = 0.0
    solution: object = field(repr=False, compare=False)

    def write_vtk(self, path: str | os.PathLike[str]) -> None:
        """Velocity and pressure to VTK (see :func:`reference.cases.write_vtk`)."""
        write_vtk(self.solution, path)


def _tube_wall_facets(geometry, tube_radius):
    """Wall facets on the tube wall (all vertices at r = R, to 1e-6 R); the rest are
    on the spheres, which never reach the wall after shrinking."""
    mesh = geometry.mesh
    facets = geometry.wall_facets
    corners = mesh.p[:, mesh.facets[:, facets]]
    on_tube = np.all(np.abs(np.hypot(corners[0], corners[1]) - tube_radius)
                     < 1e-6 * tube_radius, axis=0)
    return facets[on_tube], facets[~on_tube]


def _axial_traction(solution, facets):
    """z-force of the fluid on the given wall facets, N (StokesSolution.wall_force)."""
    if len(facets) == 0:  # an empty tube has no sphere facets
        return 0.0
    part = replace(solution, geometry=replace(solution.geometry, wall_facets=facets))
    pressure_force, viscous_force = part.wall_force()
    return float(pressure_force[2] + viscous_force[2])


def solve_packed_tube(tube_radius: float, length: float, centres: ArrayLike, radii: ArrayLike,
                      mesh_size: float, shrink: float = DEFAULT_SHRINK, viscosity: float = 1e-3,
                      body_force_density: float = 1.0, rtol: float = 1e-8, maxiter: int = 2000,
                      contact_size: float | None = None) -> PackedTubeResult:
    """Permeability of a periodic slice of a tube packed with spheres (Stokes flow).

    Parameters
    ----------
    tube_radius, length : float
        Tube radius R and period L along the axis z, m.
    centres : array (n, 3)
        Sphere centres, m; tube axis x = y = 0, 0 <= z < L.
    radii : array (n,)
        Sphere radii before shrinking, m.
    mesh_size : float
        Largest element edge over the mean sphere diameter d_p, in (0, 1].
    shrink : float
        Relative radius reduction of every sphere, in (0, 0.5); default 1 %.
    viscosity : float
        mu, Pa s (> 0).
    body_force_density : float
        f along +z, N/m^3 (> 0).
    rtol, maxiter
        MINRES tolerance and iteration limit (:func:`reference.stokes.solve_stokes`).
    contact_size : float or None
        Smallest element size near the contacts, over d_p; None: no refinement there
        (:func:`reference.meshes.packed_tube`).

    Returns
    -------
    PackedTubeResult
    """
    if not viscosity > 0.0:
        raise ValueError(f"viscosity must be > 0 Pa s, got {viscosity}")
    if not body_force_density > 0.0:
        raise ValueError(f"body_force_density must be > 0 N/m^3, got {body_force_density}")
    start = time.perf_counter()
    geometry, bed, n_straightened = packed_tube(tube_radius, length, centres, radii,
                                                mesh_size, shrink, contact_size)
    mesh_time = time.perf_counter() - start
    solution = solve_stokes(geometry, viscosity, [0.0, 0.0, body_force_density],
                            rtol=rtol, maxiter=maxiter)
    tube_volume = math.pi * tube_radius**2 * length
    superficial_velocity = float(solution.velocity_integral()[2]) / tube_volume
    fluid_volume = solution.fluid_volume()
    tube_facets, sphere_facets = _tube_wall_facets(geometry, tube_radius)
    drag_tube = _axial_traction(solution, tube_facets)
    drag_spheres = _axial_traction(solution, sphere_facets)
    return PackedTubeResult(
        tube_radius=float(tube_radius), length=float(length),
        n_spheres=int(len(bed.radii)), particle_diameter=geometry.length_scale,
        shrink=float(shrink), mesh_size=float(mesh_size), viscosity=float(viscosity),
        body_force_density=float(body_force_density),
        superficial_velocity=superficial_velocity,
        permeability=viscosity * superficial_velocity / body_force_density,
        porosity_exact=bed.porosity, porosity_mesh=fluid_volume / tube_volume,
        drag_spheres=drag_spheres, drag_tube_wall=drag_tube,
        drag_total_traction=drag_spheres + drag_tube,
        drag_body_force=body_force_density * fluid_volume,
        smallest_sphere_gap=bed.smallest_sphere_gap,
        smallest_wall_gap=bed.smallest_wall_gap, n_straightened=n_straightened, z_shift=bed.z_shift,
        n_dofs=solution.n_dofs, n_elements=geometry.mesh.nelements,
        iterations=solution.iterations, residual=solution.residual,
        mesh_time_s=mesh_time, wall_time_s=time.perf_counter() - start,
        solution=solution)
