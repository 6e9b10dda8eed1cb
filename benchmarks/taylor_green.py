"""Speed of the ISPH step on the 2D Taylor-Green vortex (printed, never asserted).

    python benchmarks/taylor_green.py --nx 100 --steps 400

prints the particle count, the mean PPE iterations per step, the peak memory, the
kinetic-energy error against exp(-16 pi^2 t / Re), and last a line
``wall_s=<seconds> particle_steps_per_s=<number>``. The first steps, which include the
numba compilation (cached on disk after the first run), are run before timing starts.
PySPH 1.0b2's ISPH scheme on the same case (``pysph run taylor_green --scheme isph --nx 100
--max-steps 400 --disable-output``, serial, h/dx = 1; its PPE is scipy's unpreconditioned
``bicgstab`` at scipy's default tolerance, 1e-5) is the speed anchor: 63 s when first measured (2026-12-14).
This machine's speed changed twofold within a day (PySPH took 60.7 s at 20:10 and 31.5 s
at 20:30 on 2026-12-14): compare only runs made side by side.

Measured 2026-12-14, quiet, one run after the other (commit a47cd33), PySPH before and
after ours: 31.5 s and 30.8 s.

    ours                                   wall    vs PySPH  PPE its  KE / exact (t = 0.5)
    NUMBA_NUM_THREADS=1                    16.4 s   1.9x      34.0     0.730
    2 threads                               9.8 s   3.2x      33.4     0.737
    2 threads, --ppe-rtol 1e-5              7.6 s   4.1x      16.4     0.733
    2 threads, --accurate                  11.2 s   2.8x      40.1     0.768

Measured again 2026-12-17 on a quiet machine of this kind (commit 75b96fd), interleaved,
two rounds; PySPH 70.4 s and 65.6 s:

    ours                                   wall             vs PySPH
    NUMBA_NUM_THREADS=1                    33.9 s / 35.4 s  2.08x / 1.85x
    2 threads (OMP_WAIT_POLICY PASSIVE,    25.4 s / 23.6 s  2.77x / 2.78x
      the package's default)
    2 threads, OMP_WAIT_POLICY=ACTIVE      20.6 s / 20.9 s  3.43x / 3.14x

What does not scale is the passive wait, not the arithmetic: profiled (cProfile, 200
steps), every kernel runs 1.6-1.77 x faster on two threads (BiCGSTAB 13.1 -> 7.5 s, PPE
fill 4.0 -> 2.3 s, shifting 3.5 -> 2.2 s, viscous term 2.4 -> 1.5 s, density 2.2 -> 1.4 s,
neighbour query 2.1 -> 1.2 s), while a step opens ~250 parallel regions (BiCGSTAB alone
five per iteration) of ~10^4 particles each, and one such region (a max-norm reduction
over 10^4 rows) costs 28 us with two passively waiting threads, 13 us with spinning ones
and 21 us on one thread. With spinning threads the whole run scales as its kernels do
(1.65-1.69 x); the package keeps PASSIVE because on a shared machine spinning threads
cost far more (see sph/__init__.py), so on a dedicated machine set OMP_WAIT_POLICY=ACTIVE.
The serial numpy passes of a step (the CFL checks, the skin test, the periodic wrap;
~4 % of a step on two threads) are one parallel pass each since that commit
(``sph.arrays``): 28.9 / 30.7 s before, 27.1 / 26.8 s after, side by side.

Measured again 2026-12-18 on a quiet machine of this kind (commit 8102e76), two rounds, PySPH
before and after (59.1 s, 58.5 s), numba's GNU OpenMP at several spin counts between
parallel regions (GOMP_SPINCOUNT; the package's default OMP_WAIT_POLICY=PASSIVE is 0):

    2 threads                              round 1   round 2   vs PySPH (mean 58.8 s)
    PASSIVE (the default)                  16.4 s    18.0 s    3.6x / 3.3x
    GOMP_SPINCOUNT=300 / 1000 / 3000       15.2 / 16.4 / 15.7 s, 16.1 / 15.9 / 15.1 s
    GOMP_SPINCOUNT=10000                   16.6 s    15.2 s
    OMP_WAIT_POLICY=ACTIVE                 14.9 s    14.7 s    3.9x / 4.0x

and with one busy process beside it (a Python loop on one core): PASSIVE 27.9 s, one thread
26.9 s, GOMP_SPINCOUNT=1000 / 3000 / 10000 33.9 / 45.7 / 81.1 s. So the 3x holds at the
default on this machine (it did not, 2.8x, earlier on 2026-12-17 on another of its kind,
PySPH 66-70 s: the machines' speed moves by more than the wait policy does), and any spin
costs more on a shared machine than it gains on a quiet one: the default stays PASSIVE.

200 MiB peak. At h/L0 = 1 neither configuration follows the exact decay closely (the
Taylor-Green tests assert the accuracy at the seed's h/L0 = 1.5). The neighbour query in one
pass took the serial run from 18.6 s to 16.4 s (measured side by side with the commit
before it).
"""

import argparse
import math
import resource
import time

import numba

from sph.setups import taylor_green, taylor_green_decay_rate


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--nx", type=int, default=100)
    parser.add_argument("--steps", type=int, default=400)
    parser.add_argument("--reynolds", type=float, default=100.0)
    parser.add_argument("--no-shifting", action="store_true", help="Lind et al. shifting off")
    parser.add_argument("--pressure-gauge", default="non_negative", choices=["zero_mean", "non_negative"],
                        help="the configuration the harness runs, measured stable to t = 2")
    parser.add_argument("--preconditioner", default="jacobi", choices=["jacobi", "ilu", "none"])
    parser.add_argument("--ppe-rtol", type=float, default=None,
                        help="BiCGSTAB relative tolerance (default: SPHParameters' 1e-8); "
                             "PySPH's ISPH calls scipy's bicgstab at its default, 1e-5")
    parser.add_argument("--accurate", action="store_true",
                        help="the configuration the Taylor-Green tests assert: difference "
                             "pressure gradient, shifting A = 6 with anti-clumping R = 0.2")
    parser.add_argument("--h-over-spacing", type=float, default=1.0,
                        help="h / L0; 1.0 is PySPH's Taylor-Green case (its --hdx default), "
                             "the seed's is 1.5 (2.25x the pairs in 2D)")
    args = parser.parse_args(argv)
    extra = {} if args.ppe_rtol is None else {"ppe_rtol": args.ppe_rtol}
    if args.accurate:
        extra.update(shifting_coefficient=6.0, shifting_anti_clumping=0.2,
                     pressure_gradient="difference")

    warm = taylor_green(16, args.reynolds, h_over_spacing=args.h_over_spacing)
    warm.run(max_steps=2, progress=False)  # compile (or load the numba cache)

    sim = taylor_green(args.nx, args.reynolds, shifting=not args.no_shifting,
                       pressure_gauge=args.pressure_gauge, preconditioner=args.preconditioner,
                       h_over_spacing=args.h_over_spacing, **extra)
    ke0 = sim.kinetic_energy()
    start = time.perf_counter()
    cpu_start = time.process_time()
    result = sim.run(max_steps=args.steps, progress=False)
    wall = time.perf_counter() - start
    cpu = time.process_time() - cpu_start
    t = sim.state.time
    exact = math.exp(2 * taylor_green_decay_rate(args.reynolds) * t)
    peak_mib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    n = sim.n_fluid
    print(f"particles={n} steps={args.steps} h/L0={args.h_over_spacing} dt={sim.dt:.4e} "
          f"t_end={t:.4f} threads={numba.get_num_threads()}")
    print(f"mean_ppe_iterations={result.mean_ppe_iterations:.1f} peak_rss_mib={peak_mib:.0f}")
    print(f"kinetic_energy_ratio={sim.kinetic_energy() / ke0:.5f} exact={exact:.5f} "
          f"over_exact={sim.kinetic_energy() / ke0 / exact:.4f}")
    print(f"us_per_particle_step={1e6 * wall / (n * args.steps):.3f} cpu_s={cpu:.2f}")
    print(f"wall_s={wall:.2f} particle_steps_per_s={n * args.steps / wall:.4e}")


if __name__ == "__main__":
    main()
