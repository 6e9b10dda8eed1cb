"""The LBM permeability of many packings of one seed bed: the packing's scatter, and the axis.

Usage: python benchmarks/packing_scatter.py [--ratio 5.8] [--seeds 0 1 2 ...] [--voxels 12]
                                            [--levels 8 12 16 24]

For each packing seed of the seed bed at ``--ratio`` (its 2.2 d_p slice,
validation.study.instances.paper_bed, packing_seed replaced), prints the packing's porosity,
its axis clearance (validation.beds.packing.Packing.axis_clearance, in d_p; negative where a
sphere crosses the axis), and the ``lbm`` backend's k at each of ``--voxels`` per d_p: k over
Ergun and Reichelt at the packing's porosity, the share of the flow within 0.5 d_p of the axis
(reports.bed_tables.axial_core_flow_fraction) and the steps.  With ``--levels`` it runs those
levels instead and prints Eca & Hoekstra's least squares over them
(validation.convergence.least_squares_uncertainty) per packing.  Then, over the packings at the
finest level: the mean and sample standard deviation of k / k_Reichelt, and its correlation
with the core share and with the axis clearance.

Run with NUMBA_NUM_THREADS=1 OMP_NUM_THREADS=1 beside other jobs.  The study in
docs/2026-12-17-lbm.md ("The packing's scatter") ran ``--ratio 5.8 --seeds 0 ... 39``.
"""

from __future__ import annotations

import argparse
import dataclasses
import time

import numpy as np

from reports.bed_tables import axial_core_flow_fraction
from validation.backends import get_backend
from validation.beds.geometry import case_packing
from validation.convergence import least_squares_uncertainty
from validation.study.instances import paper_bed


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ratio", type=float, default=5.8, help="a seed D/dp (5.2, 5.8, 6.6, 7.5, 10.4, 11.6, 13.1, 15.1)")
    parser.add_argument("--seeds", type=int, nargs="+", default=list(range(10)))
    parser.add_argument("--voxels", type=float, default=12.0, help="voxels per d_p of the LBM runs")
    parser.add_argument("--levels", type=float, nargs="+", default=None,
                        help="several voxels per d_p per packing, with a least-squares study of each (replaces --voxels)")
    args = parser.parse_args(argv)
    levels = sorted(args.levels) if args.levels else [args.voxels]
    if 1 < len(levels) < 4:
        parser.error("--levels needs four levels or more (the least-squares study's minimum)")
    lbm = get_backend("lbm")
    print("seed  spheres  porosity  clearance[dp]  voxels/dp  k[m2]  k/Ergun  k/Reichelt  core_share  steps  wall[s]",
          flush=True)
    finest = []
    for seed in args.seeds:
        case = dataclasses.replace(paper_bed(args.ratio), packing_seed=seed)
        packing, _ = case_packing(case)
        clearance = packing.axis_clearance() / packing.mean_particle_diameter
        series = []
        for voxels in levels:
            start = time.perf_counter()
            record = lbm.run(case, voxels)
            share = axial_core_flow_fraction(record["profile_velocity_wall_distance_dp"],
                                             record["profile_velocity_ratio"], args.ratio)
            series.append((record["lattice_voxels_per_diameter"], record["permeability"]))
            print(f"{seed}  {packing.n_spheres}  {packing.porosity():.4f}  {clearance:+.3f}  "
                  f"{record['lattice_voxels_per_diameter']:.2f}  {record['permeability']:.5g}  "
                  f"{record['permeability'] / record['ergun_permeability']:.4f}  "
                  f"{record['permeability'] / record['k_reichelt']:.4f}  {share:.4f}  {record['steps']}  "
                  f"{time.perf_counter() - start:.0f}", flush=True)
        if len(series) >= 4:
            voxels, k = np.array(series).T
            study = least_squares_uncertainty(1.0 / voxels, k)
            print(f"# seed {seed}: {study.fit}, p = {study.order:.2f}, extrapolated {study.extrapolated:.5g} m2, "
                  f"band {100 * study.relative_uncertainty:.2f} %, k_Reichelt / extrapolated "
                  f"{record['k_reichelt'] / study.extrapolated:.3f}", flush=True)
        finest.append((record["permeability"] / record["k_reichelt"], share, clearance))
    if len(finest) >= 3:
        ratio, share, clearance = np.array(finest).T
        print(f"# {len(finest)} packings at {levels[-1]:g} voxels per d_p: k / k_Reichelt mean {ratio.mean():.4f}, "
              f"sd {100 * ratio.std(ddof=1) / ratio.mean():.1f} %, range {ratio.min():.3f}-{ratio.max():.3f}; "
              f"correlation with the core share {np.corrcoef(share, ratio)[0, 1]:+.2f}, with the axis clearance "
              f"{np.corrcoef(clearance, ratio)[0, 1]:+.2f}", flush=True)


if __name__ == "__main__":
    main()
