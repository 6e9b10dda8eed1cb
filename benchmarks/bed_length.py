"""The bed-length study: porosity, radial porosity profile and permeability against the period.

    python benchmarks/bed_length.py [--ratios 7.5 15.1] [--lengths 2.2 3.05 4.4 6.0 8.8]
                                    [--seeds 0 1 2] [--lbm-voxels 8] [--lbm-seeds 0]

A packed bed is simulated as a slice periodic along the tube, of length L (the seed's
2.2 d_p; ``PackedBed.length_in_particle_diameters``).  The slice's spheres are packed in
that period, so L shapes the packing itself: a short period forces the spheres into an
order that a long bed does not have.  For each D/d_p, L and packing seed this prints the
sphere count, the packing's mean porosity, the rms difference of its radial porosity
profile (annuli of d_p / 10) within 3 d_p of the wall from the longest L's profile of the
same seed and from Mueller's (1992) correlation, and, with ``--lbm-voxels N``, the LBM
permeability at N voxels per d_p (the ``lbm`` backend, its bed walls; the study in the doc was
run with half-way walls, before the beds moved to Bouzidi's), over Ergun's at the
packing's porosity and over the longest L's k of the same seed.  The LBM is not converged at
8 voxels per d_p (k falls 9-11 % from 8 to 12: docs/2026-12-17-lbm.md); at one resolution
its error is nearly common to all L, so k(L) / k(L_max) is what the study reads.

Columns: D/dp, L/dp, seed, spheres, porosity, rms_vs_longest, rms_vs_mueller, k [m^2],
k/Ergun, k/Reichelt (both at the packing's porosity), k/k(L_max), LBM steps, wall [s].
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from validation.backends import get_backend
from validation.beds.geometry import case_packing
from validation.beds.packing import radial_porosity_profile
from validation.beds.porosity import radial_porosity_mueller
from validation.cases import PackedBed

#: wall distance over which the profiles are compared, d_p (where the wall orders the spheres)
WALL_ZONE_DP = 3.0


def profile(packing):
    """(distance from the wall / d_p, porosity) of annuli d_p / 10 wide."""
    dp = packing.mean_particle_diameter
    distance, porosity = radial_porosity_profile(packing, bin_width=dp / 10.0)
    return distance / dp, porosity


def rms_within_wall_zone(x, a, b):
    zone = x <= WALL_ZONE_DP
    return float(np.sqrt(np.mean((a[zone] - b[zone]) ** 2)))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--ratios", type=float, nargs="+", default=[7.5, 15.1])
    parser.add_argument("--lengths", type=float, nargs="+", default=[2.2, 3.05, 4.4, 6.0, 8.8])
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--lbm-voxels", type=float, default=0.0, help="voxels per d_p of the LBM runs; 0: none")
    parser.add_argument("--lbm-seeds", type=int, nargs="+", default=[0])
    parser.add_argument("--lbm-ratios", type=float, nargs="+", default=None,
                        help="the D/dp of the LBM runs (default: all of --ratios)")
    args = parser.parse_args(argv)
    lengths = sorted(args.lengths)
    lbm = get_backend("lbm") if args.lbm_voxels > 0 else None
    lbm_ratios = args.ratios if args.lbm_ratios is None else args.lbm_ratios
    print("D/dp  L/dp  seed  spheres  porosity  rms_vs_longest  rms_vs_mueller  k[m2]  k/Ergun  k/Reichelt  k/k(Lmax)  "
          "steps  wall[s]", flush=True)
    for ratio in args.ratios:
        for seed in args.seeds:
            rows = {}
            for length in reversed(lengths):  # the longest first: the others are compared with it
                case = PackedBed(diameter_ratio=ratio, length_in_particle_diameters=length, packing_seed=seed)
                packing, _ = case_packing(case)
                x, eps = profile(packing)
                dp = packing.mean_particle_diameter
                mueller = radial_porosity_mueller(x * dp, dp, packing.tube_diameter)
                row = {"spheres": packing.n_spheres, "porosity": packing.porosity(), "x": x, "eps": eps,
                       "rms_mueller": rms_within_wall_zone(x, eps, mueller)}
                if lbm is not None and seed in args.lbm_seeds and ratio in lbm_ratios:
                    start = time.perf_counter()
                    record = lbm.run(case, args.lbm_voxels)
                    row.update(k=record["permeability"], ergun=record["ergun_permeability"],
                               reichelt=record["k_reichelt"], steps=record["steps"],
                               wall=time.perf_counter() - start)
                rows[length] = row
                longest = rows[lengths[-1]]
                n = min(x.size, longest["x"].size)
                rms_longest = rms_within_wall_zone(x[:n], eps[:n], longest["eps"][:n])
                k = row.get("k")
                k_text = (f"{k:.5g}  {k / row['ergun']:.4f}  {k / row['reichelt']:.4f}  {k / longest['k']:.4f}  {row['steps']}  "
                          f"{row['wall']:.0f}") if k is not None and "k" in longest else "-  -  -  -  -  -"
                print(f"{ratio:g}  {length:g}  {seed}  {row['spheres']}  {row['porosity']:.4f}  {rms_longest:.4f}  "
                      f"{row['rms_mueller']:.4f}  {k_text}", flush=True)


if __name__ == "__main__":
    main()
