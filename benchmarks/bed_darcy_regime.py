"""Where Darcy stops holding in a packed bed: LBM apparent permeability against Re_p.

    python benchmarks/bed_darcy_regime.py [--ratio 5.2] [--voxels 12] [--omega 1.9]
                                          [--reynolds 0.01 0.1 0.3 1 3 10]

The seed asks it of its SPH (its Fig. 5: k from several velocities); the suite's SPH bed
with moving particles and the convective term diverges at Re_p >= 0.1
(docs/2026-12-17-sph-bed-sweep.md), so this study uses the lattice Boltzmann, whose
equilibrium keeps the u^2 terms: away from the creeping limit it solves the steady
Navier-Stokes equations.  For the case packing of the bed at ``--ratio`` (the seed's 2.2 d_p
slice) at ``--voxels`` per d_p and one relaxation rate (``--omega``: a small viscosity keeps
the lattice speed low at Re_p ~ 10), each run sets the lattice force for the particle
Reynolds number aimed at, Re_p = U d_p / nu (U superficial), from the creeping run's k.
It prints the Re_p reached, the apparent permeability k_app = mu U / (dP/L) over the
creeping one k_0 (the first, smallest Re_p), the departure k_0 / k_app - 1, and the same
departure from each correlation with an inertial term at the packing's porosity: Ergun
(seed eq 2: 1.75 Re_p / (150 (1 - eps))), Mehta-Hawley, Reichelt, Eisfeld-Schnitzlein and
Foumeny (validation.beds.correlations), each as dP/L(U) / (its own viscous part) - 1.
Columns: Re_p aimed, Re_p, u_max (lattice), steps, k_app/k_0, departure LBM, then the
correlations' departures.
"""

from __future__ import annotations

import argparse

from reference.lbm import lbm_packed_tube
from validation.beds import correlations
from validation.beds.geometry import case_packing
from validation.cases import PackedBed

VISCOSITY, DENSITY = 1e-3, 1e3  # Pa s, kg/m^3: only Re_p matters
INERTIAL = {
    "Mehta-Hawley": correlations.pressure_gradient_mehta_hawley,
    "Reichelt": correlations.pressure_gradient_reichelt,
    "Eisfeld-Schnitzlein": correlations.pressure_gradient_eisfeld_schnitzlein,
    "Foumeny": correlations.pressure_gradient_foumeny,
}


def departure(gradient, reynolds, porosity, dp, tube_diameter):
    """dP/L(U) over its value extrapolated from a creeping U, minus one, at Re_p."""
    speed = reynolds * VISCOSITY / (DENSITY * dp)
    creeping = 1e-9 * speed
    viscous = gradient(creeping, porosity, dp, tube_diameter, VISCOSITY, DENSITY) / creeping
    return gradient(speed, porosity, dp, tube_diameter, VISCOSITY, DENSITY) / (viscous * speed) - 1.0


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--ratio", type=float, default=5.2)
    parser.add_argument("--voxels", type=float, default=12.0)
    parser.add_argument("--omega", type=float, default=1.9)
    parser.add_argument("--reynolds", type=float, nargs="+", default=[0.01, 0.1, 0.3, 1.0, 3.0, 10.0])
    args = parser.parse_args(argv)
    packing, _ = case_packing(PackedBed(diameter_ratio=args.ratio))
    dp, eps, tube = packing.mean_particle_diameter, packing.porosity(), packing.tube_diameter
    nu_lu = (1.0 / args.omega - 0.5) / 3.0
    print(f"D/dp = {args.ratio:g}: {packing.n_spheres} spheres, porosity {eps:.4f}, {args.voxels:g} voxels per d_p, "
          f"omega {args.omega:g} (nu_lu {nu_lu:.4g})")
    names = ["Ergun", *INERTIAL]
    print("Re_aim  Re_p  u_max  steps  k_app/k_0  LBM  " + "  ".join(names), flush=True)
    k_creeping_lu = None
    k_0 = None
    for reynolds in sorted(args.reynolds):
        run = dict(wall="bounce-back", omega_even=args.omega, tolerance=1e-6, max_steps=400_000)
        if k_creeping_lu is not None:
            # U_lu = Re nu / n, and g = nu U / k in lattice units
            run["lattice_force"] = nu_lu * (reynolds * nu_lu / args.voxels) / k_creeping_lu
        result = lbm_packed_tube(0.5 * tube, packing.length, packing.centres, packing.radii, args.voxels, **run)
        lattice = result.lbm
        dx = lattice.voxel_size
        k_lu = result.permeability / dx**2
        u_lu = k_lu * lattice.lattice_force / nu_lu  # superficial over the tube, lattice units
        reached = u_lu * (dp / dx) / nu_lu
        if k_creeping_lu is None:
            k_creeping_lu, k_0 = k_lu, result.permeability
        ergun = 1.75 * reached / (150.0 * (1.0 - eps))
        others = [departure(f, reached, eps, dp, tube) for f in INERTIAL.values()]
        print(f"{reynolds:g}  {reached:.4g}  {lattice.max_lattice_velocity:.3g}  {lattice.steps}  "
              f"{result.permeability / k_0:.5f}  {k_0 / result.permeability - 1.0:.4g}  "
              + "  ".join(f"{d:.4g}" for d in [ergun, *others]), flush=True)


if __name__ == "__main__":
    main()
