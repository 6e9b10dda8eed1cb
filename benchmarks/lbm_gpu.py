"""The LBM's GPU target against its CPU target (printed; exit status 1 where they differ).

    python benchmarks/lbm_gpu.py --write-packings DIR        # where the suite is installed
    python benchmarks/lbm_gpu.py --packings DIR [--cases sphere bed5.2 bed15.1] [--threads N]

``--write-packings`` writes the seed beds' case packings (D/d_p = 5.2 and 15.1,
:func:`validation.beds.geometry.case_packing`, the packings every backend runs) as CSV, so
that the check itself needs only :mod:`reference.lbm` and the packing reader
(:func:`validation.beds.packing.packing_from_csv`), not the FEM's meshing stack.  The check
runs each case with ``target="cpu"`` (``--threads`` OpenMP threads) and ``target="gpu"``
(:func:`reference.lbm.solve_lbm`) and prints k, steps, wall time and MLUPS of each:

* ``sphere``: the seed's sphere cell (c = pi/48) at 16 voxels per diameter, one lattice
  position, Bouzidi walls, time-stepped: the channels' and arrays' path;
* ``bed5.2``: the D/d_p = 5.2 seed bed at 16 voxels per d_p, Bouzidi walls (the beds' rule,
  ``validation.adapters.lbm.BED_WALL``), Anderson mixing with the mass projected back: the
  beds' path, with the PDFs brought to the host and back every stride;
* ``bed15.1``: the D/d_p = 15.1 seed bed at 24 voxels per d_p (7.1 M cells), the size the
  issue's 20-minute target names; on the CPU it took 761 s on two threads here
  (k = 1.0822e-13 m^2, docs/2026-12-17-lbm.md, "D/d_p = 15.1 at 24 voxels per d_p").

Bound: the two targets run the same kernel arithmetic per cell (the GPU may contract
multiply-adds, so not to the bit), so each run stops within the steady-state tolerance
(1e-6, relative, of the flow rate) of the same steady state: |k_gpu / k_cpu - 1| <= 2e-6.
A host-device copy left out would leave one side's PDFs stale and move k by far more.

On the device machine (no package index there; its image has cupy, numpy, scipy, sympy,
numba, pandas): carry wheels of lbmpy and pystencils 2.0 and fluids for its Python
and of what they need beyond it, appdirs and fasteners (all pure Python, 1.6 MB:
``pip download --no-deps --only-binary=:all: --python-version 3.12 ...``), install them with
``--target`` onto PYTHONPATH, and run from the repository's root.  The FEM's packages are
not needed (see ``_reference_without_the_fem``); pystencils compiles the CPU kernels with
the machine's g++.
"""

import argparse
import importlib.util
import math
import sys
import time
import types
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

#: |k_gpu / k_cpu - 1| allowed: twice the default steady-state tolerance of solve_lbm
BOUND = 2e-6
#: (D/d_p, voxels per d_p) of the bed cases
BEDS = {"bed5.2": (5.2, 16), "bed15.1": (15.1, 24)}


def _reference_without_the_fem():
    """Let ``import reference.lbm`` work where gmsh is not installed.

    ``reference/__init__.py`` imports the FEM (gmsh, scikit-fem, pyamg), which the GPU
    machines do not have and this check does not use; gmsh's wheel alone is 40 MB, over
    what travels to them with the wheels.  Without gmsh, ``reference`` is entered as a bare
    package over its folder, so that its ``__init__`` does not run and ``reference.lbm``
    (numpy, scipy, lbmpy) and ``reference.analytic`` import as usual.
    """
    if "reference" in sys.modules or importlib.util.find_spec("gmsh") is not None:
        return
    package = types.ModuleType("reference")
    package.__path__ = [str(ROOT / "reference")]
    sys.modules["reference"] = package


def write_packings(folder):
    from validation.beds.geometry import case_packing
    from validation.study.instances import paper_bed

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    for name, (ratio, _) in BEDS.items():
        packing, note = case_packing(paper_bed(ratio))
        packing.to_csv(folder / f"{name}.csv")
        print(f"{folder / f'{name}.csv'}: {packing.n_spheres} spheres, {note}")


def run_case(name, target, threads, packings):
    from reference.lbm import lbm_packed_tube, lbm_sphere_array

    start = time.perf_counter()
    if name == "sphere":
        result = lbm_sphere_array(math.pi / 48.0, 16, n_threads=threads, target=target)
    else:
        from validation.beds.packing import packing_from_csv

        packing = packing_from_csv(Path(packings) / f"{name}.csv")
        result = lbm_packed_tube(0.5 * packing.tube_diameter, packing.length, packing.centres, packing.radii,
                                 BEDS[name][1], wall="bouzidi", max_mass_drift=1e-2, n_threads=threads, target=target,
                                 max_memory_bytes=64e9)
    lattice, k = result.lbm, result.permeability
    return {"case": name, "target": target, "k": k, "steps": lattice.steps, "mlups": lattice.mlups,
            "cells": math.prod(lattice.shape), "wall_s": time.perf_counter() - start}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write-packings", metavar="DIR")
    parser.add_argument("--packings", metavar="DIR", default="packings")
    parser.add_argument("--cases", nargs="+", choices=["sphere", *BEDS], default=["sphere", *BEDS])
    parser.add_argument("--threads", type=int, default=1, help="OpenMP threads of the CPU runs")
    args = parser.parse_args()
    if args.write_packings:
        write_packings(args.write_packings)
        return 0
    sys.path.insert(0, str(ROOT))
    _reference_without_the_fem()
    from reference.lbm import check_gpu_available

    print(f"GPU free memory {check_gpu_available() / 1e9:.1f} GB", flush=True)
    worst = 0.0
    for name in args.cases:
        rows = [run_case(name, target, args.threads, args.packings) for target in ("cpu", "gpu")]
        for row in rows:
            print(f"{row['case']:8s} {row['target']}: k = {row['k']:.10e} m^2, {row['steps']} steps, "
                  f"{row['cells'] / 1e6:.2f} M cells, {row['mlups']:.1f} MLUPS, {row['wall_s']:.1f} s", flush=True)
        difference = abs(rows[1]["k"] / rows[0]["k"] - 1.0)
        worst = max(worst, difference)
        print(f"{name:8s} |k_gpu / k_cpu - 1| = {difference:.2e} (bound {BOUND:g}); "
              f"GPU {rows[0]['wall_s'] / rows[1]['wall_s']:.1f} x faster", flush=True)
    print("PASS" if worst <= BOUND else "FAIL", f"largest difference {worst:.2e}")
    return 0 if worst <= BOUND else 1


if __name__ == "__main__":
    sys.exit(main())
