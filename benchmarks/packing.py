"""Benchmark of the random packings: run time, mean and radial porosity against the
correlations, for the seed's D/dp = 5.2, 10.4 and 15.1 (dp = 26.5 um, the seed's Fig 8).

    python benchmarks/packing.py [--quick] [--out DIR] [--seeds 1 2 3]
    python benchmarks/packing.py --wall-order [--ratios 7.5 15.1] [--length 6] [--seeds 0 1 2]

Columns: D/dp, L/dp, seed, sphere count, run time [s], mean porosity, porosity of the
core farther than 2 dp from the wall, the Foumeny (seed eq 7), Benyahia-O'Neill
(fluids) and Dixon mean porosities, first minimum of the radial profile (position
[dp], value), second minimum [dp], damping distance [dp] (beyond it the profile swings
by less than +-0.05 in every 1-dp window; inf: not reached before the axis), largest
overlap and protrusion through the wall [dp] (negative: smallest gap), and the rms
difference of the profile from Mueller and from de Klerk (with the packing's core
porosity as his eps_b) within 3 dp.  Lines starting with # give the same profile
measures for the seed-averaged profiles and for the two correlations.  The
correlations come from ``validation/beds/porosity.py``.

``--wall-order`` asks whether the wall ordering of the packings, stronger than Mueller's and
de Klerk's, is the generator's: for each D/dp it packs the tube (``--length`` d_p, the
seeds) jammed at three LS growth rates (0.02, the suite's; 0.3; 1) and unjammed at lower
solid fractions (``random_packing(..., solid_fraction=...)``), and prints per variant the
seed-averaged profile's features (annuli of d_p / 10, as ``benchmarks/bed_length.py``, or
``--bin-width``): mean
and core porosity, first and second minimum (position, value) and the rms differences
from Mueller and de Klerk within 3 d_p, then the minima of the two correlations.

Prints one table row per packing and writes, per D/dp, a figure of the radial porosity
profile beside Mueller (1992) and de Klerk (2003) to DIR (default
``benchmark-results/packing``).
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import numpy as np

from validation.beds.packing import radial_porosity_profile, random_packing
from validation.beds.porosity import (
    mean_porosity_benyahia_oneil,
    mean_porosity_dixon,
    mean_porosity_foumeny,
    radial_porosity_de_klerk,
    radial_porosity_mueller,
)

PARTICLE_DIAMETER = 26.5e-6  # m, the seed's Figure 8


def mueller_profile(w, d_ratio):
    """Mueller (1992) against w = distance from the wall / dp, with his bulk porosity."""
    return radial_porosity_mueller(np.minimum(w, 0.5 * d_ratio), 1.0, d_ratio)


def de_klerk_profile(w, bulk_porosity):
    """de Klerk (2003) against w = distance from the wall / dp; he leaves eps_b to the
    bed, so the measured core porosity of the packing is passed."""
    return radial_porosity_de_klerk(w, 1.0, bulk_porosity)


def core_porosity(packing, wall_distance):
    """Porosity of the core of the tube farther than wall_distance from the wall."""
    radius = 0.5 * packing.tube_diameter - wall_distance
    if radius <= 0:
        return float("nan")
    solid = packing.solid_volume_inside(np.array([radius]))[0]
    return 1.0 - solid / (math.pi * radius**2 * packing.length)


def rms_from_correlations(w, eps, d_ratio, bulk_porosity):
    """Root-mean-square differences of a profile from Mueller's and from de Klerk's (eps_b =
    bulk_porosity) within 3 dp of the wall, where the wall orders the spheres."""
    near = w <= 3.0
    rms = [float(np.sqrt(np.mean((eps[near] - model) ** 2)))
           for model in (mueller_profile(w[near], d_ratio), de_klerk_profile(w[near], bulk_porosity))]
    return rms[0], rms[1]


def profile_features(w, eps):
    """First minimum (position, value), second minimum position, damping distance [dp]."""
    w_min1, eps_min1, w_min2, _, damping = profile_extremes(w, eps)
    return w_min1, eps_min1, w_min2, damping


def profile_extremes(w, eps):
    """First minimum (position, value), second minimum (position, value), damping distance [dp]."""

    def extreme(lo, hi, fn):
        mask = (w >= lo) & (w <= hi)
        if not mask.any():
            return float("nan"), float("nan")
        k = np.flatnonzero(mask)[fn(eps[mask])]
        return float(w[k]), float(eps[k])

    w_min1, eps_min1 = extreme(0.2, 0.8, np.argmin)
    w_min2, eps_min2 = extreme(1.2, 1.9, np.argmin)
    # damping distance: start of the first 1-dp window after which every 1-dp window
    # has a peak-to-peak oscillation below 0.1 (+-0.05 about its mean); windows must
    # end 0.3 dp short of the axis (tiny annuli, large sampling noise there)
    starts = w[w + 1.0 <= w.max() - 0.3]
    swing = np.array([np.ptp(eps[(w >= s) & (w <= s + 1.0)]) for s in starts])
    loud = np.flatnonzero(swing >= 0.1)
    if starts.size == 0 or loud.size == 0:
        damping = float("nan") if starts.size == 0 else 0.0
    elif loud[-1] + 1 < starts.size:
        damping = float(starts[loud[-1] + 1])
    else:
        damping = float("inf")  # still oscillating at the last full window
    return w_min1, eps_min1, w_min2, eps_min2, damping


def run(cases, seeds, out):
    out.mkdir(parents=True, exist_ok=True)
    header = (
        f"{'D/dp':>5} {'L/dp':>5} {'seed':>4} {'n':>5} {'t[s]':>6} {'eps':>6} {'core2dp':>7} "
        f"{'Foum':>6} {'BenO':>6} {'Dixon':>6} {'w_min1':>6} {'eps_min1':>8} {'w_min2':>6} {'damp':>5} "
        f"{'ovl/dp':>8} {'wall/dp':>8} {'rmsMue':>6} {'rmsKlk':>6}"
    )
    print(header)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    for d_ratio, lengths_in_dp in cases:
        fig, ax = plt.subplots(figsize=(7, 4))
        profiles = {}
        cores = []
        for length_in_dp, seed in [(length, seed) for length in lengths_in_dp for seed in seeds]:
            start = time.perf_counter()
            packing = random_packing(d_ratio, PARTICLE_DIAMETER, length_in_dp * PARTICLE_DIAMETER, seed=seed)
            elapsed = time.perf_counter() - start
            packing.validate()
            w, eps = radial_porosity_profile(packing, bin_width=0.02 * PARTICLE_DIAMETER)
            w = w / PARTICLE_DIAMETER
            bulk = core_porosity(packing, 2.0 * PARTICLE_DIAMETER)
            w_min1, eps_min1, w_min2, damping = profile_features(w, eps)
            overlap = packing.max_overlap() / PARTICLE_DIAMETER
            reach = np.max(packing.radial_offsets() + packing.radii)
            wall = float(reach - 0.5 * packing.tube_diameter) / PARTICLE_DIAMETER
            rms_mueller, rms_klerk = rms_from_correlations(w, eps, d_ratio, bulk)
            print(
                f"{d_ratio:5.1f} {length_in_dp:5.1f} {seed:4d} {packing.n_spheres:5d} {elapsed:6.1f} "
                f"{packing.porosity():6.4f} {bulk:7.4f} {mean_porosity_foumeny(d_ratio):6.4f} "
                f"{mean_porosity_benyahia_oneil(d_ratio):6.4f} {mean_porosity_dixon(d_ratio):6.4f} "
                f"{w_min1:6.2f} {eps_min1:8.3f} {w_min2:6.2f} {damping:5.2f} {overlap:8.1e} {wall:8.1e} "
                f"{rms_mueller:6.3f} {rms_klerk:6.3f}",
                flush=True,
            )
            ax.plot(w, eps, lw=0.8, label=f"LS packing, L = {length_in_dp:g} dp, seed {seed}")
            profiles.setdefault(length_in_dp, []).append(eps)
            cores.append(bulk)
        for length_in_dp, group in profiles.items():
            # equal lengths: the plain mean is the profile of the seeds' union
            mean_profile = np.mean(group, axis=0)
            w_min1, eps_min1, w_min2, damping = profile_features(w, mean_profile)
            print(
                f"# D/dp {d_ratio:g}, L {length_in_dp:g} dp, mean of {len(group)} seeds: first minimum "
                f"{eps_min1:.3f} at {w_min1:.2f} dp, second at {w_min2:.2f} dp, "
                f"damping distance {damping:.2f} dp"
            )
        grid_w = w
        for name, model in (
            ("Mueller", mueller_profile(grid_w, d_ratio)),
            ("de Klerk", de_klerk_profile(grid_w, float(np.mean(cores)))),
        ):
            w_min1, eps_min1, w_min2, damping = profile_features(grid_w, model)
            print(
                f"# D/dp {d_ratio:g}, {name}: first minimum {eps_min1:.3f} at {w_min1:.2f} dp, "
                f"second at {w_min2:.2f} dp, damping distance {damping:.2f} dp"
            )
        grid = np.linspace(0.0, 0.5 * d_ratio, 400)
        ax.plot(grid, mueller_profile(grid, d_ratio), "k--", label="Mueller (1992)")
        bulk_label = "de Klerk (2003), eps_b = mean core porosity of the packings"
        ax.plot(grid, de_klerk_profile(grid, float(np.mean(cores))), "k:", label=bulk_label)
        ax.set_xlabel("distance from the wall / dp")
        ax.set_ylabel("porosity")
        ax.set_xlim(0.0, min(5.0, 0.5 * d_ratio))
        ax.set_ylim(0.0, 1.02)
        ax.set_title(f"D/dp = {d_ratio}, dp = {PARTICLE_DIAMETER * 1e6:g} um")
        ax.legend(fontsize=7)
        fig.tight_layout()
        path = out / f"radial_porosity_D{d_ratio:g}.png"
        fig.savefig(path, dpi=130)
        plt.close(fig)
        print(f"# figure: {path}")


#: The --wall-order variants: (label, keyword arguments of random_packing)
WALL_ORDER_VARIANTS = (
    ("jammed, growth 0.02", {}),
    ("jammed, growth 0.3", {"growth_rate": 0.3}),
    ("jammed, growth 1", {"growth_rate": 1.0}),
    ("solid fraction 0.58", {"solid_fraction": 0.58}),
    ("solid fraction 0.55", {"solid_fraction": 0.55}),
    ("solid fraction 0.50", {"solid_fraction": 0.50}),
)


def wall_order(ratios, length_in_dp, seeds, bin_width_in_dp=0.1):
    """Print the --wall-order table (see the module's docstring); annuli bin_width_in_dp d_p wide."""
    bin_width = bin_width_in_dp * PARTICLE_DIAMETER
    print(f"{'D/dp':>5} {'variant':<22} {'eps':>6} {'core2dp':>7} {'w_min1':>6} {'eps_min1':>8} "
          f"{'w_min2':>6} {'eps_min2':>8} {'rmsMue':>6} {'rmsKlk':>6} {'t[s]':>6}")
    for d_ratio in ratios:
        for label, options in WALL_ORDER_VARIANTS:
            profiles, means, cores, elapsed = [], [], [], 0.0
            for seed in seeds:
                start = time.perf_counter()
                packing = random_packing(d_ratio, PARTICLE_DIAMETER, length_in_dp * PARTICLE_DIAMETER, seed=seed,
                                         **options)
                elapsed += time.perf_counter() - start
                packing.validate()
                w, eps = radial_porosity_profile(packing, bin_width=bin_width)
                w = w / PARTICLE_DIAMETER
                profiles.append(eps)
                means.append(packing.porosity())
                cores.append(core_porosity(packing, 2.0 * PARTICLE_DIAMETER))
            # equal tubes: the plain mean is the profile of the seeds' union
            eps = np.mean(profiles, axis=0)
            core = float(np.mean(cores))
            w_min1, eps_min1, w_min2, eps_min2, _ = profile_extremes(w, eps)
            rms_mueller, rms_klerk = rms_from_correlations(w, eps, d_ratio, core)
            print(f"{d_ratio:5.1f} {label:<22} {np.mean(means):6.4f} {core:7.4f} {w_min1:6.2f} {eps_min1:8.3f} "
                  f"{w_min2:6.2f} {eps_min2:8.3f} {rms_mueller:6.3f} {rms_klerk:6.3f} {elapsed:6.1f}", flush=True)
            if not options:
                suite_core = core
        # de Klerk leaves eps_b to the bed: here the core porosity of the suite's packings
        for name, model in (("Mueller", mueller_profile(w, d_ratio)),
                            (f"de Klerk, eps_b = {suite_core:.4f}", de_klerk_profile(w, suite_core))):
            w_min1, eps_min1, w_min2, eps_min2, _ = profile_extremes(w, model)
            print(f"# D/dp {d_ratio:g}, {name}: first minimum {eps_min1:.3f} at {w_min1:.2f} dp, "
                  f"second {eps_min2:.3f} at {w_min2:.2f} dp", flush=True)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="short tubes only (L = 2.2 dp and 4 dp)")
    parser.add_argument("--seeds", type=int, nargs="+", default=[1])
    parser.add_argument("--out", type=Path, default=Path("benchmark-results/packing"))
    parser.add_argument("--wall-order", action="store_true", help="the wall-ordering study (see above)")
    parser.add_argument("--ratios", type=float, nargs="+", default=[7.5, 15.1], help="D/dp of --wall-order")
    parser.add_argument("--length", type=float, default=6.0, help="period of --wall-order's tubes [dp]")
    parser.add_argument("--bin-width", type=float, default=0.1, help="annulus width of --wall-order's profiles [dp]")
    args = parser.parse_args(argv)
    if args.wall_order:
        wall_order(args.ratios, args.length, args.seeds, args.bin_width)
        return
    if args.quick:
        cases = [(5.2, [4.0]), (10.4, [2.2]), (15.1, [2.2])]
    else:
        cases = [(5.2, [2.2, 10.0]), (10.4, [2.2, 10.0]), (15.1, [2.2, 10.0])]
    run(cases, args.seeds, args.out)


if __name__ == "__main__":
    main()
