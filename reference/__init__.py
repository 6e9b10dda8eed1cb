"""Reference solutions: a scikit-fem Taylor-Hood Stokes solver and analytic solutions.

Modules: :mod:`reference.analytic` (channel flows, sphere- and cylinder-array drag
series and tables), :mod:`reference.meshes` (gmsh periodic second-order meshes),
:mod:`reference.periodic` (periodic DOF maps), :mod:`reference.stokes` (the P2/P1
solver), :mod:`reference.cases` (the cases and their result dataclasses),
:mod:`reference.bed` (a periodic slice of a packed tube and its permeability),
:mod:`reference.lbm` (a lattice-Boltzmann solver on lbmpy for the same cases; lbmpy
is imported only when it runs, so ``import reference`` works without it).

This package never imports ``validation`` or ``sph``.
"""

from .bed import PackedTubeResult, solve_packed_tube
from .cases import (ChannelResult, CylinderArrayResult, SphereArrayResult,
                    solve_cylinder_array, solve_duct, solve_pipe, solve_plane_channel,
                    solve_sphere_array)
from .lbm import (LBMResult, LBMUnavailable, lbm_cylinder_array, lbm_duct, lbm_packed_tube,
                  lbm_pipe, lbm_plane_channel, lbm_sphere_array, solve_lbm)
from .meshes import MeshGenerationError

__all__ = ["PackedTubeResult", "solve_packed_tube", "ChannelResult", "CylinderArrayResult", "SphereArrayResult",
           "MeshGenerationError", "solve_cylinder_array", "solve_duct", "solve_pipe",
           "solve_plane_channel", "solve_sphere_array", "LBMResult", "LBMUnavailable",
           "lbm_cylinder_array", "lbm_duct", "lbm_packed_tube", "lbm_pipe", "lbm_plane_channel",
           "lbm_sphere_array", "solve_lbm"]
