"""A seed bed's LBM permeability with half-way and with Bouzidi walls over resolution (printed).

    python benchmarks/lbm_bed_walls.py 5.2 --voxels 8 12 16 24 [--walls bounce-back bouzidi] [--threads 1]

Runs :func:`reference.lbm.lbm_packed_tube` on the case packing of the seed bed at that
D/d_p (:func:`validation.study.instances.paper_beds`, :func:`validation.beds.geometry.
case_packing`: the packing every backend runs), one centred place, for each wall rule:
half-way bounce-back (the relaxation-rate schedule and Anderson mixing, ``lbm_packed_tube``'s
defaults with it), and linear interpolated bounce-back (Bouzidi et al. 2001) as the suite
runs beds: omega_even = 1, since an interpolated wall's k moves with the relaxation rate
(docs/2026-12-17-lbm.md, "Relaxation-rate (viscosity) independence"), and Anderson mixing
with the walls' mass leak projected out (``lbm_packed_tube``'s defaults for it; the first
measurements, 2026-12-18, were time-stepped and gave the same k).  Prints per level k,
voxel porosity against the packing's, steps, mass drift and wall time; then per wall the
least-squares uncertainty of Eca & Hoekstra (:func:`validation.convergence.
least_squares_uncertainty`) over the levels given, and the fit phi_0 + a1 h + a2 h^2.
Measured 2026-12-18: docs/2026-12-17-lbm.md, "Bouzidi walls on the beds".
"""

import argparse
import time

import numpy as np

#: Interpolated walls leak a little mass every step; at 8 voxels per d_p the 5.2 bed drifts by
#: about 2e-3 (docs/2026-12-17-lbm.md, "Packed tube, D/d_p = 5.2"), above the solver's default
#: 1e-3, so the study records the drift instead of stopping at it.
MAX_MASS_DRIFT = 1e-2


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("diameter_ratio", type=float, help="one of the seed's D/d_p (paper_beds)")
    parser.add_argument("--voxels", type=float, nargs="+", default=[8, 12, 16, 24], help="voxels per d_p")
    parser.add_argument("--walls", nargs="+", default=["bounce-back", "bouzidi"], choices=["bounce-back", "bouzidi"])
    parser.add_argument("--threads", type=int, default=1)
    args = parser.parse_args()

    from reference.lbm import LBMUnstable, lbm_packed_tube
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

    for wall in args.walls:
        options = {} if wall == "bounce-back" else {"max_mass_drift": MAX_MASS_DRIFT}
        levels, values = [], []
        for voxels in args.voxels:
            start = time.perf_counter()
            try:
                result = lbm_packed_tube(0.5 * packing.tube_diameter, packing.length, packing.centres, packing.radii,
                                         voxels, wall=wall, n_threads=args.threads, **options)
            except LBMUnstable as error:  # a level that drifts is reported and left out of the fits
                print(f"{wall:11s} {voxels:6.2f} voxels per d_p asked: not steady ({error})", flush=True)
                continue
            levels.append(result.voxels_per_diameter)
            values.append(result.permeability)
            print(f"{wall:11s} {result.voxels_per_diameter:6.2f} voxels per d_p: k {result.permeability * 1e12:.5f}e-12 "
                  f"m^2, voxel - packing porosity {result.voxel_porosity - porosity:+.5f}, {result.lbm.steps} steps, "
                  f"mass drift {result.lbm.mass_drift:.1e}, {time.perf_counter() - start:.0f} s", flush=True)
        if len(levels) < 4:
            continue
        spacing = 1.0 / np.asarray(levels)
        study = least_squares_uncertainty(spacing, values)
        design = np.column_stack([np.ones_like(spacing), spacing, spacing**2])
        mixed, *_ = np.linalg.lstsq(design, np.asarray(values), rcond=None)
        print(f"{wall}: least squares fit {study.fit} (p {study.order:.2f}), extrapolated "
              f"{study.extrapolated * 1e12:.5f}e-12, band {100 * study.relative_uncertainty:.1f} % of the finest; "
              f"h + h^2 fit: {mixed[0] * 1e12:.5f}e-12", flush=True)


if __name__ == "__main__":
    main()
