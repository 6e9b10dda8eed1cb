"""Anderson mixing to the LBM steady state.

The mixing is checked on linear maps whose fixed point is known, then on a bed against
time stepping: the same permeability, in fewer steps, with the period-2 mode of half-way
walls removed (docs/2026-12-17-lbm.md, "Steady state by Anderson mixing").
"""

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reference.lbm.steady import AndersonMixing

FREE = dict(fixed_loop_sizes=False)
EXAMPLE_BED = Path(__file__).parent.parent / "examples" / "bed-dp5.2.csv"


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), size=st.integers(2, 8))
def test_full_memory_solves_an_affine_map_in_size_plus_two_images(seed, size):
    # Walker & Ni (2011), section 4: with the whole history kept, Anderson mixing is
    # GMRES on (I - A) x = c, which ends in at most size steps, and the mixed iterate is
    # the image of GMRES's: size + 2 images (the first only starts the history, the last
    # maps GMRES's solution). A is a random contraction with eigenvalues up to 0.999, the
    # slow modes plain iteration takes ~10^4 images for. The bound is round-off: the Gram
    # matrix squares the conditioning of the history, and its pseudo-inverse drops what
    # falls below 1e-12 of it. Over 21,000 such maps (seeds 0-2999, sizes 2-8) the worst
    # error after size + 2 images was 1.1e-6, and 5.1e-6 with the weighted residual below
    # (cond W <= 4); with size + 1 images it was 0.70. (The first version of this test
    # asked size + 1 images to 1e-6; hypothesis found seed 1340, size 6, at 5e-4.)
    rng = np.random.default_rng(seed)
    basis = np.linalg.qr(rng.normal(size=(size, size)))[0]
    a = basis @ np.diag(rng.uniform(-0.9, 0.999, size)) @ basis.T
    c = rng.normal(size=size)
    exact = np.linalg.solve(np.eye(size) - a, c)
    mixing, x = AndersonMixing(size, memory=size), np.zeros(size)
    for _ in range(size + 2):
        x = mixing.next(x, a @ x + c)
    assert np.linalg.norm(x - exact) <= 1e-4 * np.linalg.norm(exact)
    # the same with the residual measured through an invertible weighting W, a rotation
    # and scales of 0.5-2 (what the LBM does with the cells' moments): W (g - x) = 0 has
    # the same solution
    weights = np.linalg.qr(rng.normal(size=(size, size)))[0] @ np.diag(rng.uniform(0.5, 2.0, size))
    mixing, x = AndersonMixing(size, memory=size), np.zeros(size)
    for _ in range(size + 2):
        g = a @ x + c
        x = mixing.next(x, g, weights @ (g - x))
    assert np.linalg.norm(x - exact) <= 1e-4 * np.linalg.norm(exact)


def test_short_memory_still_removes_one_slow_mode():
    # one mode at 0.9999 among 49 fast ones spread over [-0.3, 0.3], a memory of 3 (far
    # below the 50 that would make it GMRES): after 30 images the slow mode's error is
    # 4e-9 of its size (measured), where plain iteration keeps 0.9999^30 = 0.997 of it
    size = 50
    a = np.diag(np.r_[0.9999, np.linspace(-0.3, 0.3, size - 1)])
    c = np.ones(size)
    exact = c / (1.0 - np.diag(a))
    mixing, x = AndersonMixing(size, memory=3), np.zeros(size)
    for _ in range(30):
        x = mixing.next(x, a @ x + c)
    assert abs(x[0] - exact[0]) < 1e-6 * exact[0]
    assert mixing.images == 30


def test_a_single_precision_history_keeps_the_fixed_point_of_double():
    # The slow mode of the test above, rotated so that every component carries it.  The
    # history of images in single precision (what the LBM keeps, to save memory) rounds the
    # corrections to ~6e-8 of themselves, but at the fixed point the correction is zero and
    # the next iterate is the double image: the error goes on falling far below single
    # precision's 6e-8, as with a double history (measured: 2.0e-13 and 9.5e-14 after 50
    # images), where a fixed point carried in single precision would stop near 1e-7.
    size = 50
    rotation = np.linalg.qr(np.random.default_rng(1).normal(size=(size, size)))[0]
    a = rotation @ np.diag(np.r_[0.9999, np.linspace(-0.3, 0.3, size - 1)]) @ rotation.T
    c = np.ones(size)
    exact = np.linalg.solve(np.eye(size) - a, c)
    errors = {}
    for dtype in (np.float64, np.float32):
        mixing, x = AndersonMixing(size, memory=3, image_dtype=dtype), np.zeros(size)
        for _ in range(50):
            x = mixing.next(x, a @ x + c)
        assert x.dtype == np.float64
        errors[dtype] = np.linalg.norm(x - exact) / np.linalg.norm(exact)
    assert errors[np.float32] < 1e-11 and errors[np.float64] < 1e-11
    # and the history is half the size
    assert AndersonMixing(size, 3, image_dtype=np.float32)._d_g.nbytes * 2 == AndersonMixing(size, 3)._d_g.nbytes


def test_mixing_refuses_an_empty_state_or_memory():
    with pytest.raises(ValueError, match="memory"):
        AndersonMixing(10, memory=0)
    with pytest.raises(ValueError, match="size"):
        AndersonMixing(0, memory=3)
    with pytest.raises(ValueError, match="image_dtype must be float32 or float64"):
        AndersonMixing(10, memory=3, image_dtype=np.int32)


def _example_bed(**options):
    from reference.lbm import lbm_packed_tube
    from validation.beds.packing import packing_from_csv

    packing = packing_from_csv(EXAMPLE_BED)
    return lbm_packed_tube(0.5 * packing.tube_diameter, packing.length, packing.centres, packing.radii, 8,
                           **{"wall": "bounce-back", **FREE, **options}).lbm


def test_anderson_gives_the_time_stepped_bed_permeability_in_fewer_steps(lbm_available):
    # The example bed (D/dp = 5.2), 8 voxels per d_p, half-way walls. Bound on k: each
    # run stops within its tolerance (1e-6) of its own limit, so twice that, rounded up
    # to 5e-6 as in test_reference_lbm's relaxation-rate test; measured 8.2e-8. Steps:
    # measured 378 against 1102 (2026-12-24); three quarters are allowed. The period-2 mode of half-way walls
    # (eigenvalue -1 of a step, an odd stride sees it as -1) is removed by the mixing:
    # measured 7.0e-8 against 1.9e-3 left after time stepping.
    stepped = _example_bed(steady_solver="time-stepping")
    mixed = _example_bed(steady_solver="anderson")
    assert (stepped.steady_solver, mixed.steady_solver) == ("time-stepping", "anderson")
    assert mixed.permeability == pytest.approx(stepped.permeability, rel=5e-6)
    assert mixed.steps < 0.75 * stepped.steps, (mixed.steps, stepped.steps)
    assert abs(stepped.step_alternation) > 1e-4
    assert abs(mixed.step_alternation) < 1e-6
    assert mixed.check_interval % 2 == 1 and mixed.flow_history


def test_anderson_with_bouzidi_walls_gives_the_time_stepped_permeability(lbm_available):
    # The example bed, 8 voxels per d_p, Bouzidi walls at omega = 1. Those walls leak mass,
    # a mode a step leaves alone; the mixing projects each image back to the first mass
    # (reference.lbm.solver._anderson_steady). Without the projection the mixing ran along
    # that mode (the mass of a sphere in a tube changed by -7.6e5 times itself). Bound on k
    # as in the half-way test above, 5e-6; measured 1.5e-7 (on the seed case packings at
    # 8-24 voxels per d_p at most 2e-6: docs/2026-12-17-lbm.md, "Anderson mixing for Bouzidi
    # walls"). Steps: measured 462 against 2668 (2026-12-24); half are allowed. The drift reported is the
    # mass the walls changed, summed over the strides: per step it is the steady flow's leak,
    # which time stepping shows too (measured 7.42e-7 against 7.04e-7 per step; -5.4e-7
    # against -5.3e-7 on the 6.6 case packing); a projection of the wrong sign or size
    # would change it. 20 % allows the time-stepped run's start-up, whose leak differs.
    options = dict(wall="bouzidi", omega_even=1.0, max_mass_drift=1e-2)
    stepped = _example_bed(steady_solver="time-stepping", **options)
    mixed = _example_bed(steady_solver="anderson", **options)
    assert mixed.permeability == pytest.approx(stepped.permeability, rel=5e-6)
    assert mixed.steps < 0.5 * stepped.steps, (mixed.steps, stepped.steps)
    leak, stepped_leak = mixed.mass_drift / mixed.steps, stepped.mass_drift / stepped.steps
    assert leak == pytest.approx(stepped_leak, rel=0.2), (leak, stepped_leak)


def test_a_capped_anderson_run_is_not_steady(lbm_available):
    from reference.lbm import LBMNotSteady

    with pytest.raises(LBMNotSteady, match="Anderson: flow rate still moving"):
        _example_bed(steady_solver="anderson", max_steps=60)


@pytest.mark.parametrize(("options", "match"), [
    (dict(steady_solver="newton"), "steady_solver"),
    (dict(steady_solver="anderson", anderson_memory=0), "anderson_memory"),
    (dict(steady_solver="anderson", anderson_stride=20), "anderson_stride"),
])
def test_bad_steady_options_are_refused_before_the_run(options, match):
    from reference.lbm import Solids, solve_lbm

    solids = Solids(centres=np.zeros((1, 3)), radii=np.array([2e-6]))
    with pytest.raises(ValueError, match=match):
        solve_lbm(solids, (-5e-6,) * 3, (10e-6,) * 3, 1e-6, **{"wall": "bounce-back", **options})
