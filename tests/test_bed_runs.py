"""Unit tests of the bed pipeline (validation.beds, validation.adapters.sph_bed).

The Darcy fit, radial binning, the tube superficial velocity, the bed set-up, and one smoke
run of the whole pipeline (plumbing only)."""

import math

import numpy as np
import pytest

from validation.adapters import sph_bed as bed_runs
from validation.beds.correlations import correlation_column
from validation.beds.darcy import darcy_fit
from validation.beds.geometry import case_packing, minimum_periodic_cells, sph_bed_geometry, sph_lattice
from validation.beds.profiles import radial_bins
from validation.cases import PackedBed

# --- Darcy fit -------------------------------------------------------------------------

def test_darcy_fit_exact_line_through_origin():
    mu, k = 1e-3, 2.5e-12
    u = np.array([0.25, 0.5, 0.75, 1.0]) * 1e-4
    fit = darcy_fit(u, mu * u / k, mu)
    assert fit["slope"] == pytest.approx(mu / k, rel=1e-12)
    assert fit["permeability"] == pytest.approx(k, rel=1e-12)
    assert fit["r2"] == pytest.approx(1.0, abs=1e-12)


def test_darcy_fit_noisy_data_r2_below_one():
    rng = np.random.default_rng(1)
    u = np.linspace(0.25, 1.0, 6)
    g = 4.0 * u * (1.0 + 0.05 * rng.standard_normal(u.size))
    fit = darcy_fit(u, g, 1.0)
    assert 0.8 < fit["r2"] < 1.0
    assert fit["slope"] == pytest.approx(4.0, rel=0.1)


def test_darcy_fit_offset_line_is_penalised():
    # a line that does not pass through the origin: the fit through 0 is poor
    u = np.linspace(0.25, 1.0, 4)
    assert darcy_fit(u, 1.0 + 0.1 * u, 1.0)["r2"] < 0.0


def test_darcy_fit_rejects_bad_input():
    with pytest.raises(ValueError):
        darcy_fit([1.0], [1.0], 1.0)
    with pytest.raises(ValueError):
        darcy_fit([1.0, np.nan], [1.0, 2.0], 1.0)


# --- radial binning --------------------------------------------------------------------

def _cross_section(diameter, n):
    """Points of a fine square lattice inside the circle of ``diameter`` centred at (D/2, D/2)."""
    s = diameter / n
    x = (np.arange(n) + 0.5) * s
    xx, yy = np.meshgrid(x, x, indexing="ij")
    pts = np.column_stack([xx.ravel(), yy.ravel(), np.zeros(xx.size)])
    r = np.hypot(pts[:, 0] - diameter / 2, pts[:, 1] - diameter / 2)
    return pts[r < diameter / 2], s * s


def test_radial_bins_synthetic_field():
    diameter = 2e-4
    pts, area = _cross_section(diameter, 400)
    wall = diameter / 2 - np.hypot(pts[:, 0] - diameter / 2, pts[:, 1] - diameter / 2)
    bins = radial_bins(pts, wall, area, diameter, bin_width=diameter / 20)
    # a field equal to the wall distance averages to the area-weighted centre of each annulus
    edges = np.linspace(0.0, diameter / 2, 11)
    outer, inner = diameter / 2 - edges[:-1], diameter / 2 - edges[1:]
    exact = diameter / 2 - (2.0 / 3.0) * (outer ** 3 - inner ** 3) / (outer ** 2 - inner ** 2)
    assert bins["distance"] == pytest.approx(0.5 * (edges[:-1] + edges[1:]))
    assert bins["mean"] == pytest.approx(exact, rel=2e-3)
    # points fill each annulus: fraction 1, and density = mean x fraction
    assert bins["fraction"] == pytest.approx(np.ones(10), abs=0.02)
    assert bins["density"] == pytest.approx(bins["mean"] * bins["fraction"], rel=1e-12)
    assert bins["count"].sum() == pts.shape[0]


def test_radial_bins_half_filled_annulus_and_empty_bin():
    diameter = 2e-4
    pts, area = _cross_section(diameter, 300)
    keep = pts[:, 0] < diameter / 2  # half of every annulus
    bins = radial_bins(pts[keep], np.full(keep.sum(), 3.0), area, diameter, bin_width=diameter / 10)
    assert bins["fraction"] == pytest.approx(np.full(5, 0.5), abs=0.03)
    assert bins["mean"] == pytest.approx(np.full(5, 3.0))
    empty = radial_bins(pts[:1], [1.0], area, diameter, bin_width=diameter / 10)
    assert np.isnan(empty["mean"]).sum() == 4
    with pytest.raises(ValueError):
        radial_bins(pts, np.zeros(len(pts)), area, diameter, bin_width=diameter)


# --- tube superficial velocity -----------------------------------------------------------

def test_tube_superficial_velocity_uniform_plug():
    # A uniform velocity u0 filling the tube: the solver's box average is u0 pi/4, the
    # tube superficial velocity is u0 again.
    diameter, n, u0 = 2e-4, 200, 3e-4
    pts, area = _cross_section(diameter, n)
    spacing = diameter / n
    length = 10 * spacing
    volume = area * spacing
    layers = 10
    box_average = u0 * volume * pts.shape[0] * layers / (diameter * diameter * length)
    assert box_average == pytest.approx(u0 * math.pi / 4, rel=2e-3)
    assert bed_runs.tube_superficial_velocity(box_average, diameter) == pytest.approx(u0, rel=2e-3)
    assert bed_runs.tube_superficial_velocity(1.0, 1.0) == pytest.approx(4 / math.pi)


# --- set-up ----------------------------------------------------------------------------

def test_minimum_periodic_cells_exceeds_twice_the_cutoff():
    cells = minimum_periodic_cells(1.5)
    assert cells * 1.0 > 2 * (3 * 1.5 + 1.5)


def test_body_accelerations_follow_darcy():
    case = PackedBed(diameter_ratio=5.2, superficial_velocity=1e-4)
    g = bed_runs.body_accelerations(case, 2e-12, (0.5, 1.0))
    assert bed_runs.target_fractions(3).tolist() == [0.5, 1.0]
    assert g == pytest.approx(case.viscosity * np.array([0.5e-4, 1e-4]) / (2e-12 * case.density))


def test_step_caps_coarse_only():
    assert bed_runs.step_caps(16) == bed_runs.COARSE_STEP_CAPS
    assert bed_runs.step_caps(32) == (None, None)


def test_sph_lattice_fits_the_slice_it_is_given():
    # a slice shorter than the neighbour search's 13 spacings is repeated; the spacing is
    # adjusted so that the box is a whole number of them, within half a spacing of the asked one
    for length, n in ((5.867e-5, 32), (1.25e-4, 24), (1.25e-4, 80), (8.46e-5, 24), (3e-5, 16)):
        lattice = sph_lattice(length, 2e-4, n)
        assert lattice.cells_along >= minimum_periodic_cells()
        assert lattice.box_length == pytest.approx(lattice.periods * length, rel=1e-12)
        assert abs(lattice.particles_across(2e-4) / n - 1) <= 0.5 / lattice.cells_along + 1e-12
        assert lattice.box_side >= 2e-4 > lattice.box_side - lattice.spacing
        assert lattice.periods == 1 or (lattice.periods - 1) * length < minimum_periodic_cells() * 2e-4 / n
    # 3.25 dp at D/dp = 5.2 is 0.625 n spacings: the asked resolution exactly, one period
    exact = sph_lattice(3.25 * 2e-4 / 5.2, 2e-4, 80)
    assert (exact.periods, exact.cells_along, exact.cells_across) == (1, 50, 80)
    with pytest.raises(ValueError, match="slice_length"):
        sph_lattice(float("nan"), 2e-4, 16)


def test_the_packing_is_the_cases_at_every_resolution():
    pytest.importorskip("spheropack")
    case = PackedBed(diameter_ratio=5.2)
    packing, _ = case_packing(case)
    assert packing.length == pytest.approx(case.length_in_particle_diameters * case.particle_diameter, rel=1e-12)
    for n in (16, 24, 31):
        geometry = sph_bed_geometry(case, n)
        assert (geometry.packing.centres == packing.centres).all()
        # the spheres of each copy, on the box's axis (x = y = box side / 2)
        copies = geometry.spheres.reshape(geometry.lattice.periods, -1, 4)
        for k, copy in enumerate(copies):
            assert copy[:, 0] == pytest.approx(packing.centres[:, 0] + geometry.axis_xy[0])
            assert copy[:, 2] == pytest.approx(packing.centres[:, 2] + k * packing.length)


def test_a_csv_bed_of_any_length_gets_a_lattice(tmp_path):
    from validation.beds.packing import Packing

    path = tmp_path / "bed.csv"
    # one sphere on the axis of a 200 um tube, 130.3 um long (not a multiple of 200/16 um)
    Packing([[0.0, 0.0, 5e-5]], [2e-5], tube_diameter=2e-4, length=1.303e-4).to_csv(path)
    case = PackedBed(diameter_ratio=5.0, length_in_particle_diameters=1.303e-4 / 4e-5, sphere_centres_csv=str(path))
    geometry = sph_bed_geometry(case, 16)
    # 10.4 spacings of 12.5 um, under the 13 the neighbour search needs: two copies, 21 spacings
    assert geometry.lattice.periods == 2 and geometry.length == pytest.approx(2 * 1.303e-4)
    assert geometry.length == pytest.approx(geometry.lattice.cells_along * geometry.spacing)
    np.testing.assert_allclose(geometry.spheres, [[*geometry.axis_xy, 5e-5, 2e-5], [*geometry.axis_xy, 5e-5 + 1.303e-4, 2e-5]])


@pytest.mark.parametrize("diameter_ratio, across", [(5.2, 40), (7.5, 48)])
def test_the_memory_estimate_counts_the_particles_a_bed_run_makes(diameter_ratio, across):
    # validation.adapters.sph.bed_particles, against the simulation run_packed_bed builds
    pytest.importorskip("spheropack")
    import sph.setups
    from validation.adapters.sph import bed_particles
    from validation.beds.porosity import mean_porosity_foumeny
    from validation.study.instances import paper_bed

    case = paper_bed(diameter_ratio)
    geometry = sph_bed_geometry(case, across)
    sim = sph.setups.tube_segment(geometry.lattice.particles_across(geometry.tube_diameter), geometry.tube_diameter,
                                  geometry.length, spheres=geometry.spheres, **bed_runs.BED_SPH_PARAMETERS)
    fluid, dummies = bed_particles(case, across)
    # the fluid is Foumeny's porosity of the tube: off by the packing's own porosity, and by the
    # lattice's staircase, which at 40 across and more is under 2 % (5.2 at 32: 1.6 %, docs/2026-12-25-sph-bed-memory.md)
    porosity_ratio = mean_porosity_foumeny(diameter_ratio) / geometry.packing.porosity()
    assert fluid / sim.n_fluid == pytest.approx(porosity_ratio, rel=0.02)
    # shells counted as if no two spheres touched: -5 / +3 % at 32-349 across on 5.2-15.1 (same note)
    assert dummies / len(sim.walls.lattice_points) == pytest.approx(1.0, abs=0.06)


# --- smoke run ---------------------------------------------------------------------------

@pytest.mark.filterwarnings("ignore")
def test_anderson_and_time_stepping_give_one_permeability():
    """The two ways to a bed run's steady state find the same fixed point (the coarse
    D/dp = 5.2 bed, 24 across, one force): the time-stepped run stops when U changes by
    less than STEADY_TOLERANCE per window, so the two permeabilities agree to that; the
    accelerated solve takes several times fewer steps (4 x on the study bed at 64 across,
    docs/2026-12-17-sph-bed-sweep.md)."""
    pytest.importorskip("spheropack")
    case = PackedBed(diameter_ratio=5.2, superficial_velocity=1e-4)
    accelerated = bed_runs.run_packed_bed(case, 24, solver="anderson")
    stepped = bed_runs.run_packed_bed(case, 24, solver="time-stepping")
    assert accelerated["all_steady"] and stepped["all_steady"]
    assert accelerated["fixed_point_residual_per_velocity"][0] < 1e-4
    assert stepped["fixed_point_residual_per_velocity"] == [None]
    assert accelerated["permeability"] == pytest.approx(stepped["permeability"], rel=bed_runs.STEADY_TOLERANCE)
    assert accelerated["iterations"] < stepped["iterations"] / 3


def test_run_packed_bed_smoke():
    """Plumbing only: a very coarse bed (16 across D), 4 steps per run, 2 body forces.

    Checks that the record has every quantity, finite and of the right shape; it says
    nothing about the accuracy of the permeability (nowhere near steady).
    """
    pytest.importorskip("spheropack")
    case = PackedBed(diameter_ratio=5.2, superficial_velocity=1e-4, body_forces=2)
    record = bed_runs.run_packed_bed(case, 16, max_steps_per_velocity=4)
    for key in ("porosity", "sph_porosity", "permeability", "darcy_r2", "ergun_permeability",
                "pressure_gradient", "wall_time_s", "k_reichelt", "k_foumeny"):
        assert math.isfinite(record[key]), key
    parts = record["geometry_wall_s"] + record["setup_wall_s"] + record["solve_wall_s"]
    assert min(record["geometry_wall_s"], record["setup_wall_s"], record["solve_wall_s"]) > 0
    assert parts <= record["wall_time_s"]
    assert 0.3 < record["porosity"] < 0.6
    assert record["permeability"] > 0 and record["darcy_r2"] <= 1.0
    assert len(record["darcy_velocity"]) == len(record["darcy_pressure_gradient"]) == 2
    assert record["iterations"] <= 2 * 4  # two runs of at most 4 steps
    assert record["steady_solver"] == "anderson" and len(record["fixed_point_residual_per_velocity"]) == 2
    assert record["bed_length"] == pytest.approx(case.length_in_particle_diameters * case.particle_diameter)
    assert record["sph_periods"] == 2 and math.isfinite(record["force_ratio"])
    assert len(record["profile_velocity_ratio"]) == len(record["profile_velocity_wall_distance_dp"])
    assert len(record["profile_porosity"]) == len(record["profile_porosity_wall_distance_dp"])
    assert record["profile_porosity"][0] > 0.8  # the wall annulus is nearly empty


# --- report ------------------------------------------------------------------------------

def _bed_table():
    """A campaign table of three synthetic bed records (the fields run_packed_bed returns)."""
    import pandas as pd

    from validation.beds.correlations import WALL_CORRELATIONS, permeability_ergun

    rows = []
    for ratio, eps in ((5.2, 0.43), (10.4, 0.39), (15.1, 0.38)):
        case = PackedBed(diameter_ratio=ratio, superficial_velocity=1e-4)
        dp, D = case.particle_diameter, case.bed_diameter
        k = 1.2 * permeability_ergun(eps, dp)
        u = np.array([0.25, 0.5, 0.75, 1.0]) * 1e-4
        row = {"case": "packed-bed", "backend": "sph", "resolution": 32.0, "status": "ok", "error": None,
               **{f"param_{key}": value for key, value in case.parameters().items()},
               "porosity": eps, "sph_porosity": eps + 0.05, "permeability": k, "darcy_r2": 0.999,
               "darcy_slope": case.viscosity / k, "darcy_velocity": list(u),
               "darcy_pressure_gradient": list(case.viscosity * u / k),
               "ergun_permeability": permeability_ergun(eps, dp),
               "profile_porosity_wall_distance_dp": [0.05, 0.5, 1.0], "profile_porosity": [0.9, 0.2, 0.5],
               "profile_velocity_wall_distance_dp": [0.1, 0.6], "profile_velocity_ratio": [2.5, 0.3],
               "profile_sph_porosity": [0.8, 0.3], "wall_time_s": 1.0, "iterations": 10}
        for name, f in WALL_CORRELATIONS.items():
            row[correlation_column(name)] = f(eps, dp, D)
        rows.append(row)
    return pd.DataFrame(rows)


def test_report_draws_the_bed_figures_and_table():
    from reports import bed_captions, bed_tables, build

    table = _bed_table()
    differences = bed_tables.bed_correlation_table(table)
    reichelt = differences.set_index("correlation").loc["Reichelt"]
    assert reichelt["beds"] == 3 and reichelt["seed median [%]"] == "26"
    ergun = differences.set_index("correlation").loc["Ergun"]
    assert ergun["median difference [%]"] == pytest.approx(100 * (1 - 1 / 1.2), abs=0.05)
    report = build.collect_report(table, "quick")
    titles = [title for title, _ in report.figures]
    for title in (bed_captions.BED_PERMEABILITY_TITLE, bed_captions.BED_DARCY_TITLE, bed_captions.BED_PROFILE_TITLE):
        assert title in titles
    assert report.tables and report.tables[0][0] == bed_captions.BED_TABLE_TITLE
    # the ranking drawn from it: the SPH's closest correlation, by median, is the table's
    assert report.tables[1][0] == bed_captions.BED_RANKING_TITLE
    ranking = report.tables[1][1].set_index("backend").loc["sph"]
    sph = differences[(differences["against"] == "sph") & (differences["correlation"] != "Ergun")]
    best = sph.sort_values("median difference [%]").iloc[0]
    assert ranking["closest"].startswith(best["correlation"] + " (")
    assert "Reichelt" in build.render_html(report)


def test_bed_correlation_table_has_one_block_per_backend_without_the_study_bed():
    import pandas as pd

    from reports import bed_tables
    from validation.study.instances import BED_STUDY

    sph = _bed_table()
    fem = sph.iloc[:1].copy()
    fem["backend"], fem["resolution"] = "fem", 3.0
    fem["permeability"] = fem["ergun_permeability"] / 0.8  # Ergun 20 % below the FEM
    study = sph.iloc[:1].copy()
    study["param_length_in_particle_diameters"] = BED_STUDY.length_in_particle_diameters
    study["permeability"] = 1e3 * study["ergun_permeability"]  # would dominate the averages
    differences = bed_tables.bed_correlation_table(pd.concat([sph, fem, study], ignore_index=True))
    assert list(differences["against"].unique()) == ["sph", "fem"]
    ergun = differences.set_index(["against", "correlation"]).loc[("fem", "Ergun")]
    assert ergun["beds"] == 1 and ergun["D/dp"] == "5.2"
    assert ergun["median difference [%]"] == pytest.approx(20.0, abs=0.05)
    ergun = differences.set_index(["against", "correlation"]).loc[("sph", "Ergun")]
    assert ergun["beds"] == 3 and ergun["D/dp"] == "5.2-15.1"
    assert ergun["average difference [%]"] == pytest.approx(100 * (1 - 1 / 1.2), abs=0.05)


def test_report_without_bed_runs_says_so():
    import pandas as pd

    from reports import build

    report = build.collect_report(pd.DataFrame(), "quick")
    assert not report.tables
    assert any("packed-bed" in note or "Packed-bed" in note for note in report.notes)
    verdicts = {c.name: c.passed for c in report.claims}
    assert verdicts["sph-bed-force-independence"] is None and verdicts["bed-porosity-foumeny"] is None


def test_bed_profile_figure_draws_each_backend_at_the_largest_ratio():
    import pandas as pd

    from reports import bed_figures

    sph = _bed_table()
    largest = sph["param_diameter_ratio"].max()
    lbm = sph[sph["param_diameter_ratio"] == largest].copy()
    lbm["backend"], lbm["resolution"] = "lbm", 16.0
    lbm = lbm.drop(columns=["profile_sph_porosity"])
    lbm["profile_voxel_porosity"] = [[0.85, 0.25]]
    lbm["profile_velocity_ratio"] = [[2.2, 0.4]]
    fig = bed_figures.bed_profile_figure(pd.concat([sph, lbm], ignore_index=True))
    porosity_axis, velocity_axis = fig.axes
    velocity_lines = {line.get_label(): list(line.get_ydata()) for line in velocity_axis.get_lines()}
    assert len(velocity_lines) == 2
    assert any("(sph," in label and values == [2.5, 0.3] for label, values in velocity_lines.items())
    assert any("(lbm," in label and values == [2.2, 0.4] for label, values in velocity_lines.items())
    fractions = [line.get_label() for line in porosity_axis.get_lines()]
    assert "fluid fraction of the LBM voxels" in fractions and "fluid fraction of the SPH particles" in fractions
    assert f"D/dp = {largest:g}" in porosity_axis.get_title() or f"{largest:g}" in porosity_axis.get_title()
