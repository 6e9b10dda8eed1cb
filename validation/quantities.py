"""What each column of a results table means, and in which unit: one table for the CSV, the report and the CLI.

A backend's record is a flat dict of named quantities; :data:`QUANTITIES` gives each name
its unit (SI, written as in ``m^2 s^-1``; ``1`` for a dimensionless number, empty for a
text or a flag) and a one-line meaning. Case parameters appear as ``param_<name>`` with
the unit their case declares (:func:`validation.cases.parameter_info`); a wall
correlation's permeability as :func:`validation.beds.correlations.correlation_column`.
:func:`describe_column` answers for any of these and raises for a name nobody
documented, which the suite's tests use to keep the table complete.
"""

from __future__ import annotations

from dataclasses import dataclass

import pandas as pd

__all__ = ["QUANTITIES", "Quantity", "data_dictionary", "describe_column"]


@dataclass(frozen=True)
class Quantity:
    """A column of the results table: its unit (SI) and what it is."""

    unit: str
    meaning: str


_Q = Quantity
#: Every quantity a backend or the campaign writes, by column name.
QUANTITIES: dict[str, Quantity] = {
    # the run
    "case": _Q("", "case name (python -m validation list)"),
    "backend": _Q("", "backend that ran the case (sph, fem, ...)"),
    "resolution": _Q("1", "backend resolution: particles or elements across the case's length scale"),
    "status": _Q("", "ok, error or unsupported"),
    "error": _Q("", "why the run failed (last line of the exception)"),
    "wall_time_s": _Q("s", "wall-clock time of the run"),
    "iterations": _Q("1", "solver iterations (FEM: MINRES) or time steps (SPH)"),
    "code_version": _Q("", "package version + hash of the sources and libraries the run imports"),
    "git_commit": _Q("", "commit of the code that computed the result"),
    "cache_key": _Q("", "SHA-256 of the run's identity (validation.cache.run_identity)"),
    "cached": _Q("", "whether the result was read from the cache"),
    "numba_threads": _Q("1", "numba threads the run's parallel loops had (validation.campaign.THREADS_PER_RUN)"),
    "worker": _Q("", "host:pid of the worker process that computed the result"),
    "cache_error": _Q("", "why the result could not be written to the cache (it is kept in the table)"),
    # the long table of series (validation.tables)
    "series": _Q("", "the column a series belongs to (its unit is that column's)"),
    "index": _Q("1", "position of the value in its series"),
    "value": _Q("", "one element of the series, in the unit of its column (flags as 1 or 0)"),
    # periodic arrays
    "K": _Q("1", "drag factor F / (6 pi mu a U), U superficial (sphere and random arrays)"),
    "solid_fraction": _Q("1", "volume fraction of the spheres in the periodic cube (random array)"),
    "box_length": _Q("m", "edge of the periodic cube (random array)"),
    "F_over_mu_U": _Q("1", "drag per unit length over mu U (cylinder array)"),
    "K_standard_error": _Q("1", "standard error of K as the mean over lattice positions (LBM arrays)"),
    "K_positions": _Q("1", "K at each lattice position of the solid (LBM arrays; series)"),
    "F_over_mu_U_standard_error": _Q("1", "standard error of F/(mu U) over lattice positions (LBM arrays)"),
    "F_over_mu_U_positions": _Q("1", "F/(mu U) at each lattice position of the solid (LBM arrays; series)"),
    "lattice_positions": _Q("1", "places of the solid on the lattice an LBM array's drag is averaged over"),
    "superficial_velocity": _Q("m s^-1", "flow rate over the whole cross-section (cell face or tube)"),
    "pressure_gradient": _Q("Pa m^-1", "mean pressure gradient (or body force density) driving the flow"),
    "drag_pressure": _Q("N", "pressure part of the drag on the solid (N m^-1 in 2D)"),
    "drag_viscous": _Q("N", "viscous part of the drag on the solid (N m^-1 in 2D)"),
    "drag_total_traction": _Q("N", "traction-integrated drag on the solid"),
    "drag_coefficient": _Q("1", "C_d = 2 F / (rho U^2 pi a^2) = 24 K / Re"),
    "re_measured": _Q("1", "Reynolds number of the steady SPH flow, rho U d / mu"),
    "permeability": _Q("m^2", "Darcy permeability k = mu U / (dP/L)"),
    # channels and vortex
    "flow_rate": _Q("m^2 s^-1", "volume flow rate (per unit depth in 2D; m^3 s^-1 in 3D)"),
    "max_velocity": _Q("m s^-1", "largest axial velocity"),
    "flow_rate_error": _Q("1", "|Q_h - Q| / Q against the analytic flow rate"),
    "velocity_error": _Q("1", "max |u_h - u| / max u against the analytic profile"),
    "profile_position": _Q("m", "sample positions of the velocity profile across the channel"),
    "profile_velocity": _Q("m s^-1", "axial velocity at profile_position"),
    "decay_rate": _Q("s^-1", "fitted decay rate of the kinetic energy / 2 (Taylor-Green)"),
    "decay_rate_exact": _Q("s^-1", "exact decay rate -8 pi^2 nu / L^2 (Taylor-Green)"),
    "kinetic_energy_ratio": _Q("1", "kinetic energy at the end over its initial value"),
    # solvers
    "residual": _Q("1", "relative residual of the linear solve"),
    "n_dofs": _Q("1", "degrees of freedom of the FEM system"),
    "n_elements": _Q("1", "elements of the FEM mesh"),
    "mesh_size": _Q("1", "largest element edge over the case's length scale"),
    "mesh_time_s": _Q("s", "time spent meshing"),
    "n_particles": _Q("1", "fluid particles of the SPH run"),
    "time_step": _Q("s", "SPH time step"),
    "mean_ppe_iterations": _Q("1", "mean BiCGSTAB iterations of the pressure Poisson equation per step"),
    "steady": _Q("", "whether the run met its steady-state criterion"),
    "simulated_time": _Q("s", "physical time reached"),
    "h_over_spacing": _Q("1", "SPH smoothing length over particle spacing"),
    # what a run's accuracy rests on (validation.resolution)
    "resolved": _Q("", "whether the resolution reaches the threshold measured for this case and backend"),
    "resolved_threshold": _Q("1", "the measure from which the backend was found within resolved_accuracy"),
    "resolved_resolution": _Q("1", "the resolution that reaches resolved_threshold for this case"),
    "resolved_accuracy": _Q("", "the accuracy measured at resolved_threshold"),
    "resolved_source": _Q("", "where the threshold was measured (claim, study, document)"),
    "sphere_diameter_over_h": _Q("1", "sphere diameter over the SPH smoothing length"),
    "d_p_over_h": _Q("1", "particle diameter over the SPH smoothing length"),
    "particles_across": _Q("1", "SPH particles across the case's length scale"),
    "elements_across": _Q("1", "FEM elements across the case's length scale"),
    "elements_per_particle_diameter": _Q("1", "FEM elements per particle diameter (largest edge d_p / this)"),
    # lattice Boltzmann (validation.adapters.lbm)
    "voxels_per_diameter": _Q("1", "lattice cells per sphere, cylinder or particle diameter"),
    "lattice_voxels_per_diameter": _Q("1", "d / dx the lattice realises (an array: whole cells per side; "
                                          "a bed: whole voxels along the slice)"),
    "voxels_across": _Q("1", "lattice cells across the channel"),
    "voxel_porosity": _Q("1", "fluid-cell fraction of the lattice (of the tube, for a bed)"),
    "steps": _Q("1", "lattice time steps to steady state"),
    "mlups": _Q("1", "million lattice cell updates per second (time loop)"),
    "max_lattice_velocity": _Q("1", "largest speed in lattice units (Mach check, < 0.1)"),
    "lattice_reynolds_number": _Q("1", "largest speed x voxel hydraulic diameter / lattice viscosity"),
    "mass_drift": _Q("1", "relative change of the fluid mass over the run"),
    "steady_change": _Q("1", "relative change of the flow rate over the last steady-state check "
                             "(Anderson-mixed LBM: its range over the last quarter of the run)"),
    "lbm_wall": _Q("", "no-slip rule at the walls: bouzidi (interpolated) or bounce-back (half-way)"),
    "lbm_omega_even": _Q("1", "even (viscous) TRT relaxation rate of the run, nu_lu = (1/omega - 1/2) / 3"),
    "lbm_step_alternation": _Q("1", "relative flow-rate difference of the last two steps (the period-2 mode left)"),
    "lbm_steady_solver": _Q("", "how the LBM reached steady state: time-stepping or anderson (mixing of strides)"),
    "lbm_threads": _Q("1", "OpenMP threads of the LBM kernel"),
    "lbm_target": _Q("", "where the LBM's lattice steps ran: cpu, or gpu (MPBED_LBM_TARGET)"),
    "lbm_wall_kernel": _Q("", "what applied the LBM's walls: numba (reference.lbm.walls, lbmpy's links), or lbmpy"),
    "n_cells": _Q("1", "lattice cells of the box"),
    # packed beds
    "porosity": _Q("1", "exact porosity of the packing (fluid fraction of the tube slice)"),
    "sph_porosity": _Q("1", "sum of SPH particle volumes over the tube volume"),
    "fem_porosity": _Q("1", "fluid fraction of the FEM mesh"),
    "shrunk_porosity": _Q("1", "exact porosity of the spheres as shrunk for the FEM mesh"),
    "shrink": _Q("1", "relative shrink of the spheres for the FEM mesh"),
    "contact_size": _Q("1", "FEM element size at near-contacts over d_p"),
    "drag_total_traction_over_force_balance": _Q("1", "traction on all walls over the driving force (FEM check)"),
    "tube_wall_drag_fraction": _Q("1", "share of the drag taken by the tube wall"),
    "n_straightened": _Q("1", "curved FEM elements straightened to keep them valid"),
    "darcy_r2": _Q("1", "R^2 of the Darcy fit dP/L = (mu / k) U through the origin (body_forces > 1)"),
    "darcy_slope": _Q("Pa s m^-2", "slope mu / k of the Darcy fit"),
    "ergun_permeability": _Q("m^2", "Ergun's permeability at the packing's porosity (seed eq. 2)"),
    "particle_diameter": _Q("m", "mean particle diameter d_p of the packing"),
    "diameter_ratio_packing": _Q("1", "D / d_p of the packing"),
    "n_spheres": _Q("1", "spheres in the periodic slice (bed) or cube (random array)"),
    "bed_length": _Q("m", "length of the periodic slice"),
    "bed_length_dp": _Q("1", "length of the periodic slice over d_p"),
    "bed_length_note": _Q("", "where the packing comes from (generated or CSV) and how the SPH box repeats it"),
    "lattice_particles_across": _Q("1", "D over the SPH lattice spacing fitted to the slice (the resolution asked for, "
                                        "within half a spacing over the box)"),
    "sph_periods": _Q("1", "copies of the periodic slice along the SPH box (its neighbour search needs 13 spacings)"),
    "force_dependence": _Q("1", "largest |k_i / k - 1| over the runs at different body forces (0 for a scheme linear "
                                "in the force)"),
    "force_ratio": _Q("1", "k of the last body-force run over k of the first (1 for a scheme linear in the force)"),
    "darcy_velocity": _Q("m s^-1", "superficial velocity of each body-force run (the first from rest)"),
    "darcy_pressure_gradient": _Q("Pa m^-1", "pressure gradient rho g of each body-force run"),
    "steps_per_velocity": _Q("1", "time steps of each body-force run"),
    "steady_per_velocity": _Q("", "whether each body-force run was steady"),
    "steady_solver": _Q("", "how each SPH bed run reached its steady state: anderson or time-stepping"),
    "fixed_point_residual_per_velocity": _Q("1", "per accelerated run: |step(v) - v| / |first step from rest| "
                                            "at its last step (None: time-stepped)"),
    "all_steady": _Q("", "whether every body-force run was steady"),
    "geometry_wall_s": _Q("s", "SPH bed: wall time of the packing and the lattice fitted to it"),
    "setup_wall_s": _Q("s", "SPH bed: wall time of the simulations' set-up and lattice relaxation"),
    "solve_wall_s": _Q("s", "SPH bed: wall time of the steps to steady state"),
    "steady_window_s": _Q("s", "window over which steadiness was judged"),
    "profile_porosity_wall_distance_dp": _Q("1", "distance from the wall over d_p (porosity profile)"),
    "profile_porosity": _Q("1", "radial porosity of the packing"),
    "profile_velocity_wall_distance_dp": _Q("1", "distance from the wall over d_p (velocity profile)"),
    "profile_velocity_ratio": _Q("1", "local superficial axial velocity over U"),
    "profile_interstitial_velocity_ratio": _Q("1", "mean interstitial axial velocity over U"),
    "profile_sph_porosity": _Q("1", "SPH fluid fraction per annulus"),
    "profile_voxel_porosity": _Q("1", "LBM fluid-voxel fraction per annulus"),
}


def _parameter_unit(name: str) -> Quantity | None:
    from validation.cases import CASES, parameter_info

    for case_class in CASES.values():
        for info in parameter_info(case_class):
            if info.name == name:
                return Quantity(info.unit, f"case parameter: {info.description}")
    return None


def describe_column(column: str) -> Quantity:
    """Unit and meaning of a results-table column; KeyError for an undocumented one.

    >>> describe_column("permeability")
    Quantity(unit='m^2', meaning='Darcy permeability k = mu U / (dP/L)')
    >>> describe_column("param_viscosity").unit
    'Pa s'
    >>> describe_column("k_reichelt").unit
    'm^2'
    """
    if column in QUANTITIES:
        return QUANTITIES[column]
    if column.startswith("param_"):
        quantity = _parameter_unit(column.removeprefix("param_"))
        if quantity is not None:
            return quantity
    from validation.beds.correlations import WALL_CORRELATIONS, correlation_column

    for name in WALL_CORRELATIONS:
        if correlation_column(name) == column:
            return Quantity("m^2", f"permeability of the {name} correlation at the packing's porosity")
    raise KeyError(f"column {column!r} is not documented in validation.quantities.QUANTITIES")


def data_dictionary(columns: list[str] | pd.Index) -> pd.DataFrame:
    """A table ``column, unit, meaning`` for ``columns`` (undocumented ones say so), to write beside results.

    >>> data_dictionary(["K", "param_re"]).to_dict("records")[0]
    {'column': 'K', 'unit': '1', 'meaning': 'drag factor F / (6 pi mu a U), U superficial (sphere and random arrays)'}
    """
    rows = []
    for column in columns:
        try:
            quantity = describe_column(str(column))
        except KeyError:
            quantity = Quantity("?", "undocumented")
        rows.append({"column": str(column), "unit": quantity.unit, "meaning": quantity.meaning})
    return pd.DataFrame(rows, columns=["column", "unit", "meaning"])
