"""The reference cases on the lattice: arrays, channels and a packed tube.

Each ``lbm_*`` function builds the geometry of its counterpart in
:mod:`reference.cases` / :mod:`reference.bed` as a :class:`~reference.lbm.geometry.Solids`
in a periodic box, calls :func:`~reference.lbm.solver.solve_lbm`, and returns a
result dataclass of SI numbers with the full :class:`~reference.lbm.solver.LBMResult`
in ``lbm`` (fields, lattice diagnostics, ``write_vtk``).  Keyword arguments not
named here (``wall``, ``omega_even``, ``tolerance``, ``n_threads``,
``max_memory_bytes``, ...) go to :func:`solve_lbm`.

Force balance of a periodic cell (as in :mod:`reference.cases`): drag per solid
F = f V_cell, so K = f L^3 / (6 pi mu a U) = L^3 / (6 pi a k) for the sphere array
and F / (mu U) = f L^2 / (mu U) = L^2 / k for the cylinder array, with U the
superficial velocity over the whole cell face and k = mu U / f.
"""

import math
from dataclasses import dataclass, field

import numpy as np

from .. import analytic
from .geometry import Solids
from .solver import DEFAULT_WALL, LBMResult, lattice_viscosity, solve_lbm


def _whole_cells(length, dx, name):
    n = round(length / dx)
    if n < 1 or abs(n * dx - length) > 1e-6 * dx:
        raise ValueError(f"{name} = {length} m is not a whole number of voxels of {dx} m")
    return n


@dataclass(kw_only=True)
class LBMArrayResult:
    """A periodic array cell on the lattice (flow along x), SI units.

    ``voxels_per_diameter`` is the one used, d / dx (the cell holds a whole number
    of voxels, so it differs slightly from the one asked for unless L / d times it
    is whole).  ``drag`` is K (spheres) or F / (mu U) (cylinders): with more than one
    lattice position, the mean over them (``drag_positions``, each the drag with the
    solid shifted by ``offsets`` voxels), ``drag_standard_error`` the standard error of
    that mean (0 for one position), and ``permeability`` the one of the mean drag.
    ``lbm`` is the last position's run.
    """

    solid_fraction: float
    cell_length: float
    radius: float
    voxels_per_diameter: float
    permeability: float
    superficial_velocity: float
    drag: float
    drag_positions: tuple = ()
    drag_standard_error: float = 0.0
    offsets: np.ndarray = field(default=None, repr=False)
    lbm: LBMResult = field(repr=False)


def lattice_offsets(positions, dim, seed=0):
    """Shifts of a solid against the lattice, in voxels, one row per position in [0, 1)^dim.

    One position is no shift: the solid at the cell centre keeps the cell's symmetries.
    More are a scrambled Halton sequence (scipy.stats.qmc, seeded), so that the positions
    cover the voxel evenly and the same ``seed`` gives the same ones.  Why average over
    them: a solid's voxelisation and link fractions q change irregularly with its place
    on the lattice, and for one sphere in a cell that scatter (0.3 % in K at 16 voxels per
    d, c = 0.125) is larger than the smooth discretisation error it hides; the mean over
    positions converges at second order (docs/2026-12-17-lbm.md, "Lattice positions").

    >>> lattice_offsets(1, 3).tolist()
    [[0.0, 0.0, 0.0]]
    >>> off = lattice_offsets(4, 2, seed=1); off.shape, bool(((0 <= off) & (off < 1)).all())
    ((4, 2), True)
    """
    if positions < 1 or int(positions) != positions:
        raise ValueError(f"positions must be a whole number >= 1, got {positions}")
    if positions == 1:
        return np.zeros((1, dim))
    from scipy.stats import qmc

    return qmc.Halton(d=dim, scramble=True, seed=seed).random(int(positions))


def _array(dim, solid_fraction, voxels_per_diameter, viscosity, body_force_density,
           cell_length, positions=1, position_seed=0, **solver_options):
    if dim == 3:
        if not 0.0 < solid_fraction < math.pi / 6.0:
            raise ValueError(f"solid_fraction must be in (0, pi/6), got {solid_fraction}")
        radius = cell_length * (3.0 * solid_fraction / (4.0 * math.pi)) ** (1.0 / 3.0)
    else:
        if not 0.0 < solid_fraction < math.pi / 4.0:
            raise ValueError(f"solid_fraction must be in (0, pi/4), got {solid_fraction}")
        radius = cell_length * math.sqrt(solid_fraction / math.pi)
    n = max(1, round(voxels_per_diameter * cell_length / (2.0 * radius)))
    dx = cell_length / n
    offsets = lattice_offsets(positions, dim, position_seed)

    def drag_of(k):
        return cell_length**3 / (6.0 * math.pi * radius * k) if dim == 3 else cell_length**2 / k

    drags = []
    for offset in offsets:
        solids = Solids(centres=(0.5 * cell_length + offset * dx)[None, :], radii=[radius])
        result = solve_lbm(solids, (0.0,) * dim, (cell_length,) * dim, dx, viscosity=viscosity,
                           body_force_density=body_force_density, flow_axis=0, **solver_options)
        drags.append(drag_of(result.permeability))
    drag = float(np.mean(drags))
    error = float(np.std(drags, ddof=1) / math.sqrt(len(drags))) if len(drags) > 1 else 0.0
    k = drag_of(drag)  # the map K <-> k is its own inverse
    return LBMArrayResult(solid_fraction=float(solid_fraction), cell_length=float(cell_length),
                          radius=radius, voxels_per_diameter=2.0 * radius / dx,
                          permeability=k, superficial_velocity=float(result.body_force_density * k / viscosity),
                          drag=drag, drag_positions=tuple(float(d) for d in drags), drag_standard_error=error,
                          offsets=offsets, lbm=result)


def lbm_sphere_array(solid_fraction, voxels_per_diameter, viscosity=1e-3,
                     body_force_density=1.0, cell_length=200e-6, positions=1, position_seed=0,
                     **solver_options):
    """Simple cubic array of spheres on D3Q19: K = f L^3 / (6 pi mu a U).

    ``solid_fraction`` c in (0, pi/6); the cell of edge ``cell_length`` L (m) has
    round(voxels_per_diameter L / d) voxels along each axis, the sphere at its centre, or
    with ``positions`` > 1 the mean over that many places on the lattice
    (:func:`lattice_offsets`, ``position_seed``).  Compare ``drag`` with :func:`reference.analytic.sphere_array_drag_zick_homsy`
    (2.8419 at c = pi/48).  Measured convergence: ``docs/2026-12-17-lbm.md``.
    """
    return _array(3, solid_fraction, voxels_per_diameter, viscosity, body_force_density,
                  cell_length, positions, position_seed, **solver_options)


def lbm_cylinder_array(solid_fraction, voxels_per_diameter, viscosity=1e-3,
                       body_force_density=1.0, cell_length=200e-6, positions=1, position_seed=0,
                       **solver_options):
    """Square array of cylinders on D2Q9 (flow across, along x): F/(mu U) = f L^2/(mu U).

    ``solid_fraction`` c = pi a^2 / L^2 in (0, pi/4); ``positions`` as for
    :func:`lbm_sphere_array`.  Compare ``drag`` with
    :func:`reference.analytic.cylinder_array_drag_sangani_acrivos`.
    """
    return _array(2, solid_fraction, voxels_per_diameter, viscosity, body_force_density,
                  cell_length, positions, position_seed, **solver_options)


@dataclass(kw_only=True)
class LBMRandomArrayResult:
    """Equal spheres in a triply periodic cube on the lattice (flow along x), SI units.

    ``K`` = f L^3 / (3 pi mu d U n), the whole force per sphere over Stokes' drag at the
    superficial velocity U, = d^2 / (18 phi k) with phi = ``solid_fraction`` (exact, from
    the spheres); ``voxel_porosity`` the fluid-cell fraction of the lattice.
    """

    n_spheres: int
    particle_diameter: float
    box_length: float
    solid_fraction: float
    voxels_per_diameter: float
    permeability: float
    superficial_velocity: float
    K: float
    voxel_porosity: float
    lbm: LBMResult = field(repr=False)


def lbm_random_array(centres, particle_diameter, box_length, voxels_per_diameter, viscosity=1e-3,
                     body_force_density=1.0, **solver_options):
    """Permeability and drag of equal spheres in a triply periodic cube on D3Q19 (flow along +x).

    ``centres`` (n, 3) in [0, L)^3 with L = ``box_length`` (m), spheres of diameter
    ``particle_diameter`` d (m, periodic images included; they must not overlap); the cube
    has round(voxels_per_diameter L / d) voxels along each axis.  Force balance of the cube:
    n F = f L^3, so K = F / (3 pi mu d U) = L^3 / (3 pi d n k).

    Walls (measured at phi = 0.3, 32 spheres, ``docs/2026-12-17-lbm.md``, "Random arrays"):
    half-way bounce-back K = 11.158 / 11.435 / 11.475 at 8 / 12 / 16 voxels per d, settled
    to 0.35 %; Bouzidi (the solver's default) 10.164 / 10.682 / 10.870, still rising: pass
    ``wall="bounce-back"`` (the ``lbm`` backend does).
    """
    centres = np.atleast_2d(np.asarray(centres, dtype=float))
    n_spheres = len(centres)
    cells = max(1, round(voxels_per_diameter * box_length / particle_diameter))
    dx = box_length / cells
    solids = Solids(centres=centres, radii=np.full(n_spheres, 0.5 * particle_diameter))
    result = solve_lbm(solids, (0.0, 0.0, 0.0), (box_length,) * 3, dx, viscosity=viscosity,
                       body_force_density=body_force_density, flow_axis=0, **solver_options)
    k = result.permeability
    return LBMRandomArrayResult(
        n_spheres=n_spheres, particle_diameter=float(particle_diameter), box_length=float(box_length),
        solid_fraction=n_spheres * math.pi * particle_diameter**3 / (6.0 * box_length**3),
        voxels_per_diameter=particle_diameter / dx, permeability=k,
        superficial_velocity=result.superficial_velocity,
        K=box_length**3 / (3.0 * math.pi * particle_diameter * n_spheres * k),
        voxel_porosity=result.voxel_porosity, lbm=result)


@dataclass(kw_only=True)
class LBMChannelResult:
    """Fully developed flow along x in a channel, duct or pipe on the lattice, SI.

    ``flow_rate`` m^3/s (m^2/s per unit depth for the plane channel), from the sum of
    the cell velocities times the cell area (a midpoint rule: for the exactly
    parabolic nodal profile of half-way bounce-back it still errs by h^2 / (2 H^2));
    ``flow_rate_error`` = Q / Q_exact - 1.
    """

    geometry_name: str
    voxels_across: int
    flow_rate: float
    flow_rate_exact: float
    flow_rate_error: float
    max_velocity: float
    max_velocity_exact: float
    lbm: LBMResult = field(repr=False)


def _channel(name, solids, lower, size, dx, n, q_exact, u_exact, viscosity,
             body_force_density, **solver_options):
    result = solve_lbm(solids, lower, size, dx, viscosity=viscosity,
                       body_force_density=body_force_density, flow_axis=0, **solver_options)
    flow_rate = result.superficial_velocity * float(np.prod(size[1:]))
    return LBMChannelResult(geometry_name=name, voxels_across=int(n), flow_rate=flow_rate,
                            flow_rate_exact=float(q_exact),
                            flow_rate_error=flow_rate / q_exact - 1.0,
                            max_velocity=result.max_velocity,
                            max_velocity_exact=float(u_exact), lbm=result)


def lbm_plane_channel(height, voxels_across, viscosity=1e-3, body_force_density=1.0,
                      wall_offset=0.0, **solver_options):
    """Plane Poiseuille flow on D2Q9: walls at y = 0 and H, periodic along x.

    H / dx = ``voxels_across`` fluid cells.  ``wall_offset`` in [0, 1): how far (in
    cells) the cell centres sit off the half-way position between the walls (0: the
    walls lie half-way between the last fluid and the first solid node, where
    half-way bounce-back with TRT 3/16 reproduces the parabola at the nodes).
    Exact: Q = f H^3 / (12 mu), u_max = f H^2 / (8 mu).
    """
    if not 0.0 <= wall_offset < 1.0:
        raise ValueError(f"wall_offset must be in [0, 1), got {wall_offset}")
    dx = height / voxels_across
    # one solid layer below and one (or two, with an offset) above
    lower = (0.0, -(1.0 + wall_offset) * dx)
    size = (2 * dx, (voxels_across + (2 if wall_offset == 0.0 else 3)) * dx)
    ratio = body_force_density / viscosity
    return _channel("plane_channel", Solids(slabs=((1, 0.0, height),)), lower, size, dx,
                    voxels_across, ratio * height**3 / 12.0, ratio * height**2 / 8.0,
                    viscosity, body_force_density, **solver_options)


def lbm_duct(half_width_y, half_width_z, voxels_across, viscosity=1e-3,
             body_force_density=1.0, **solver_options):
    """Rectangular duct -a < y < a, -b < z < b on D3Q19, periodic along x.

    dx = 2 min(a, b) / ``voxels_across``; 2 max(a, b) must be a whole number of
    voxels.  Exact: :func:`reference.analytic.duct_flow_rate`.
    """
    a, b = half_width_y, half_width_z
    dx = 2.0 * min(a, b) / voxels_across
    ny, nz = _whole_cells(2 * a, dx, "2 a"), _whole_cells(2 * b, dx, "2 b")
    lower = (0.0, -a - dx, -b - dx)
    size = (2 * dx, (ny + 2) * dx, (nz + 2) * dx)
    solids = Solids(slabs=((1, -a, a), (2, -b, b)))
    return _channel("rectangular_duct", solids, lower, size, dx, voxels_across,
                    analytic.duct_flow_rate(a, b, body_force_density, viscosity),
                    float(analytic.duct_velocity(0.0, 0.0, a, b, body_force_density, viscosity)),
                    viscosity, body_force_density, **solver_options)


def lbm_pipe(radius, voxels_across, viscosity=1e-3, body_force_density=1.0,
             **solver_options):
    """Hagen-Poiseuille flow in a pipe of radius R along x on D3Q19.

    dx = 2 R / ``voxels_across``; the axis through the centre of the (voxels_across
    + 2)^2 cross-section.  Exact: Q = pi f R^4 / (8 mu).
    """
    dx = 2.0 * radius / voxels_across
    n = voxels_across + 2
    lower = (0.0, -0.5 * n * dx, -0.5 * n * dx)
    size = (2 * dx, n * dx, n * dx)
    solids = Solids(tube_radius=radius, tube_axis=0, tube_centre=(0.0, 0.0))
    return _channel("circular_pipe", solids, lower, size, dx, voxels_across,
                    analytic.pipe_flow_rate(radius, body_force_density, viscosity),
                    body_force_density * radius**2 / (4.0 * viscosity),
                    viscosity, body_force_density, **solver_options)


@dataclass(kw_only=True)
class LBMPackedTubeResult:
    """A periodic slice of a packed tube (axis z at x = y = 0) on the lattice, SI.

    ``superficial_velocity`` and ``permeability`` = mu U / f use the tube's cross-
    section pi R^2 (as :class:`reference.bed.PackedTubeResult`); ``voxel_porosity``
    is the fluid fraction of the cells whose centres lie inside the tube (the
    spheres are not shrunk; the exact porosity is the caller's).
    ``voxels_per_diameter`` = d_p / dx as used (dx = L / round(L / (d_p / n))).
    With more than one lattice position (``offsets``, voxels), ``permeability``,
    ``superficial_velocity`` and ``voxel_porosity`` are the means over them,
    ``permeability_positions`` and ``voxel_porosity_positions`` each position's, and
    ``permeability_standard_error`` the standard error of the mean (0 for one position).
    ``lbm`` is the last position's run.
    """

    tube_radius: float
    length: float
    n_spheres: int
    particle_diameter: float
    voxels_per_diameter: float
    viscosity: float
    body_force_density: float
    superficial_velocity: float
    permeability: float
    voxel_porosity: float
    permeability_positions: tuple = ()
    permeability_standard_error: float = 0.0
    voxel_porosity_positions: tuple = ()
    offsets: np.ndarray = field(default=None, repr=False)
    lbm: LBMResult = field(repr=False)


#: nu_lu of a packed tube per (voxels per d_p) / (D / d_p): see :func:`packed_tube_relaxation_rate`
PACKED_TUBE_VISCOSITY_COEFFICIENT = 0.035
#: the range of omega_even a packed tube is run at (nu_lu 0.5 ... 0.0185)
PACKED_TUBE_OMEGA_RANGE = (0.5, 1.8)
#: how a packed tube reaches steady state (:func:`reference.lbm.solve_lbm`, ``steady_solver``):
#: its slow pressure modes, ~nu (D/d_p)^2 steps, are what Anderson mixing removes (with any
#: wall: an interpolated wall's mass leak is projected out)
PACKED_TUBE_STEADY_SOLVER = "anderson"
#: omega_even of a packed tube with interpolated (Bouzidi) walls: one rate at every resolution,
#: because their k moves with it.  On the D/d_p = 5.2 case packing, the relaxation-rate schedule
#: (omega 1.50 / 1.35 / 1.22 / 1.01 at 8 / 12 / 16 / 24 voxels per d_p) gave k 2.214 / 2.095 /
#: 2.046 / 2.011e-12 m^2, against 2.619 / 2.266 / 2.113 / 2.013e-12 at omega = 1 (15 % apart at
#: 8, 0.1 % at 24, where the rates meet): the schedule would mix two discretisation errors in one
#: series.  At omega = 1 the series converges monotonically at second order
#: (docs/2026-12-17-lbm.md, "Bouzidi walls on the beds", "Anderson mixing for Bouzidi walls").
PACKED_TUBE_INTERPOLATED_WALL_OMEGA = 1.0
#: Earlier strides the Anderson mixing of a packed tube keeps (``solve_lbm``'s
#: ``anderson_memory``).  At omega = 1 the pressure mode of a wide tube is slow (t_p ~ nu
#: (D/d_p)^2, :func:`packed_tube_relaxation_rate`), and eight strides did not span it: the
#: D/d_p = 15.1 bed at 8 voxels per d_p, Bouzidi walls, took 4935 steps with 8 and 1827 with
#: 16 (half-way walls at omega = 1 and 8: 3654), k the same to 1e-6
#: (docs/2026-12-17-lbm.md, "Anderson mixing for Bouzidi walls").
PACKED_TUBE_ANDERSON_MEMORY = 16


def packed_tube_relaxation_rate(diameter_ratio, voxels_per_diameter):
    """omega_even for a packed tube that shortens its approach to steady state (not an optimum).

    Two slow modes set how long a run from rest takes (measured on the D/d_p = 5.2 bed,
    ``docs/2026-12-17-lbm.md``, "Steady state of a bed"):

    * the viscous one, on the pore scale: t_v ~ (n d_p)^2 / nu_lu steps, n voxels per d_p;
    * the lattice fluid's pressure (density) diffusion across the tube: the weakly
      compressible lattice fluid evens out its density by Darcy flow, at the diffusivity
      c_s^2 k / (nu eps), so t_p ~ D^2 nu eps / (c_s^2 k) steps, with D and k in lattice
      units both growing as n: t_p ~ nu (D/d_p)^2, whatever the resolution.

    At the old default nu = 1/6 (omega = 1) the pressure mode set the pace: 2980 steps at
    8 voxels per d_p, about 3000-3400 at 12-24, and at omega = 0.5 (nu three times larger)
    9720 steps, at omega = 1.6 (nu a quarter) 460.  Balancing the two, nu ~ (n d_p / D)
    sqrt(.), gives nu_lu = c n / (D / d_p) with c = PACKED_TUBE_VISCOSITY_COEFFICIENT
    (from the e-folding times measured at D/d_p = 5.2, n = 8), kept inside
    PACKED_TUBE_OMEGA_RANGE.  With half-way bounce-back the TRT permeability depends on
    omega only weakly here (+0.17 % from omega = 1 to 1.6 at n = 8; measured, see the doc).

    >>> round(packed_tube_relaxation_rate(5.2, 8), 3), round(packed_tube_relaxation_rate(15.1, 8), 3)
    (1.512, 1.8)
    """
    if not (diameter_ratio > 0 and voxels_per_diameter > 0):
        raise ValueError("diameter_ratio and voxels_per_diameter must be > 0")
    low, high = PACKED_TUBE_OMEGA_RANGE
    nu = PACKED_TUBE_VISCOSITY_COEFFICIENT * voxels_per_diameter / diameter_ratio
    nu = min(max(nu, lattice_viscosity(high)), lattice_viscosity(low))
    return 1.0 / (3.0 * nu + 0.5)


def lbm_packed_tube(tube_radius, length, centres, radii, voxels_per_diameter,
                    viscosity=1e-3, body_force_density=1.0, omega_even=None,
                    steady_solver=None, positions=1, position_seed=0, **solver_options):
    """Permeability of a periodic slice of a packed tube on D3Q19 (flow along +z).

    Same geometry convention as :func:`reference.bed.solve_packed_tube`: tube radius
    R and period L along z (m), sphere ``centres`` (n, 3) with the axis at x = y = 0
    and 0 <= z < L, ``radii`` (n,) (m, not shrunk: touching spheres are fine on a
    lattice, the contacts just close).  The box spans |x|, |y| <= R plus at least
    one solid layer; the spheres' periodic images along z are included.

    Resolution (measured on the seed's D/d_p = 5.2 case packing, 2.2 d_p, one place;
    ``docs/2026-12-17-lbm.md``, "Bouzidi walls on the beds"): with Bouzidi walls at omega = 1,
    k = 2.619 / 2.266 / 2.113 / 2.013 / 1.982 / 1.959e-12 m^2 at 8 / 12 / 16 / 24 / 32 / 48
    voxels per d_p, monotone at order 2.0 towards 1.94e-12; with half-way bounce-back
    (``wall="bounce-back"``) 2.147 / 1.978 / 1.892 / 1.864 / 1.858 / 1.879e-12, a series
    that turns below that limit.  Bouzidi's mass drift exceeds the default
    ``max_mass_drift`` (1e-3) at 8 voxels per d_p when time-stepped (1.9e-3; 4.2e-4 in the
    fewer steps of Anderson mixing).

    ``positions`` > 1: the mean over that many places of the whole bed (tube and spheres)
    on the lattice, the lattice moved by :func:`lattice_offsets` (``position_seed``) of a
    voxel along each axis, as for the arrays.  One position (the default) is the box
    centred on the axis.  A bed's k moves with its place on the lattice by more than its
    smooth discretisation error: at D/d_p = 5.2 (2.2 d_p) and 16 voxels per d_p four places
    span 1.85-1.90e-12 (docs/2026-12-17-lbm.md, "Beds on shifted lattices").

    ``omega_even`` None (default): with half-way walls :func:`packed_tube_relaxation_rate`
    for this D/d_p and resolution, which reaches steady state in 3-9 times fewer time steps
    than omega = 1 and leaves k alone; with interpolated walls
    :data:`PACKED_TUBE_INTERPOLATED_WALL_OMEGA`, whose k depends on the rate.
    ``steady_solver`` None (default): :data:`PACKED_TUBE_STEADY_SOLVER` (Anderson mixing,
    2.1-3.1 times fewer steps than time stepping with half-way walls, 3.8-10 with Bouzidi's;
    see :func:`reference.lbm.solve_lbm`).
    """
    centres = np.asarray(centres, dtype=float)
    radii = np.broadcast_to(np.asarray(radii, dtype=float), (len(centres),))
    d_p = float(2.0 * np.mean(radii))
    nz = max(1, round(length * voxels_per_diameter / d_p))
    dx = length / nz
    offsets = lattice_offsets(positions, 3, position_seed)
    # one solid layer beyond the tube on each side; a shifted lattice needs one more, so
    # that the first and last cells across stay outside the tube (geometry.voxelise)
    n_across = int(math.ceil(2.0 * tube_radius / dx)) + (2 if positions == 1 else 3)
    half = 0.5 * n_across * dx
    size = (n_across * dx, n_across * dx, length)
    solids = Solids(centres=centres, radii=radii, tube_radius=tube_radius, tube_axis=2,
                    tube_centre=(0.0, 0.0))
    if omega_even is None:
        if solver_options.get("wall", DEFAULT_WALL) == "bounce-back":
            omega_even = packed_tube_relaxation_rate(2.0 * tube_radius / d_p, d_p / dx)
        else:
            omega_even = PACKED_TUBE_INTERPOLATED_WALL_OMEGA
    if steady_solver is None:
        steady_solver = PACKED_TUBE_STEADY_SOLVER
    solver_options.setdefault("anderson_memory", PACKED_TUBE_ANDERSON_MEMORY)
    tube_area = math.pi * tube_radius**2
    superficial, porosity = [], []
    for offset in offsets:
        lower = (-half - offset[0] * dx, -half - offset[1] * dx, -offset[2] * dx)
        result = solve_lbm(solids, lower, size, dx, viscosity=viscosity, omega_even=omega_even,
                           body_force_density=body_force_density, flow_axis=2, steady_solver=steady_solver,
                           **solver_options)
        superficial.append(result.superficial_velocity * size[0] * size[1] / tube_area)
        axis_x = lower[0] + (np.arange(n_across) + 0.5) * dx
        axis_y = lower[1] + (np.arange(n_across) + 0.5) * dx
        in_tube = (axis_x[:, None]**2 + axis_y[None, :]**2 < tube_radius**2)
        porosity.append(float(np.count_nonzero(~result.solid & in_tube[:, :, None])
                              / (np.count_nonzero(in_tube) * nz)))
    k = viscosity * np.asarray(superficial) / body_force_density
    error = float(np.std(k, ddof=1) / math.sqrt(k.size)) if k.size > 1 else 0.0
    return LBMPackedTubeResult(
        tube_radius=float(tube_radius), length=float(length), n_spheres=len(centres),
        particle_diameter=d_p, voxels_per_diameter=d_p / dx, viscosity=float(viscosity),
        body_force_density=float(body_force_density), superficial_velocity=float(np.mean(superficial)),
        permeability=float(np.mean(k)), voxel_porosity=float(np.mean(porosity)),
        permeability_positions=tuple(float(v) for v in k), permeability_standard_error=error,
        voxel_porosity_positions=tuple(porosity), offsets=offsets, lbm=result)
