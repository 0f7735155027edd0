"""The real-time verdict (evaluation/realtime.py) on synthetic stamps: the manager's late periods
judged against its own allowance plus what a floor loop in the same window suffers."""
import numpy as np

from op3_manager import config
from op3_manager.evaluation.realtime import RealTimeBounds, judge_periods
from op3_manager.framework.platform_jitter import loop_period_error, steps_for

PERIOD = 0.008
WINDOW = 30.0
MIN_PERIOD = 0.0034
CYCLES = int(WINDOW / PERIOD)
BOUNDS = RealTimeBounds.from_config(config.load_yaml('evaluation.yaml')['realtime'])


def stamps_with_late_periods(late_every, late_by=0.005):
    """Stamps of a manager whose every ``late_every``-th period is ``late_by`` long (0: none)."""
    periods = np.full(CYCLES, PERIOD)
    if late_every:
        periods[::late_every] += late_by
    return np.concatenate([[0.0], np.cumsum(periods)])


def floor_with_late_fraction(fraction):
    errors = np.zeros(CYCLES)
    errors[:int(round(fraction * CYCLES))] = 0.004
    return errors


def test_a_steady_manager_on_a_quiet_machine_passes():
    verdict = judge_periods(stamps_with_late_periods(0), floor_with_late_fraction(0.0), PERIOD, MIN_PERIOD,
                            WINDOW, BOUNDS)
    assert verdict.failures == [] and verdict.tail_judgeable
    assert verdict.late_fraction == 0.0


def test_two_percent_late_on_a_quiet_machine_fails_with_the_figures():
    verdict = judge_periods(stamps_with_late_periods(50), floor_with_late_fraction(0.0), PERIOD, MIN_PERIOD,
                            WINDOW, BOUNDS)
    assert verdict.tail_judgeable
    assert len(verdict.failures) == 1
    assert '2.00 % of the periods late' in verdict.failures[0]
    assert 'the floor loop\'s 0.00 %' in verdict.failures[0]


def test_the_machines_own_late_periods_are_allowed_twice_over():
    # 2 % late, while a floor loop in the same window was late 0.64 %: 1 % + 2 x 0.64 % = 2.28 % allowed
    verdict = judge_periods(stamps_with_late_periods(50), floor_with_late_fraction(0.0064), PERIOD, MIN_PERIOD,
                            WINDOW, BOUNDS)
    assert verdict.failures == [] and verdict.tail_judgeable
    assert abs(verdict.allowed_late_fraction - 0.0228) < 1e-9


def test_an_overrunning_manager_fails_wherever_the_tail_can_be_judged():
    # timing_misses' manager: one period in ten late; the worst floor still judged (2 %) allows 5 %
    verdict = judge_periods(stamps_with_late_periods(10, 0.009), floor_with_late_fraction(0.02), PERIOD, MIN_PERIOD,
                            WINDOW, BOUNDS)
    assert verdict.tail_judgeable and verdict.failures


def test_a_floor_loop_late_too_often_makes_the_tail_unjudgeable_not_passed():
    verdict = judge_periods(stamps_with_late_periods(10, 0.009), floor_with_late_fraction(0.05), PERIOD, MIN_PERIOD,
                            WINDOW, BOUNDS)
    assert not verdict.tail_judgeable
    assert verdict.failures == []     # the test reports this as skipped with both figures
    verdict = judge_periods(stamps_with_late_periods(10, 0.009), [], PERIOD, MIN_PERIOD, WINDOW, BOUNDS)
    assert not verdict.tail_judgeable


def test_the_other_bounds_hold_whatever_the_floor():
    stamps = stamps_with_late_periods(0)
    stamps[100:] -= 0.006        # one period of 2 ms: shorter than the bus's transfer
    verdict = judge_periods(stamps[:CYCLES // 2], floor_with_late_fraction(0.05), PERIOD, MIN_PERIOD, WINDOW,
                            BOUNDS)
    assert any('shorter than the bus needs' in f for f in verdict.failures)
    assert any('fewer than 80 %' in f for f in verdict.failures)


def test_the_floor_loop_computes_what_it_was_given():
    steps = steps_for(0.001)
    assert steps > 0
    errors = loop_period_error(0.008, 25, 0.002, spin=0.001, overrun_threshold=0.0001, overrun_reset=0.003,
                               min_period=0.0034)
    assert errors.shape == (25,)
    assert np.median(errors) < 0.001
