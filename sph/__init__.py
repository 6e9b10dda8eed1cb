"""Incompressible SPH (projection method) for creeping flow in periodic cells and beds.

The solver of Navvab Kashani et al. (seed paper, section 2): quintic spline kernel,
Shao-Lo pressure Poisson equation, mirror (type 1) and repulsive (type 2) wall particles,
or fixed dummy wall particles instead of the mirrors (:mod:`sph.wall_models`).
Hot loops are numba functions over flat arrays; this package never imports ``validation``
or ``reference``.
"""

import importlib.metadata
import os

# numba's OpenMP threads spin-wait between parallel regions, and a step has a few hundred
# of them (every BiCGSTAB iteration is four). Measured on the 2-core machine with another
# job running (2D Taylor-Green, nx = 100): 857 ms per step spinning against 138 ms with
# passive waiting and 158 ms on one thread. On a quiet machine a short spin pays instead
# (one PPE solve, 10^4 unknowns, 2 threads: passive 42 ms, GOMP_SPINCOUNT=10000 28 ms,
# but 98 ms against passive's 57 with one busy process beside it; the 400-step
# Taylor-Green benchmark: 40.1 s passive, 35.8 s with the spin; measured again quiet,
# 24.5 s passive, 21.1 s with OMP_WAIT_POLICY=ACTIVE: benchmarks/taylor_green.py). The
# shared machines this suite runs on favour passive; on a dedicated one, set
# OMP_WAIT_POLICY=ACTIVE (or GOMP_SPINCOUNT=10000). Set before
# numba's threading layer starts; a user's own setting wins.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

try:  # the installed distribution's version; a bare source tree has none
    __version__ = importlib.metadata.version("mpbed-vv")
except importlib.metadata.PackageNotFoundError:
    __version__ = "0+unknown"
