"""SPH drag in a dense simple cubic sphere array against Zick & Homsy (printed, never asserted).

    python benchmarks/sph_dense_array.py --solid-fraction 0.45 --n 6 8 12 16 24
    python benchmarks/sph_dense_array.py --n 8 16 --h-over-spacing 1.5
    python benchmarks/sph_dense_array.py --n 16 --mirror --h-over-spacing 1.5

Why: the SPH bed permeability at D/dp = 5.2 is 7.8 / 5.2 / 3.6 / 2.6 times the FEM's on
the same packing at 24 / 32 / 40 / 48 particles across the tube with h = 1.5 L0
(benchmarks/sph_bed.py), while the SPH sphere cell of the seed's Table 1 (c = 0.065) is
within 2 % at 32 across. Is the bed's deficit of drag a defect of the bed runs (the tube,
the packing, the contacts) or what the scheme gives for spheres resolved by so few
particles in so dense an array?
This runs the same scheme (the beds' parameters, validation.adapters.sph_bed.BED_SPH_PARAMETERS:
dummy walls, wall gap 0, fixed particles, h = L0) on a problem whose answer is known, the simple
cubic array at a solid fraction near the bed's (Zick & Homsy 1982 tabulate c = 0.45; the
bed's is 0.57), with the sphere diameter in smoothing lengths swept over the bed's range.
The flow rate is held and the holding force is judged steady to 1e-3, as in
validation.adapters.sph.run_sphere_array. Cells of fewer than 13 particles are run as 2 x 2 x 2
or 3 x 3 x 3 cells in one box (``sphere_in_periodic_cell(spheres_per_side=...)``).

Measured 2026-12-14 (1-2 threads, machine shared with other runs), c = 0.45, K_ZH = 28.1,
the beds' parameters (h = L0, dummy velocities interpolated at the images):

    n per cell  cells  d / h   gap / h  4 R_h / h  K / K_ZH   steps  wall
     6          3^3     5.70    0.30       4.65      0.414       70      8 s
     8          2^3     7.61    0.39       6.20      0.589       80      7 s
     9          2^3     8.56    0.44       6.97      0.812       85      5 s
    10          2^3     9.51    0.49       7.75      0.749       90      6 s
    11          2^3    10.46    0.54       8.52      0.947       95      8 s
    12          2^3    11.41    0.59       9.30      0.743      105     26 s
    13          1      12.36    0.64      10.07      0.988      105      1 s
    14          1      13.31    0.69      10.85      0.959      115      2 s
    15          1      14.26    0.74      11.62      0.940      120      3 s
    16          1      15.21    0.79      12.40      1.009      130      7 s
    17          1      16.16    0.84      13.17      1.028      135      4 s
    24          1      22.82    1.18      18.59      1.023      200     34 s

(4 R_h = (2/3) d (1 - c) / c, the hydraulic diameter of the pores; every run steady.)
A box of 2^3 or 3^3 cells gives the flow of one cell: 0.98780 / 0.98772 at 13 per cell
(1 and 2^3 cells), 0.74280 / 0.74319 at 12 (2^3 and 3^3). Below d / h ~ 13 the drag is
low and depends on where the lattice sits: odd n, which puts a lattice point at the
sphere's centre, gives 0.81 / 0.95 / 0.99 at 9 / 11 / 13, even n 0.59 / 0.75 / 0.74 at
8 / 10 / 12; from 13 per cell on it lies within 0.94-1.03 of Zick & Homsy.

What sets it is the smoothing length, not the spacing: K / K_ZH at 8 and 16 per cell is
0.389 / 0.894 with h = 1.5 L0, 0.501 / 0.969 with 1.2 L0, 0.589 / 1.009 with 1.0 L0, and
h = 1.5 L0 at 12 per cell (the same h as 1.0 L0 at 8) gives 0.597 (``--h-over-spacing``).
The dummies' velocity rule matters less: with the nearest fluid particle's velocity
instead of the interpolated one, h = 1.5 L0, 0.854 / 0.935 at 16 / 24 per cell (against
0.894 / 0.984). The seed's mirror walls (``--mirror``, wall gap 0.5 L0) give 1.018 at 16
per cell, h = 1.5 L0, but cannot run the beds (validation.adapters.sph_bed, "Stability").

The bed at D/dp = 5.2 with the same parameters (validation/bed_runs.py, "Resolution"):
k / k_FEM = 4.20 / 2.92 / 1.61 / 1.25 at 24 / 32 / 48 / 64 across, d_p / h = 4.6 / 6.2 /
9.2 / 12.3. The array, with a known answer, shows the same low drag at the same sphere
sizes in h (a random packing averages over the lattice placements) and how it ends:
within a few per cent once d / h >~ 13-15, so the bed needs d_p / h >~ 15, i.e. ~80
particles across D at D/dp = 5.2; its deficit is the resolution of the pores, not a defect
of the bed runs.
"""

import argparse
import math
import time

from reference.analytic import sphere_array_drag_zick_homsy
from sph.setups import sphere_in_periodic_cell
from validation.adapters.sph_bed import BED_SPH_PARAMETERS
from validation.beds.geometry import minimum_periodic_cells

CELL_LENGTH = 40e-6  # [m]; K is scale-free in Stokes flow, this only sets the units
# particles along the periodic box: the beds' minimum (13, for h up to 1.5 L0), so that
# the measured table's boxes are the ones rerun whatever --h-over-spacing says
MINIMUM_BOX = minimum_periodic_cells()


def dense_array_drag(n_per_cell: int, solid_fraction: float, **overrides):
    """K of the simple cubic array at ``solid_fraction`` with ``n_per_cell`` particles per cell edge.

    The beds' SPH parameters (BED_SPH_PARAMETERS) updated with ``overrides``
    (``SPHParameters`` keywords). Returns (K, simulation, whether the run became steady).
    """
    a = (3.0 * solid_fraction / (4.0 * math.pi)) ** (1.0 / 3.0) * CELL_LENGTH
    expected = sphere_array_drag_zick_homsy(solid_fraction)
    params = {**BED_SPH_PARAMETERS, **overrides}
    per_side = math.ceil(MINIMUM_BOX / n_per_cell)
    sim = sphere_in_periodic_cell(n_per_cell, cell_length=CELL_LENGTH, sphere_diameter=2 * a,
                                  expected_drag_factor=expected, hold_flow_rate=True,
                                  spheres_per_side=per_side, **params)
    nu = sim.fluid.viscosity / sim.fluid.density
    tau = 2 * a * a / (9 * solid_fraction * expected) / nu  # k / nu
    # windows of tau / 2, as the sphere cell's, but at least 25 steps: in so dense an
    # array tau = k / nu is only a few time steps; at most 40 windows
    window = max(0.5 * tau, 25 * sim.dt)
    result = sim.run(end_time=40 * window, steady_tolerance=1e-3, steady_window=window, record_every=5,
                     progress=False)
    u = float(result.superficial_velocity[0])
    g = float(result.mean_pressure_gradient[0])
    return g * CELL_LENGTH ** 3 / (6 * math.pi * sim.fluid.viscosity * a * u), sim, bool(result.steady)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--solid-fraction", type=float, default=0.45)
    parser.add_argument("--n", type=int, nargs="+", default=[8, 12, 16, 20, 24],
                        help="SPH particles per cell edge")
    parser.add_argument("--h-over-spacing", type=float, default=None, help="default: the beds'")
    parser.add_argument("--dummy-velocity", choices=("nearest", "interpolated"), default=None,
                        help="default: the beds'")
    parser.add_argument("--mirror", action="store_true",
                        help="the seed's mirror walls (wall gap 0.5 L0) instead of the beds' dummies")
    args = parser.parse_args(argv)
    overrides = {}
    if args.h_over_spacing is not None:
        overrides["h_over_spacing"] = args.h_over_spacing
    if args.dummy_velocity is not None:
        overrides["dummy_velocity"] = args.dummy_velocity
    if args.mirror:
        overrides.update(wall_model="mirror", wall_gap=0.5, dummy_velocity="nearest")
    c = args.solid_fraction
    expected = sphere_array_drag_zick_homsy(c)
    diameter = 2 * (3.0 * c / (4.0 * math.pi)) ** (1.0 / 3.0) * CELL_LENGTH
    print(f"simple cubic array, c = {c:g}, K_ZH = {expected:.4g}, parameters: {BED_SPH_PARAMETERS} with {overrides}")
    print(f"{'n':>4} {'cells':>5} {'d/L0':>6} {'gap/L0':>7} {'4Rh/L0':>7} {'particles':>9} {'K':>8} "
          f"{'K/K_ZH':>7} {'steps':>5} {'steady':>6} {'wall_s':>7}")
    for n in args.n:
        start = time.perf_counter()
        k, sim, steady = dense_array_drag(n, c, **overrides)
        spacing = CELL_LENGTH / n
        per_side = math.ceil(MINIMUM_BOX / n)
        print(f"{n:>4} {per_side:>3}^3 {diameter / spacing:>6.2f} {(CELL_LENGTH - diameter) / spacing:>7.2f} "
              f"{2 / 3 * diameter * (1 - c) / c / spacing:>7.2f} {sim.n_fluid:>9} {k:>8.4f} {k / expected:>7.3f} "
              f"{sim.state.step:>5} {str(steady):>6} {time.perf_counter() - start:>7.1f}", flush=True)


if __name__ == "__main__":
    main()
