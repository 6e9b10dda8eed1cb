"""A seed bed's LBM resolution study beyond the paper tier's levels, judged as the claim judges it (printed).

    python benchmarks/lbm_bed_levels.py 15.1 --levels 32 --results out/results.csv [--threads 1] [--cache DIR]

The paper tier runs every seed bed at four levels (``LBM_BED_RESOLUTIONS``, 8-24 voxels per
d_p), and the claim ``lbm-beds-uncertainty`` asks that Eca & Hoekstra's band of the finest be
at most 5 % at each.  This script adds levels to one bed's study: it takes the bed's LBM runs
from a results table of a paper-tier build (``--results``, read with
:func:`validation.tables.read_results`; the levels it holds are not rerun), runs the levels
it lacks through the campaign and its cache (:func:`validation.campaign.run_campaign`, one
run at a time, since a fine bed can take most of the memory: D/d_p = 15.1 at 32 voxels per
d_p is estimated at 20.4 GB; raise ``MPBED_MAX_MEMORY_GB`` to allow it), and prints per
level the voxels per d_p the lattice realised, k, steps, mass drift and wall time; then
:func:`validation.study.claims.lbm_study.lbm_resolution_study` (the claim's own study) over all the
levels, and over all but the coarsest.  Without ``--results`` every level is run.
Measured: docs/2026-12-17-lbm.md, "The fifth level at D/d_p = 5.8 and 15.1, by a benchmark
that reruns it".
"""

import argparse
import concurrent.futures
import time

import pandas as pd


def main():
    from validation.study.instances import LBM_BED_RESOLUTIONS

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("diameter_ratio", type=float, help="one of the seed's D/d_p (validation.study.instances.paper_beds)")
    parser.add_argument("--levels", type=float, nargs="+", default=[32.0], help="voxels per d_p to add (default 32)")
    parser.add_argument("--results", help="results.csv of a paper-tier build, for the levels it holds")
    parser.add_argument("--threads", type=int, default=1, help="numba and OpenMP threads of each run (default 1)")
    parser.add_argument("--cache", help="cache directory of the runs (default validation.cache.default_cache_dir)")
    args = parser.parse_args()
    if any(not level > 0 for level in args.levels):
        parser.error(f"--levels must be positive voxels per d_p, got {args.levels}")
    if args.threads < 1:
        parser.error(f"--threads must be at least 1, got {args.threads}")

    from validation.campaign import RunSpec, run_campaign
    from validation.claims import select_runs
    from validation.study.claims.beds import LBM_BED_MAX_UNCERTAINTY, LBM_BED_MIN_LEVELS
    from validation.study.claims.lbm_study import lbm_resolution_study
    from validation.study.instances import paper_bed
    from validation.tables import read_results

    try:
        bed = paper_bed(args.diameter_ratio)
    except ValueError as error:
        parser.error(str(error))
    known = pd.DataFrame()
    if args.results:
        known = select_runs(read_results(args.results), bed, "lbm")
        known = known[known["status"] == "ok"] if not known.empty else known
    held = set(known["resolution"].astype(float)) if not known.empty else set()
    levels = sorted(set(args.levels) | (set() if args.results else set(LBM_BED_RESOLUTIONS)))
    missing = [level for level in levels if level not in held]
    print(f"D/d_p = {bed.diameter_ratio:g} ({bed.label()}): from the table {sorted(held) or 'none'}, "
          f"to run {missing or 'none'}", flush=True)
    start = time.perf_counter()
    with concurrent.futures.ProcessPoolExecutor(max_workers=1) as executor:
        ran = run_campaign([RunSpec(bed, "lbm", level) for level in missing], executor, cache_dir=args.cache,
                           threads_per_run=args.threads) if missing else pd.DataFrame()
    print(f"ran in {time.perf_counter() - start:.0f} s", flush=True)
    table = pd.concat([known, ran], ignore_index=True)
    failed = ran[ran["status"] != "ok"] if not ran.empty else ran
    for _, row in failed.iterrows():
        print(f"  {row['resolution']:g} voxels per d_p: {row['status']}: {row.get('error', '')}")

    rows = table[table["status"] == "ok"].sort_values("resolution")
    print("voxels per d_p (asked, realised) | k [m^2] | steps | mass drift | wall [s]")
    for _, row in rows.iterrows():
        print(f"  {row['resolution']:g}, {row.get('lattice_voxels_per_diameter', float('nan')):.4g} | "
              f"{row['permeability']:.10g} | {row.get('steps', float('nan')):.0f} | "
              f"{row.get('mass_drift', float('nan')):.2g} | {row.get('wall_time_s', float('nan')):.0f}")
    coarsest = rows["resolution"].min() if not rows.empty else None
    for title, subset in (("all levels", rows), ("all but the coarsest", rows[rows["resolution"] > coarsest])):
        _, study = lbm_resolution_study(subset, bed, "permeability", minimum=LBM_BED_MIN_LEVELS)
        if study is None:
            print(f"{title}: fewer than {LBM_BED_MIN_LEVELS} levels, no least-squares study")
        elif study.band is None:
            print(f"{title}: {study.what}")
        else:
            verdict = "within" if study.band <= LBM_BED_MAX_UNCERTAINTY else "above"
            print(f"{title} ({', '.join(f'{r:g}' for r in study.resolutions)}): {study.what}; band of the finest "
                  f"{100 * study.band:.2f} %, {verdict} the claim's {100 * LBM_BED_MAX_UNCERTAINTY:.0f} %")


if __name__ == "__main__":
    main()
