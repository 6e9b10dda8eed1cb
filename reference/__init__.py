"""Reference solutions: a scikit-fem Taylor-Hood Stokes solver and analytic solutions.

Modules: :mod:`reference.analytic` (channel flows, sphere- and cylinder-array drag
series and tables), :mod:`reference.meshes` (gmsh periodic second-order meshes),
:mod:`reference.periodic` (periodic DOF maps), :mod:`reference.stokes` (the P2/P1
solver), :mod:`reference.cases` (the cases and their result dataclasses),
:mod:`reference.bed` (a periodic slice of a packed tube and its permeability),
:mod:`reference.lbm` (a lattice-Boltzmann solver on lbmpy for the same cases; import it
as ``reference.lbm``: this package's namespace holds the FEM, so that a change to one
solver leaves the other's cached runs alone, and lbmpy is imported only when it runs).

This package never imports ``validation`` or ``sph``.
"""

import importlib.metadata

try:  # the installed distribution's version; a bare source tree has none
    __version__ = importlib.metadata.version("mpbed-vv")
except importlib.metadata.PackageNotFoundError:
    __version__ = "0+unknown"

from .bed import PackedTubeResult, solve_packed_tube
from .cases import (
    ChannelResult,
    CylinderArrayResult,
    SphereArrayResult,
    solve_cylinder_array,
    solve_duct,
    solve_pipe,
    solve_plane_channel,
    solve_sphere_array,
)
from .meshes import MeshGenerationError

__all__ = ["__version__", "PackedTubeResult", "solve_packed_tube", "ChannelResult", "CylinderArrayResult", "SphereArrayResult",
           "MeshGenerationError", "solve_cylinder_array", "solve_duct", "solve_pipe",
           "solve_plane_channel", "solve_sphere_array"]
