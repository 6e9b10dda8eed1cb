"""Verification of the Taylor-Hood Stokes reference solver (reference.cases).

Each test is one claim of docs/targets.md; tolerances say where they come from.  The 3D
cases use moderate meshes so that the default run stays within a few minutes on 2
cores; the sharper sphere-array claims are marked ``slow``.
"""

import math

import meshio
import numpy as np
import pytest

from reference import analytic
from reference.cases import (
    extrapolate_to_touching,
    solve_cylinder_array,
    solve_duct,
    solve_pipe,
    solve_plane_channel,
    solve_sphere_array,
)
from reference.meshes import MeshGenerationError, _gmsh_model, sphere_in_periodic_cube

SEED_FRACTION = math.pi / 48  # d / L = 0.5, the seed paper's cell
SEED_K = 2.8419               # docs/reference-facts.md; the Sangani-Acrivos series gives 2.84192


def observed_order(errors, n_elements, dim):
    """Least-squares slope of log|error| against log h, h = (1 / N_elements)^(1/dim).

    The nominal gmsh size is only a target; the element count measures the
    resolution actually reached (Roache 1998, representative cell size).
    """
    h = np.asarray(n_elements, dtype=float) ** (-1.0 / dim)
    return float(np.polyfit(np.log(h), np.log(np.abs(errors)), 1)[0])


def test_plane_poiseuille_to_round_off():
    # P2 contains the exact parabola and the pressure is constant: the only error
    # is round-off, amplified by the condition number (~1e5 here): 1e-11
    result = solve_plane_channel(200e-6, 0.2, viscosity=1e-3, body_force_density=10.0)
    assert abs(result.flow_rate_error) < 1e-11
    assert result.velocity_error < 1e-11


def test_duct_flow_rate_converges_at_expected_order():
    """Q_h -> Q (White eq. 3-48) at order 3, the order of the P2 velocity L2 error.

    Asserted >= 2.5 to allow for the scatter of unstructured meshes; observed 3.5
    with h from the element count (2.6 to 3.0 against the nominal size).
    Galerkin orthogonality makes Q_h <= Q for this symmetric problem: checked too.
    """
    results = [solve_duct(100e-6, 100e-6, h, viscosity=1e-3, body_force_density=1e3,
                          length=30e-6) for h in (0.3, 0.2, 0.14)]
    errors = [r.flow_rate_error for r in results]
    order = observed_order(errors, [r.n_elements for r in results], 3)
    print(f"duct: flow-rate errors {errors}, observed order {order:.2f}, "
          f"MINRES iterations {[r.iterations for r in results]}")
    assert all(e < 0 for e in errors)
    assert order >= 2.5
    assert abs(errors[-1]) < 1e-4


def test_pipe_flow_rate_converges():
    """Hagen-Poiseuille Q on a curved (second-order) mesh, order >= 2.5 (P2 velocity
    and isoparametric geometry are both O(h^3) in this functional)."""
    results = [solve_pipe(50e-6, h, viscosity=1e-3, body_force_density=1e3,
                          length=25e-6) for h in (0.5, 0.35, 0.25)]
    errors = [r.flow_rate_error for r in results]
    order = observed_order(errors, [r.n_elements for r in results], 3)
    print(f"pipe: flow-rate errors {errors}, observed order {order:.2f}")
    assert order >= 2.5
    assert abs(errors[-1]) < 1e-4


# c = 0.75 is left out: the transcribed entry 1.263e5 is 1.0 % below the two-term
# lubrication asymptote, far outside its remainder, while the FEM converges to
# 1.275316e5, within it (see SANGANI_ACRIVOS_SQUARE_CYLINDERS and the next test)
@pytest.mark.parametrize("c", [0.05, 0.1, 0.2, 0.4, 0.6, 0.7])
def test_cylinder_array_against_sangani_acrivos(c):
    # docs/targets.md: within 0.2 % of Sangani & Acrivos' Table 1
    result = solve_cylinder_array(c, 0.025)
    reference = analytic.cylinder_array_drag_sangani_acrivos(c)
    assert result.F_over_mu_U == pytest.approx(reference, rel=2e-3)


def _lubrication_remainder_coefficient(c):
    """(table / asymptote - 1) / (g / a)^2: the asymptote's O((g/a)^2) remainder
    as Sangani & Acrivos' table measures it (no FEM involved)."""
    a = math.sqrt(c / math.pi)
    ratio = (analytic.cylinder_array_drag_sangani_acrivos(c)
             / analytic.cylinder_array_drag_lubrication(c))
    return (ratio - 1.0) / ((1.0 - 2.0 * a) / a) ** 2


@pytest.mark.parametrize("c, mesh_size", [(0.75, 0.05), (0.77, 0.025)])
def test_cylinder_array_near_touching_against_lubrication(c, mesh_size):
    """F / (mu U) near touching against the two-term lubrication asymptote.

    Tolerance: the asymptote's relative remainder is O((g/a)^2); its coefficient,
    estimated without this solver from Sangani & Acrivos' c = 0.70 entry (-0.19),
    is doubled for its unknown variation with c: 8.4e-4 at c = 0.75 (g/a = 0.047),
    1.5e-4 at c = 0.77.  The discretisation error at these meshes is below 1e-6
    (c = 0.75) and 2e-6 (c = 0.77), measured by ``benchmarks/fem_near_touching.py``.
    Measured: -3.7e-4 and -5.5e-5.  The transcribed table entry at c = 0.75,
    1.263e5, is 1.0 % below the asymptote: not a reference for this test.
    """
    a = math.sqrt(c / math.pi)
    remainder = 2.0 * abs(_lubrication_remainder_coefficient(0.70)) * ((1 - 2 * a) / a)**2
    result = solve_cylinder_array(c, mesh_size)
    asymptote = analytic.cylinder_array_drag_lubrication(c)
    print(f"c = {c}: F/(mu U) = {result.F_over_mu_U:.7g}, asymptote {asymptote:.7g}, "
          f"{result.F_over_mu_U / asymptote - 1:+.2e} (bound {remainder:.1e})")
    assert result.F_over_mu_U == pytest.approx(asymptote, rel=remainder + 2e-6)


def test_cylinder_traction_drag_balances_body_force():
    """Traction-integrated drag -> f V_fluid = (1 - c) f L^2 as the mesh is refined.

    The traction of P2/P1 (P1 velocity gradient and pressure on the wall) converges
    at O(h^2); at h = L/80 the mismatch was 3e-5; bound 1e-4, and it must shrink.
    """
    results = [solve_cylinder_array(0.2, h) for h in (0.1, 0.0125)]
    mismatch = [abs(r.drag_total_traction / r.drag_body_force - 1) for r in results]
    print(f"cylinder c = 0.2: traction / body-force drag - 1 = {mismatch}")
    assert mismatch[1] < mismatch[0]
    assert mismatch[1] < 1e-4
    # the mesh area is (1 - c) L^2 up to the O(h^4) isoparametric area error
    assert results[1].fluid_volume == pytest.approx(0.8 * (200e-6)**2, rel=1e-7)


def test_sphere_array_seed_cell_quick():
    """K at c = pi/48 on two moderate meshes: converging to 2.8419, flat MINRES.

    At h = L/14 the error is 0.16 %; asserted: within 0.2 % (docs/targets.md, Zick &
    Homsy tolerance), decreasing from h = L/10, MINRES iterations under 150 at
    both, and the traction drag approaching (1 - c) f L^3.  The 0.05 % claim needs
    a finer mesh: see the slow test.
    """
    results = [solve_sphere_array(SEED_FRACTION, h) for h in (0.1, 0.07)]
    errors = [r.K / SEED_K - 1 for r in results]
    mismatch = [abs(r.drag_total_traction / r.drag_body_force - 1) for r in results]
    print(f"sphere c = pi/48: K = {[r.K for r in results]}, errors {errors}, "
          f"iterations {[r.iterations for r in results]}, traction mismatch "
          f"{mismatch}, times {[round(r.wall_time_s, 1) for r in results]} s")
    assert abs(errors[1]) < 2e-3
    assert abs(errors[1]) < abs(errors[0])
    assert all(r.iterations < 150 for r in results)
    # MINRES stops at a preconditioned residual of 1e-8; the true relative
    # residual of the dimensionless system was 3e-5 at h = L/14
    assert all(r.residual < 1e-4 for r in results)
    assert mismatch[1] < mismatch[0]
    # Darcy and K agree: k = 2 a^2 / (9 c K)
    last = results[1]
    assert last.permeability == pytest.approx(
        analytic.permeability_from_sphere_drag(last.K, last.radius, SEED_FRACTION),
        rel=1e-12)


@pytest.mark.slow
def test_sphere_array_seed_cell_within_005_percent():
    """A sharper claim than docs/targets.md's: K(pi/48) within 0.05 % of 2.8419 (h = L/22, ~1 min)."""
    result = solve_sphere_array(SEED_FRACTION, 0.045)
    print(f"sphere c = pi/48, h = 0.045: K = {result.K}, "
          f"iterations {result.iterations}, {result.wall_time_s:.1f} s")
    assert result.K == pytest.approx(SEED_K, rel=5e-4)


# h = L/20 resolves the spheres up to c = 0.343 (at L/14 the smallest sphere,
# c = 0.027, was 0.25 % off); at c = 0.45 the gap refinement sets the resolution
# (33k elements at h = L/10, 0.002 % from the table)
ZICK_HOMSY_CASES = [(c, k, 0.05) for c, k in analytic.ZICK_HOMSY_SIMPLE_CUBIC[:5]]
ZICK_HOMSY_CASES.append((0.45, 28.1, 0.1))


@pytest.mark.slow
@pytest.mark.parametrize("c, k, mesh_size", ZICK_HOMSY_CASES)
def test_sphere_array_against_zick_homsy(c, k, mesh_size):
    """docs/targets.md: within 0.2 % of Zick & Homsy's Table 2 at each tabulated c
    below touching.  Where the table has 3 significant digits (c = 0.343, 0.45)
    its rounding, half a unit of the last digit, is added to the tolerance."""
    digits_error = {15.4: 0.05 / 15.4, 28.1: 0.05 / 28.1}.get(k, 0.0)
    result = solve_sphere_array(c, mesh_size)
    print(f"c = {c}: K = {result.K}, Zick & Homsy {k}, "
          f"{(result.K / k - 1) * 100:.3f} %, {result.wall_time_s:.0f} s")
    assert result.K == pytest.approx(k, rel=2e-3 + digits_error)


def test_extrapolation_to_touching_recovers_a_polynomial_in_the_gap():
    # exact for a quadratic in g = 1 - 2a/L (to round-off, 1e-9 here)
    from reference.cases import sphere_gap
    fractions = (0.48, 0.50, 0.51, 0.52)
    values = [42.1 - 300.0 * sphere_gap(c) + 900.0 * sphere_gap(c)**2 for c in fractions]
    assert extrapolate_to_touching(fractions, values, 2) == pytest.approx(42.1, rel=1e-9)
    with pytest.raises(ValueError, match="solid_fractions"):
        extrapolate_to_touching((0.5, 0.5, 0.51), [1.0, 1.0, 2.0], 2)


# c = 0.50, 0.51, 0.52: gaps of 0.015, 0.0087 and 0.0023 L, refined by the mesh
# generator (35k, 51k and 157k elements at h = 0.15 L; the last ~4 min, 6.2 GB)
TOUCHING_FRACTIONS = (0.50, 0.51, 0.52)


@pytest.mark.slow
def test_sphere_array_touching_entry_by_extrapolation():
    """docs/targets.md's claim at Zick & Homsy's touching entry, c = pi/6, K = 42.1.

    A touching mesh is singular: K is solved at c = 0.50, 0.51, 0.52 (h = 0.15 L)
    and extrapolated to zero gap by a quadratic in g
    (:func:`reference.cases.extrapolate_to_touching`, which says why K is
    regular in g).  Tolerance: docs/targets.md's 0.2 % plus the rounding of the
    3-digit entry, 0.05 / 42.1 = 0.12 %.  The error budget, measured with
    ``benchmarks/fem_near_touching.py``, is far inside it: the extrapolation
    spread between quadratic and cubic fits over c = 0.45 (h = 0.1 L) to 0.52
    is 0.05 %, and
    refining h = 0.15 -> 0.1 L at c = 0.48, 0.50, 0.51 moves the quadratic
    through those three by -0.06 %.  Measured: 42.112, +0.03 %.
    """
    values = [solve_sphere_array(c, 0.15).K for c in TOUCHING_FRACTIONS]
    touching = extrapolate_to_touching(TOUCHING_FRACTIONS, values, 2)
    print(f"K at c = {TOUCHING_FRACTIONS}: {values}; extrapolated to pi/6: "
          f"{touching:.4f} ({(touching / 42.1 - 1) * 100:+.3f} % from 42.1)")
    assert touching == pytest.approx(42.1, rel=2e-3 + 0.05 / 42.1)


def test_drag_is_independent_of_units_and_driving():
    """F / (mu U) is dimensionless: the same for any mu, f and L, and U scales as
    f L^2 / mu (Stokes flow is linear).  The solver works in scaled variables, so
    the agreement is to round-off and MINRES-free (2D direct solve): 1e-9."""
    si = solve_cylinder_array(0.2, 0.1, viscosity=1e-3, body_force_density=50.0,
                              cell_length=200e-6)
    unit = solve_cylinder_array(0.2, 0.1, viscosity=1.0, body_force_density=1.0,
                                cell_length=1.0)
    assert si.F_over_mu_U == pytest.approx(unit.F_over_mu_U, rel=1e-9)
    assert si.superficial_velocity == pytest.approx(
        unit.superficial_velocity * 50.0 * (200e-6)**2 / 1e-3, rel=1e-9)
    assert si.drag_total_traction == pytest.approx(
        unit.drag_total_traction * 50.0 * (200e-6)**2, rel=1e-9)  # f L^2


def test_vtk_output_round_trip(tmp_path):
    result = solve_cylinder_array(0.2, 0.2)
    path = tmp_path / "cylinder.vtu"
    result.write_vtk(str(path))
    back = meshio.read(path)
    n_vertices = result.solution.velocity_basis.mesh.nvertices
    assert back.points.shape == (n_vertices, 3)
    ux = result.solution.velocity[result.solution.velocity_basis.split_indices()[0]]
    assert np.allclose(back.point_data["velocity"][:, 0], ux[:n_vertices])


@pytest.mark.parametrize("call, name", [
    (lambda: solve_sphere_array(0.53, 0.1), "solid_fraction"),
    (lambda: solve_sphere_array(SEED_FRACTION, 0.1, viscosity=0.0), "viscosity"),
    (lambda: solve_sphere_array(SEED_FRACTION, 1.5), "mesh_size"),
    (lambda: solve_cylinder_array(0.8, 0.1), "solid_fraction"),
    (lambda: solve_cylinder_array(0.2, 0.1, body_force_density=-1.0),
     "body_force_density"),
    (lambda: solve_plane_channel(-1.0, 0.1), "height"),
    (lambda: solve_duct(1.0, 1.0, 0.0), "mesh_size"),
    (lambda: solve_pipe(1.0, 0.3, viscosity=-1e-3), "viscosity"),
    (lambda: sphere_in_periodic_cube(0.1, 0.1, cell_length=0.0), "cell_length"),
])
def test_bad_input_names_the_parameter(call, name):
    with pytest.raises(ValueError, match=name):
        call()


def test_gmsh_failure_becomes_a_clear_error():
    import gmsh
    with pytest.raises(MeshGenerationError, match="gmsh failed"):
        with _gmsh_model("broken"):
            gmsh.model.mesh.setPeriodic(2, [998], [999], list(np.eye(4).ravel()))
