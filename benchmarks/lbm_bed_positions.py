"""A seed bed's LBM permeability on shifted lattices, and the resolution study of the means (printed).

    python benchmarks/lbm_bed_positions.py 5.2 --voxels 8 12 16 24 [--positions 4] [--threads 1]

Runs :func:`reference.lbm.lbm_packed_tube` on the case packing of the seed bed at that
D/d_p (:func:`validation.study.instances.paper_beds`, :func:`validation.beds.geometry.
case_packing`: the packing every backend runs) with ``positions`` places of the whole bed
on the lattice (:func:`reference.lbm.lattice_offsets`, seed 0) at each resolution, half-way
walls as the suite runs beds, and prints per resolution each place's k and voxel porosity
(against the packing's), the mean and its standard error, and the centred lattice's k (the
one position the suite's runs use) beside it; then the least-squares uncertainty
(:func:`validation.convergence.least_squares_uncertainty`) of the means and of the centred
runs over the resolutions given.  Measured 2026-12-18: docs/2026-12-17-lbm.md, "Beds on
shifted lattices".
"""

import argparse
import time

import numpy as np


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("diameter_ratio", type=float, help="one of the seed's D/d_p (paper_beds)")
    parser.add_argument("--voxels", type=float, nargs="+", default=[8, 12, 16, 24], help="voxels per d_p")
    parser.add_argument("--positions", type=int, default=4)
    parser.add_argument("--threads", type=int, default=1)
    args = parser.parse_args()

    from reference.lbm import lbm_packed_tube
    from validation.beds.geometry import case_packing
    from validation.convergence import least_squares_uncertainty
    from validation.study.instances import paper_bed

    try:
        bed = paper_bed(args.diameter_ratio)
    except ValueError as error:
        parser.error(str(error))
    packing, note = case_packing(bed)
    porosity = packing.porosity()
    print(f"D/d_p = {args.diameter_ratio}: {packing.n_spheres} spheres, {note}, porosity {porosity:.5f}", flush=True)

    def run(voxels, positions):
        start = time.perf_counter()
        result = lbm_packed_tube(0.5 * packing.tube_diameter, packing.length, packing.centres, packing.radii,
                                 voxels, wall="bounce-back", n_threads=args.threads, positions=positions)
        return result, time.perf_counter() - start

    levels, means, centred = [], [], []
    for voxels in args.voxels:
        shifted, wall = run(voxels, args.positions)
        single, wall_single = run(voxels, 1)
        levels.append(shifted.voxels_per_diameter)
        means.append(shifted.permeability)
        centred.append(single.permeability)
        places = " ".join(f"{k * 1e12:.5f} ({eps - porosity:+.4f})"
                          for k, eps in zip(shifted.permeability_positions, shifted.voxel_porosity_positions))
        print(f"{shifted.voxels_per_diameter:6.2f} voxels per d_p: k (1e-12 m^2; voxel - packing porosity) {places}; "
              f"mean {shifted.permeability * 1e12:.5f} +- {shifted.permeability_standard_error * 1e12:.5f} "
              f"({wall:.0f} s); centred {single.permeability * 1e12:.5f} "
              f"({single.voxel_porosity - porosity:+.4f}, {wall_single:.0f} s), "
              f"{100 * (single.permeability / shifted.permeability - 1):+.2f} % from the mean", flush=True)
    if len(levels) >= 4:
        spacing = 1.0 / np.asarray(levels)
        for name, values in (("mean over places", means), ("centred", centred)):
            study = least_squares_uncertainty(spacing, values)
            print(f"least squares, {name}: fit {study.fit}, extrapolated {study.extrapolated * 1e12:.5f}, "
                  f"band {100 * study.relative_uncertainty:.1f} % of the finest")


if __name__ == "__main__":
    main()
