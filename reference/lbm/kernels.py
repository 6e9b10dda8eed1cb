"""The lattice's step, built with lbmpy: the stream-collide kernel, its compilation, the walls' kernel.

:func:`make_step` builds lbmpy's ``LatticeBoltzmannStep`` for a box: D3Q19 (D2Q9 in 2D) TRT with
Guo forcing (:func:`lb_config`: the relaxation rates and the force are kernel parameters, so
one compiled kernel serves every rate and force), pystencils' vector code and OpenMP threads
(:func:`kernel_config`), C++ compiled at -O3 rather than pystencils' -Ofast
(:func:`compile_without_fast_math`), and without the macroscopic kernels that
:func:`reference.lbm.solver.solve_lbm` does not use (:func:`step_class`).
:func:`set_boundary` puts lbmpy's walls' kernel on its cells with the step's threads, and
:func:`periodic_axes` says along which axes the periodic copy is needed.  Each function
works around one measured property of lbmpy 2.0 or pystencils 2.0; its docstring says which.
lbmpy is imported inside the functions, so importing this module never needs it.
"""

import warnings
from collections import OrderedDict
from dataclasses import replace
from functools import lru_cache

import numpy as np

__all__ = ["compile_without_fast_math", "free_size_kernel", "kernel_config", "lb_config", "make_step", "periodic_axes",
           "set_boundary", "step_class"]


@lru_cache(maxsize=None)
def lb_config(dim):
    """TRT/Guo configuration with the relaxation rates and the force as symbols, so that
    they are kernel parameters and one compiled kernel serves every rate and force."""
    import sympy as sp
    from lbmpy import ForceModel, LBMConfig, LBStencil, Method, Stencil

    omega_even, omega_odd = sp.symbols("omega_even omega_odd")
    force = sp.symbols(f"force_0:{dim}")
    stencil = LBStencil(Stencil.D3Q19 if dim == 3 else Stencil.D2Q9)
    return LBMConfig(stencil=stencil, method=Method.TRT, relaxation_rates=[omega_even, omega_odd],
                     force=force, force_model=ForceModel.GUO, compressible=False), omega_even


@lru_cache(maxsize=None)
def free_size_kernel(dim, n_threads, vectorise=True):
    """The stream-collide kernel with loop sizes left free: compiled once per (dim,
    threads) and process for any box (about 1.6x slower than fixed sizes here)."""
    from lbmpy import LBMOptimisation
    from lbmpy.creationfunctions import create_lb_function

    config, _ = lb_config(dim)
    # the field names LatticeBoltzmannStep gives its PDF arrays (name "lbm")
    config = replace(config, field_name="lbm_pdfSrc", temporary_field_name="lbm_pdfTmp")
    return create_lb_function(lbm_config=config, lbm_optimisation=LBMOptimisation(),
                              config=kernel_config(n_threads, vectorise))


@lru_cache(maxsize=None)
def compile_without_fast_math() -> None:
    """Make pystencils compile its C++ kernels at -O3 instead of its default -Ofast.

    -Ofast implies -ffast-math, and g++ then links crtfastmath.o into each kernel module,
    whose loading switches the whole process's floating point to flush-to-zero and
    denormals-are-zero: every FEM, SPH or scipy computation that runs later in the same
    process (a campaign worker, the test session) computes in another arithmetic. Measured
    here: after the LBM tests had run, scipy's cKDTree.query_pairs in reference.periodic
    segfaulted in one pytest session and grew to 24 GB in another. pystencils 2.0 has no
    setting for the default optimisation level, so its default compiler factory is wrapped
    (once); the flags are part of pystencils' module cache key, so no -Ofast module is
    reused. The LBM costs a few per cent of speed for it.
    """
    from pystencils.jit.cpu import compiler_info

    default = compiler_info.CompilerInfo.get_default
    if getattr(default, "without_fast_math", False):
        return

    def get_default(**kwargs):
        kwargs.setdefault("optlevel", "3")
        return default(**kwargs)

    get_default.without_fast_math = True
    compiler_info.CompilerInfo.get_default = staticmethod(get_default)


def step_class():
    """lbmpy's LatticeBoltzmannStep without its macroscopic getter and setter kernels.

    This module starts every run from rest at unit density and reads the moments from
    the PDFs itself (see ``fields`` in :func:`solve_lbm`), so those two kernels, code-
    generated and compiled for every box shape (about 60 % of the set-up time of a
    small run here), are not built."""
    from lbmpy.lbstep import LatticeBoltzmannStep

    compile_without_fast_math()

    class _Step(LatticeBoltzmannStep):
        def _compile_macroscopic_setter_and_getter(self):
            return None, None

        @property
        def stream_collide_kernel(self):
            # lbmpy keeps its kernels in a private list: one, for the stream-collide order
            return self._lbmKernels[0]

        def set_pdf_fields_from_macroscopic_values(self):
            # equilibrium at rest, rho = 1; zero-centred PDFs store f - w
            weights = np.array([float(w) for w in self.method.weights])
            if self.method.conserved_quantity_computation.zero_centered_pdfs:
                weights[:] = 0.0
            pdfs = self.data_handling.cpu_arrays[self.pdf_array_name]
            pdfs[...] = weights

        def post_run(self):
            # lbmpy's also runs the macroscopic getter; this module reads the PDFs itself,
            # on the host, after every run: on the GPU target they come back here (and
            # lbmpy's pre_run sends the host's, written or not, to the device before a run)
            if self._gpu:
                self.data_handling.to_cpu(self.pdf_array_name)

    return _Step


def kernel_config(n_threads, vectorise=True, target="cpu"):
    """pystencils' kernel configuration: the CPU's vector instructions, OpenMP with
    ``n_threads`` > 1; with ``target="gpu"`` CUDA (``Target.CUDA``, the other arguments
    unused: pystencils' ``Target.CurrentGPU`` would also take HIP, but asks cupy which,
    and the kernel is generated before cupy is needed).

    The vector target is the most capable one pystencils finds on this CPU
    (``Target.auto_cpu``, which reads the instruction sets with py-cpuinfo; none found:
    scalar C).  Explicit vector code matters for the threads: g++ vectorises the scalar
    kernel itself, but not inside an OpenMP region, so two threads lost speed (the 15.1
    bed's box at 24 voxels per d_p, ``benchmarks/lbm.py --bed 15.1 24``: scalar 26.2 MLUPS
    on one thread, 16.0 on two; vector 26.3 and 44.5; docs/2026-12-17-lbm.md, "Vector
    code, walls on two threads, a shorter stopping window").  The results are the same to
    the bit (tests/test_lbm_kernel.py).  The inner loop runs along x, stride one in lbmpy's
    structure-of-arrays layout (fzyx), which is what ``assume_inner_stride_one`` states.

    OpenMP through ``CreateKernelConfig.cpu.openmp``: lbmpy 2.0's ``LatticeBoltzmannStep``
    drops an ``optimization={"openmp": n}`` without a word (only the keys of its own list
    pass), so a kernel built that way runs on one thread whatever was asked (measured: 100 %
    CPU, not 200 %, with two threads asked, until this was found)."""
    from pystencils import CreateKernelConfig, Target

    if target == "gpu":
        return CreateKernelConfig(target=Target.CUDA)
    kernel_config = CreateKernelConfig()
    cpu = Target.auto_cpu() if vectorise else Target.GenericCPU
    if cpu.is_vector_cpu():
        kernel_config.target = cpu
        kernel_config.cpu.vectorize.enable = True
        kernel_config.cpu.vectorize.assume_inner_stride_one = True
    if n_threads > 1:
        kernel_config.cpu.openmp.enable = True
        kernel_config.cpu.openmp.num_threads = int(n_threads)
    return kernel_config


def set_boundary(step, boundary, mask, n_threads):
    """Put the walls' kernel on the cells ``mask`` selects, on ``n_threads`` OpenMP threads.

    lbmpy 2.0's ``LatticeBoltzmannStep`` hands its boundary handling ``config.cpu_openmp``,
    an init-only field of pystencils 2.0's configuration that reads None afterwards, so
    the walls' kernel (a loop over the boundary links) is built for one thread whatever
    the step's own kernel has.  On a bed it is as long as the stream-collide kernel (the
    15.1 bed at 16 voxels per d_p, two threads: 36.8 ms of a 86.4 ms step), so its
    OpenMP setting is made here, before the kernel is built, through the legacy option
    that the boundary handling passes on (``cpu_openmp``, deprecated in pystencils 2.0,
    hence the warning filter)."""
    handling = step.boundary_handling
    if not hasattr(handling, "_openmp"):
        raise RuntimeError("lbmpy's boundary handling has no _openmp setting (lbmpy changed): "
                           "reference.lbm.kernels.set_boundary needs a look")
    handling._openmp = int(n_threads) if n_threads > 1 else False
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*cpu_openmp.*")
        handling.set_boundary(boundary, mask_callback=mask)


def periodic_axes(solid):
    """Per axis of the box, whether the lattice needs its periodic copy along it.

    The box is periodic along every axis, but along one whose two boundary layers of
    cells are entirely solid (a tube's box across its axis, with a solid layer each side)
    no fluid cell reads across the faces, so the copy of the ghost layers there would only
    move PDFs of solid cells: skipped.  The copies across the faces are strided slabs of
    all 19 PDFs; on the 15.1 bed at 16 voxels per d_p they took 10.9 ms of a 75 ms step.

    >>> solid = np.zeros((4, 5, 6), dtype=bool); solid[0] = solid[-1] = True
    >>> periodic_axes(solid)
    (False, True, True)
    """
    solid = np.asarray(solid, dtype=bool)
    return tuple(not (solid.take(0, axis=a).all() and solid.take(-1, axis=a).all()) for a in range(solid.ndim))


#: The fixed-size stream-collide kernels this process built, by (box shape, threads, vector
#: code), the latest used last; at most FIXED_SIZE_KERNELS_KEPT, each a compiled function
#: and its syntax tree (about 2 MB of resident memory each, measured over ten 3D boxes:
#: docs/2026-12-25-setup-costs.md).  A campaign runs the costliest first, so the runs of
#: one box (the packings of one D/d_p at one resolution) come close together.
_fixed_size_kernels = OrderedDict()
FIXED_SIZE_KERNELS_KEPT = 32


def make_step(shape, n_threads, kernel_params, fixed_loop_sizes=True, vectorise=True, periodicity=True,
               target="cpu"):
    """lbmpy's step for a box of ``shape`` cells (see the module's docstring) and its omega_even symbol.

    On the CPU a fixed-size kernel is built once per box shape, threads and vector code in a
    process, and reused by later steps of that box: generating it (sympy and pystencils'
    code generation) took 2.3 s of a 9.2 s run of the D/d_p = 7.5 bed at 12 voxels per
    d_p in a warm process, about 4 s where pystencils' disk cache did not hold the
    compiled module yet.  Boxes repeat: the lattice positions of an array
    run, and the packings of one D/d_p and length at one resolution
    (docs/2026-12-25-setup-costs.md).  The kernel takes the relaxation rates and the force
    as parameters (:func:`lb_config`), and a reused one is checked against the step's PDF
    field (shape, strides, type), so that reuse cannot run it on another layout.
    """
    LatticeBoltzmannStep = step_class()

    config, omega_even = lb_config(len(shape))
    if target != "cpu":
        # fixed sizes always, compiled by NVRTC, not kept: the GPU target has not been measured with reuse
        step = LatticeBoltzmannStep(domain_size=tuple(shape), periodicity=periodicity,
                                    lbm_config=config, config=kernel_config(n_threads, vectorise, target),
                                    kernel_params=kernel_params)
    elif fixed_loop_sizes:
        key = (tuple(int(n) for n in shape), int(n_threads), bool(vectorise))
        kept = _fixed_size_kernels.get(key)
        step = LatticeBoltzmannStep(domain_size=tuple(shape), periodicity=periodicity,
                                    lbm_kernel=None if kept is None else kept[0],
                                    lbm_config=config, config=kernel_config(n_threads, vectorise, target),
                                    kernel_params=kernel_params)
        field = step.data_handling.fields[step.pdf_array_name]
        if kept is None:
            _fixed_size_kernels[key] = (step.stream_collide_kernel, field)
            while len(_fixed_size_kernels) > FIXED_SIZE_KERNELS_KEPT:
                _fixed_size_kernels.popitem(last=False)
        else:
            if kept[1] != field:
                raise RuntimeError(f"the kept kernel of box {key[0]} was built for the PDF field {kept[1]!r}, "
                                   f"not this step's {field!r}: reference.lbm.kernels.make_step needs a look")
            _fixed_size_kernels.move_to_end(key)
    else:
        step = LatticeBoltzmannStep(domain_size=tuple(shape), periodicity=periodicity,
                                    lbm_kernel=free_size_kernel(len(shape), n_threads, vectorise),
                                    lbm_config=config, config=kernel_config(n_threads, vectorise),
                                    fixed_loop_sizes=False, kernel_params=kernel_params)
    return step, omega_even
