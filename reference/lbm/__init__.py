"""Lattice-Boltzmann (lbmpy) reference solver for periodic creeping flow.

:mod:`reference.lbm.geometry`: solids, voxelisation and link-wall distances (numpy
only); :mod:`reference.lbm.solver`: :func:`solve_lbm` and :class:`LBMResult`;
:mod:`reference.lbm.kernels`: lbmpy's step for a box (the stream-collide and walls'
kernels, their compilation and threads); :mod:`reference.lbm.steady`: the steady-state
monitor and Anderson mixing;
:mod:`reference.lbm.cases`: the cases of :mod:`reference.cases` and
:func:`reference.bed.solve_packed_tube` on the lattice; :mod:`reference.lbm.walls`: the
walls' kernel on the CPU (lbmpy's links, applied in numba).  lbmpy is imported only
when a solve runs, so importing this package never needs it.
"""

from .geometry import Solids
from .solver import (
                     DEFAULT_WALL,
                     TARGETS,
                     LBMNotSteady,
                     LBMResult,
                     LBMUnavailable,
                     LBMUnstable,
                     anderson_bytes_per_fluid_cell,
                     bytes_per_cell,
                     check_available,
                     check_gpu_available,
                     memory_estimate,
                     solve_lbm,
)

__all__ = ["Solids", "DEFAULT_WALL", "TARGETS", "LBMNotSteady", "LBMResult", "LBMUnavailable",
           "LBMUnstable", "anderson_bytes_per_fluid_cell", "bytes_per_cell", "check_available", "check_gpu_available",
           "memory_estimate", "solve_lbm"]

from .cases import (
                     LBMArrayResult,
                     LBMChannelResult,
                     LBMPackedTubeResult,
                     LBMRandomArrayResult,
                     lattice_offsets,
                     lbm_cylinder_array,
                     lbm_duct,
                     lbm_packed_tube,
                     lbm_pipe,
                     lbm_plane_channel,
                     lbm_random_array,
                     lbm_sphere_array,
)

__all__ += ["LBMArrayResult", "LBMChannelResult", "LBMPackedTubeResult", "LBMRandomArrayResult",
            "lattice_offsets", "lbm_cylinder_array", "lbm_duct", "lbm_packed_tube", "lbm_pipe", "lbm_plane_channel",
            "lbm_random_array", "lbm_sphere_array"]
