"""Periodic lattice-Boltzmann Stokes solver (lbmpy): TRT, Guo forcing, no-slip solids.

:func:`solve_lbm` voxelises a :class:`~reference.lbm.geometry.Solids` in a fully
periodic box, drives the fluid with a uniform body force density f along one axis,
runs D3Q19 (D2Q9 in 2D) TRT with the magic parameter Lambda = 3/16 and Guo forcing
(``compressible=False``) to steady state, and returns Darcy's permeability
k = mu U / f with U the superficial velocity over the whole box cross-section.

Lattice units inside, SI in and out.  Stokes flow is linear in f, so the lattice
force is chosen for a small lattice velocity (``target_velocity``, estimated from a
permeability guess) and the velocities are scaled back to the requested f; the
permeability does not depend on f in the creeping limit (the lattice Reynolds
number stays O(target_velocity x pore size / nu_lu), and the run refuses a max
lattice speed above 0.1, where compressibility errors of O(Ma^2) appear).

lbmpy is imported inside the functions; :class:`LBMUnavailable` says what is
missing (lbmpy, or a C++ compiler: pystencils compiles the kernels with g++ or
clang++ at first use and caches them in the user's cache directory; for
``target="gpu"``, cupy and a CUDA device).
"""

import math
import shutil
import time
from dataclasses import dataclass, field

import numpy as np

from .geometry import Solids, count_boundary_links, hydraulic_diameter, link_wall_distances, voxelise
from .kernels import make_step, periodic_axes, set_boundary
from .steady import AndersonMixing, SteadyStateMonitor

#: TRT magic parameter Lambda = (1/w_even - 1/2)(1/w_odd - 1/2); 3/16 puts half-way
#: bounce-back walls exactly half-way for Poiseuille flow (Ginzburg & d'Humieres 2003).
MAGIC = 3.0 / 16.0

#: wall treatments: interpolated (Bouzidi et al. 2001, linear), lbmpy's quadratic
#: interpolated bounce-back, and plain half-way bounce-back (staircase)
WALLS = ("bouzidi", "quadratic", "bounce-back")
#: what applies the walls on the CPU (solve_lbm's ``wall_kernel``)
WALL_KERNELS = ("numba", "lbmpy")

#: default wall treatment; chosen from the sphere-array convergence study in
#: ``docs/2026-12-17-lbm.md`` (see :func:`solve_lbm`)
DEFAULT_WALL = "bouzidi"

DEFAULT_MAX_MEMORY = 16e9

#: The precision of the Anderson mixing's history of images, its largest array (memory x Q
#: values per fluid cell): single, which leaves the fixed point where it is
#: (reference.lbm.steady.AndersonMixing) and cuts the mixing's bytes per fluid cell by a third
#: at sixteen strides (anderson_bytes_per_fluid_cell).  The PDFs, iterates and residuals stay double.
ANDERSON_IMAGE_DTYPE = np.float32

#: ways to the steady state (see :func:`solve_lbm`, ``steady_solver``)
STEADY_SOLVERS = ("time-stepping", "anderson")

#: where the lattice kernels run (see :func:`solve_lbm`, ``target``)
TARGETS = ("cpu", "gpu")


class LBMUnavailable(RuntimeError):
    """lbmpy or a C++ compiler for its kernels is missing."""


class LBMNotSteady(RuntimeError):
    """The flow rate did not reach steady state within ``max_steps``."""


class LBMUnstable(RuntimeError):
    """Lattice speed above the Mach limit, non-finite values, or mass not conserved."""


def check_available():
    """Raise :class:`LBMUnavailable` naming what is missing; return lbmpy's version."""
    try:
        import lbmpy  # noqa: F401
        import pystencils  # noqa: F401
    except ImportError as error:
        raise LBMUnavailable(
            f"the lattice-Boltzmann solver needs lbmpy 2.x (pip install 'lbmpy>=2.0,<3'): "
            f"{error}") from error
    # pystencils 2 builds its CPU kernels as C++ extension modules (g++ or clang++)
    if shutil.which("g++") is None and shutil.which("clang++") is None:
        found = [c for c in ("cc", "gcc") if shutil.which(c)]
        raise LBMUnavailable(
            "the lattice-Boltzmann solver needs a C++ compiler (g++ or clang++) on PATH "
            "to compile lbmpy's kernels" + (f"; found only {', '.join(found)}" if found else ""))
    return lbmpy.__version__


def check_gpu_available():
    """Raise :class:`LBMUnavailable` unless cupy and a CUDA device are there; return the
    device's free memory in bytes.

    lbmpy's GPU target (pystencils ``Target.CUDA``) keeps the PDF arrays on the device
    as cupy arrays and compiles its kernels with cupy's NVRTC at first use; neither is part
    of the default install (the extra ``gpu`` of this project installs cupy for CUDA 12).
    """
    check_available()
    try:
        import cupy
    except ImportError as error:
        raise LBMUnavailable(
            "the lattice-Boltzmann solver's GPU target needs cupy (pip install 'mpbed-vv[gpu]', "
            f"cupy for CUDA 12) and a CUDA device: {error}") from error
    try:
        devices = cupy.cuda.runtime.getDeviceCount()
        free, _ = cupy.cuda.runtime.memGetInfo() if devices else (0, 0)
    except Exception as error:  # cupy raises its CUDARuntimeError without a driver
        raise LBMUnavailable(f"the lattice-Boltzmann solver's GPU target found no usable CUDA device: {error}") \
            from error
    if devices == 0:
        raise LBMUnavailable("the lattice-Boltzmann solver's GPU target found no CUDA device")
    return int(free)


def _velocities(dim):
    """Q, the lattice velocities (PDFs per cell): D3Q19 in 3D, D2Q9 in 2D."""
    return 19 if dim == 3 else 9


def bytes_per_cell(dim):
    """Estimated memory per lattice cell, bytes, for the solver's arrays (double).

    Two PDF grids (Q values each, Q = 19 in 3D, 9 in 2D), lbmpy's velocity and
    density fields, its flag field (uint32), this module's solid mask and labels
    (bool + int32), and transient coordinate arrays of the boundary setup and the
    velocity copies of the result (~3 doubles per axis).

    >>> bytes_per_cell(3), bytes_per_cell(2)
    (417, 225)
    """
    q = _velocities(dim)
    return 2 * q * 8 + (dim + 1) * 8 + 4 + 1 + 4 + 3 * dim * 8


def anderson_bytes_per_fluid_cell(dim, memory):
    """Estimated memory per fluid cell, bytes, of Anderson mixing with ``memory`` earlier strides.

    Its history holds ``memory`` differences of the images (Q values per fluid cell, single
    precision: :data:`ANDERSON_IMAGE_DTYPE`) and of the residuals (the dim + 1 hydrodynamic
    moments, double); beside them live the iterate, its image, the kept image, the next
    iterate and the gathered PDFs (5 Q values), and the residual and the kept one
    (2 (dim + 1)), all double.  (:class:`reference.lbm.steady.AndersonMixing`,
    :func:`_anderson_steady`; the estimate against the measured peak: docs/2026-12-17-lbm.md,
    "Sixteen strides of history", and "The mixing's image history in single precision".)

    >>> anderson_bytes_per_fluid_cell(3, 8), anderson_bytes_per_fluid_cell(2, 8)
    (1688, 888)
    """
    q = _velocities(dim)
    image = np.dtype(ANDERSON_IMAGE_DTYPE).itemsize
    return image * q * memory + 8 * (5 * q + (dim + 1) * (memory + 2))


def memory_estimate(shape, fluid_cells=0, anderson_memory=0):
    """Estimated peak memory of a run on ``shape`` cells (ghost layers included), bytes.

    With ``anderson_memory`` > 0, the history of Anderson mixing over ``fluid_cells``
    cells is added (:func:`anderson_bytes_per_fluid_cell`).

    >>> round(memory_estimate((100, 100, 60)) / 1e9, 3)
    0.269
    >>> round(memory_estimate((100, 100, 60), fluid_cells=200_000, anderson_memory=8) / 1e9, 3)
    0.607
    """
    ghosted = np.prod([n + 2 for n in shape], dtype=float)
    history = fluid_cells * anderson_bytes_per_fluid_cell(len(shape), anderson_memory) if anderson_memory else 0.0
    return float(ghosted * bytes_per_cell(len(shape)) + history)


def magic_odd_rate(omega_even, magic=MAGIC):
    """Odd TRT relaxation rate for a given even (viscous) rate and magic parameter.

    Lambda = (1/w_e - 1/2)(1/w_o - 1/2).

    >>> round(magic_odd_rate(1.0), 6)
    1.142857
    """
    if not 0.0 < omega_even < 2.0:
        raise ValueError(f"omega_even must be in (0, 2), got {omega_even}")
    return 1.0 / (0.5 + magic / (1.0 / omega_even - 0.5))


def lattice_viscosity(omega_even):
    """nu = (1/w - 1/2) / 3 in lattice units (dx^2/dt), c_s^2 = 1/3.

    >>> lattice_viscosity(1.0)
    0.16666666666666666
    """
    return (1.0 / omega_even - 0.5) / 3.0


@dataclass(kw_only=True)
class LBMResult:
    """Steady periodic Stokes flow from :func:`solve_lbm`, SI units.

    ``permeability`` k = mu U / f (m^2) with ``superficial_velocity`` U (m/s) the
    flow rate along ``flow_axis`` over the whole box cross-section (= mean of the
    axial velocity over the box, solids counted as zero); ``voxel_porosity`` the
    fluid-cell fraction of the box; ``n_boundary_links`` the fluid-to-solid links and
    ``n_fallback_links`` those of them treated by half-way bounce-back because the
    Bouzidi scheme's second node is solid (narrow gaps); ``max_velocity`` the largest speed in the fluid
    (m/s) at ``body_force_density`` f (N/m^3).  Lattice side: ``max_lattice_velocity``
    (Mach check, < 0.1), ``reynolds_number`` (max speed x l / nu with l the voxel
    hydraulic diameter, at most the box width across the flow), ``lattice_force`` (per unit lattice volume, rho = 1),
    ``omega_even`` / ``omega_odd``, ``lattice_viscosity``, ``mass_drift`` (relative
    change of the total fluid mass over the run), ``steps``, ``check_interval``,
    ``steady_change`` (relative change of the flow rate over the last check),
    ``mlups`` (million cell updates per second over the whole box, time loop only),
    ``wall_time_s`` (the whole call).  ``velocity`` (SI, shape + (dim,), zero in
    solids) and ``solid`` (bool, shape) are the fields, kept out of the repr;
    ``flow_history`` the (step, sum of the axial lattice velocity over the fluid) pairs
    of every check, how the run approached steady state.  ``step_alternation`` is the
    relative difference of the flow rate between the last two steps, (Q_next - Q_now) /
    mean: the size of the period-2 mode whose mean the fields are (0 to the steady
    tolerance where there is none; ~1e-8 after Anderson mixing, which removes the mode).
    ``steady_solver`` says how the steady state was reached; with "anderson",
    ``check_interval`` is the stride, ``steady_change`` the range of the flow rate over the
    last quarter of the run (relative), ``flow_history`` has one entry per stride and
    ``fixed_point_residual`` is the last stride's change of the fluid PDFs relative to the
    first's (NaN when time-stepped).  ``target`` is where the steps ran ("cpu" or "gpu"),
    ``wall_kernel`` what applied the walls ("numba": :mod:`reference.lbm.walls`; "lbmpy").
    """

    permeability: float
    superficial_velocity: float
    max_velocity: float
    body_force_density: float
    viscosity: float
    density: float
    flow_axis: int
    wall: str
    voxel_size: float
    shape: tuple
    lower: tuple
    voxel_porosity: float
    n_boundary_links: int
    n_fallback_links: int
    omega_even: float
    omega_odd: float
    lattice_viscosity: float
    lattice_force: float
    max_lattice_velocity: float
    reynolds_number: float
    mass_drift: float
    steps: int
    check_interval: int
    steady_change: float
    mlups: float
    wall_time_s: float
    memory_estimate_bytes: float
    n_threads: int
    step_alternation: float
    steady_solver: str = "time-stepping"
    fixed_point_residual: float = math.nan
    target: str = "cpu"
    wall_kernel: str = "lbmpy"
    velocity: np.ndarray = field(repr=False, compare=False)
    solid: np.ndarray = field(repr=False, compare=False)
    flow_history: tuple = field(default=(), repr=False, compare=False)

    def write_vtk(self, path):
        """The voxels as hexahedra (quads in 2D) with cell data velocity (m/s, 3
        components) and solid (0/1), via meshio; ParaView opens the .vtu/.vtk."""
        write_voxels_vtk(path, self.lower, self.voxel_size, self.velocity, self.solid)


def write_voxels_vtk(path, lower, dx, velocity, solid):
    """Write a voxel field as an unstructured grid of hexahedra/quads (meshio)."""
    import meshio

    shape = solid.shape
    dim = len(shape)
    axes = [lower[k] + dx * np.arange(n + 1) for k, n in enumerate(shape)]
    grid = np.meshgrid(*axes, indexing="ij")
    points = np.zeros((grid[0].size, 3))
    for k in range(dim):
        points[:, k] = grid[k].ravel()
    node = np.arange(grid[0].size).reshape(tuple(n + 1 for n in shape))
    if dim == 3:
        n0 = node[:-1, :-1, :-1]
        corners = [n0, node[1:, :-1, :-1], node[1:, 1:, :-1], node[:-1, 1:, :-1],
                   node[:-1, :-1, 1:], node[1:, :-1, 1:], node[1:, 1:, 1:], node[:-1, 1:, 1:]]
        cell_type = "hexahedron"
    else:
        corners = [node[:-1, :-1], node[1:, :-1], node[1:, 1:], node[:-1, 1:]]
        cell_type = "quad"
    cells = np.stack([c.ravel() for c in corners], axis=1)
    vel = np.zeros((cells.shape[0], 3))
    vel[:, :dim] = velocity.reshape(-1, dim)
    meshio.write(path, meshio.Mesh(points, [(cell_type, cells)],
                                   cell_data={"velocity": [vel],
                                              "solid": [solid.ravel().astype(np.int8)]}))


@dataclass
class _History:
    steps: list = field(default_factory=list)
    flows: list = field(default_factory=list)


#: Fewest strides an Anderson run takes before it may count as steady
ANDERSON_MIN_STRIDES = 6

#: The last part of an Anderson run, as a fraction of its steps, over which the flow rate
#: must stay within the tolerance.  Measured on eight runs (the seed beds 5.2, 5.8, 6.6, 7.5
#: and 15.1 at 8 voxels per d_p, 15.1 at 12, 16 and 24), each against its own value after
#: the half-run test (Q within 1e-6 over the last half), which was ~1e-8 of its limit by
#: then: stopping on the last quarter took 2/3 of the steps (15.1 at 24: 2625 against
#: 3927) with Q at most 1.3e-7 from that value; the last fifth 4.2e-7 (15.1 at 12), the
#: last three strides 1.1e-5 (15.1 at 16; docs/2026-12-17-lbm.md, "Vector code, walls on
#: two threads, a shorter stopping window").
ANDERSON_WINDOW = 0.25


def _anderson_steady(step, dh, fluid, stencil, flow_axis, force_lu, tolerance, max_steps, memory, stride,
                     progress, shape, weights=None):
    """Run ``step`` to its steady state by Anderson mixing of ``stride`` steps at a time.

    The fixed point sought is that of G = S^stride, S one lattice step, over the fluid
    cells' PDFs (the solid cells' are rewritten by the walls before they are read).
    ``stride`` is odd, so that the period-2 mode of half-way walls (S's eigenvalue -1,
    see ``two_step_fields`` in :func:`solve_lbm`) is one G acts on as -1 and the mixing
    removes, instead of a direction in which G is the identity.

    Steady when the flow rate Q of the images stayed within ``tolerance`` (relative) over
    the last ANDERSON_WINDOW (a quarter) of the run, after at least ANDERSON_MIN_STRIDES
    strides. Not the residual |G(x) - x| of the PDFs: it is dominated by modes that do not
    move Q, and fell slowly at fine lattices (D/d_p = 15.1, 24 voxels per d_p: 1.3e-3 of
    the first after 777 steps, 6.3e-4 after 1050), while on the 8-voxel bed Q was within
    1e-6 of its limit once the residual was 1e-3. Not the change over the last few strides either:
    the mixed Q wanders in slow waves (15.1 at 16 voxels: from -1.1e-5 to +7e-6 of its
    final value over 400 steps), and a wave's crest changes by 1e-8 per stride. Over a
    fixed fraction of the run, as in the time-stepped test's log-time view, a wave must
    have died out (docs/2026-12-17-lbm.md, "Steady state by Anderson mixing").
    ``weights`` (the lattice weights w_i) is for walls that do not conserve mass
    (interpolated bounce-back): the total mass is a mode a step leaves alone (eigenvalue
    1), which the mixing minimising the residual cannot fix, so a wall that leaks a little
    every stride drives the mixing along it (a sphere in a tube, Bouzidi walls, unprojected:
    the mass changed by -7.6e5 times itself).  Each image is therefore projected back to
    the first iterate's mass, g_i -= w_i (M(g) - M_0) / n_fluid in every fluid cell: a
    uniform density shift, which in the incompressible equilibrium (rho_0 = 1) moves no
    velocity, and which interpolated bounce-back maps to itself (its coefficients sum to 1),
    so the mixing seeks the fixed point of the projected map.  The mass the walls changed,
    summed over the strides, is returned relative to the fluid's (the result's ``mass_drift``).
    Returns (steps, loop seconds, stride, the relative range of Q over the window,
    history, the last residual relative to the first stride's, that mass change).
    """
    # The state is (19, fluid cells), each row gathered from its direction's block of the
    # PDF array with flat indices: lbmpy stores the PDFs as structure of arrays (fzyx: x
    # fastest, each direction a block; with a vector target the x lines are padded for
    # alignment), so a boolean mask over the cells, which gathers a cell's 19 values from
    # 19 blocks at once, cost 0.9 s to read and 2.7 s to write back per stride on the 15.1
    # bed at 24 voxels per d_p, against 0.5 s and 0.2 s this way (and ~5 s of lattice
    # steps per stride).  The array is fetched per stride: a step swaps the source and
    # temporary arrays behind the name.
    def planes():
        array = dh.cpu_arrays[step.pdf_array_name]
        item, strides, extent = array.itemsize, array.strides, array.shape
        if not (strides[0] == item and all(strides[k + 1] >= extent[k] * strides[k] for k in range(dim))):
            raise RuntimeError(f"lbmpy's PDF array (shape {extent}, strides {strides}) is not in the fzyx "
                               f"layout the mixing reads")
        # (only the cells' own places are read and written through it)
        return np.lib.stride_tricks.as_strided(array, shape=(extent[-1], strides[-1] // item),
                                               strides=(strides[-1], item))

    dim = len(shape)
    ghosts = dh.ghost_layers_of_field(step.pdf_array_name)
    first_array = dh.cpu_arrays[step.pdf_array_name]
    strides = np.array(first_array.strides[:-1]) // first_array.itemsize
    where = np.nonzero(fluid)
    cells = np.sort(sum((where[k] + ghosts) * strides[k] for k in range(dim)))
    n_fluid = cells.size

    def pdfs():
        return np.take(planes(), cells, axis=1)

    axis_velocities = stencil[:, flow_axis]
    x = pdfs().ravel()
    mass_zero, leaked = float(x.sum()), 0.0
    shift = None if weights is None else np.asarray(weights, dtype=float)[:, None] / n_fluid
    # the hydrodynamic moments (density, momentum) of the residual, which the mixing minimises
    moments = np.column_stack([np.ones(len(stencil)), stencil])
    mixing = AndersonMixing(x.size, memory, residual_size=n_fluid * moments.shape[1], image_dtype=ANDERSON_IMAGE_DTYPE)
    history = _History()
    bar = _progress_bar(progress, shape)
    steps, loop_time, first = 0, 0.0, None
    try:
        while True:
            t0 = time.perf_counter()
            step.run(stride)
            loop_time += time.perf_counter() - t0
            steps += stride
            g = pdfs().ravel()
            if not np.all(np.isfinite(g)):
                raise LBMUnstable(f"non-finite PDFs after {steps} steps")
            if shift is not None:
                # (zero-centred or not, a cell's mass is the sum of its PDFs up to a constant);
                # in place: g is this stride's own gather, and a copy of it is 0.3 GB on the
                # 15.1 bed at 24 voxels per d_p
                leak = float(g.sum()) - mass_zero
                g.reshape(-1, n_fluid)[...] -= leak * shift
                leaked += leak / n_fluid
            flow = float((axis_velocities @ g.reshape(-1, n_fluid)).sum()) - 0.5 * force_lu[flow_axis] * n_fluid
            history.steps.append(steps)
            history.flows.append(flow)
            late = np.asarray(history.flows)[np.asarray(history.steps) >= (1.0 - ANDERSON_WINDOW) * steps]
            spread = float(np.ptp(late) / abs(flow)) if flow else math.inf
            # one stride's change of the PDFs, formed once for its norm and its moments
            change = g - x
            residual = float(np.linalg.norm(change))
            first = residual if first is None else first
            relative = residual / first if first > 0 else 0.0
            if bar is not None:
                bar.update(stride)
                bar.set_postfix(flow_range=f"{spread:.1e}", residual=f"{relative:.1e}", refresh=False)
            if len(history.flows) >= ANDERSON_MIN_STRIDES and spread < tolerance:
                return steps, loop_time, stride, spread, history, relative, leaked
            if steps >= max_steps:
                raise LBMNotSteady(f"Anderson: flow rate still moving by {spread:.2e} over the last quarter of the run "
                                   f"after {steps} steps (tolerance {tolerance:g}); raise max_steps")
            x = mixing.next(x, g, (moments.T @ change.reshape(-1, n_fluid)).ravel())
            planes()[:, cells] = x.reshape(-1, n_fluid)
    finally:
        if bar is not None:
            bar.close()


def _progress_bar(enabled, shape):
    if not enabled:
        return None
    from tqdm.auto import tqdm

    return tqdm(total=None, unit="step", desc=f"lbm {'x'.join(map(str, shape))}", mininterval=2.0)


def _box_cells(size, voxel_size):
    shape = []
    for length in size:
        n = round(length / voxel_size)
        if n < 1 or abs(n * voxel_size - length) > 1e-6 * voxel_size:
            raise ValueError(f"box length {length} m is not a whole number of voxels "
                             f"of {voxel_size} m")
        shape.append(int(n))
    return tuple(shape)


def solve_lbm(solids, lower, size, voxel_size, *, viscosity=1e-3, density=1e3,
              body_force_density=1.0, flow_axis=0, wall=DEFAULT_WALL, omega_even=1.0,
              target_velocity=0.02, max_reynolds=0.05, tolerance=1e-6, check_interval=None,
              max_steps=200_000, n_threads=1, max_memory_bytes=DEFAULT_MAX_MEMORY,
              max_mass_drift=1e-3, permeability_guess=None, fixed_loop_sizes=True,
              progress=False, lattice_force=None, steady_solver="time-stepping",
              anderson_memory=8, anderson_stride=None, target="cpu", wall_kernel="numba"):
    """Steady Stokes flow through a periodic box of solids, and its permeability.

    Parameters
    ----------
    solids : Solids
        Spheres (discs in 2D), tube wall, plane walls (:mod:`reference.lbm.geometry`), m.
    lower, size : sequence of float
        Lower corner and edge lengths of the periodic box, m (2 or 3 axes); each
        length a whole number of voxels.
    voxel_size : float
        Lattice spacing dx, m.
    viscosity, density : float
        mu (Pa s) and rho (kg/m^3); only mu enters the Stokes result, rho only the
        time step dt = nu_lu dx^2 rho / mu.
    body_force_density : float
        f along ``flow_axis`` (0, 1 or 2), N/m^3 (> 0).
    wall : {"bouzidi", "quadratic", "bounce-back"}
        No-slip treatment: linear interpolated bounce-back (lbmpy
        ``NoSlipLinearBouzidi``), quadratic interpolated bounce-back (lbmpy
        ``QuadraticBounceBack``), both with q from exact geometry, or half-way
        bounce-back (lbmpy ``NoSlip``, a staircase wall).  Measured on the sphere
        array c = pi/48 (K = 2.8419) at omega = 1, d = 8 / 12 / 16 / 24 voxels per
        diameter: Bouzidi -1.72 / -1.12 / -0.53 / -0.32 % (monotone, order ~1.7-1.8),
        bounce-back +4.08 / +2.19 / +3.03 / +1.07 % (not monotone), hence the
        default; quadratic (omega = 0.8) -3.89 / -2.10 / -1.15 %.  Bouzidi's K
        depends on omega (-1.3 % from omega = 1 to 0.7 at d = 8); bounce-back's does
        not (1e-8).  Details: ``docs/2026-12-17-lbm.md``.  With Bouzidi, links with
        q < 1/2 whose second fluid node is solid (gaps one cell wide) fall back to
        half-way bounce-back (``LBMResult.n_fallback_links``).
    omega_even : float
        Even (viscous) TRT relaxation rate in (0, 2); nu_lu = (1/w - 1/2)/3; the odd
        rate follows from Lambda = 3/16 (:func:`magic_odd_rate`).
    target_velocity : float
        Max lattice speed aimed at when choosing the lattice force (from
        ``permeability_guess``, or k ~ eps l^2 / 32 with l the voxel hydraulic
        diameter D_h, at most the box width across the flow).  The run raises :class:`LBMUnstable` above 0.1.
    max_reynolds : float
        Cap on the lattice Reynolds number u_max l / nu_lu aimed at (l as above), so
        that the flow is creeping (default 0.05: the inertial change of the drag,
        O(Re^2) in a symmetric array, is then ~1e-5 or less).  The result reports
        ``reynolds_number`` = max speed x l / nu.
    tolerance : float
        Relative change of the flow rate still to come that is allowed: the change over
        the last half of the run, summed as a geometric series over doublings of the
        run's length, once the flow rate has moved monotonically over its last three
        quarters (:class:`~reference.lbm.steady.SteadyStateMonitor`, which explains why:
        a bed's approach is a power-law-like tail, not one exponential).
    check_interval : int or None
        First number of steps between checks; default half the Darcy time
        k / (nu eps) of the permeability guess (at least 20 steps); later checks are
        steps / 32 apart when that is larger.  It sets the cost of checking, not the
        accuracy; the result's ``check_interval`` is the last one.
    max_steps : int
        Cap; :class:`LBMNotSteady` when reached before steady state.
    n_threads : int
        OpenMP threads of the stream-collide and walls' kernels (pystencils
        ``CreateKernelConfig.cpu.openmp``; :func:`reference.lbm.kernels.set_boundary`), and numba threads of
        the walls in numba (``wall_kernel``, at most NUMBA_NUM_THREADS); default 1, so that
        runs in parallel workers do not oversubscribe the cores (the harness passes the
        run's numba threads).  With the vector code two threads ran the 15.1 bed's box
        at 24 voxels per d_p at 44.5 MLUPS against 26.3 on one (``benchmarks/lbm.py
        --bed 15.1 24``); the PDFs do not depend on it.
    max_memory_bytes : float
        Refuse (ValueError) boxes whose :func:`memory_estimate` exceeds this
        (default 16e9 bytes): the lattice before it is voxelised, and with
        ``steady_solver="anderson"`` the lattice and the mixing's history once the
        fluid cells are known; raise it to run larger boxes.
    max_mass_drift : float
        Raise :class:`LBMUnstable` if |total fluid mass change| / mass exceeds it.
    permeability_guess : float or None
        m^2, only used to pick the lattice force and the check interval.
    fixed_loop_sizes : bool
        Compile the kernel for this box shape (default; ~1.6x faster here, a new C++
        compile of ~10 s per shape, cached on disk by pystencils), or once per process
        for any shape.
    progress : bool
        Show a bar on stderr (tqdm): steps, MLUPS and the estimated change still to come.
    steady_solver : {"time-stepping", "anderson"}
        How the steady state is reached.  "time-stepping": run and watch the flow rate
        (``tolerance`` as above).  "anderson": Anderson mixing (:class:`~reference.lbm.
        steady.AndersonMixing`) of ``anderson_stride`` steps at a time, with
        ``anderson_memory`` earlier strides mixed in, the residual measured on the
        density and momentum of the cells; steady when the flow rate stayed within
        ``tolerance`` over the last quarter of the run (``ANDERSON_WINDOW``).  With
        interpolated walls, which leak mass a little every step, each stride's image is
        projected back to the initial mass (a uniform density shift, which moves no
        velocity; :func:`_anderson_steady`), and ``mass_drift`` is the mass the walls
        changed over the strides.  Measured on the seed beds against time stepping:
        ``docs/2026-12-17-lbm.md``, "Steady state by Anderson mixing" (half-way walls) and
        "Anderson mixing for Bouzidi walls" (the same k to 2e-6, 3.8-10 times fewer steps).
        It also removes the period-2 mode (the result's ``step_alternation`` ~1e-8),
        whose mean the time-stepped result reads.
    anderson_memory : int
        Earlier strides mixed in (>= 1); each costs two copies of the fluid PDFs.
    anderson_stride : int or None
        Odd number of steps per mixing; default the first ``check_interval`` made odd.
    lattice_force : float or None
        The lattice body force g_lu itself, instead of the one chosen from
        ``target_velocity`` and ``max_reynolds``: for runs away from the creeping limit
        (the lattice equilibrium keeps the u^2 terms, so this is Navier-Stokes flow at
        the result's ``reynolds_number``, and ``permeability`` the apparent one,
        nu U / g); the Mach check still applies.
    target : {"cpu", "gpu"}
        Where the lattice steps run.  "gpu": lbmpy's GPU target (cupy arrays, kernels
        compiled by NVRTC; :func:`check_gpu_available` says what is missing), the PDFs
        brought to the host after every run of steps, where the checks and the Anderson
        mixing read and write them, and sent back before the next.  The lattice's PDFs
        (two arrays of 19 per cell) must fit in the device's free memory.  Not yet run
        on a GPU by this project: ``benchmarks/lbm_gpu.py`` compares it with the CPU.
    wall_kernel : {"numba", "lbmpy"}
        What applies Bouzidi and half-way walls on the CPU: the same links and rule as
        lbmpy's kernel as one gather-scatter over flat offsets (:mod:`reference.lbm.walls`,
        the default; the quadratic walls and the GPU keep lbmpy's), or lbmpy's kernel.  On
        the D/d_p = 5.2 bed at 24 voxels per d_p (Bouzidi, one thread) the walls took
        17.5 ms of a 42 ms step with lbmpy's kernel (docs/2026-12-17-lbm.md, "The walls'
        kernel in numba").  The PDFs agree to round-off.

    Returns
    -------
    LBMResult

    Raises
    ------
    LBMUnavailable, LBMNotSteady, LBMUnstable, ValueError
    """
    start = time.perf_counter()
    dim = len(size)
    if dim not in (2, 3) or len(lower) != dim:
        raise ValueError("lower and size must both have 2 or 3 entries")
    if wall not in WALLS:
        raise ValueError(f"wall must be one of {WALLS}, got {wall!r}")
    if target not in TARGETS:
        raise ValueError(f"target must be one of {TARGETS}, got {target!r}")
    if wall_kernel not in WALL_KERNELS:
        raise ValueError(f"wall_kernel must be one of {WALL_KERNELS}, got {wall_kernel!r}")
    if steady_solver not in STEADY_SOLVERS:
        raise ValueError(f"steady_solver must be one of {STEADY_SOLVERS}, got {steady_solver!r}")
    if steady_solver == "anderson" and not (isinstance(anderson_memory, int) and anderson_memory >= 1):
        raise ValueError(f"anderson_memory must be a whole number >= 1, got {anderson_memory!r}")
    if anderson_stride is not None and not (isinstance(anderson_stride, int) and anderson_stride >= 1
                                            and anderson_stride % 2 == 1):
        raise ValueError(f"anderson_stride must be an odd whole number of steps >= 1, got {anderson_stride!r}")
    if not 0 <= flow_axis < dim:
        raise ValueError(f"flow_axis must be in 0..{dim - 1}, got {flow_axis}")
    if wall == "quadratic" and abs(omega_even - 1.0) < 0.05:
        # lbmpy's QuadraticBounceBack recovers the pre-collision PDF by inverting a
        # BGK collision, dividing by 1 - omega: singular at omega = 1
        raise ValueError("wall='quadratic' needs omega_even away from 1 (|omega - 1| >= 0.05)")
    if not (viscosity > 0 and density > 0 and body_force_density > 0 and voxel_size > 0):
        raise ValueError("viscosity, density, body_force_density and voxel_size must be > 0")
    shape = _box_cells(size, voxel_size)
    estimate = memory_estimate(shape)
    if estimate > max_memory_bytes:
        raise ValueError(
            f"the lattice of {shape} cells needs about {estimate / 1e9:.4g} GB "
            f"({bytes_per_cell(dim)} bytes per cell), more than max_memory_bytes = "
            f"{max_memory_bytes / 1e9:.4g} GB; pass a larger max_memory_bytes= to run it anyway")
    check_available()
    if target == "gpu":
        device_free = check_gpu_available()
        # the device holds the source and temporary PDF arrays (the host keeps one copy)
        device_bytes = 2 * 8 * _velocities(dim) * math.prod(n + 2 for n in shape)
        if device_bytes > device_free:
            raise ValueError(f"the lattice of {shape} cells needs about {device_bytes / 1e9:.4g} GB on the GPU, "
                             f"more than its free {device_free / 1e9:.4g} GB")

    geometry = voxelise(solids, lower, voxel_size, shape)
    inner_solid = geometry.inner_solid.copy()
    fluid = ~inner_solid
    n_fluid = int(np.count_nonzero(fluid))
    if n_fluid == 0:
        raise ValueError("the box holds no fluid cell")
    if steady_solver == "anderson":
        # the mixing's history scales with the fluid cells, known only now
        estimate = memory_estimate(shape, n_fluid, anderson_memory)
        if estimate > max_memory_bytes:
            raise ValueError(
                f"the lattice of {shape} cells and the Anderson history of its {n_fluid} fluid cells "
                f"(anderson_memory = {anderson_memory}) need about {estimate / 1e9:.4g} GB, more than "
                f"max_memory_bytes = {max_memory_bytes / 1e9:.4g} GB; pass a larger max_memory_bytes= "
                f"or a smaller anderson_memory= to run it anyway")
    porosity = n_fluid / fluid.size

    omega_odd = magic_odd_rate(omega_even)
    nu_lu = lattice_viscosity(omega_even)
    d_h = hydraulic_diameter(inner_solid)
    across = max(n for k, n in enumerate(shape) if k != flow_axis)
    length = min(d_h, across)
    if permeability_guess is not None:
        k_guess = permeability_guess / voxel_size**2
    else:
        k_guess = porosity * length**2 / 32.0
    # creeping flow needs a small Reynolds number as well as a small Mach number:
    # the equilibrium keeps the u^2 (inertial) terms, which at u_max l / nu ~ 1 moved
    # the sphere array's K by 0.2-0.4 % here
    u_aim = min(target_velocity, max_reynolds * nu_lu / length)
    # the peak speed is a few times the mean interstitial speed k g / (nu eps)
    g_lu = u_aim * nu_lu * porosity / (3.0 * k_guess)
    if lattice_force is not None:
        if not lattice_force > 0:
            raise ValueError(f"lattice_force must be > 0, got {lattice_force}")
        g_lu = float(lattice_force)
    if check_interval is None:
        # the mean flow relaxes on t ~ k / (nu eps) (the Darcy time; ~ H^2 / (12 nu)
        # for a channel, close to its slowest viscous mode H^2 / (pi^2 nu))
        check_interval = max(20, int(math.ceil(0.5 * k_guess / (nu_lu * porosity))))

    kernel_params = {"omega_even": omega_even, "omega_odd": omega_odd}
    for k in range(dim):
        kernel_params[f"force_{k}"] = g_lu if k == flow_axis else 0.0
    step, omega_symbol = make_step(shape, n_threads, kernel_params, fixed_loop_sizes,
                                    periodicity=periodic_axes(inner_solid), target=target)

    from lbmpy.boundaries import NoSlip, NoSlipLinearBouzidi, QuadraticBounceBack

    n_fallback = [0]

    def init_q(boundary_data):
        index = boundary_data.index_array
        cells = np.stack([index[a] for a in "xyz"[:dim]], axis=1)
        lattice = np.array(step.method.stencil)
        q = link_wall_distances(geometry, cells, index["dir"], lattice)
        if wall == "bouzidi":
            # for q < 1/2 the linear scheme interpolates with the node behind the fluid
            # cell (x_f - c); in a gap one cell wide that node is solid and its PDFs are
            # not fluid (a packed bed gained 10 % of its mass that way): fall back to
            # half-way bounce-back (q = 1/2) on those links
            behind = cells - lattice[index["dir"]]
            blind = (q < 0.5) & geometry.solid[tuple(behind.T)]
            q[blind] = 0.5
            n_fallback[0] += int(np.count_nonzero(blind))
        index["q"] = q

    if wall == "bouzidi":
        boundary = NoSlipLinearBouzidi(init_wall_distance=init_q)
    elif wall == "quadratic":
        # its BGK reconstruction of the pre-collision PDF uses the viscous rate
        boundary = QuadraticBounceBack(omega_symbol, init_wall_distance=init_q)
    else:
        boundary = NoSlip()
    ghosted_solid = geometry.solid

    def mask(*coordinates):
        if coordinates[0].shape != ghosted_solid.shape:
            raise RuntimeError(f"lbmpy passed a {coordinates[0].shape} block, expected "
                               f"{ghosted_solid.shape}")
        return ghosted_solid

    set_boundary(step, boundary, mask, n_threads if target == "cpu" else 1)
    if target == "cpu" and wall_kernel == "numba" and wall != "quadratic":
        from .walls import use_flat_walls

        use_flat_walls(step, n_threads)
    else:
        wall_kernel = "lbmpy"
    dh = step.data_handling

    stencil = np.array(step.method.stencil, dtype=float)
    force_lu = np.array([kernel_params[f"force_{k}"] for k in range(dim)])

    background = 1.0 if step.method.conserved_quantity_computation.zero_centered_pdfs else 0.0

    def fields():
        # Moments from the PDFs themselves rather than lbmpy's velocity getter: between
        # time steps the source field holds post-collision PDFs, whose momentum is the
        # pre-collision one plus the whole Guo force F, so the physical velocity
        # (momentum + F/2, incompressible: rho_0 = 1) is the post-collision momentum
        # minus F/2.  The getter adds +F/2 to it, which was measured here as a uniform
        # offset of exactly F in plane Poiseuille flow.
        pdfs = np.asarray(dh.gather_array(step.pdf_array_name, ghost_layers=False))
        # Solid cells hold no fluid: the walls' kernel writes only the links fluid cells
        # read, and the cells beside a non-periodic box face keep whatever the temporary
        # PDF array was allocated with (once "invalid value encountered in matmul").
        # So the moments are formed over the fluid cells only, and are 0 in the solid.
        in_fluid = pdfs[fluid]
        u, rho = np.zeros(shape + (dim,)), np.zeros(shape)
        rho[fluid] = in_fluid.sum(axis=-1) + background  # zero-centred PDFs store f - w
        u[fluid] = in_fluid @ stencil - 0.5 * force_lu
        return u, rho

    def two_step_fields():
        # The mean of two successive steps.  A packed tube with half-way walls carries a
        # period-2 mode that does not decay: the flow rate alternates between two steady
        # values, 0.19 % apart at D/d_p = 5.2, 8 voxels per d_p, omega 1.5 (0.58 % at
        # omega 1, 1.1 % at 0.7), carried by the fluid cells of one-cell gaps (solid on both
        # sides along an axis): 16 % of the fluid cells, 99.8 % of the net alternation.
        # Their mean is the same at omega 0.7-1.6 to 3e-6, where the value after an even
        # number of steps moved by 0.5 %: this was the beds' omega dependence
        # (docs/2026-12-17-lbm.md, "A period-2 mode").  The arrays and channels show none.
        u_now, rho_now = fields()
        t0 = time.perf_counter()
        step.run(1)
        elapsed = time.perf_counter() - t0
        u_next, rho_next = fields()
        q_now, q_next = float(u_now[..., flow_axis][fluid].sum()), float(u_next[..., flow_axis][fluid].sum())
        alternation = 2.0 * (q_next - q_now) / (q_next + q_now) if q_next + q_now else 0.0
        return 0.5 * (u_now + u_next), 0.5 * (rho_now + rho_next), elapsed, 0.5 * (q_now + q_next), alternation

    if steady_solver == "anderson":
        # interpolated walls leak mass, which the mixing projects back (_anderson_steady)
        weights = None if wall == "bounce-back" else np.array(step.method.weights, dtype=float)
        steps, loop_time, interval, change, monitor, fixed_point_residual, leaked = _anderson_steady(
            step, dh, fluid, stencil, flow_axis, force_lu, tolerance, max_steps, anderson_memory,
            anderson_stride or (2 * (check_interval // 2) + 1), progress, shape, weights)
        u, rho, elapsed, flow, alternation = two_step_fields()
        loop_time += elapsed
        speed_max = float(np.sqrt((u[fluid]**2).sum(axis=1)).max())
        if speed_max > 0.1:
            raise LBMUnstable(f"max lattice speed {speed_max:.3g} > 0.1 after {steps} steps (Mach limit)")
    else:
        fixed_point_residual, leaked = math.nan, 0.0
        monitor = SteadyStateMonitor(tolerance=tolerance, interval=max(2, check_interval))
        steps = 0
        loop_time = 0.0
        interval = monitor.interval
        bar = _progress_bar(progress, shape)
        try:
            while True:
                t0 = time.perf_counter()
                step.run(interval - 1)
                loop_time += time.perf_counter() - t0
                steps += interval
                u, rho, elapsed, flow, alternation = two_step_fields()
                loop_time += elapsed
                if not math.isfinite(flow):
                    raise LBMUnstable(f"non-finite velocity after {steps} steps")
                speed_max = float(np.sqrt((u[fluid]**2).sum(axis=1)).max())
                if speed_max > 0.1:
                    raise LBMUnstable(f"max lattice speed {speed_max:.3g} > 0.1 after {steps} steps "
                                      f"(Mach limit); lower target_velocity or give a smaller "
                                      f"permeability_guess")
                decision = monitor.add(steps, flow)
                change = decision.change
                if bar is not None:
                    bar.update(interval)
                    bar.set_postfix(mlups=f"{fluid.size * steps / loop_time / 1e6:.3g}",
                                    still_to_come="?" if decision.remaining is None else f"{decision.remaining:.1e}",
                                    refresh=False)
                if decision.steady:
                    break
                if steps >= max_steps:
                    raise LBMNotSteady(
                        f"flow rate still changing by {change:.2e} per {interval} steps after "
                        f"{steps} steps (tolerance {tolerance:g}); raise max_steps")
                interval = decision.interval
        finally:
            if bar is not None:
                bar.close()


    mass_drift = leaked + float(rho[fluid].sum() / n_fluid - 1.0)
    if abs(mass_drift) > max_mass_drift:
        raise LBMUnstable(f"total fluid mass changed by {mass_drift:.2e} (relative), "
                          f"more than max_mass_drift = {max_mass_drift:g}; interpolated walls "
                          f"do not conserve mass exactly, least so in narrow gaps: compare "
                          f"with wall='bounce-back' (exact) before raising max_mass_drift")
    u = np.where(fluid[..., None], u, 0.0)
    superficial_lu = float(u[..., flow_axis].sum()) / fluid.size
    k_lu = nu_lu * superficial_lu / g_lu
    permeability = k_lu * voxel_size**2
    # u_SI / u_lu: the same Stokes flow at f / mu instead of g_lu / nu_lu, dx^2 per dx
    scale = voxel_size**2 * (body_force_density / viscosity) * nu_lu / g_lu
    return LBMResult(
        permeability=permeability,
        superficial_velocity=permeability * body_force_density / viscosity,
        max_velocity=speed_max * scale, body_force_density=float(body_force_density),
        viscosity=float(viscosity), density=float(density), flow_axis=int(flow_axis),
        wall=wall, voxel_size=float(voxel_size), shape=shape,
        lower=tuple(float(v) for v in lower), voxel_porosity=porosity,
        n_boundary_links=count_boundary_links(geometry.solid, np.array(step.method.stencil)),
        n_fallback_links=n_fallback[0], omega_even=float(omega_even),
        omega_odd=float(omega_odd), lattice_viscosity=nu_lu, lattice_force=g_lu,
        max_lattice_velocity=speed_max, reynolds_number=speed_max * length / nu_lu,
        mass_drift=mass_drift, steps=steps,
        check_interval=int(interval), steady_change=change,
        mlups=fluid.size * steps / loop_time / 1e6,
        wall_time_s=time.perf_counter() - start, memory_estimate_bytes=estimate,
        n_threads=int(n_threads), step_alternation=alternation, steady_solver=steady_solver, target=target,
        wall_kernel=wall_kernel,
        fixed_point_residual=fixed_point_residual, velocity=u * scale, solid=inner_solid,
        flow_history=tuple(zip(monitor.steps, monitor.flows)))


__all__ = ["LBMResult", "LBMUnavailable", "LBMNotSteady", "LBMUnstable", "Solids",
           "solve_lbm", "memory_estimate", "bytes_per_cell", "anderson_bytes_per_fluid_cell", "check_available",
           "magic_odd_rate", "lattice_viscosity", "MAGIC", "WALLS", "WALL_KERNELS", "DEFAULT_WALL", "STEADY_SOLVERS",
           "TARGETS", "check_gpu_available"]
