"""One micro-packed bed on the ISPH solver at the seed's resolution (printed, never asserted).

    python benchmarks/sph_bed.py --diameter-ratio 5.2 --n 32

runs the bed pipeline of the harness (validation.adapters.sph_bed.run_packed_bed: one run to
steady state; with --body-forces N, N - 1 more and the Darcy fit through the origin) on one
D/dp at n particles across the tube (the seed's L0 = 6.25 um in a 200 um tube is n = 32)
and prints the particle count, the steps, the wall time, k, R^2 and k / Ergun, the
peak memory per particle and the adapter's estimate over the peak
(validation.adapters.sph.estimate_memory_bytes), the microseconds per particle-step of the steps and the wall
time of each part (packing and lattice, set-up and relaxation, steps). ``--solver``
picks how each run reaches its steady state (default the adapter's). The
issue's target: one D/dp at the seed's Table 2 resolution, four velocities, to steady
state, under 30 minutes on 2 cores.

Measured 2026-12-13 (the paper tier's bed entries through the campaign, 2 worker processes
of one thread each on the 2-core machine, dummy walls, U = 1e-4 m/s, D = 200 um), n = 32:

    D/dp   porosity  k [m^2]    k / Ergun  R^2       wall
    5.2    0.436     9.95e-12    3.9       0.999999  234 s
    5.8    0.436     9.87e-12    4.8       0.999997  177 s
    6.6    0.401     8.25e-12    7.5       0.999999  133 s
    7.5    0.378     7.30e-12   11.1       0.999999  118 s
    10.4   0.392     7.15e-12   17.9       0.999999  168 s
    11.6   0.379     6.70e-12   24.0       1.000000  186 s
    13.1   0.382     6.96e-12   30.5       1.000000  228 s
    15.1   0.378     5.55e-12   34.0       0.462     817 s

FEM on the D/dp = 5.2 packing (reference.bed, 1 % shrink): 1.82 / 1.83 / 1.85e-12 m^2 at
3 / 4 / 5 elements per d_p, so SPH at n = 32 is 5.4 x FEM there. With D fixed at 200 um
(the seed's Table 2) and L0 = 6.25 um the particle diameter is only 32 / (D/dp) spacings
(2.1 at D/dp = 15.1): the SPH k hardly changes with D/dp, i.e. the spheres are not
resolved at the seed's own resolution. (The seed's Figure 8 quotes d_p = 26.5 um at
D/dp = 15.1, i.e. D = 400 um, which contradicts its Table 2.)

Resolution study on one packing (validation.study.instances.BED_STUDY: D/dp = 5.2, 3.25 dp = 125 um
long, the same 75 spheres at every resolution; the case's 2.2 dp would give a different
packing at each, because the length is rounded to the spacing), measured 2026-12-14, 2
threads, U = 1e-4 m/s, each point the Darcy fit of four steady runs (R^2 >= 0.999996):

    python -m validation run packed-bed --param diameter_ratio=5.2 \
        --param length_in_particle_diameters=3.25 --param superficial_velocity=1e-4 \
        --backend sph --resolution 48 --json

    n across  d_p / L0  particles  k [m^2]     k / k_FEM  wall
    24         4.6       2,846     1.499e-11   7.8         41 s
    32         6.2       7,081     1.002e-11   5.2        117 s
    40         7.7      13,749     6.94e-12    3.6        318 s
    48         9.2      23,205     5.09e-12    2.6        564 s

FEM on the same packing (1 % shrink): 1.895 / 1.913 / 1.928e-12 m^2 at 3 / 4 / 5 elements
per d_p; Ergun at its porosity 0.431: 2.44e-12. Celik et al.'s study of the finest three:
monotonic, observed order 1.50 (0.88 from 24 / 32 / 40: the order is not settled), the
Richardson value negative (-8.3e-13) and the fine-grid GCI 145 %: the SPH permeability is
not in its asymptotic range at 48 across (k falls as n^-1.4 ... n^-1.7 between neighbours
and must level off near the FEM value), so at the seed's 32 across its discretisation
error is a factor of 5, not a few per cent. The paper tier runs this study
(claim sph-bed-k-vs-fem).

The beds' parameters since 2026-12-14 (validation.adapters.sph_bed.BED_SPH_PARAMETERS: fixed
particles, h = L0 instead of 1.5 L0, dummy velocities interpolated at their images; why:
benchmarks/sph_dense_array.py), same bed and command, through the paper tier's campaign
entries, 2 threads, quiet but for n = 24 / 32:

    n across  d_p / h  particles  k [m^2]     k / k_FEM  steps  wall
    24         4.6       2,846     8.105e-12   4.20        270    20 s
    32         6.2       7,081     5.628e-12   2.92        275    51 s
    40         7.7      13,749     4.060e-12   2.11        305   109 s
    48         9.2      23,205     3.101e-12   1.61        295   158 s
    64        12.3      55,847     2.401e-12   1.25        320   339 s
    80        15.4     108,142     2.031e-12   1.053       375   858 s

(every velocity steady, R^2 >= 0.9999999999). At 80 across the SPH k is 5.3 % above the
FEM's 1.928e-12 at 5 elements per d_p and 4.5 % above its 1.944e-12 at 6 (the FEM still
rising ~0.8 % per refinement: reference.bed), where the
dense-array benchmark puts the recovery of the drag (d / h >~ 13-15). The study is
monotonic but not yet asymptotic: the orders of successive triplets are 0.79 / 1.42 /
3.38 / 1.49 (the lattice placement on the spheres, see the dense array), so Richardson
from the finest three (48 / 64 / 80) gives 1.09e-12 with a fine-grid GCI of 58 %, which
holds the FEM value; from 40 / 48 / 64 it gave 1.97e-12. The issue's target (one D/dp at
the seed's Table 2 resolution, ~10,000 particles, four velocities to steady state, under
30 minutes on 2 cores): 13,749 particles in 109 s.
"""

import argparse
import resource
import time

from validation.adapters.sph import estimate_memory_bytes
from validation.adapters.sph_bed import STEADY_SOLVER, STEADY_SOLVERS, run_packed_bed
from validation.cases import PackedBed
from validation.study.instances import BED_SUPERFICIAL_VELOCITY


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--diameter-ratio", type=float, default=5.2)
    parser.add_argument("--n", type=float, default=32.0, help="SPH particles across the tube")
    parser.add_argument("--velocity", type=float, default=BED_SUPERFICIAL_VELOCITY,
                        help="superficial velocity of the case [m/s]")
    parser.add_argument("--solver", default=STEADY_SOLVER, choices=STEADY_SOLVERS)
    parser.add_argument("--body-forces", type=int, default=1, help="body forces per bed (Darcy fit from 2)")
    args = parser.parse_args(argv)
    case = PackedBed(diameter_ratio=args.diameter_ratio, superficial_velocity=args.velocity,
                     body_forces=args.body_forces)
    start = time.perf_counter()
    record = run_packed_bed(case, args.n, solver=args.solver)
    wall = time.perf_counter() - start
    print(f"diameter_ratio={args.diameter_ratio:g} n={args.n:g} particles={record['n_particles']} "
          f"steps={record['iterations']}")
    print(f"porosity={record['porosity']:.4f} permeability={record['permeability']:.4e} "
          f"ergun={record['ergun_permeability']:.4e} "
          f"k_over_ergun={record['permeability'] / record['ergun_permeability']:.3f} "
          f"darcy_r2={record.get('darcy_r2', float('nan')):.6f}")
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    particle_steps = record["n_particles"] * record["iterations"]
    print(f"peak_rss_mib={peak / 2**20:.0f} bytes_per_particle={peak / record['n_particles']:.0f} "
          f"us_per_particle_step={1e6 * record['solve_wall_s'] / particle_steps:.2f} "
          f"mean_ppe_iterations={record['mean_ppe_iterations']:.1f} solver={record['steady_solver']}")
    estimate = estimate_memory_bytes(case, args.n)
    print(f"estimate_mib={estimate / 2**20:.0f} estimate_over_peak={estimate / peak:.3f}")
    print(f"geometry_s={record['geometry_wall_s']:.1f} setup_s={record['setup_wall_s']:.1f} "
          f"solve_s={record['solve_wall_s']:.1f}")
    print(f"wall_s={wall:.1f}")


if __name__ == "__main__":
    main()
