"""The walls' kernel in numba (reference.lbm.walls) against lbmpy's, on the same links.

The flat gather-scatter applies lbmpy's own rule to lbmpy's own index list, so a run with
it must give lbmpy's PDFs to round-off: a wrong offset, a direction paired with the wrong
opposite or a weight of the other branch moves k by per cent, not by 1e-12.
"""

import numpy as np
import pytest

from reference.lbm import walls

_INDEX = [("x", "<i4"), ("y", "<i4"), ("dir", "<i4"), ("q", "<f8")]
_LINE = (np.array([[0, 0], [1, 0], [-1, 0]]), np.array([0, 2, 1]))  # rest, +x, -x


def _result(wall_kernel, wall, bed):
    from reference.lbm.cases import lbm_packed_tube, lbm_sphere_array

    if bed:
        from validation.beds.geometry import case_packing
        from validation.study.instances import QUICK_BED

        packing = next(item for item in case_packing(QUICK_BED) if hasattr(item, "porosity"))
        result = lbm_packed_tube(0.5 * packing.tube_diameter, packing.length, packing.centres, packing.radii, 8.0,
                                 wall=wall, wall_kernel=wall_kernel)
    else:
        result = lbm_sphere_array(0.125, 8.0, wall=wall, wall_kernel=wall_kernel)
    return result.permeability, result.lbm


@pytest.mark.parametrize(("wall", "bed"), [("bouzidi", True), ("bounce-back", False)])
def test_numba_walls_give_lbmpys_flow_to_round_off(lbm_available, wall, bed):
    k_numba, numba_run = _result("numba", wall, bed)
    k_lbmpy, lbmpy_run = _result("lbmpy", wall, bed)
    assert (numba_run.wall_kernel, lbmpy_run.wall_kernel) == ("numba", "lbmpy")
    assert numba_run.steps == lbmpy_run.steps
    assert k_numba == pytest.approx(k_lbmpy, rel=1e-12, abs=0.0)
    scale = np.abs(lbmpy_run.velocity).max()
    assert np.abs(numba_run.velocity - lbmpy_run.velocity).max() <= 1e-12 * scale
    if bed:  # the bed has the links that fall back to half-way in one-cell gaps
        assert numba_run.n_fallback_links > 0


def test_two_threads_give_the_one_thread_flow_to_the_bit(lbm_available):
    import numba

    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("numba has one thread here (NUMBA_NUM_THREADS)")
    from reference.lbm.cases import lbm_sphere_array

    one, two = (lbm_sphere_array(0.125, 8.0, n_threads=n).lbm for n in (1, 2))
    assert one.steps == two.steps and np.array_equal(one.velocity, two.velocity)


def test_links_that_read_what_another_writes_are_refused():
    # two cells side by side on a line, each with a link towards the other: each writes
    # the PDF that the other's cell holds, which the other reads
    index = np.array([(1, 0, 1, 0.7), (2, 0, 2, 0.7)], dtype=_INDEX)
    with pytest.raises(ValueError, match="not independent"):
        walls.flat_walls(index, *_LINE, np.zeros((4, 1, 3)))


def test_a_pdf_array_of_another_layout_is_refused():
    index = np.array([(1, 0, 1, 0.7)], dtype=_INDEX)
    links = walls.flat_walls(index, *_LINE, np.zeros((4, 1, 3)))
    with pytest.raises(ValueError, match="not the one the links were laid out for"):
        links.apply(np.zeros((4, 1, 3), order="F"))
    with pytest.raises(ValueError, match="float64"):
        walls.flat_walls(index, *_LINE, np.zeros((4, 1, 3), dtype=np.float32))


def test_the_three_branches_of_the_rule_on_a_padded_array():
    # a line of cells, solid at 3 and 7, in a view with padding along x as lbmpy allocates its PDFs
    pdfs = np.zeros((10, 1, 3))[:9]
    index = np.array([(2, 0, 1, 0.75), (4, 0, 2, 0.25), (6, 0, 1, -1.0)], dtype=_INDEX)
    pdfs[2, 0, 1], pdfs[2, 0, 2] = 3.0, 5.0  # f_+x, f_-x of cell 2
    pdfs[4, 0, 2], pdfs[5, 0, 2] = 7.0, 11.0  # f_-x of cell 4 and of the cell behind it
    pdfs[6, 0, 1] = 13.0
    links = walls.flat_walls(index, *_LINE, pdfs)
    assert links.n_links == 3
    links.apply(pdfs)
    assert pdfs[3, 0, 2] == pytest.approx(3.0 / 1.5 + 0.5 / 1.5 * 5.0)  # q >= 1/2: with f_-x of cell 2
    assert pdfs[3, 0, 1] == pytest.approx(0.5 * 7.0 + 0.5 * 11.0)  # q < 1/2: with the cell behind
    assert pdfs[7, 0, 2] == 13.0  # no distance: half-way bounce-back


def test_solve_lbm_names_the_wall_kernels():
    from reference.lbm import Solids, solve_lbm

    with pytest.raises(ValueError, match="wall_kernel must be one of"):
        solve_lbm(Solids(), (0.0, 0.0), (1e-5, 1e-5), 1e-6, wall_kernel="fortran")
