"""Throughput of the lattice-Boltzmann reference (printed, never asserted).

    python benchmarks/lbm.py [--shape 100 100 60 | --bed D/dp VOXELS] [--threads 1 2] [--steps 100]
                             [--steady-steps N]

Times ``--steps`` D3Q19 TRT/Guo stream-collide steps (the kernel of
:func:`reference.lbm.solve_lbm`, fixed loop sizes, periodic, no solid) on a box of
``--shape`` cells for each OpenMP thread count, and prints MLUPS (million lattice
cell updates per second), the estimated bytes per cell held
(:func:`reference.lbm.bytes_per_cell`) and the bytes moved per cell update (two
grids: read and write 19 doubles, 2 x 19 x 8 = 304 B), beside the memory-bandwidth
bound: copy bandwidth measured here with numpy (a large array copy reads and writes
each byte once) over 304 B.  The first run of a shape compiles its kernel (~10 s; cached
afterwards by pystencils).  Each thread count runs in its own process, so that
OMP_NUM_THREADS applies.

``--bed 15.1 24`` takes the box of the seed's bed at that D/d_p, 24 voxels per d_p and the
case's default length (2.2 d_p), as :func:`reference.lbm.lbm_packed_tube` builds it (the tube
plus one solid layer each side), and prints the projected time to steady state at
``--steady-steps`` steps (default 4000; the time-stepped bed runs of docs/2026-12-17-lbm.md
took 1100-3500 steps at 8 voxels per d_p and up to 7800 at 16, the Anderson-mixed ones
357-861 at 8 and 2625 for D/d_p = 15.1 at 24).

``--code vector scalar`` (default both) times the kernel in the CPU's vector instructions,
as the solver compiles it, and in scalar C.

Measured 2026-12-17 (2-core machine shared with other jobs, gcc 12, lbmpy 2.0):
see ``docs/2026-12-17-lbm.md``.  Measured 2026-12-18, quiet, ``--bed 15.1 24 --threads 1 2
--steps 30`` (7.10 M cells, bound 100 MLUPS from 30.4 GB/s): vector code 26.3 MLUPS on one
thread, 44.5 on two; scalar 26.2 and 16.0 (g++ vectorises the scalar kernel itself, but
not inside an OpenMP region).  ``--bed 15.1 16 --steps 40`` (2.07 M cells): vector 27.2 /
41.3, scalar 21.2 / 17.4.  Before 2026-12-18 every "two threads" here was one: lbmpy 2.0
dropped ``optimization={"openmp": n}`` (docs/2026-12-17-lbm.md, "The kernel's threads" and
"Vector code, walls on two threads, a shorter stopping window").
"""

import argparse
import itertools
import os
import subprocess
import sys
import time

import numpy as np

BYTES_PER_UPDATE = 2 * 19 * 8


def copy_bandwidth(n_bytes=400_000_000, repeats=5):
    """Best of ``repeats`` numpy copies of an n_bytes array: bytes read + written per s."""
    source = np.ones(n_bytes // 8)
    target = np.empty_like(source)
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        np.copyto(target, source)
        best = min(best, time.perf_counter() - start)
    return 2.0 * source.nbytes / best


def bed_box(diameter_ratio, voxels_per_dp):
    """Cells of the LBM box of the seed bed at ``diameter_ratio`` (the case's packing length)."""
    import math

    from validation.cases import PackedBed

    length_dp = PackedBed(diameter_ratio=diameter_ratio).length_in_particle_diameters
    nz = max(1, round(length_dp * voxels_per_dp))
    dx_dp = length_dp / nz
    across = int(math.ceil(diameter_ratio / dx_dp)) + 2
    return [across, across, nz]


def _time_steps(shape, threads, steps, vectorise=True):
    from reference.lbm.kernels import make_step

    params = {"omega_even": 1.0, "omega_odd": 1.0 / (0.5 + 0.1875 / 0.5)}
    params.update({f"force_{k}": (1e-6 if k == 0 else 0.0) for k in range(3)})
    step, _ = make_step(tuple(shape), threads, params, vectorise=vectorise)
    step.run(2)  # compile and warm up
    start = time.perf_counter()
    step.run(steps)
    elapsed = time.perf_counter() - start
    return float(np.prod(shape)) * steps / elapsed / 1e6


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--shape", type=int, nargs=3, default=[100, 100, 60])
    parser.add_argument("--bed", type=float, nargs=2, default=None, metavar=("D_OVER_DP", "VOXELS"),
                        help="the box of a seed bed at this D/dp and voxels per d_p instead of --shape")
    parser.add_argument("--steady-steps", type=int, default=4000)
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--steps", type=int, default=100)
    parser.add_argument("--code", nargs="+", choices=["vector", "scalar"], default=["vector", "scalar"],
                        help="the kernel's code: the CPU's vector instructions (the solver's) or scalar C")
    parser.add_argument("--child", type=int, default=None, help=argparse.SUPPRESS)
    parser.add_argument("--child-code", default="vector", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child is not None:
        print(_time_steps(args.shape, args.child, args.steps, vectorise=args.child_code == "vector"))
        return
    from reference.lbm import bytes_per_cell, memory_estimate

    if args.bed is not None:
        args.shape = bed_box(*args.bed)
    bandwidth = copy_bandwidth()
    bound = bandwidth / BYTES_PER_UPDATE / 1e6
    print(f"box {tuple(args.shape)}: {np.prod(args.shape):,} cells, {bytes_per_cell(3)} B per "
          f"cell held, {memory_estimate(args.shape) / 1e9:.3f} GB estimated")
    print(f"numpy copy bandwidth {bandwidth / 1e9:.1f} GB/s -> bound "
          f"{bound:.1f} MLUPS at {BYTES_PER_UPDATE} B per cell update")
    for threads, code in itertools.product(args.threads, args.code):
        env = dict(os.environ, OMP_NUM_THREADS=str(threads))
        out = subprocess.run([sys.executable, __file__, "--shape", *map(str, args.shape),
                              "--steps", str(args.steps), "--child", str(threads), "--child-code", code],
                             env=env, capture_output=True, text=True, check=True)
        mlups = float(out.stdout.strip().splitlines()[-1])
        print(f"{threads} thread(s), {code} code: {mlups:.1f} MLUPS = {mlups / bound:.0%} of the bound "
              f"({mlups * BYTES_PER_UPDATE / 1e3:.1f} GB/s moved); {args.steady_steps} steps: "
              f"{np.prod(args.shape) * args.steady_steps / mlups / 1e6 / 60:.1f} min")


if __name__ == "__main__":
    main()
