"""The seed's Table 1 benchmark on the ISPH solver: cost and drag (printed, never asserted).

    python benchmarks/sphere_cell.py --n 32            # the seed's resolution, to steady state
    python benchmarks/sphere_cell.py --scaling 12 16 20 --steps 40

The first form runs the sphere in the 200 um periodic cell at n particles across
(L0 = 200 um / n; the seed's L0 = 6.25 um is n = 32, a 32^3 lattice, not the 19^3 = 6859
particles its Table 1 also lists, which do not fit that L0) to steady state, and prints
the wall time (the initial lattice relaxation included), steps, PPE iterations per step,
peak memory, K against 2.8419 and the pressure share of the drag. The second times a fixed number of steps at several sizes to
show how the cost per step grows with the particle count.

Measured 2026-12-13 (sph/ of commit a5e438c, whose mirror-wall path later commits leave
numerically unchanged; one thread, 2-core machine shared with
other jobs; flow rate held, initial lattice relaxed), K against 2.8419:

    n    particles  K       error    pressure share  steps  wall
    12     1,568    2.379   -16.3 %  0.374              85    46 s
    16     3,736    2.5985   -8.6 %  0.366             150   405 s (loaded)
    24    12,736    2.7346   -3.8 %  0.355             325   348 s
    32    30,256    2.7825   -2.1 %  0.350             575  2010 s (loaded)

Measured 2026-12-14 (commit 32cb2ff: pair sums over the half neighbour list), quiet,
2 numba threads: n = 32 to steady state in 389.5 s wall (6.5 min; 242 relaxation
iterations and 575 steps; 3.9 PPE iterations per step on average, 662 MiB peak), K =
2.7825, pressure share 0.350: the same figures as the serial run above, in a fifth of its
time (that one was on a loaded machine). Cost per step, ``--scaling 16 24 32 --steps 40``
(commit a47cd33, 2 threads): 3,736 / 12,736 / 30,256 particles, 0.065 / 0.279 / 0.565 s per
step, 17.3 / 21.9 / 18.7 us per particle-step: linear in the particle count within the
spread of the PPE iterations of the first steps.

Measured 2026-12-17 (quiet, 2 threads), one after the other: n = 32 to steady state 567.8 s
at commit e116eb6 and 502.0 s at 8908bd7 (before sph.arrays and sph.steady; K = 2.7825 and
4.1 PPE iterations per step in both); per step, interleaved (``--scaling 32 --steps 30``),
0.972 / 0.982 s before and 0.984 / 1.000 s after. So the step is the same to 1-2 % and the
full runs differ by more than that, which this pair does not separate from the machine's
drift (the Taylor-Green anchor moved 63.5-74.6 s within the same hour).

Measured 2026-12-18 (quiet, 2 threads), one after the other: n = 32 to steady state 579.3 s
at commit f02a091 and 620.4 s at 32cb2ff, the commit that took 389.5 s on 2026-12-14 (its
numba cache cold, which adds its compile time to its run; K = 2.7825, 575 steps, 4.1 PPE
iterations per step in both). So the code has not made the run slower than the 6.5 min one;
the machine takes ~10 min for that commit today.

Observed order of the error 2.0-2.2 (12 -> 16 -> 24 -> 32); Richardson with order 2
from n = 24 and 32 gives K = 2.844, 0.07 % from 2.8419. Before the lattice relaxation
was added (this benchmark's first run) n = 12 and 16 gave 2.27 and 2.31. The traction-integrated drag is 0.592 / 0.691 /
0.797 / 0.849 of the force balance at n = 12 / 16 / 24 / 32: a first-order discretisation
error of the stresses at the wall (orders 0.97-1.04; Richardson with order 1 from 24 and 32
gives 1.002; tests/test_sph_sphere_traction.py), so the pressure share, read off it, carries
an error of that order too.
"""

import argparse
import math
import resource
import time

from sph.setups import sphere_in_periodic_cell

K_PERIODIC = 2.8419  # simple cubic array at c = pi/48 (Zick & Homsy 1982; docs/reference-facts.md)


def steady_run(n):
    # as the harness runs it (validation.adapters.sph.run_sphere_array): the flow rate held,
    # steady when the holding force changes by < 1e-3 over windows of tau / 2
    sim = sphere_in_periodic_cell(n, hold_flow_rate=True)
    a, length = 50e-6, 200e-6
    c = 4 / 3 * math.pi * a ** 3 / length ** 3
    tau = 2 * a * a / (9 * c * K_PERIODIC) / 1e-6  # k / nu, the relaxation time
    start = time.perf_counter()
    result = sim.run(end_time=30 * tau, steady_tolerance=1e-3, steady_window=0.5 * tau,
                     record_every=5, progress=True)
    wall = time.perf_counter() - start
    print(f"relaxation: iterations={sim.relaxation[0]} last_shift_over_h={sim.relaxation[1]:.2e}")
    u = result.superficial_velocity[0]
    g = result.mean_pressure_gradient[0]
    k = g * length ** 3 / (6 * math.pi * 1e-3 * a * u)
    force = result.body_forces[0]
    print(f"n={n} particles={sim.n_fluid} dt={sim.dt:.3e} steps={result.steps} steady={result.steady}")
    print(f"K={k:.4f} reference={K_PERIODIC} relative_error={k / K_PERIODIC - 1:+.4f}")
    print(f"pressure_share={force.pressure[0] / force.total[0]:.3f} "
          f"traction_over_force_balance={force.total[0] / ((1 - c) * g * length ** 3):.4f}")
    print(f"mean_ppe_iterations={result.mean_ppe_iterations:.1f} "
          f"peak_rss_mib={resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f}")
    print(f"wall_s={wall:.1f} particle_steps_per_s={sim.n_fluid * result.steps / wall:.4e}")


def scaling(sizes, steps):
    for n in sizes:
        sim = sphere_in_periodic_cell(n)
        sim.run(max_steps=2, progress=False)  # compile / load the cache, build the lists
        start = time.perf_counter()
        sim.run(max_steps=steps, progress=False)
        wall = time.perf_counter() - start
        print(f"n={n} particles={sim.n_fluid} s_per_step={wall / steps:.4f} "
              f"us_per_particle_step={1e6 * wall / (steps * sim.n_fluid):.3f}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=32, help="particles across the cell")
    parser.add_argument("--scaling", type=int, nargs="+", help="sizes for the cost-per-step table")
    parser.add_argument("--steps", type=int, default=40, help="steps per size in --scaling")
    args = parser.parse_args(argv)
    if args.scaling:
        scaling(args.scaling, args.steps)
    else:
        steady_run(args.n)


if __name__ == "__main__":
    main()
