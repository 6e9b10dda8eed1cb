"""The ``lbm`` backend: each case on the lattice-Boltzmann solver of ``reference.lbm`` (lbmpy).

Resolution: voxels across the case's length scale: per sphere or cylinder diameter for
the arrays, per particle diameter d_p for a bed, across the channel height, the duct's
smaller side or the pipe diameter. Stokes flow is linear in the driving, so every case
is solved at a unit body force density and scaled to the case's velocity, as the FEM
does (K and F/(mu U) do not depend on Re). The plane channel is steady only.

Walls: interpolated bounce-back (Bouzidi) for the arrays, channels and beds, where it
converges monotonically (the centred sphere at c = pi/48: K -1.72 / -1.12 / -0.53 / -0.32 %
at 8 / 12 / 16 / 24 voxels per diameter, against +4.1 / +2.2 / +3.0 / +1.1 % with
half-way bounce-back; an array's drag is the mean over ARRAY_LATTICE_POSITIONS places of
the solid on the lattice, because one place scatters). A bed is the packing the FEM meshes
(:func:`validation.beds.geometry.case_packing`), spheres not shrunk, with BED_WALL walls at
omega_even = 1 (:data:`reference.lbm.cases.PACKED_TUBE_INTERPOLATED_WALL_OMEGA`), steadied by
Anderson mixing. A random array is the packing of
:func:`validation.beds.periodic.case_periodic_packing`.
"""

from __future__ import annotations

import math
import os
import time
from typing import Any

import numpy as np

from validation.adapters.availability import missing_modules
from validation.adapters.fields import save_fields
from validation.adapters.progress import show_progress
from validation.adapters.resources import check_memory, memory_limit_bytes
from validation.beds.correlations import bed_correlations
from validation.beds.geometry import case_packing
from validation.beds.packing import radial_porosity_profile
from validation.beds.periodic import case_periodic_packing
from validation.beds.porosity import mean_porosity_foumeny
from validation.beds.profiles import radial_bins
from validation.cases import (
    Case,
    CylinderArray,
    PackedBed,
    Pipe,
    PlanePoiseuille,
    RandomArray,
    RectangularDuct,
    SphereArray,
)
from validation.resolution import Resolution, Runner, itself

__all__ = ["LBMBackend", "RUNNERS", "estimate_memory_bytes"]

#: Bytes per lattice cell of a D3Q19 double-precision run with two PDF grids and its fields
#: (reference.lbm.solver.bytes_per_cell(3)), used before lbmpy is imported.
BYTES_PER_CELL_3D = 417.0
#: Bytes per fluid cell of the Anderson mixing that steadies a packed bed, sixteen strides of
#: history (reference.lbm.solver.anderson_bytes_per_fluid_cell(3, 16), the memory
#: reference.lbm.cases.PACKED_TUBE_ANDERSON_MEMORY), used before lbmpy is imported.
ANDERSON_BYTES_PER_FLUID_CELL_3D = 2552.0


def _lbm():
    # lazily, so that the harness and the CLI work without lbmpy (validation.backends)
    import reference.lbm

    return reference.lbm


def _threads() -> int:
    """OpenMP threads of the lattice kernel: the numba threads this run was given, so that the
    LBM shares the cores as the SPH does (a campaign gives each of its parallel runs one,
    ``python -m validation run`` one run all of them).  With the kernel's vector code two
    threads run the 15.1 bed's box at 24 voxels per d_p 1.7 x faster than one
    (reference.lbm.kernels.kernel_config); the PDFs are the same to the bit
    (tests/test_lbm_kernel.py), so the thread count is recorded (lbm_threads) but is not
    part of what a result depends on."""
    import numba

    return int(numba.get_num_threads())


#: the environment variable that puts the lattice steps on a GPU (reference.lbm.solve_lbm, target)
TARGET_VARIABLE = "MPBED_LBM_TARGET"


def _target() -> str:
    """Where the lattice steps run: ``MPBED_LBM_TARGET`` = cpu (default) or gpu (lbmpy's CUDA
    target, cupy and a CUDA device needed; reference.lbm.solver.check_gpu_available).  Not
    part of the cache key, as the thread count is not: the GPU runs the same kernel
    arithmetic, and its result differs from the CPU's by rounding, inside the steady-state
    tolerance (benchmarks/lbm_gpu.py compares the two); the record keeps ``lbm_target``."""
    from reference.lbm import TARGETS

    target = os.environ.get(TARGET_VARIABLE, "cpu").strip().lower() or "cpu"
    if target not in TARGETS:
        raise ValueError(f"{TARGET_VARIABLE} must be one of {', '.join(TARGETS)}, got {target!r}")
    return target


def _execution() -> dict[str, Any]:
    """How the lattice runs (threads, device), never what it computes."""
    return {"n_threads": _threads(), "target": _target()}


def _solver_record(result: Any) -> dict[str, Any]:
    return {"iterations": int(result.steps), "steps": int(result.steps), "mlups": float(result.mlups),
            "voxel_porosity": float(result.voxel_porosity), "max_lattice_velocity": float(result.max_lattice_velocity),
            "lattice_reynolds_number": float(result.reynolds_number), "mass_drift": float(result.mass_drift),
            "steady_change": float(result.steady_change), "lbm_wall": str(result.wall),
            "lbm_omega_even": float(result.omega_even), "lbm_step_alternation": float(result.step_alternation),
            "lbm_steady_solver": str(result.steady_solver), "lbm_threads": int(result.n_threads),
            "lbm_target": str(result.target), "lbm_wall_kernel": str(result.wall_kernel),
            "n_cells": int(math.prod(result.shape))}


#: Places of the solid on the lattice an array's drag is averaged over
#: (:func:`reference.lbm.cases.lattice_offsets`). One sphere's drag scatters with its
#: place on the lattice by more than its smooth discretisation error (c = 0.125: 0.3 % at
#: 16 voxels per d, between places; the centred sphere's K moves by up to 0.8 % from one
#: voxel count to the next), which is why the arrays' three-level studies gave no usable
#: order; the mean over 4 places converges smoothly, at second order
#: (docs/2026-12-17-lbm.md, "Lattice positions"). Four: the standard error of the mean at
#: 16 voxels per d is then 0.1 % (c = pi/48 and 0.125), below the errors the claims read.
ARRAY_LATTICE_POSITIONS = 4


def _array_record(result: Any, quantity: str) -> dict[str, Any]:
    solver = _solver_record(result.lbm)  # of the last position: its steps, its lattice
    return {quantity: float(result.drag), f"{quantity}_standard_error": float(result.drag_standard_error),
            f"{quantity}_positions": [float(d) for d in result.drag_positions],
            "lattice_positions": len(result.drag_positions), "permeability": float(result.permeability),
            # the lattice's own d / dx (a whole number of cells per side): the record's
            # voxels_per_diameter is the resolution asked for (validation.resolution)
            "lattice_voxels_per_diameter": float(result.voxels_per_diameter), **solver}


def _sphere_array(case: SphereArray, resolution: float) -> dict[str, Any]:
    result = _lbm().lbm_sphere_array(case.solid_fraction, resolution, viscosity=case.viscosity,
                                     cell_length=case.cell_length, positions=ARRAY_LATTICE_POSITIONS,
                                     progress=show_progress(), **_execution())
    save_fields(result.lbm, "lbm-sphere-array")
    scale = case.superficial_velocity / result.superficial_velocity
    return {**_array_record(result, "K"), "superficial_velocity": case.superficial_velocity,
            "pressure_gradient": float(result.lbm.body_force_density * scale),
            # C_d = 24 K / Re, as for the FEM (validation.references.drag_coefficient_from_K)
            "drag_coefficient": 24.0 * float(result.drag) / case.re}


def _cylinder_array(case: CylinderArray, resolution: float) -> dict[str, Any]:
    result = _lbm().lbm_cylinder_array(case.solid_fraction, resolution, viscosity=case.viscosity,
                                       cell_length=case.cell_length, positions=ARRAY_LATTICE_POSITIONS,
                                       progress=show_progress(), **_execution())
    save_fields(result.lbm, "lbm-cylinder-array")
    scale = case.superficial_velocity / result.superficial_velocity
    return {**_array_record(result, "F_over_mu_U"), "superficial_velocity": case.superficial_velocity,
            "pressure_gradient": float(result.lbm.body_force_density * scale)}


def _channel_record(result: Any, name: str) -> dict[str, Any]:
    save_fields(result.lbm, name)
    return {"flow_rate": float(result.flow_rate), "max_velocity": float(result.max_velocity),
            "flow_rate_error": float(result.flow_rate_error),
            "velocity_error": abs(float(result.max_velocity) / float(result.max_velocity_exact) - 1.0),
            "voxels_across": float(result.voxels_across), **_solver_record(result.lbm)}


def _plane_poiseuille(case: PlanePoiseuille, resolution: float) -> dict[str, Any]:
    case.require_steady("lbm")
    result = _lbm().lbm_plane_channel(case.channel_height, int(round(resolution)), viscosity=case.viscosity,
                                      body_force_density=case.density * case.body_force, progress=show_progress(),
                                      **_execution())
    return _channel_record(result, "lbm-plane-poiseuille")


def _duct(case: RectangularDuct, resolution: float) -> dict[str, Any]:
    result = _lbm().lbm_duct(case.width / 2.0, case.height / 2.0, int(round(resolution)), viscosity=case.viscosity,
                             body_force_density=case.pressure_gradient, progress=show_progress(), **_execution())
    return _channel_record(result, "lbm-duct")


def _pipe(case: Pipe, resolution: float) -> dict[str, Any]:
    result = _lbm().lbm_pipe(case.diameter / 2.0, int(round(resolution)), viscosity=case.viscosity,
                             body_force_density=case.pressure_gradient, progress=show_progress(), **_execution())
    return _channel_record(result, "lbm-pipe")


#: The wall rule of packed beds, chosen by measurement (docs/2026-12-17-lbm.md, "Bouzidi walls
#: on the beds", "Anderson mixing for Bouzidi walls"). On the D/dp = 5.2 case packing, half-way
#: bounce-back gave k 2.147 / 1.978 / 1.892 / 1.864 / 1.858 / 1.879e-12 m^2 at 8 / 12 / 16 / 24 /
#: 32 / 48 voxels per d_p: a series that turns, so that its finest runs lie 3-4 % below the
#: limit and a least-squares band over 8-24 cannot tell. Bouzidi at omega = 1 gave 2.619 /
#: 2.266 / 2.113 / 2.013 / 1.982 / 1.959e-12, monotone at order 2.0 (Eca & Hoekstra over 8-48:
#: p 2.04, extrapolated 1.940e-12, the limit the half-way series' h + h^2 fit points to).
BED_WALL = "bouzidi"
#: The mass drift a bed run may show (reference.lbm.solve_lbm, max_mass_drift): the mass Bouzidi's
#: walls change, summed over the run's strides, which the Anderson mixing projects out as a uniform
#: density shift that moves no velocity. On the paper tier's 48 bed runs it was at most 2.7e-3 (D/dp =
#: 15.1 at 8 voxels per d_p), 2.1e-4 from 12 on and 3.6e-5 from 16 on; the time-stepped runs, which keep the drift,
#: gave the same k to 2e-6 at drifts of 1.9e-3 and -3.4e-3 (docs/2026-12-17-lbm.md, "Anderson mixing
#: for Bouzidi walls"). A wall that fails, as one-cell gaps did before their fallback (+10 % of
#: the mass), still stops the run.
BED_MAX_MASS_DRIFT = 1e-2


def _packed_bed(case: PackedBed, resolution: float) -> dict[str, Any]:
    packing, note = case_packing(case)
    dp = packing.mean_particle_diameter
    porosity = packing.porosity()
    result = _lbm().lbm_packed_tube(0.5 * packing.tube_diameter, packing.length, packing.centres, packing.radii,
                                    resolution, viscosity=case.viscosity, wall=BED_WALL, progress=show_progress(),
                                    max_mass_drift=BED_MAX_MASS_DRIFT, **_execution(),
                                    max_memory_bytes=memory_limit_bytes())
    save_fields(result.lbm, "lbm-packed-bed")
    k = float(result.permeability)
    wall_eps, eps_profile = radial_porosity_profile(packing, bin_width=dp / 10.0)
    profile = _bed_velocity_profile(result, packing.tube_diameter)
    return {"porosity": float(porosity), "voxel_porosity": float(result.voxel_porosity), "permeability": k,
            "profile_porosity_wall_distance_dp": (wall_eps / dp).tolist(), "profile_porosity": eps_profile.tolist(),
            "profile_velocity_wall_distance_dp": (profile["distance"] / dp).tolist(),
            "profile_velocity_ratio": (profile["density"] / result.superficial_velocity).tolist(),
            "profile_interstitial_velocity_ratio": (profile["mean"] / result.superficial_velocity).tolist(),
            "profile_voxel_porosity": profile["fraction"].tolist(),
            "pressure_gradient": case.viscosity * case.superficial_velocity / k,
            "superficial_velocity": case.superficial_velocity, **bed_correlations(porosity, dp, packing.tube_diameter),
            "particle_diameter": float(dp), "diameter_ratio_packing": float(packing.d_ratio),
            "n_spheres": int(packing.n_spheres), "bed_length": float(packing.length),
            "bed_length_dp": float(packing.length / dp), "bed_length_note": note,
            "voxels_per_diameter": float(result.voxels_per_diameter),
            # the same, under the name the resolution studies read for every LBM case
            # (validation.study.claims.lbm_resolution_study): the slice holds whole voxels
            "lattice_voxels_per_diameter": float(result.voxels_per_diameter),
            **{k_: v for k_, v in _solver_record(result.lbm).items() if k_ != "voxel_porosity"}}


def _bed_velocity_profile(result: Any, tube_diameter: float) -> dict[str, Any]:
    """The axial velocity of a packed tube's fluid voxels over coaxial annuli one voxel wide (the seed's Fig. 8).

    The voxels are the particles of :func:`validation.beds.profiles.radial_bins`, each with its
    volume per unit length of the slice, dx^3 / L, and its position at its centre (the tube's
    axis at x = y = 0), as the SPH runner bins its particles.
    """
    lattice = result.lbm
    dx = lattice.voxel_size
    fluid = ~lattice.solid
    index = np.argwhere(fluid)
    centres = np.asarray(lattice.lower) + (index + 0.5) * dx
    length = lattice.shape[2] * dx
    return radial_bins(centres, lattice.velocity[..., 2][fluid], dx**3 / length, tube_diameter, dx,
                       axis_xy=(0.0, 0.0))


#: The wall rule of random arrays, chosen by measurement (docs/2026-12-17-lbm.md, "Random
#: arrays"; phi = 0.3, 32 spheres, seed 0, K at 8 / 12 / 16 voxels per d): half-way
#: bounce-back 11.158 / 11.435 / 11.475, settled to 0.35 % between 12 and 16, mass exact;
#: Bouzidi 10.164 / 10.682 / 10.870, still moving 1.8 % per step at 16, with half-way
#: fallbacks on ~1000 links of the near-contacts. As in the beds, bounce-back; the 5 % between
#: the two at 16 is the wall's share of the error.
RANDOM_ARRAY_WALL = "bounce-back"


def _random_array(case: RandomArray, resolution: float) -> dict[str, Any]:
    packing = case_periodic_packing(case)
    result = _lbm().lbm_random_array(packing.centres, packing.particle_diameter, packing.box_length, resolution,
                                     viscosity=case.viscosity, wall=RANDOM_ARRAY_WALL, progress=show_progress(),
                                     **_execution())
    save_fields(result.lbm, "lbm-random-array")
    k = float(result.permeability)
    return {"permeability": k, "K": float(result.K), "porosity": float(packing.porosity),
            "voxel_porosity": float(result.voxel_porosity), "particle_diameter": float(packing.particle_diameter),
            "solid_fraction": float(packing.solid_fraction), "n_spheres": int(packing.n_spheres),
            "box_length": float(packing.box_length), "voxels_per_diameter": float(result.voxels_per_diameter),
            **{k_: v for k_, v in _solver_record(result.lbm).items() if k_ != "voxel_porosity"}}


#: How each case runs on this backend and from which resolution it is resolved (measured in
#: docs/2026-12-17-lbm.md): the one table the backend's ``cases`` and defaults come from.
RUNNERS: dict[type, Runner] = {
    SphereArray: Runner(_sphere_array, Resolution(
        "voxels_per_diameter", itself, 16.0, "1 % of Zick & Homsy's K",
        "docs/2026-12-17-lbm.md: K -0.80 % at 16 voxels per diameter, c = pi/48, Bouzidi walls, the mean over "
        "4 lattice positions")),
    CylinderArray: Runner(_cylinder_array, Resolution(
        "voxels_per_diameter", itself, 22.0, "0.5 % of Sangani & Acrivos' F/(mu U)",
        "docs/2026-12-17-lbm.md, 'Lattice positions': -0.48 % at 22 voxels per diameter (-0.80 % at 16), "
        "c = 0.2, the mean over 4 lattice positions")),
    PlanePoiseuille: Runner(_plane_poiseuille, Resolution(
        "voxels_across", itself, 16.0, "0.2 % of the flow rate",
        "docs/2026-12-17-lbm.md: second order, flow-rate error 1/(2 n^2) with half-way walls")),
    RectangularDuct: Runner(_duct, Resolution(
        "voxels_across", itself, 20.0, "0.3 % of White's flow rate",
        "docs/2026-12-17-lbm.md: +0.24 % at 20 voxels across a square duct")),
    Pipe: Runner(_pipe, Resolution(
        "voxels_across", itself, 20.0, "0.2 % of Hagen-Poiseuille",
        "docs/2026-12-17-lbm.md: +0.14 % at 20 voxels across")),
    # not converged at 24 voxels per d_p (the two wall rules 9 % apart): no threshold yet
    PackedBed: Runner(_packed_bed, fallback_resolution=16.0),
    # no resolution study of random arrays yet: no threshold
    RandomArray: Runner(_random_array, fallback_resolution=16.0),
}


def _cells(case: Case, resolution: float) -> float:
    """Lattice cells of the run of ``case`` at ``resolution``, from the case's geometry (before meshing anything)."""
    if isinstance(case, SphereArray):
        return (resolution * case.cell_length / case.sphere_diameter) ** 3
    if isinstance(case, CylinderArray):
        return (resolution * case.cell_length / case.cylinder_diameter) ** 2
    if isinstance(case, PlanePoiseuille):
        return (resolution + 2.0) * 4.0
    if isinstance(case, RectangularDuct):
        across = resolution / min(case.width, case.height)
        return (case.width * across + 2.0) * (case.height * across + 2.0) * 4.0
    if isinstance(case, Pipe):
        return (resolution + 2.0) ** 2 * 4.0
    if isinstance(case, RandomArray):
        return (resolution * case.box_length / case.particle_diameter) ** 3
    if isinstance(case, PackedBed):
        # the case packing is the case's length (validation.beds.geometry.case_packing), plus ghost layers
        return (case.bed_diameter * resolution / case.particle_diameter + 2.0) ** 2 * (
            case.length_in_particle_diameters * resolution + 2.0)
    raise ValueError(f"the lbm backend does not run case {case.cli_name!r}")


def estimate_memory_bytes(case: Case, resolution: float) -> float:
    """Peak memory [bytes] of the run: its lattice cells times BYTES_PER_CELL_3D (2D runs are smaller).

    A packed bed is steadied by Anderson mixing (reference.lbm.cases.PACKED_TUBE_STEADY_SOLVER),
    whose history adds ANDERSON_BYTES_PER_FLUID_CELL_3D per fluid cell: pi/4 of the box is
    the tube, and Foumeny's mean porosity (seed eq 7) of it fluid, which lies above the
    packings' (0.39 against 0.359 at D/dp = 15.1: docs/2026-12-17-lbm.md), so the fluid is
    overestimated; not counted are the interpreter, lbmpy and its generated code, a few
    hundred MB that matter on small beds only (the estimates against the measured peaks:
    docs/2026-12-17-lbm.md, "The mixing's image history in single precision").  At D/dp =
    15.1 and 32 voxels per d_p:

    >>> round(estimate_memory_bytes(SphereArray(), 16) / 2**20)  # 32^3 cells
    13
    >>> from validation.study.instances import paper_beds
    >>> round(estimate_memory_bytes(paper_beds()[-1], 32) / 1e9, 1)
    20.4
    """
    cells = _cells(case, resolution)
    if isinstance(case, PackedBed):
        fluid = 0.25 * math.pi * mean_porosity_foumeny(case.diameter_ratio) * cells
        return BYTES_PER_CELL_3D * cells + ANDERSON_BYTES_PER_FLUID_CELL_3D * fluid
    return BYTES_PER_CELL_3D * cells


class LBMBackend:
    """Adapter of the lattice-Boltzmann solver of ``reference.lbm`` (see the module docstring)."""

    name = "lbm"
    cases: frozenset[type] = frozenset(RUNNERS)

    def default_resolution(self, case: Case) -> float:
        return RUNNERS[type(case)].default_resolution(case)

    def seed_resolution(self, case: Case) -> float | None:
        """The seed ran no lattice Boltzmann: None."""
        return None

    def accuracy(self, case: Case, resolution: float) -> dict[str, Any]:
        """Whether ``resolution`` resolves ``case`` here, and by what measure."""
        return RUNNERS[type(case)].accuracy(case, resolution)

    def unavailable_reason(self) -> str | None:
        reason = missing_modules("reference.lbm", "lbmpy")
        if reason is None:
            try:
                _lbm().check_available()
            except Exception as error:  # LBMUnavailable: no C++ compiler, say so
                return str(error)
        return reason

    def resolution_range(self, case: Case) -> tuple[float, float]:
        """(coarsest, finest) resolution for ``case``: 4 voxels across, and the finest that fits in memory."""
        from validation.adapters.resources import largest_fitting_resolution

        return 4.0, largest_fitting_resolution(lambda n: estimate_memory_bytes(case, n), 4.0)

    def check(self, case: Case, resolution: float) -> float:
        """Refuse what this backend cannot run (ValueError naming ``resolution``); return the memory estimate."""
        if type(case) not in RUNNERS:
            raise ValueError(f"the lbm backend does not run case {case.cli_name!r}")
        if not (math.isfinite(resolution) and resolution >= 4):
            raise ValueError(f"resolution = {resolution!r}: the lbm backend needs at least 4 voxels across")
        return check_memory(estimate_memory_bytes(case, resolution), f"lbm {case.cli_name} at resolution {resolution:g}")

    def run(self, case: Case, resolution: float) -> dict[str, Any]:
        self.check(case, resolution)
        start = time.perf_counter()
        record = RUNNERS[type(case)].run(case, resolution)
        # the whole run (geometry, every lattice position of an array), not one solve
        record["wall_time_s"] = time.perf_counter() - start
        return {**record, **self.accuracy(case, resolution)}
