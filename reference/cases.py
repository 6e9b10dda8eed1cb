"""Stokes reference cases: periodic sphere and cylinder arrays, channel, duct, pipe.

Each ``solve_*`` function meshes the geometry (:mod:`reference.meshes`), solves
steady Stokes flow driven by a uniform body force density f (N/m^3; the same flow
as a mean pressure gradient -dp/dx = f) with :func:`reference.stokes.solve_stokes`,
and returns a result dataclass of plain numbers in SI units, with the solution kept
for :meth:`write_vtk`.

Force balance of a periodic cell (used to define the drag): the fluid's momentum
balance gives traction drag on the solid = f V_fluid = (1 - c) f V_cell, and the
force on the solid in the mean-pressure-gradient formulation adds the mean gradient
acting on the solid's volume, f V_solid, so the drag per solid is F = f V_cell.
Hence K = f L^3 / (6 pi mu a U) for the sphere array (Zick & Homsy 1982) and
F / (mu U) = f L^2 / (mu U) per unit length for the cylinder array (Sangani &
Acrivos 1982), with U the superficial velocity (flow rate over the whole cell
face, equal to the velocity integral over the cell divided by its volume).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import meshio
import numpy as np

from . import analytic
from .meshes import (
    circular_pipe,
    cylinder_in_periodic_square,
    cylinder_radius_from_fraction,
    plane_channel,
    rectangular_duct,
    sphere_in_periodic_cube,
    sphere_radius_from_fraction,
)
from .stokes import solve_stokes

if TYPE_CHECKING:
    import os
    from collections.abc import Sequence

    from .stokes import StokesSolution


def _check_common(viscosity, body_force_density):
    if not viscosity > 0.0:
        raise ValueError(f"viscosity must be > 0 Pa s, got {viscosity}")
    if not body_force_density > 0.0:
        raise ValueError(f"body_force_density must be > 0 N/m^3, got "
                         f"{body_force_density}")


def write_vtk(solution: StokesSolution, path: str | os.PathLike[str]) -> None:
    """Write velocity and pressure at the mesh vertices to a VTK file via meshio.

    The cells are written as straight (first-order) simplices with the P2 velocity
    and P1 pressure at the vertices; the mid-edge values are not written.
    ``path``: the file to write (meshio picks the format from its suffix, e.g. ``.vtu``).
    """
    mesh = solution.velocity_basis.mesh
    dim = mesh.dim()
    n_vertices = mesh.nvertices
    if mesh.t.max() >= n_vertices:
        raise RuntimeError("mesh vertices are not numbered first; cannot write VTK")
    # in scikit-fem the first DOFs of a nodal basis are the vertex DOFs, in order
    components = solution.velocity_basis.split_indices()
    velocity = np.zeros((n_vertices, 3))
    for i, indices in enumerate(components):
        velocity[:, i] = solution.velocity[indices[:n_vertices]]
    points = np.zeros((n_vertices, 3))
    points[:, :dim] = mesh.p[:, :n_vertices].T
    cell_type = "tetra" if dim == 3 else "triangle"
    meshio.write(path, meshio.Mesh(
        points, [(cell_type, mesh.t.T)],
        point_data={"velocity": velocity,
                    "pressure": solution.pressure[:n_vertices]}))


@dataclass(kw_only=True)
class _PeriodicArrayResult:
    """What the sphere and the cylinder array results share (see their docstrings)."""

    solid_fraction: float
    mesh_size: float
    cell_length: float
    radius: float
    viscosity: float
    body_force_density: float
    superficial_velocity: float
    permeability: float
    drag_pressure: float
    drag_viscous: float
    drag_total_traction: float
    drag_body_force: float
    fluid_volume: float
    n_dofs: int
    n_elements: int
    iterations: int
    residual: float
    wall_time_s: float
    solution: object = field(repr=False, compare=False)

    def write_vtk(self, path: str | os.PathLike[str]) -> None:
        """Velocity and pressure to VTK (see :func:`write_vtk`)."""
        write_vtk(self.solution, path)


@dataclass(kw_only=True)
class SphereArrayResult(_PeriodicArrayResult):
    """Stokes flow through a simple cubic array of spheres (one periodic cell).

    Forces in N, velocities in m/s, permeability in m^2.  ``drag_*`` are the
    x-components of the traction-integrated force on the sphere, which should equal
    ``drag_body_force`` = f V_fluid (mesh fluid volume; (1 - c) f L^3 up to the
    geometry error) to the discretisation error.
    """

    K: float


def _array_fields(solid_fraction, mesh_size, cell_length, radius, viscosity,
                  body_force_density, superficial_velocity, geometry, solution, start):
    """The fields of :class:`_PeriodicArrayResult` from a solved periodic cell."""
    pressure_force, viscous_force = solution.wall_force()
    fluid_volume = solution.fluid_volume()
    return dict(
        solid_fraction=solid_fraction, mesh_size=mesh_size, cell_length=cell_length,
        radius=radius, viscosity=viscosity, body_force_density=body_force_density,
        superficial_velocity=superficial_velocity,
        permeability=viscosity * superficial_velocity / body_force_density,
        drag_pressure=float(pressure_force[0]), drag_viscous=float(viscous_force[0]),
        drag_total_traction=float(pressure_force[0] + viscous_force[0]),
        drag_body_force=body_force_density * fluid_volume, fluid_volume=fluid_volume,
        n_dofs=solution.n_dofs, n_elements=geometry.mesh.nelements,
        iterations=solution.iterations, residual=solution.residual,
        wall_time_s=time.perf_counter() - start, solution=solution)


def solve_sphere_array(solid_fraction: float, mesh_size: float, viscosity: float = 1e-3,
                       body_force_density: float = 1.0, cell_length: float = 200e-6,
                       rtol: float = 1e-8) -> SphereArrayResult:
    """Stokes flow through a simple cubic array of spheres, and its drag K.

    Parameters
    ----------
    solid_fraction : float
        c = 4 pi a^3 / (3 L^3), in (0, pi/6).
    mesh_size : float
        Element size over L, in (0, 1].
    viscosity : float
        mu, Pa s (> 0).
    body_force_density : float
        f along x, N/m^3 (> 0): the mean pressure gradient.
    cell_length : float
        L, m (> 0).
    rtol : float
        MINRES tolerance.

    Returns
    -------
    SphereArrayResult
        K = f L^3 / (6 pi mu a U), permeability k = mu U / f (Darcy).
    """
    _check_common(viscosity, body_force_density)
    start = time.perf_counter()
    geometry = sphere_in_periodic_cube(solid_fraction, mesh_size, cell_length)
    solution = solve_stokes(geometry, viscosity, [body_force_density, 0.0, 0.0],
                            rtol=rtol)
    radius = sphere_radius_from_fraction(solid_fraction, cell_length)
    cell_volume = cell_length**3
    superficial_velocity = solution.velocity_integral()[0] / cell_volume
    return SphereArrayResult(
        K=body_force_density * cell_volume
        / (6.0 * math.pi * viscosity * radius * superficial_velocity),
        **_array_fields(solid_fraction, mesh_size, cell_length, radius, viscosity,
                        body_force_density, superficial_velocity, geometry, solution, start))


def sphere_gap(solid_fraction: float) -> float:
    """Gap between neighbouring spheres of a simple cubic array over L, 1 - 2 a / L.

    Dimensionless; ``solid_fraction`` c = 4 pi a^3 / (3 L^3) in (0, pi/6] (0 at touching).
    """
    return 1.0 - 2.0 * (3.0 * solid_fraction / (4.0 * math.pi)) ** (1.0 / 3.0)


def extrapolate_to_touching(solid_fractions: Sequence[float], values: Sequence[float],
                            degree: int) -> float:
    """K of the simple cubic array at touching (c = pi/6, g = 0) by extrapolation.

    A mesh of touching spheres is singular, so K is solved at c close to pi/6 and a
    least-squares polynomial of the given degree in the gap g = 1 - 2a/L
    (:func:`sphere_gap`) is evaluated at g = 0.

    Why a polynomial in g (an argument, not a proof): unlike the 2D array, the
    touching simple cubic array stays permeable (K finite), so the gap regions
    near the six contacts carry little flow.  Across a contact normal to the flow
    the lubrication (Hele-Shaw) pressure of touching spheres goes as
    r^(sqrt(10) - 3) cos(theta) (div(h^3 grad p) = 0 with h = r^2 / a), and a gap
    g perturbs it by O(g^sqrt(10)) (inner region of size sqrt(a g)); at the
    contacts along the flow the pressure is 4-fold symmetric about the axis
    (exponents 2 and -8).  So K(g) = K_touching + k1 g + k2 g^2 + O(g^3): the gap
    enters regularly, through the change of the sphere radius.  Checked: a
    quadratic through c = 0.48, 0.50, 0.51 (h = 0.15 L) predicted K(0.52) to
    0.013 % (benchmarks/fem_near_touching.py).

    Parameters
    ----------
    solid_fractions : sequence of float
        c of each solve, in (0, pi/6); at least degree + 1 distinct values.
    values : sequence of float
        K at those c.
    degree : int
        Degree of the polynomial in g (1 to 3).

    Returns
    -------
    float
        The polynomial at g = 0.
    """
    gaps = np.array([sphere_gap(c) for c in solid_fractions])
    if len(set(gaps)) < degree + 1:
        raise ValueError(f"degree {degree} needs at least {degree + 1} distinct "
                         f"solid_fractions, got {list(solid_fractions)}")
    coefficients = np.polyfit(gaps, np.asarray(values, dtype=float), degree)
    return float(np.polyval(coefficients, 0.0))


@dataclass(kw_only=True)
class CylinderArrayResult(_PeriodicArrayResult):
    """Stokes flow through a square array of cylinders (2D periodic cell).

    Forces per unit length (N/m); ``F_over_mu_U`` = f L^2 / (mu U).
    """

    F_over_mu_U: float


def solve_cylinder_array(solid_fraction: float, mesh_size: float, viscosity: float = 1e-3,
                         body_force_density: float = 1.0,
                         cell_length: float = 200e-6) -> CylinderArrayResult:
    """Stokes flow across a square array of cylinders (direct solve, 2D).

    ``solid_fraction`` c = pi a^2 / L^2 in (0, pi/4); ``mesh_size`` over L in (0, 1];
    flow along x driven by ``body_force_density`` f, N/m^3 (> 0); ``viscosity`` mu,
    Pa s (> 0); ``cell_length`` L, m (> 0).

    Returns
    -------
    CylinderArrayResult
        F / (mu U) = f L^2 / (mu U), permeability k = mu U / f.
    """
    _check_common(viscosity, body_force_density)
    start = time.perf_counter()
    geometry = cylinder_in_periodic_square(solid_fraction, mesh_size, cell_length)
    solution = solve_stokes(geometry, viscosity, [body_force_density, 0.0])
    cell_area = cell_length**2
    superficial_velocity = solution.velocity_integral()[0] / cell_area
    radius = cylinder_radius_from_fraction(solid_fraction, cell_length)
    return CylinderArrayResult(
        F_over_mu_U=body_force_density * cell_area / (viscosity * superficial_velocity),
        **_array_fields(solid_fraction, mesh_size, cell_length, radius, viscosity,
                        body_force_density, superficial_velocity, geometry, solution, start))


@dataclass
class ChannelResult:
    """Fully developed flow in a channel, duct or pipe (periodic along x).

    ``flow_rate`` in m^3/s (m^2/s per unit depth for the 2D plane channel);
    ``flow_rate_error`` = Q_h / Q_exact - 1; ``velocity_error`` = the largest
    difference between the computed and exact velocity at the velocity DOFs, over
    the exact maximum velocity.
    """

    geometry_name: str
    mesh_size: float
    viscosity: float
    body_force_density: float
    flow_rate: float
    flow_rate_exact: float
    flow_rate_error: float
    max_velocity: float
    max_velocity_exact: float
    velocity_error: float
    n_dofs: int
    n_elements: int
    iterations: int
    residual: float
    wall_time_s: float
    solution: object = field(repr=False, compare=False)

    def write_vtk(self, path: str | os.PathLike[str]) -> None:
        """Velocity and pressure to VTK (see :func:`write_vtk`)."""
        write_vtk(self.solution, path)


def _channel_result(name, geometry, solution, mesh_size, viscosity,
                    body_force_density, exact_flow_rate, exact_velocity,
                    exact_max_velocity, start):
    basis = solution.velocity_basis
    axial = basis.split_indices()[0]
    u_axial = solution.velocity[axial]
    u_exact = exact_velocity(basis.doflocs[:, axial])
    length = geometry.upper[0] - geometry.lower[0]
    flow_rate = solution.velocity_integral()[0] / length
    return ChannelResult(
        geometry_name=name, mesh_size=mesh_size, viscosity=viscosity,
        body_force_density=body_force_density, flow_rate=float(flow_rate),
        flow_rate_exact=float(exact_flow_rate),
        flow_rate_error=float(flow_rate / exact_flow_rate - 1.0),
        max_velocity=float(u_axial.max()), max_velocity_exact=float(exact_max_velocity),
        velocity_error=float(np.abs(u_axial - u_exact).max() / exact_max_velocity),
        n_dofs=solution.n_dofs, n_elements=geometry.mesh.nelements,
        iterations=solution.iterations, residual=solution.residual,
        wall_time_s=time.perf_counter() - start, solution=solution)


def solve_plane_channel(height: float, mesh_size: float, viscosity: float = 1e-3,
                        body_force_density: float = 1.0,
                        length: float | None = None) -> ChannelResult:
    """Plane Poiseuille flow: 2D channel of height H, walls at y = 0 and H.

    ``mesh_size`` over H in (0, 1]; ``length`` of the periodic cell (default H).
    Exact: u = f y (H - y) / (2 mu), Q = f H^3 / (12 mu) per unit depth.
    ``height``, ``length`` in m (> 0); ``viscosity`` mu, Pa s (> 0);
    ``body_force_density`` f along x, N/m^3 (> 0).
    """
    _check_common(viscosity, body_force_density)
    start = time.perf_counter()
    geometry = plane_channel(height, mesh_size, length)
    solution = solve_stokes(geometry, viscosity, [body_force_density, 0.0])
    # only the ratio F / nu = f / mu enters the steady profile
    ratio = body_force_density / viscosity

    def exact(x):
        return analytic.poiseuille_plane_steady(np.clip(x[1], 0.0, height), height,
                                                ratio, 1.0)

    return _channel_result("plane_channel", geometry, solution, mesh_size, viscosity,
                           body_force_density, ratio * height**3 / 12.0, exact,
                           ratio * height**2 / 8.0, start)


def solve_duct(half_width_y: float, half_width_z: float, mesh_size: float,
               viscosity: float = 1e-3, body_force_density: float = 1.0,
               length: float | None = None, rtol: float = 1e-8) -> ChannelResult:
    """Flow in the rectangular duct -a < y < a, -b < z < b, periodic along x.

    ``mesh_size`` over min(a, b) in (0, 1]; exact solution from
    :func:`reference.analytic.duct_flow_rate` and :func:`~reference.analytic.duct_velocity`.
    ``half_width_y`` a, ``half_width_z`` b and ``length`` (default min(a, b)) in m (> 0);
    ``viscosity`` mu, Pa s (> 0); ``body_force_density`` f along x, N/m^3 (> 0);
    ``rtol``: MINRES tolerance.
    """
    _check_common(viscosity, body_force_density)
    start = time.perf_counter()
    geometry = rectangular_duct(half_width_y, half_width_z, mesh_size, length)
    solution = solve_stokes(geometry, viscosity, [body_force_density, 0.0, 0.0],
                            rtol=rtol)
    a, b = half_width_y, half_width_z

    def exact(x):
        # DOFs on the walls may lie a rounding error outside the duct
        return analytic.duct_velocity(np.clip(x[1], -a, a), np.clip(x[2], -b, b),
                                      a, b, body_force_density, viscosity)

    return _channel_result(
        "rectangular_duct", geometry, solution, mesh_size, viscosity,
        body_force_density,
        analytic.duct_flow_rate(a, b, body_force_density, viscosity), exact,
        float(analytic.duct_velocity(0.0, 0.0, a, b, body_force_density, viscosity)),
        start)


def solve_pipe(radius: float, mesh_size: float, viscosity: float = 1e-3,
               body_force_density: float = 1.0, length: float | None = None,
               rtol: float = 1e-8) -> ChannelResult:
    """Hagen-Poiseuille flow in a circular pipe of radius R, periodic along x.

    ``mesh_size`` over R in (0, 1]; exact u = f (R^2 - r^2) / (4 mu).
    ``radius`` R and ``length`` (default R) in m (> 0); ``viscosity`` mu, Pa s (> 0);
    ``body_force_density`` f along x, N/m^3 (> 0); ``rtol``: MINRES tolerance.
    """
    _check_common(viscosity, body_force_density)
    start = time.perf_counter()
    geometry = circular_pipe(radius, mesh_size, length)
    solution = solve_stokes(geometry, viscosity, [body_force_density, 0.0, 0.0],
                            rtol=rtol)

    def exact(x):
        r = np.minimum(np.hypot(x[1], x[2]), radius)  # wall nodes: rounding
        return analytic.pipe_velocity(r, radius, body_force_density, viscosity)

    return _channel_result(
        "circular_pipe", geometry, solution, mesh_size, viscosity, body_force_density,
        analytic.pipe_flow_rate(radius, body_force_density, viscosity), exact,
        body_force_density * radius**2 / (4.0 * viscosity), start)
