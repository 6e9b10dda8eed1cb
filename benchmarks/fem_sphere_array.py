"""Benchmark of the FEM reference on the simple cubic sphere array (prints, asserts nothing).

For c = pi/48 (the seed paper's cell, d / L = 0.5) it solves at a sequence of mesh
sizes, each in a fresh process so that its peak resident memory can be read, and
prints per mesh: elements, unknowns, MINRES iterations and residual, K and its error
against 2.8419, the traction force balance, wall and CPU time and peak memory; then the
observed order of convergence of K and the first mesh that reaches the target
accuracy (default 0.1 %) with its wall time and memory.

    python benchmarks/fem_sphere_array.py [--mesh-sizes 0.1 0.07 0.05] [--target 1e-3]
"""

import argparse
import math
import multiprocessing
import resource
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

REFERENCE_K = 2.8419  # Zick & Homsy / Sangani & Acrivos at c = pi/48 (docs/reference-facts.md)


def _run_one(solid_fraction, mesh_size):
    from reference.cases import solve_sphere_array
    start, start_cpu = time.perf_counter(), time.process_time()
    result = solve_sphere_array(solid_fraction, mesh_size)
    wall, cpu = time.perf_counter() - start, time.process_time() - start_cpu
    peak_mib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # kB on Linux
    return dict(mesh_size=mesh_size, n_elements=result.n_elements,
                n_dofs=result.n_dofs, iterations=result.iterations,
                residual=result.residual, K=result.K,
                balance=result.drag_total_traction / result.drag_body_force - 1.0,
                wall_time_s=wall, cpu_time_s=cpu, peak_mib=peak_mib)


def run_in_fresh_process(solid_fraction, mesh_size):
    """One solve in a new process (spawned), so that ru_maxrss is its own peak."""
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=1, mp_context=context) as pool:
        return pool.submit(_run_one, solid_fraction, mesh_size).result()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--solid-fraction", type=float, default=math.pi / 48)
    parser.add_argument("--mesh-sizes", type=float, nargs="+",
                        default=[0.1, 0.07, 0.05])
    parser.add_argument("--target", type=float, default=1e-3,
                        help="relative accuracy of K to report the cost of")
    parser.add_argument("--reference-k", type=float, default=REFERENCE_K)
    args = parser.parse_args()

    print(f"simple cubic array, c = {args.solid_fraction:.6f}, reference K = "
          f"{args.reference_k}")
    header = (f"{'h/L':>6} {'elements':>9} {'unknowns':>9} {'MINRES':>6} "
              f"{'residual':>9} {'K':>9} {'error %':>8} {'balance %':>9} "
              f"{'wall s':>7} {'CPU s':>7} {'peak MiB':>8}")
    print(header)
    rows = []
    for mesh_size in args.mesh_sizes:
        row = run_in_fresh_process(args.solid_fraction, mesh_size)
        row["error"] = row["K"] / args.reference_k - 1.0
        rows.append(row)
        print(f"{mesh_size:6.3f} {row['n_elements']:9d} {row['n_dofs']:9d} "
              f"{row['iterations']:6d} {row['residual']:9.1e} {row['K']:9.5f} "
              f"{100 * row['error']:8.3f} {100 * row['balance']:9.3f} "
              f"{row['wall_time_s']:7.1f} {row['cpu_time_s']:7.1f} "
              f"{row['peak_mib']:8.0f}", flush=True)

    if len(rows) >= 3:
        # representative size h = N^(-1/3) (Roache 1998); least-squares slope
        h = np.array([r["n_elements"] for r in rows], dtype=float) ** (-1.0 / 3.0)
        errors = np.abs([r["error"] for r in rows])
        order = np.polyfit(np.log(h), np.log(errors), 1)[0]
        print(f"observed order of K (h = N_elements^(-1/3)): {order:.2f}")
    reached = [r for r in rows if abs(r["error"]) <= args.target]
    if reached:
        first = reached[0]
        print(f"first mesh within {100 * args.target:g} %: h = {first['mesh_size']} L, "
              f"{first['wall_time_s']:.1f} s wall ({first['cpu_time_s']:.1f} s CPU; the "
              f"wall time grows when other jobs share the cores), "
              f"{first['peak_mib']:.0f} MiB peak (target: under 60 s on 2 cores)")
    else:
        print(f"no mesh reached {100 * args.target:g} %; refine further")
    iterations = [r["iterations"] for r in rows]
    print(f"MINRES iterations over the meshes: {iterations} (target: flat, under 150)")


if __name__ == "__main__":
    main()
