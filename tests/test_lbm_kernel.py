"""The LBM stream-collide kernel as compiled: OpenMP threads and the CPU's vector code.

Both change how the kernel runs, not what it computes: a vectorised kernel on two
threads must give the scalar one-thread kernel's PDFs to the bit (the same operations in
the same order per cell), on boxes whose x lines are not a whole number of vector lanes
(docs/2026-12-17-lbm.md, "Vector code").
"""

from pathlib import Path

import numpy as np
import pytest

PARAMS = {"omega_even": 1.5, "omega_odd": 1.2, "force_0": 0.0, "force_1": 3e-5, "force_2": 1e-4}


def _code(step):
    return step._lbmKernels[0].kernel.get_c_code()


@pytest.mark.parametrize("fixed_loop_sizes", [True, False])
def test_two_threads_compile_an_openmp_kernel(lbm_available, fixed_loop_sizes):
    # lbmpy's LatticeBoltzmannStep drops optimization={"openmp": n} without a word; the
    # kernel built for two threads must carry the OpenMP loop, the one for one must not
    from reference.lbm.kernels import make_step

    codes = {n: _code(make_step((6, 6, 6), n, PARAMS, fixed_loop_sizes)[0]) for n in (1, 2)}
    assert "#pragma omp parallel" in codes[2] and "num_threads(2)" in codes[2]
    assert "#pragma omp" not in codes[1]


def test_the_kernel_is_vectorised_where_the_cpu_has_vector_instructions(lbm_available):
    from pystencils import Target

    from reference.lbm.kernels import make_step

    vector = _code(make_step((9, 7, 5), 1, PARAMS)[0])
    scalar = _code(make_step((9, 7, 5), 1, PARAMS, vectorise=False)[0])
    target = Target.auto_cpu()
    if target.is_vector_cpu():
        assert vector != scalar
        if target.name.startswith("X86"):
            assert "_mm" in vector  # the SSE / AVX intrinsics
    else:
        assert vector == scalar
    assert "_mm" not in scalar


@pytest.mark.parametrize("shape", [(13, 7, 9), (31, 17, 5), (8, 8, 8)])
@pytest.mark.parametrize("fixed_loop_sizes", [True, False])
def test_vector_code_on_two_threads_gives_the_scalar_pdfs_to_the_bit(lbm_available, shape, fixed_loop_sizes):
    from reference.lbm.kernels import make_step

    rng = np.random.default_rng(sum(shape))
    start = 1e-3 * rng.standard_normal(tuple(n + 2 for n in shape) + (19,))  # ghost layer of one
    pdfs = {}
    for threads, vectorise in [(1, False), (2, True), (1, True)]:
        step = make_step(shape, threads, PARAMS, fixed_loop_sizes, vectorise=vectorise)[0]
        name = step.pdf_array_name
        step.data_handling.cpu_arrays[name][...] = start
        step.run(7)  # odd: ends in the other of the two arrays
        pdfs[threads, vectorise] = step.data_handling.cpu_arrays[name][1:-1, 1:-1, 1:-1].copy()
    reference = pdfs[1, False]
    assert np.abs(reference - start[1:-1, 1:-1, 1:-1]).max() > 1e-4  # the steps did move the PDFs
    for key, value in pdfs.items():
        np.testing.assert_array_equal(value, reference, err_msg=f"threads, vectorised = {key}")


def test_a_bed_on_two_threads_without_the_lateral_copy_is_the_bed_on_one_with_it(lbm_available, monkeypatch):
    # Two threads run the stream-collide and the walls' kernels, and the periodic copy is
    # skipped across the tube's solid faces (reference.lbm.kernels.periodic_axes); none of
    # it may change a PDF of a fluid cell, so the example bed's permeability, after the
    # same number of Anderson strides, is the same to the bit.
    import reference.lbm.kernels as kernels
    import reference.lbm.solver as solver
    from reference.lbm import lbm_packed_tube
    from validation.beds.packing import packing_from_csv

    packing = packing_from_csv(Path(__file__).parent.parent / "examples" / "bed-dp5.2.csv")

    def bed(threads):
        return lbm_packed_tube(0.5 * packing.tube_diameter, packing.length, packing.centres, packing.radii, 6,
                               wall="bounce-back", n_threads=threads).lbm

    fast = bed(2)
    with monkeypatch.context() as patch:
        patch.setattr(solver, "periodic_axes", lambda solid: (True,) * solid.ndim)
        full = bed(1)
    assert kernels.periodic_axes(fast.solid) == (False, False, True)  # the tube's box: along its axis only
    assert (fast.steps, fast.n_threads, full.n_threads) == (full.steps, 2, 1)
    assert fast.permeability == full.permeability


def test_the_gpu_kernel_is_generated_for_the_solvers_method(lbm_available):
    # the GPU target (solve_lbm(target="gpu")) runs where no device is here, so what this
    # machine can check is the code generation: the solver's TRT/Guo method as a CUDA or HIP
    # kernel with the same run-time parameters as the CPU kernel (one kernel for every rate
    # and force); running it is benchmarks/lbm_gpu.py's job, on a GPU
    import pystencils as ps
    from lbmpy import LBMOptimisation
    from lbmpy.creationfunctions import create_lb_ast

    from reference.lbm.kernels import kernel_config, lb_config

    config, _ = lb_config(3)
    gpu = kernel_config(1, target="gpu")
    assert gpu.get_target() == ps.Target.CUDA
    kernel = create_lb_ast(lbm_config=config, lbm_optimisation=LBMOptimisation(), config=gpu)
    code = kernel.get_c_code()
    assert code.lstrip().startswith("__global__ void")
    cpu = create_lb_ast(lbm_config=config, lbm_optimisation=LBMOptimisation(), config=kernel_config(1, False))
    names = {p.name for p in kernel.parameters if p.name in PARAMS}
    assert names == {p.name for p in cpu.parameters if p.name in PARAMS} == set(PARAMS)


def test_the_gpu_target_says_what_is_missing(lbm_available, monkeypatch):
    import sys

    from reference.lbm import LBMUnavailable, Solids, solve_lbm

    solids = Solids(centres=[[0.5e-4, 0.5e-4]], radii=[0.2e-4])
    with pytest.raises(ValueError, match="target must be one of"):
        solve_lbm(solids, (0.0, 0.0), (1e-4, 1e-4), 1e-5, target="tpu")
    monkeypatch.setitem(sys.modules, "cupy", None)  # an import of cupy now fails, as without it
    with pytest.raises(LBMUnavailable, match="GPU target needs cupy"):
        solve_lbm(solids, (0.0, 0.0), (1e-4, 1e-4), 1e-5, target="gpu")


def test_a_second_step_of_a_box_reuses_its_kernel_and_gives_a_fresh_kernels_pdfs_to_the_bit(lbm_available):
    # make_step keeps the fixed-size kernel of a box (threads, vector code) for the next
    # step of the same box in the process: the code generation is skipped, nothing else
    import reference.lbm.kernels as kernels

    shape = (11, 7, 6)
    start = 1e-3 * np.random.default_rng(5).standard_normal(tuple(n + 2 for n in shape) + (19,))

    def run(params):
        step = kernels.make_step(shape, 1, params)[0]
        step.data_handling.cpu_arrays[step.pdf_array_name][...] = start
        step.run(5)
        return step, step.data_handling.cpu_arrays[step.pdf_array_name][1:-1, 1:-1, 1:-1].copy()

    kernels._fixed_size_kernels.clear()
    fresh, fresh_pdfs = run(PARAMS)
    again, again_pdfs = run(PARAMS)
    assert again.stream_collide_kernel is fresh.stream_collide_kernel
    np.testing.assert_array_equal(again_pdfs, fresh_pdfs)
    # the rates and the force stay parameters of the kept kernel
    other = dict(PARAMS, omega_even=1.1, force_2=-1e-4)
    kept, kept_pdfs = run(other)
    kernels._fixed_size_kernels.clear()
    rebuilt, rebuilt_pdfs = run(other)
    assert kept.stream_collide_kernel is fresh.stream_collide_kernel
    assert rebuilt.stream_collide_kernel is not fresh.stream_collide_kernel
    assert np.abs(kept_pdfs - fresh_pdfs).max() > 1e-6
    np.testing.assert_array_equal(kept_pdfs, rebuilt_pdfs)
    # another box, another number of threads: another kernel
    assert kernels.make_step((11, 7, 7), 1, PARAMS)[0].stream_collide_kernel is not fresh.stream_collide_kernel
    assert kernels.make_step(shape, 2, PARAMS)[0].stream_collide_kernel is not fresh.stream_collide_kernel
