"""Benchmark of the FEM permeability of a packed bed (prints, asserts nothing).

The bed is the one the harness gives both backends (``validation.adapters.fem.fem_bed_packing``:
the SPH packing at ``--packing-resolution`` particles across D; default SPH's own default,
32, a 2.27 d_p slice at D/d_p = 5.2).  For each (mesh size, shrink) it solves in a fresh
process (so that its peak resident memory is its own) and prints elements, unknowns,
MINRES iterations, k, k / k_Ergun, the mesh and exact (shrunk) porosities, the traction
force balance, mesh and total wall time and peak memory; then the observed order and a
Richardson estimate of k where three mesh sizes with a constant-sign difference allow it.

    python benchmarks/fem_bed.py [--diameter-ratio 5.2] [--mesh-sizes 0.3 0.22 0.16]
                                 [--shrinks 0.01] [--packing-resolution 32] [--contact-ratio 4]
"""

import argparse
import math
import multiprocessing
import resource
import time
from concurrent.futures import ProcessPoolExecutor


def _run_one(diameter_ratio, packing_resolution, mesh_size, shrink, contact_size):
    from reference.bed import solve_packed_tube
    from validation.adapters.fem import fem_bed_packing
    from validation.beds.correlations import permeability_ergun
    from validation.cases import PackedBed

    case = PackedBed(diameter_ratio=diameter_ratio)
    packing, note = fem_bed_packing(case, packing_resolution)
    start = time.perf_counter()
    result = solve_packed_tube(0.5 * packing.tube_diameter, packing.length, packing.centres,
                               packing.radii, mesh_size, shrink=shrink, viscosity=case.viscosity,
                               contact_size=contact_size)
    wall = time.perf_counter() - start
    ergun = permeability_ergun(packing.porosity(), packing.mean_particle_diameter)
    return dict(mesh_size=mesh_size, shrink=shrink, n_spheres=packing.n_spheres, note=note,
                porosity=packing.porosity(), n_elements=result.n_elements, n_dofs=result.n_dofs,
                iterations=result.iterations, k=result.permeability, k_over_ergun=result.permeability / ergun,
                porosity_mesh=result.porosity_mesh, porosity_exact=result.porosity_exact,
                balance=result.drag_total_traction / result.drag_body_force - 1.0,
                n_straightened=result.n_straightened, mesh_time_s=result.mesh_time_s, wall_time_s=wall,
                peak_mib=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0)


def run_in_fresh_process(*arguments):
    """One solve in a new (spawned) process, so that ru_maxrss is its own peak."""
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=1, mp_context=context) as pool:
        return pool.submit(_run_one, *arguments).result()


def richardson(mesh_sizes, values):
    """Observed order p and extrapolated value from three meshes with a constant ratio r
    (Roache 1998, eqs. 5.4.1 and 5.4.4: p = ln(e32 / e21) / ln r, f_h0 = f1 + (f1 - f2) /
    (r^p - 1)), or None when the differences change sign (not in the asymptotic range)."""
    (h1, h2, h3), (f1, f2, f3) = sorted(mesh_sizes)[:3], [v for _, v in sorted(zip(mesh_sizes, values))][:3]
    e21, e32 = f2 - f1, f3 - f2
    if e21 == 0.0 or e32 / e21 <= 0.0:
        return None
    r = math.sqrt((h2 / h1) * (h3 / h2))  # geometric mean ratio when not exactly constant
    p = math.log(e32 / e21) / math.log(r)
    return p, f1 + (f1 - f2) / (r**p - 1.0)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--diameter-ratio", type=float, default=5.2)
    parser.add_argument("--packing-resolution", type=float, default=32.0)
    parser.add_argument("--mesh-sizes", type=float, nargs="+", default=[0.3, 0.22, 0.16])
    parser.add_argument("--shrinks", type=float, nargs="+", default=[0.01])
    parser.add_argument("--contact-ratio", type=float, default=4.0,
                        help="contacts refined to h / ratio (the harness's 4); 0: no refinement")
    args = parser.parse_args()
    rows = []
    for shrink in args.shrinks:
        for h in args.mesh_sizes:
            contact = h / args.contact_ratio if args.contact_ratio > 0 else None
            row = run_in_fresh_process(args.diameter_ratio, args.packing_resolution, h, shrink, contact)
            rows.append(row)
            if len(rows) == 1:
                print(f"D/dp = {args.diameter_ratio:g}, {row['n_spheres']} spheres, porosity {row['porosity']:.4f}; "
                      f"{row['note']}")
                print("shrink  h/dp  elements  unknowns  MINRES  k [m^2]      k/Ergun  eps_mesh  eps_exact  "
                      "balance  straight  mesh[s]  wall[s]  peak[MiB]")
            print(f"{shrink:6.3f} {h:5.3f} {row['n_elements']:9d} {row['n_dofs']:9d} {row['iterations']:7d}  "
                  f"{row['k']:.5e}  {row['k_over_ergun']:7.4f}  {row['porosity_mesh']:.5f}   {row['porosity_exact']:.5f}  "
                  f"{row['balance']:+.4f}  {row['n_straightened']:8d}  {row['mesh_time_s']:7.1f}  "
                  f"{row['wall_time_s']:7.1f}  {row['peak_mib']:9.0f}", flush=True)
        same = [r for r in rows if r["shrink"] == shrink]
        if len(same) >= 3:
            estimate = richardson([r["mesh_size"] for r in same], [r["k"] for r in same])
            if estimate is None:
                print(f"shrink {shrink:g}: k does not converge monotonically over these meshes; no Richardson estimate")
            elif not 0.5 <= estimate[0] <= 4.0:
                # far from the formal order (3 for the P2 velocity, less at the contacts): the
                # meshes are not in the asymptotic range and the extrapolation means nothing
                print(f"shrink {shrink:g}: observed order {estimate[0]:.2f}, outside [0.5, 4]: no Richardson estimate")
            else:
                print(f"shrink {shrink:g}: observed order {estimate[0]:.2f}, Richardson k = {estimate[1]:.5e} m^2")


if __name__ == "__main__":
    main()
