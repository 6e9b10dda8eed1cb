"""The beds' SPH scheme in a dense simple cubic array, whose drag is known (Zick & Homsy).

At D/dp = 5.2 the SPH bed permeability is 4.2 / 2.9 / 1.6 / 1.25 times the FEM's on the
same packing at 24 / 32 / 48 / 64 particles across the tube (d_p = 4.6-12.3 smoothing
lengths; docs/2026-12-13-sph-bed-runs.md, "Resolution"). The same scheme
(validation.adapters.sph_bed.BED_SPH_PARAMETERS) in the array at c = 0.45, with spheres of the same
few smoothing lengths, loses a like share of its drag and recovers it as the spheres span
more of them (benchmarks/sph_dense_array.py): the bed's deficit is the resolution of its
pores, not a defect of the bed runs.
If the scheme's low-resolution drag improves, the first bound below fails, and the bed
notes in docs/2026-12-13-sph-bed-runs.md must be revisited with it.
"""

import math

import pytest

from reference.analytic import sphere_array_drag_zick_homsy
from sph.setups import sphere_in_periodic_cell
from validation.adapters.sph_bed import BED_SPH_PARAMETERS

SOLID_FRACTION = 0.45
CELL = 40e-6
RADIUS = (3 * SOLID_FRACTION / (4 * math.pi)) ** (1 / 3) * CELL
K_ZH = sphere_array_drag_zick_homsy(SOLID_FRACTION)


def array(n, spheres_per_side):
    return sphere_in_periodic_cell(n, cell_length=CELL, sphere_diameter=2 * RADIUS, expected_drag_factor=K_ZH,
                                   hold_flow_rate=True, spheres_per_side=spheres_per_side,
                                   **BED_SPH_PARAMETERS)


def steady_drag(n, spheres_per_side):
    sim = array(n, spheres_per_side)
    tau = 2 * RADIUS ** 2 / (9 * SOLID_FRACTION * K_ZH) / (sim.fluid.viscosity / sim.fluid.density)
    # windows of tau / 2, as the sphere cell's, but at least 25 steps: in so dense an
    # array tau = k / nu is only a few time steps; at most 40 windows
    window = max(0.5 * tau, 25 * sim.dt)
    result = sim.run(end_time=40 * window, steady_tolerance=1e-3, steady_window=window, record_every=5,
                     progress=False)
    assert result.steady
    u, g = result.superficial_velocity[0], result.mean_pressure_gradient[0]
    return g * CELL ** 3 / (6 * math.pi * sim.fluid.viscosity * RADIUS * u)


def test_a_box_of_cells_carries_the_flow_of_one_cell():
    # 9 per cell is the smallest cell the neighbour search takes alone at h = L0; 2 x 2 x 2
    # of them must give the same flow, so that a box of smaller cells can stand for one
    # cell. Measured after 5 steps: 1e-4 apart (the dummies' density and pressure come
    # from their nearest fluid particle, and the ties between equidistant ones, which the
    # lattice's symmetry makes common, are broken by list order, which differs between
    # the boxes; with the velocity taken from the nearest particle as well: 1.4e-3)
    one, eight = array(9, 1), array(9, 2)
    assert eight.n_fluid == 8 * one.n_fluid
    for sim in (one, eight):
        sim.run(max_steps=5, progress=False)
    g1, g8 = one.g[0], eight.g[0]  # the body force that holds the flow rate
    assert math.isclose(g8, g1, rel_tol=1e-3), (g1, g8)


def test_spheres_per_side_must_be_a_positive_integer():
    with pytest.raises(ValueError, match="spheres_per_side"):
        sphere_in_periodic_cell(16, spheres_per_side=0)
    with pytest.raises(ValueError, match="n_across"):
        sphere_in_periodic_cell(6, spheres_per_side=1)


def test_the_beds_scheme_recovers_the_drag_of_a_dense_array_once_the_spheres_span_15_h():
    # d / h = 7.6 (8 per cell, 2^3 cells; the study bed's d_p at 40 across) and 15.2 (16
    # per cell), h = L0: measured K / K_ZH = 0.589 and 1.009
    coarse, fine = steady_drag(8, 2) / K_ZH, steady_drag(16, 1) / K_ZH
    # the low drag of under-resolved pores, which the bed at 24-48 across shows too
    assert coarse < 0.7, coarse
    assert coarse < fine, (coarse, fine)
    # within 8 % of Zick & Homsy: the spread of K / K_ZH over 13-17 per cell (0.940-1.028,
    # benchmarks/sph_dense_array.py), which is where the lattice sits on the spheres
    assert abs(fine - 1.0) < 0.08, fine
