"""The solver's object layer: input checks, time-step limits, divergence, outputs."""

import math

import numpy as np
import pytest

from sph.geometry import Ball, Domain, Plane
from sph.parameters import FluidProperties, SPHParameters
from sph.setups import plane_channel, sphere_in_periodic_cell, taylor_green
from sph.solver import Simulation, SimulationDiverged

BOX = Domain((0.0, 0.0), (1.0, 1.0), (True, True))


@pytest.mark.parametrize("kwargs, name", [
    ({"density": 0.0}, "density"),
    ({"viscosity": -1.0}, "viscosity"),
])
def test_fluid_properties_name_the_bad_parameter(kwargs, name):
    with pytest.raises(ValueError, match=name):
        FluidProperties(**kwargs)


@pytest.mark.parametrize("kwargs, name", [
    ({"particle_spacing": 0.0}, "particle_spacing"),
    ({"particle_spacing": 0.1, "h_over_spacing": 3.0}, r"h_over_spacing must lie in \[1.0, 2.0\]"),
    ({"particle_spacing": 0.1, "kernel": "cubic"}, "kernel must be one of"),
    ({"particle_spacing": 0.1, "viscous_model": "sps"}, "viscous_model"),
    ({"particle_spacing": 0.1, "preconditioner": "amg"}, "preconditioner"),
    ({"particle_spacing": 0.1, "pressure_gradient": "weak"}, "pressure_gradient"),
    ({"particle_spacing": 0.1, "shifting_anti_clumping": -0.2}, "shifting_anti_clumping"),
    ({"particle_spacing": 0.1, "wall_model": "ghost"}, "wall_model"),
    ({"particle_spacing": 0.1, "dummy_velocity": "extrapolated"}, "dummy_velocity must be 'nearest' or 'interpolated'"),
])
def test_parameters_name_the_bad_parameter(kwargs, name):
    with pytest.raises(ValueError, match=name):
        SPHParameters(**kwargs)


def test_time_step_above_a_limit_is_refused_naming_it():
    with pytest.raises(ValueError, match="exceeds the viscous limit"):
        plane_channel(10, time_step=1.0)


def test_a_ball_larger_than_the_cell_is_refused():
    domain = Domain((0.0, 0.0), (1.0, 1.0), (True, True), (Ball((0.5, 0.5), 0.6),))
    with pytest.raises(ValueError, match="does not fit the cell"):
        Simulation(domain, FluidProperties(), SPHParameters(0.05), (0.0, 0.0))


def test_an_empty_fluid_domain_is_refused():
    # fluid only where y < -1: nowhere in the box
    domain = Domain((0.0, 0.0), (1.0, 1.0), (True, True), (Plane((0.0, -1.0), (0.0, -1.0)),))
    with pytest.raises(ValueError, match="fluid domain is empty"):
        Simulation(domain, FluidProperties(), SPHParameters(0.05), (0.0, 0.0))


def test_a_box_not_a_multiple_of_the_spacing_is_refused():
    with pytest.raises(ValueError, match=r"length\[0\]"):
        Simulation(Domain((0.0, 0.0), (1.03, 1.0), (True, True)), FluidProperties(),
                   SPHParameters(0.1), (0.0, 0.0))


def test_divergence_reports_the_step_and_keeps_the_last_good_state():
    sim = taylor_green(16)
    sim.run(max_steps=3, progress=False)
    good = sim.state.copy()
    sim.state.velocities[0, 0] = np.nan  # a corrupted particle
    with pytest.raises(SimulationDiverged) as info:
        sim.step()
    assert info.value.step == good.step + 1
    assert "non-finite" in info.value.reason
    np.testing.assert_array_equal(info.value.last_state.positions, good.positions)


def test_a_periodic_flow_at_rest_stays_at_rest():
    sim = Simulation(BOX, FluidProperties(1.0, 0.01), SPHParameters(1 / 16), (0.0, 0.0))
    sim.run(max_steps=5, progress=False)
    assert np.abs(sim.state.velocities).max() < 1e-14


def test_history_vtk_and_csv_outputs(tmp_path):
    meshio = pytest.importorskip("meshio")
    from sph.io import write_particles_csv

    sim = plane_channel(8)
    result = sim.run(max_steps=4, record_every=2, progress=False)
    assert len(result.history.time) == 3  # the initial state and two records
    path = tmp_path / "channel.vtu"
    result.write_vtk(path)
    mesh = meshio.read(path)
    assert mesh.points.shape == (sim.n_fluid, 3)
    np.testing.assert_allclose(mesh.point_data["velocity"][:, :2], result.state.velocities)
    csv = tmp_path / "channel.csv"
    write_particles_csv(csv, result.state)
    import pandas as pd

    table = pd.read_csv(csv)
    assert list(table.columns) == ["x", "y", "ux", "uy", "pressure", "density"]
    assert len(table) == sim.n_fluid


def test_body_force_equals_pressure_gradient_definition():
    sim = sphere_in_periodic_cell(12)
    result = sim.run(max_steps=1, progress=False)
    np.testing.assert_allclose(result.mean_pressure_gradient, 1000.0 * sim.g)
    assert math.isclose(sim.domain.volume, (200e-6) ** 3)


def _first_layer_density(sim):
    """Mean summation density / rho0 of the fluid particles within h of the disc."""
    x = sim.state.positions
    rho = sim.summation_density(x)
    centre, radius = sim.domain.solids[0].centre, sim.domain.solids[0].radius
    near = np.hypot(*(x - np.asarray(centre)).T) - radius < sim.h
    return float(rho[near].mean()) / sim.fluid.density


def disc_cell(n):
    domain = Domain((0.0, 0.0), (1e-3, 1e-3), (True, True), (Ball((5e-4, 5e-4), 1.784e-4),))
    return Simulation(domain, FluidProperties(1000.0, 1e-3), SPHParameters(1e-3 / n), (1e-3, 0.0),
                      velocity_scale=3e-4)


def test_relaxation_fills_the_empty_shell_at_a_curved_wall():
    sim = disc_cell(20)
    before = _first_layer_density(sim)
    iterations, last_shift = sim.relax_particles()
    after = _first_layer_density(sim)
    # measured 0.78 -> 0.97: the lattice cut leaves about one spacing empty around the disc
    assert before < 0.85 and after > 0.95, (before, after)
    assert last_shift < 3e-4 and iterations <= 400
    # the particles stay in the fluid, off the disc
    r = np.hypot(*(sim.state.positions - 5e-4).T)
    assert r.min() > 1.784e-4


def test_relaxation_leaves_a_plane_channel_lattice_alone():
    sim = plane_channel(10)
    x0 = sim.state.positions.copy()
    iterations, last_shift = sim.relax_particles()
    assert iterations == 1 and last_shift < 1e-12
    np.testing.assert_allclose(sim.state.positions, x0, rtol=0, atol=1e-15)


def test_relaxation_runs_once_before_the_first_step_only():
    sim = disc_cell(12)
    sim.run(max_steps=1, progress=False)
    assert sim.relaxation is not None
    with pytest.raises(RuntimeError, match="before the first step"):
        sim.relax_particles()
    with pytest.raises(ValueError, match="diffusion_number"):
        disc_cell(12).relax_particles(diffusion_number=2.0)


def test_a_target_flow_rate_gives_the_force_a_fixed_force_run_needs():
    """Plane Poiseuille both ways: at a fixed force the flow rate, at a fixed flow rate the
    force; the two runs must agree on the channel's resistance g / U (the resolution error,
    +5 % in U at n = 10, is the same for both), and the second settles faster (measured
    85 steps against 340: the mean flow is held from the first step)."""
    height, g, nu = 1e-3, 1e-4, 1e-6
    u_exact = g * height ** 2 / (12 * nu)
    force = plane_channel(10, height=height, body_acceleration=g)
    by_force = force.run(end_time=5.0, steady_tolerance=1e-4, steady_window=0.05, record_every=5,
                         progress=False)
    held = plane_channel(10, height=height, body_acceleration=0.3 * g)
    held.target_superficial_velocity = u_exact
    by_rate = held.run(end_time=5.0, steady_tolerance=1e-4, steady_window=0.05, record_every=5,
                       progress=False)
    assert by_force.steady and by_rate.steady
    assert abs(by_rate.superficial_velocity[0] / u_exact - 1) < 1e-12
    resistance_force = by_force.body_acceleration[0] / by_force.superficial_velocity[0]
    resistance_rate = by_rate.body_acceleration[0] / by_rate.superficial_velocity[0]
    assert abs(resistance_rate / resistance_force - 1) < 2e-3, (resistance_rate, resistance_force)
    assert by_rate.steps < by_force.steps
    with pytest.raises(ValueError, match="target_superficial_velocity"):
        Simulation(BOX, FluidProperties(1.0, 0.01), SPHParameters(1 / 16), (0.0, 0.0),
                   target_superficial_velocity=1.0)
