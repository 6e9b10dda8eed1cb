"""The lattice-Boltzmann steady-state test on flow-rate histories of known limit.

The histories are the shapes measured on the beds (docs/2026-12-17-lbm.md, "The
steady-state test"): a single slow mode from rest, an overshoot followed by a creep of
the opposite sign, and a round-off floor.  The limit of each is 1, so the error at the
stop is known.
"""

import math

import numpy as np
import pytest

from reference.lbm.steady import SteadyStateMonitor

TOLERANCE = 1e-6


def run(history, tolerance=TOLERANCE, interval=20, max_steps=400_000):
    """Step a monitor over ``history(t)``; return (stop step, Q at the stop, monitor)."""
    monitor = SteadyStateMonitor(tolerance=tolerance, interval=interval)
    step = 0
    step_interval = interval
    while step < max_steps:
        step += step_interval
        decision = monitor.add(step, history(step))
        if decision.steady:
            return step, history(step), monitor
        step_interval = decision.interval
    raise AssertionError(f"not steady after {max_steps} steps")


def previous_test_stop(history, tolerance=TOLERANCE, interval=20):
    """The test solve_lbm used before: one change and one ratio, the ratio capped at 0.99."""
    flows = []
    step = 0
    while True:
        step += interval
        flows.append(history(step))
        if len(flows) >= 3:
            change = abs(flows[-1] - flows[-2]) / abs(flows[-1])
            previous = abs(flows[-2] - flows[-3])
            ratio = min(abs(flows[-1] - flows[-2]) / previous, 0.99) if previous > 0 else 0.0
            if change < tolerance and change * ratio / (1.0 - ratio) < tolerance:
                return step, flows[-1]


@pytest.mark.parametrize("tau", [40.0, 380.0, 3000.0])
def test_one_mode_stops_within_the_tolerance_and_soon(tau):
    step, flow, monitor = run(lambda t: 1.0 - math.exp(-t / tau))
    assert abs(flow - 1.0) < TOLERANCE
    # the summed change overestimates an exponential's remainder: it stops where
    # e^(-3t / 4 tau) reaches the tolerance (module docstring), at 4/3 of the ideal time
    # tau ln(1 / tol), plus one check of t / 32
    assert step <= (4.0 / 3.0) * tau * math.log(1.0 / TOLERANCE) * (1.0 + 1.0 / 32.0) + 20


@pytest.mark.parametrize(("exponent", "tolerance"), [(0.3, 1e-2), (0.5, 1e-3), (1.0, 1e-3)])
def test_power_law_tail_is_summed(exponent, tolerance):
    # the bed's tail: changes over equal intervals shrinking by ~0.8 at any interval
    def history(t):
        return 1.0 - (1.0 + t / 50.0) ** -exponent

    step, flow, _ = run(history, tolerance=tolerance, max_steps=10**9)
    assert 0.8 * tolerance < 1.0 - flow < tolerance
    # a one-ratio extrapolation (the earlier test) stops far outside the tolerance
    old_step, old_flow = previous_test_stop(history, tolerance=tolerance)
    assert 1.0 - old_flow > 2 * tolerance


def overshoot_then_creep(t):
    # D/d_p = 5.2 at omega = 1.6 (docs): +3.4e-4 at step 120, then a creep of tau ~ 1400
    # from below, 5.2e-5 short at step 480
    return 1.0 + 2.0e-3 * math.exp(-t / 60.0) - 1.0e-4 * math.exp(-t / 1400.0)


def test_overshoot_then_creep_is_not_taken_for_steady():
    step, flow, _ = run(overshoot_then_creep)
    assert abs(flow - 1.0) < TOLERANCE
    # the earlier test stopped where the fast mode's return crosses the creep
    old_step, old_flow = previous_test_stop(overshoot_then_creep)
    assert abs(old_flow - 1.0) > 10 * TOLERANCE
    assert old_step < step


@pytest.mark.parametrize("tau", [2500.0, 3000.0])
def test_slow_mode_is_bounded(tau):
    # a tail of tau > 2000 steps sampled every 20 steps: the earlier test capped the ratio
    # of changes at 0.99 (e^(-20/tau) = 0.992-0.993), underestimated the change still to
    # come and stopped outside the tolerance
    def history(t):
        return 1.0 - 0.3 * math.exp(-t / tau)

    step, flow, _ = run(history)
    old_step, old_flow = previous_test_stop(history)
    assert abs(flow - 1.0) < TOLERANCE < abs(old_flow - 1.0)


def test_round_off_floor_stops():
    # changes of no sign at 1e-9 of Q (the lattice's floor measured on the beds) under a
    # tolerance of 1e-7: the tail below the floor cannot be summed, the floor test stops it
    noise = np.random.default_rng(0).normal(scale=1e-9, size=10**6)

    def history(t):
        return 1.0 - math.exp(-t / 200.0) + noise[t // 20]

    step, flow, _ = run(history, tolerance=1e-7)
    assert abs(flow - 1.0) < 1e-7


def test_oscillation_without_decay_is_never_steady():
    # an undamped lattice wave of amplitude 10 x tolerance at a period that the checks
    # resolve: the changes alternate in sign, so no stop
    with pytest.raises(AssertionError, match="not steady"):
        run(lambda t: 1.0 + 1e-5 * math.sin(2.0 * math.pi * t / 130.0), max_steps=50_000)


def test_bad_parameters_are_named():
    with pytest.raises(ValueError, match="tolerance"):
        SteadyStateMonitor(tolerance=0.0, interval=20)
    with pytest.raises(ValueError, match="interval"):
        SteadyStateMonitor(tolerance=1e-6, interval=0)
    with pytest.raises(ValueError, match="max_ratio"):
        SteadyStateMonitor(tolerance=1e-6, interval=20, max_ratio=1.0)
    monitor = SteadyStateMonitor(tolerance=1e-6, interval=20)
    monitor.add(20, 1.0)
    with pytest.raises(ValueError, match="not after"):
        monitor.add(20, 1.0)
    with pytest.raises(ValueError, match="not finite"):
        SteadyStateMonitor(tolerance=1e-6, interval=20).add(20, math.nan)
