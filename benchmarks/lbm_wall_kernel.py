"""The walls' kernel in numba against lbmpy's, on whole bed runs (printed, never asserted).

    python benchmarks/lbm_wall_kernel.py [--ratio 5.2] [--voxels 24] [--wall bouzidi] [--repeats 2]

Runs the seed bed of D/d_p ``--ratio`` (its case packing, as the harness's LBM adapter
builds it) to steady state at ``--voxels`` voxels per d_p with ``solve_lbm(wall_kernel=
"numba")`` and ``"lbmpy"``, alternating, ``--repeats`` times each, one thread (set
NUMBA_NUM_THREADS=1 OMP_NUM_THREADS=1 for the numba and OpenMP pools alike), and prints per
run the steps, the time per step and k, then the ratio of the mean times per step and the
largest relative difference in k.  Compare ratios from one run on a quiet machine only.

Measured 2026-12-21: docs/2026-12-17-lbm.md, "The walls' kernel in numba".
"""

import argparse
import time

import numpy as np

from reference.lbm.cases import lbm_packed_tube
from validation.beds.geometry import case_packing
from validation.study.instances import paper_bed


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ratio", type=float, default=5.2, help="the seed bed's D/d_p")
    parser.add_argument("--voxels", type=float, default=24.0, help="voxels per d_p")
    parser.add_argument("--wall", choices=["bouzidi", "bounce-back"], default="bouzidi")
    parser.add_argument("--repeats", type=int, default=2)
    args = parser.parse_args()
    packing = next(item for item in case_packing(paper_bed(args.ratio)) if hasattr(item, "porosity"))
    per_step = {"numba": [], "lbmpy": []}
    k = {"numba": [], "lbmpy": []}
    print(f"D/d_p = {args.ratio:g}, {args.voxels:g} voxels per d_p, {args.wall} walls, {packing.n_spheres} spheres")
    print(f"{'kernel':>7} {'steps':>6} {'wall [s]':>9} {'ms/step':>8} {'MLUPS':>7} {'links':>9}  k [m^2]")
    for _ in range(args.repeats):
        for kernel in ("numba", "lbmpy"):
            start = time.perf_counter()
            result = lbm_packed_tube(0.5 * packing.tube_diameter, packing.length, packing.centres, packing.radii,
                                     args.voxels, wall=args.wall, wall_kernel=kernel)
            wall = time.perf_counter() - start
            run = result.lbm
            # the stepping alone: the run's MLUPS counts the cells over the time of its steps
            step_ms = 1e3 * np.prod(run.shape) / (run.mlups * 1e6)
            per_step[kernel].append(step_ms)
            k[kernel].append(result.permeability)
            print(f"{kernel:>7} {run.steps:6d} {wall:9.1f} {step_ms:8.2f} {run.mlups:7.2f} {run.n_boundary_links:9d}  "
                  f"{result.permeability:.12e}")
    ratio = np.mean(per_step["numba"]) / np.mean(per_step["lbmpy"])
    spread = max(abs(a / b - 1.0) for a in k["numba"] for b in k["lbmpy"])
    print(f"time per step, numba walls / lbmpy walls: {ratio:.3f}; largest |k_numba / k_lbmpy - 1|: {spread:.2e}")


if __name__ == "__main__":
    main()
