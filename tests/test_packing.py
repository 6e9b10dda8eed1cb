"""Tests of validation/beds/packing.py: geometry, exact volumes, CSV, and the physics of the beds."""

import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from scipy import integrate

from validation.beds.packing import Packing, packing_from_csv, radial_porosity_profile, random_packing
from validation.beds.porosity import mean_porosity_benyahia_oneil, mean_porosity_dixon, mean_porosity_foumeny

# ---------------------------------------------------------------- exact geometry


def volume_inside_cylinder_by_chords(offset, radius, cylinder_radius):
    """Independent reference: V = integral over the disk rho < R of the chord length
    2 sqrt(a^2 - d^2) of the sphere along z (d: distance to the sphere's centre in the
    xy plane), by scipy's adaptive 2D quadrature in polar coordinates (rho, theta);
    theta runs to the sphere's silhouette, where the chord has its square-root end."""

    def chord(theta, rho):
        d2 = rho**2 + offset**2 - 2.0 * rho * offset * math.cos(theta)
        return 2.0 * rho * 2.0 * math.sqrt(max(0.0, radius**2 - d2))  # 2: theta < 0 half

    def silhouette(rho):
        denominator = 2.0 * rho * offset
        if denominator == 0.0:  # centred sphere (or an offset so small the product underflows)
            return math.pi
        return math.acos(min(1.0, max(-1.0, (rho**2 + offset**2 - radius**2) / denominator)))

    lo = max(0.0, offset - radius)
    hi = min(cylinder_radius, offset + radius)
    if hi <= lo:
        return 0.0
    value, _ = integrate.dblquad(chord, lo, hi, 0.0, silhouette, epsabs=1e-14, epsrel=1e-12)
    return value


def test_single_sphere_porosity_is_exact():
    # 1 - (pi/6) dp^3 / (pi D^2 L / 4) with dp = 1, D = 2, L = 1: 1 - 1/6 = 5/6
    p = Packing([[0.0, 0.0, 0.5]], [0.5], tube_diameter=2.0, length=1.0)
    assert p.porosity() == pytest.approx(5.0 / 6.0, rel=1e-13)


def test_sphere_across_the_periodic_end_counts_once():
    # the part below z = 0 is the image entering at z = L: same porosity as a centred sphere
    p = Packing([[0.3, -0.2, 0.1]], [0.5], tube_diameter=2.0, length=1.0)
    assert p.porosity() == pytest.approx(5.0 / 6.0, rel=1e-13)


def test_simple_square_arrangement_porosity():
    # four spheres of radius a at (+-a, +-a) touching the wall of a tube of radius
    # a (1 + sqrt 2), one layer per period L = 2a: eps = 1 - 4 (4/3 pi a^3) / (pi R^2 2a)
    a = 1e-5
    tube_radius = a * (1.0 + math.sqrt(2.0))
    centres = [[sx * a, sy * a, a] for sx in (-1, 1) for sy in (-1, 1)]
    p = Packing(centres, [a] * 4, 2.0 * tube_radius, 2.0 * a)
    expected = 1.0 - 4.0 * (4.0 / 3.0) * math.pi * a**3 / (math.pi * tube_radius**2 * 2.0 * a)
    assert p.porosity() == pytest.approx(expected, rel=1e-12)
    p.validate(overlap_tolerance=1e-9)  # contacts but no overlap, up to rounding


@pytest.mark.parametrize("cylinder_radius", [0.1, 0.3, 0.49, 0.5])
def test_coaxial_sphere_volume_closed_form(cylinder_radius):
    # sphere of radius a on the axis: V(R) = 4/3 pi (a^3 - (a^2 - R^2)^(3/2)) for R <= a
    a = 0.5
    p = Packing([[0.0, 0.0, 0.0]], [a], 2.0, 1.0)
    expected = 4.0 / 3.0 * math.pi * (a**3 - (a**2 - cylinder_radius**2) ** 1.5)
    assert p.solid_volume_inside([cylinder_radius])[0] == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize(
    "offset, cylinder_radius", [(0.36, 0.2), (0.36, 0.5), (0.36, 0.8), (1.2, 1.0), (0.2, 0.25)]
)
def test_off_axis_sphere_volume_against_independent_quadrature(offset, cylinder_radius):
    # tolerance 1e-10 relative: the reference is good to ~1e-12 (epsrel), the 24-point
    # Gauss rule on the smoothed pieces to ~1e-14 (measured)
    a = 0.5
    p = Packing([[offset * 0.6, offset * 0.8, 0.0]], [a], 4.0, 1.0)
    expected = volume_inside_cylinder_by_chords(offset, a, cylinder_radius)
    assert p.solid_volume_inside([cylinder_radius])[0] == pytest.approx(expected, rel=1e-10)


@example(offset=5e-324, radius=1.0, cylinder_radius=1.0)  # found by hypothesis: a subnormal offset
@settings(max_examples=25, deadline=None)
@given(
    offset=st.floats(0.0, 2.0),
    radius=st.floats(0.05, 1.0),
    cylinder_radius=st.floats(0.01, 3.0),
)
def test_volume_inside_any_cylinder_against_independent_quadrature(offset, radius, cylinder_radius):
    p = Packing([[offset, 0.0, 0.0]], [radius], 8.0, 3.0)
    expected = volume_inside_cylinder_by_chords(offset, radius, cylinder_radius)
    # 1e-9 relative (plus 1e-15 absolute for slivers): the adaptive reference is good to
    # ~1e-12 in the worst draws seen, the Gauss rule to ~1e-14
    assert p.solid_volume_inside([cylinder_radius])[0] == pytest.approx(expected, rel=1e-9, abs=1e-15)


def test_sphere_through_the_wall_counts_only_the_part_inside():
    a, offset, tube_radius = 0.5, 0.8, 1.0
    p = Packing([[offset, 0.0, 0.5]], [a], 2.0 * tube_radius, 1.0)
    inside = volume_inside_cylinder_by_chords(offset, a, tube_radius)
    assert p.porosity() == pytest.approx(1.0 - inside / (math.pi * tube_radius**2), rel=1e-10)
    assert inside < 4.0 / 3.0 * math.pi * a**3


# ---------------------------------------------------------------- input checks


@pytest.mark.parametrize(
    "centres, radii, message",
    [
        ([[0.0, 0.0]], [0.5], "shape"),
        ([[0.0, 0.0, 0.0]], [0.5, 0.5], "radii must have shape"),
        ([[0.0, 0.0, 0.0]], [-0.5], "sphere 0"),
        ([[0.0, np.nan, 0.0]], [0.5], "finite"),
    ],
)
def test_packing_rejects_bad_arrays(centres, radii, message):
    with pytest.raises(ValueError, match=message):
        Packing(centres, radii, 2.0, 1.0)


def test_packing_is_read_only():
    p = Packing([[0.0, 0.0, 0.5]], [0.5], 2.0, 1.0)
    with pytest.raises(ValueError):
        p.centres[0, 0] = 1.0


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(d_ratio=2.9), "d_ratio"),
        (dict(d_ratio=20.5), "d_ratio"),
        (dict(particle_diameter=0.0), "particle_diameter"),
        (dict(length=1e-6), "length"),
        (dict(seed=-1), "seed"),
        (dict(growth_rate=2.0), "growth_rate"),
        (dict(solid_fraction=0.0), "solid_fraction"),
        (dict(solid_fraction=0.7), "solid_fraction"),
        (dict(solid_fraction=float("nan")), "solid_fraction"),
    ],
)
def test_random_packing_rejects_bad_parameters(kwargs, name):
    args = dict(d_ratio=5.0, particle_diameter=1e-5, length=3e-5, seed=0) | kwargs
    with pytest.raises(ValueError, match=name):
        random_packing(**args)


# ---------------------------------------------------------------- generated beds

DP = 26.5e-6  # m, the seed's Figure 8


@pytest.fixture(scope="module")
def bed_5_2():
    return random_packing(5.2, DP, 6.0 * DP, seed=0)


@pytest.fixture(scope="module")
def bed_7_5():
    return random_packing(7.5, DP, 4.0 * DP, seed=0)


def test_same_seed_same_packing_other_seed_other_packing():
    first = random_packing(4.0, DP, 3.0 * DP, seed=11)
    again = random_packing(4.0, DP, 3.0 * DP, seed=11)
    other = random_packing(4.0, DP, 3.0 * DP, seed=12)
    np.testing.assert_array_equal(first.centres, again.centres)
    np.testing.assert_array_equal(first.radii, again.radii)
    assert first.n_spheres != other.n_spheres or not np.array_equal(first.centres, other.centres)


def test_a_packing_at_a_solid_fraction_has_the_sphere_count_nearest_it_and_no_overlap():
    bed = random_packing(5.2, DP, 2.2 * DP, seed=0, solid_fraction=0.5)
    sphere_share = (np.pi / 6.0 * DP**3) / bed.tube_volume
    # the count is the nearest integer: the fraction is off by at most half a sphere's share
    assert abs((1.0 - bed.porosity()) - 0.5) <= 0.5 * sphere_share
    np.testing.assert_array_equal(bed.radii, 0.5 * DP)
    bed.validate()


def test_a_solid_fraction_the_tube_cannot_reach_says_where_it_jammed():
    # this tube jams at a solid fraction of about 0.58 (its wall layer is loose); 0.64 is bulk RCP
    with pytest.raises(ValueError, match=r"solid_fraction = 0.64: .* jammed at 0\.5"):
        random_packing(5.2, DP, 2.2 * DP, seed=0, solid_fraction=0.64)


def test_generated_bed_has_the_asked_geometry(bed_5_2):
    assert bed_5_2.tube_diameter == pytest.approx(5.2 * DP, rel=1e-14)
    assert bed_5_2.length == pytest.approx(6.0 * DP, rel=1e-14)
    assert bed_5_2.d_ratio == pytest.approx(5.2, rel=1e-14)
    np.testing.assert_array_equal(bed_5_2.radii, 0.5 * DP)


def test_generated_bed_has_no_overlap_and_stays_in_the_tube(bed_5_2):
    # LS is exact and the spheres were shrunk from their jammed size: zero tolerance
    bed_5_2.validate(overlap_tolerance=0.0)
    assert bed_5_2.max_overlap() <= 0.0
    assert np.all(bed_5_2.radial_offsets() + bed_5_2.radii <= 0.5 * bed_5_2.tube_diameter)
    assert np.all((bed_5_2.centres[:, 2] >= 0) & (bed_5_2.centres[:, 2] < bed_5_2.length))


def test_radial_profile_area_weighted_mean_is_the_porosity(bed_5_2):
    radius = 0.5 * bed_5_2.tube_diameter
    width = 0.07 * DP  # does not divide D/2 = 2.6 dp: the last annulus is narrower
    for kwargs, edges in (
        (dict(n_bins=37), np.linspace(0.0, radius, 38)),
        (dict(bin_width=width), np.append(np.arange(0.0, radius, width), radius)),
    ):
        w, eps = radial_porosity_profile(bed_5_2, **kwargs)
        np.testing.assert_allclose(w, 0.5 * (edges[:-1] + edges[1:]), rtol=1e-12)
        rho = radius - edges
        area = math.pi * (rho[:-1] ** 2 - rho[1:] ** 2)
        assert np.sum(eps * area) / (math.pi * radius**2) == pytest.approx(bed_5_2.porosity(), rel=1e-12)


def test_radial_profile_is_one_at_the_wall(bed_5_2):
    # in a shell of depth delta the solid fraction of spheres touching the wall is O(delta)
    w, eps = radial_porosity_profile(bed_5_2, bin_width=1e-4 * DP)
    assert eps[0] > 1.0 - 1e-3
    assert np.all((eps >= -1e-12) & (eps <= 1.0 + 1e-12))


def test_radial_profile_rejects_bad_bins(bed_5_2):
    with pytest.raises(ValueError, match="exactly one"):
        radial_porosity_profile(bed_5_2)
    with pytest.raises(ValueError, match="n_bins"):
        radial_porosity_profile(bed_5_2, n_bins=0)
    with pytest.raises(ValueError, match="bin_width"):
        radial_porosity_profile(bed_5_2, bin_width=bed_5_2.tube_diameter)


def porosity_correlations(d_ratio):
    # validation/porosity.py: seed eq 7 (Foumeny), Dixon (1988), Benyahia & O'Neill (fluids)
    return {
        "Foumeny": mean_porosity_foumeny(d_ratio),
        "Dixon": mean_porosity_dixon(d_ratio),
        "Benyahia-O'Neill": mean_porosity_benyahia_oneil(d_ratio),
    }


@pytest.mark.parametrize("bed_name, d_ratio", [("bed_5_2", 5.2), ("bed_7_5", 7.5)])
def test_mean_porosity_against_correlations(request, bed_name, d_ratio):
    # Tolerance 0.03: the measured porosities the correlations were fitted to scatter by
    # about +-0.02-0.03 around them at these D/dp (random loose to dense packing), and
    # the three correlations differ from each other by up to 0.02 here.
    bed = request.getfixturevalue(bed_name)
    eps = bed.porosity()
    for name, value in porosity_correlations(d_ratio).items():
        assert abs(eps - value) < 0.03, f"D/dp = {d_ratio}: porosity {eps:.4f}, {name} {value:.4f}"


def test_radial_profile_oscillates_like_a_real_bed(bed_7_5):
    w, eps = radial_porosity_profile(bed_7_5, bin_width=0.02 * DP)
    w = w / DP
    near = (w > 0.2) & (w < 0.8)
    w_min1 = w[near][np.argmin(eps[near])]
    eps_min1 = eps[near].min()
    second = (w > 1.1) & (w < 1.9)
    w_min2 = w[second][np.argmin(eps[second])]
    # First minimum: the wall layer of centres sits at 0.5 dp, de Klerk's parabola puts
    # the minimum at 0.59 dp (value 0.25), Mueller's J0 at 0.55 dp at D/dp = 7.5;
    # allowed: 0.45-0.65 dp (the geometric 0.5 dp to de Klerk, +-0.05 for the 0.02 dp
    # bins and the scatter of their data).
    assert 0.45 <= w_min1 <= 0.65, w_min1
    # Measured minima of real beds are 0.2-0.3 (de Klerk 0.25, Mueller 0.18 here).
    assert 0.15 <= eps_min1 <= 0.30, eps_min1
    # Period: de Klerk's cosine has 0.87 dp, Mueller's first two J0 minima are 0.90 dp
    # apart at this D/dp; require 0.75-1.0 dp.
    assert 0.75 <= w_min2 - w_min1 <= 1.0, (w_min1, w_min2)


# ---------------------------------------------------------------- CSV


def test_csv_round_trip_is_exact(tmp_path, bed_5_2):
    path = tmp_path / "bed.csv"
    bed_5_2.to_csv(path)
    back = packing_from_csv(path)
    np.testing.assert_array_equal(back.centres, bed_5_2.centres)
    np.testing.assert_array_equal(back.radii, bed_5_2.radii)
    assert back.tube_diameter == bed_5_2.tube_diameter
    assert back.length == bed_5_2.length


def write_csv(path, rows, header=("# tube_diameter_m = 4.0", "# length_m = 3.0")):
    path.write_text("\n".join([*header, "x,y,z,r", *(",".join(str(v) for v in row) for row in rows)]) + "\n")
    return path


GOOD_ROWS = [(0.0, 0.0, 0.5, 0.5), (1.0, 0.0, 0.5, 0.5), (-1.0, 0.0, 2.5, 0.5)]


def test_csv_overlap_names_both_spheres(tmp_path):
    rows = [*GOOD_ROWS, (0.0, 0.0, 1.4, 0.5)]  # 0.1 dp into sphere 0
    with pytest.raises(ValueError, match=r"spheres 0 and 3 overlap by 0\.1"):
        packing_from_csv(write_csv(tmp_path / "a.csv", rows))


def test_csv_overlap_across_the_periodic_end(tmp_path):
    rows = [*GOOD_ROWS[:2], (-1.0, 0.0, 0.1, 0.5), (-1.0, 0.0, 2.95, 0.5)]  # 0.15 apart through z = 0
    with pytest.raises(ValueError, match="spheres 2 and 3 overlap"):
        packing_from_csv(write_csv(tmp_path / "b.csv", rows))


def test_sphere_longer_than_the_period_is_named():
    p = Packing([[0.0, 0.0, 0.1], [1.0, 0.0, 0.1]], [0.5, 0.4], tube_diameter=4.0, length=0.9)
    with pytest.raises(ValueError, match="sphere 0 .* overlaps its own periodic image"):
        p.validate()


def test_csv_sphere_through_the_wall_is_named(tmp_path):
    rows = [*GOOD_ROWS, (0.0, 1.6, 1.5, 0.5)]  # reaches r = 2.1 > D/2 = 2
    with pytest.raises(ValueError, match="sphere 3 .* sticks through the tube wall"):
        packing_from_csv(write_csv(tmp_path / "c.csv", rows))


def test_csv_sphere_outside_the_segment_is_named(tmp_path):
    rows = [*GOOD_ROWS, (0.0, -1.0, 3.2, 0.5)]
    with pytest.raises(ValueError, match="sphere 3: z = 3.2"):
        packing_from_csv(write_csv(tmp_path / "d.csv", rows))


def test_csv_within_tolerance_is_accepted(tmp_path):
    rows = [*GOOD_ROWS, (0.0, 0.0, 1.5 - 1e-6, 0.5)]  # overlap 1e-6 dp < 1e-4 dp
    assert packing_from_csv(write_csv(tmp_path / "e.csv", rows)).n_spheres == 4


def test_csv_geometry_from_arguments_and_conflicts(tmp_path):
    path = write_csv(tmp_path / "f.csv", GOOD_ROWS, header=())
    with pytest.raises(ValueError, match="tube_diameter"):
        packing_from_csv(path)
    assert packing_from_csv(path, tube_diameter=4.0, length=3.0).length == 3.0
    with pytest.raises(ValueError, match="disagrees"):
        packing_from_csv(write_csv(tmp_path / "g.csv", GOOD_ROWS), tube_diameter=5.0)


def test_csv_bad_columns_and_values(tmp_path):
    path = tmp_path / "h.csv"
    path.write_text("# tube_diameter_m = 4\n# length_m = 3\nx,y,z\n0,0,0\n")
    with pytest.raises(ValueError, match="lacks column"):
        packing_from_csv(path)
    with pytest.raises(ValueError, match="sphere 1 "):
        packing_from_csv(write_csv(tmp_path / "i.csv", [GOOD_ROWS[0], (1.0, "abc", 0.5, 0.5)]))


def test_a_run_that_jams_without_spheropack_saying_so_is_kept():
    # D/dp = 5.2, L = 3.05 d_p, seed 0: a run stops at the collision cap with a reduced
    # pressure of ~1e16 (jammed in substance); before JAMMED_REDUCED_PRESSURE this raised
    from validation.beds.packing import JAMMED_REDUCED_PRESSURE

    bed = random_packing(5.2, DP, 3.05 * DP, seed=0)
    assert JAMMED_REDUCED_PRESSURE >= 1e12
    bed.validate(overlap_tolerance=0.0)
    assert bed.max_overlap() <= 0.0
    assert np.all(bed.radial_offsets() + bed.radii <= 0.5 * bed.tube_diameter)
    assert 0.38 < bed.porosity() < 0.46  # the seed's 5.2 beds, Foumeny 0.42-0.44
