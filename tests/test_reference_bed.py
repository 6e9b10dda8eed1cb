"""Verification of the packed-tube Stokes solver (reference.meshes.packed_tube, reference.bed).

Each test checks the solver against something outside it that it could miss: the
Hagen-Poiseuille permeability of the empty tube, the resistance of one sphere on the
tube axis (bracketed by low-Reynolds-number theory), the exact fluid volume when
spheres cross the periodic planes, and the force balance.  Together about 20 s on one
core.
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reference.bed import solve_packed_tube
from reference.meshes import periodic_plane_shift, shrink_spheres

RADIUS = 100e-6  # tube radius R, m (the seed's D = 200 um)


def test_empty_tube_is_hagen_poiseuille():
    # k = mu U / f with U = f R^2 / (8 mu): k = R^2 / 8 (Hagen-Poiseuille; White, Viscous
    # Fluid Flow, 3rd ed., eq. 3-52).  The curved P2 pipe of reference.circular_pipe is
    # within 1.1e-4 at h = R / 4 (validation.backends); this mesh, h = R / 4, gave 1.6e-5.
    result = solve_packed_tube(RADIUS, 1.5 * RADIUS, np.zeros((0, 3)), np.zeros(0), 0.25)
    assert result.permeability / (RADIUS**2 / 8.0) - 1.0 == pytest.approx(0.0, abs=1.1e-4)
    assert result.drag_spheres == 0.0
    # wall traction from the P2 velocity gradient (one order below the velocity):
    # measured 2e-3 below the force balance f V_fluid at this mesh
    assert result.drag_total_traction / result.drag_body_force == pytest.approx(1.0, abs=5e-3)


def test_one_sphere_on_the_axis_is_within_the_theoretical_bracket():
    """A fixed sphere of radius a on the axis, spheres every L along it (L = 1.5 R).

    Extra pressure drop of a fixed particle in Poiseuille flow, to leading order
    (Lorentz reciprocal theorem; Happel & Brenner, *Low Reynolds Number
    Hydrodynamics*, 1965, sec. 7-4): dP+ pi R^2 = F u(axis) / U = 2 F, with the drag
    F = 6 pi mu a (2 U) K.  Then dP/L = 8 mu U / R^2 (1 + 3 a K / L), i.e.
    k / (R^2 / 8) = 1 / (1 + 3 a K / L).  The wall factor K lies between the Faxen
    value 1 - 2 lambda^2 / 3 (unbounded Poiseuille flow; the wall only adds
    dissipation) and the first-reflection value 1 / (1 - 2.10444 lambda) for a sphere
    on a tube's axis (Faxen / Bohlin coefficient, Happel & Brenner ch. 7; recalled, the
    equation number not checked), lambda = a / R = 0.15: K in [0.985, 1.461]; the
    bracket is taken as K in [0.97, 1.47] for the O(lambda^2) terms of the
    pressure-drop relation.  The images' interaction decays as exp(-4.47 L / R) ~ 1e-3
    (real part 4.466 of the slowest Stokes eigenmode of a tube, recalled).  Measured:
    0.7017 at h = 0.5 d_p, 0.7032 at 0.35 d_p (the bracket is 0.695 ... 0.775; a
    wrong U normalisation, 4 / pi, or a missing sphere, k = R^2 / 8, fall outside).
    """
    lam, length = 0.15, 1.5 * RADIUS
    a = lam * RADIUS
    shrink = 0.01
    result = solve_packed_tube(RADIUS, length, [[0.0, 0.0, 0.5 * length]], [a / (1.0 - shrink)], 0.5,
                               shrink=shrink)
    ratio = result.permeability / (RADIUS**2 / 8.0)
    low, high = (1.0 / (1.0 + 3.0 * a * k / length) for k in (1.47, 0.97))
    assert low < ratio < high, f"k / (R^2/8) = {ratio:.4f}, expected in ({low:.4f}, {high:.4f})"
    # the traction on the sphere and the wall balances the driving (to the
    # discretisation error of the traction integral: measured -0.7 % here)
    assert result.drag_total_traction / result.drag_body_force == pytest.approx(1.0, abs=0.02)


def test_spheres_crossing_the_periodic_planes_keep_the_exact_fluid_volume():
    # One sphere crosses z = 0, one z = L: each is cut out with its image.  Without the
    # images the fluid volume would be off by their two caps beyond the planes, 4.8e-3
    # of it here; the curved P2 geometry (4 elements straightened) was 5.3e-4 above
    # the exact volume at h = 0.4 d_p (measured), hence the tolerance 1e-3.
    d = 0.6 * RADIUS
    length = 2.0 * d
    centres = [[0.4 * RADIUS, 0.0, 0.05 * d], [-0.4 * RADIUS, 0.0, 1.95 * d], [0.0, 0.45 * RADIUS, d]]
    radii = [0.3 * d, 0.3 * d, 0.3 * d]
    result = solve_packed_tube(RADIUS, length, centres, radii, 0.4, shrink=0.01)
    assert result.n_spheres == 3
    assert result.porosity_mesh == pytest.approx(result.porosity_exact, rel=1e-3)
    assert result.drag_total_traction / result.drag_body_force == pytest.approx(1.0, abs=0.02)
    assert 0.0 < result.permeability < RADIUS**2 / 8.0


def test_shrink_spheres_reports_the_narrowest_gaps():
    # two touching spheres of radius r shrunk by s: gap 2 s r; sphere touching the wall: s r
    r = 0.25 * RADIUS
    centres = [[0.0, RADIUS - r, 0.5 * RADIUS], [0.0, RADIUS - 3 * r, 0.5 * RADIUS]]
    bed = shrink_spheres(RADIUS, 2.0 * RADIUS, centres, [r, r], shrink=0.02)
    assert bed.smallest_sphere_gap == pytest.approx(0.04 * r)
    assert bed.smallest_wall_gap == pytest.approx(0.02 * r)
    solid = 2 * 4.0 / 3.0 * math.pi * (0.98 * r) ** 3
    assert bed.porosity == pytest.approx(1.0 - solid / (math.pi * RADIUS**2 * 2.0 * RADIUS))


@pytest.mark.parametrize("kwargs, match", [
    (dict(shrink=0.0), "shrink must lie in"),
    (dict(tube_radius=-1.0), "tube_radius must be > 0"),
    (dict(length=0.0), "length must be > 0"),
    (dict(centres=[[0.0, 0.0, 3 * RADIUS]]), "outside \\[0, length"),
    (dict(centres=[[0.8 * RADIUS, 0.0, RADIUS]]), "reaches the tube wall"),
    (dict(centres=[[0.0, 0.0, RADIUS], [0.0, 0.0, 1.2 * RADIUS]], radii=[0.3 * RADIUS] * 2),
     "spheres 0 and 1 overlap"),
    (dict(length=0.5 * RADIUS, centres=[[0.0, 0.0, 0.2 * RADIUS]]), "meets its own periodic image"),
    (dict(radii=[-1.0]), "radii finite and > 0"),
])
def test_bad_beds_are_refused_naming_the_parameter(kwargs, match):
    arguments = dict(tube_radius=RADIUS, length=2.0 * RADIUS, centres=[[0.0, 0.0, RADIUS]],
                     radii=[0.3 * RADIUS], shrink=0.01)
    arguments.update(kwargs)
    with pytest.raises(ValueError, match=match):
        shrink_spheres(**arguments)


def _plane_clearances(length, z, radii):
    """Distance of each sphere's poles from the nearest periodic plane (z in [0, L))."""
    return np.minimum(np.abs(z - radii), np.abs(z + radii - length))


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(st.floats(0.0, 0.999), st.floats(0.05, 0.3)), min_size=0, max_size=40),
       st.floats(1e-6, 1e-3))
def test_the_plane_shift_clears_every_pole_and_is_zero_when_nothing_needs_it(spheres, clearance):
    length = 1.0
    z = np.array([zi for zi, _ in spheres])
    radii = np.array([r for _, r in spheres])
    shift = periodic_plane_shift(length, z, radii, clearance)
    assert 0.0 <= shift < length
    moved = np.mod(z + shift, length)
    assert np.all(_plane_clearances(length, moved, radii) >= clearance)
    if np.all(_plane_clearances(length, z, radii) >= clearance):
        assert shift == 0.0


def test_a_sphere_pole_on_a_periodic_plane_moves_the_origin_not_the_answer():
    # One sphere on the axis (as in the bracket test) whose shrunk pole lies 1e-10 m above
    # z = 0: shrink_spheres refuses that slice (sliver faces), packed_tube translates it.
    # A translated periodic slice is the same flow, so k equals the centred sphere's up to
    # the mesh's dependence on where the planes cut the sphere: measured at h = 0.35 d_p,
    # k / (R^2 / 8) = 0.70323 / 0.70300 / 0.70320 with the sphere at L / 2, L / 4 and its pole
    # 0.1 d_p from z = 0 (0.03 % spread; 1 % at h = 0.5 d_p, 0.01 % at 0.25), so 0.3 % here.
    length, shrink = 1.5 * RADIUS, 0.01
    a = 0.15 * RADIUS
    pole = [[0.0, 0.0, a + 1e-10]]
    with pytest.raises(ValueError, match="periodic plane"):
        shrink_spheres(RADIUS, length, pole, [a / (1.0 - shrink)], shrink=shrink)
    shifted = solve_packed_tube(RADIUS, length, pole, [a / (1.0 - shrink)], 0.35, shrink=shrink)
    centred = solve_packed_tube(RADIUS, length, [[0.0, 0.0, 0.5 * length]], [a / (1.0 - shrink)], 0.35,
                                shrink=shrink)
    assert 0.0 < shifted.z_shift < 0.01 * length and centred.z_shift == 0.0
    assert shifted.permeability / centred.permeability == pytest.approx(1.0, abs=3e-3)
    assert shifted.porosity_exact == pytest.approx(centred.porosity_exact, rel=1e-12)


def test_bad_mesh_size_is_refused():
    with pytest.raises(ValueError, match="mesh_size must lie in"):
        solve_packed_tube(RADIUS, RADIUS, [[0.0, 0.0, 0.5 * RADIUS]], [0.2 * RADIUS], 1.5)


def test_bad_contact_size_is_refused():
    with pytest.raises(ValueError, match="contact_size must lie in"):
        solve_packed_tube(RADIUS, RADIUS, [[0.0, 0.0, 0.5 * RADIUS]], [0.2 * RADIUS], 0.5, contact_size=0.6)
