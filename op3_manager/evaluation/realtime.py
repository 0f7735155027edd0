"""Judging the real-time manager's period from the stamps of its cycles (seconds).

A stamp is the wall-clock time at which a cycle woke up (the clock's own reading), so the
differences of consecutive stamps are the periods the bus saw. Bounds: the ``realtime``
section of config/evaluation.yaml.

The tail is judged against the machine it runs on. A *late* period is one more than
``p99_error`` (1 ms) off the nominal. The manager may have ``late_fraction`` (1 %) of them of
its own (its p99 under 1 ms), plus what the machine takes from any loop that computes as it
does: a floor loop with the same clock and ``floor_work`` of computation per cycle runs in its
own process during the same window, and the manager is allowed ``floor_exposure`` times that
loop's late fraction on top, because its cycle rests on two processes that are each as exposed
as the floor loop (the manager and its simulated hardware). Where the floor loop is late more
often than ``judgeable_floor_fraction``, the machine cannot judge the tail at all.
"""
from dataclasses import dataclass, field

import numpy as np

from op3_manager.errors import ConfigError


@dataclass(frozen=True)
class RealTimeBounds:
    """Bounds of a real-time run (s, or a fraction of the periods / cycles; see the module)."""
    p50_error: float
    p99_error: float               # s off the nominal that makes a period late
    late_fraction: float           # of the periods: the manager's own late ones (its p99)
    floor_work: float              # s of computation per cycle of the floor loop
    floor_exposure: float          # the manager's late periods allowed per late one of the floor loop
    judgeable_floor_fraction: float  # a floor loop late more often: the tail cannot be judged
    min_cycles_fraction: float     # of window / period: the manager kept cycling
    period_resolution: float       # s: what the stamps' rounding may take off a period

    @classmethod
    def from_config(cls, section):
        keys = ('p50_error', 'p99_error', 'late_fraction', 'floor_work', 'floor_exposure',
                'judgeable_floor_fraction', 'min_cycles_fraction', 'period_resolution')
        missing = [k for k in keys if k not in section]
        if missing:
            raise ConfigError('evaluation.yaml realtime: missing %s' % ', '.join(missing))
        return cls(**{k: float(section[k]) for k in keys})


@dataclass
class PeriodVerdict:
    """What a window of stamps says (figures in seconds, fractions of the periods)."""
    cycles: int
    expected_cycles: int
    p50_error: float
    p99_error: float
    max_error: float
    shortest_period: float
    mean_period: float
    late_fraction: float           # the manager's periods late by more than the p99 bound
    floor_late_fraction: float     # the floor loop's, in the same window
    floor_p99_error: float
    allowed_late_fraction: float
    failures: list = field(default_factory=list)   # the bounds missed, each a sentence
    tail_judgeable: bool = True   # False: the floor loop is late too often on this machine

    def describe(self):
        return ('%d cycles (%d expected): period error p50 %.3f ms, p99 %.3f ms, max %.3f ms; shortest period '
                '%.3f ms, mean %.4f ms; late periods %.2f %% (allowed %.2f %%); the floor loop: late %.2f %%, '
                'p99 %.3f ms'
                % (self.cycles, self.expected_cycles, 1e3 * self.p50_error, 1e3 * self.p99_error,
                   1e3 * self.max_error, 1e3 * self.shortest_period, 1e3 * self.mean_period,
                   100 * self.late_fraction, 100 * self.allowed_late_fraction, 100 * self.floor_late_fraction,
                   1e3 * self.floor_p99_error))


def judge_periods(stamps, floor_errors, period, min_period, window, bounds):
    """The verdict on a window of cycle stamps (s) against ``bounds`` (RealTimeBounds).

    floor_errors: |period - nominal| of the floor loop over the same window; min_period: the
    clock's floor (the bus's transfer of one cycle); window: seconds the stamps were taken over.
    """
    periods = np.diff(np.asarray(stamps, dtype=float))
    expected = int(window / period)
    floor_errors = np.asarray(floor_errors, dtype=float)
    if floor_errors.size:
        floor_late = float(np.mean(floor_errors > bounds.p99_error))
        floor_p99 = float(np.percentile(floor_errors, 99))
    else:
        floor_late = floor_p99 = float('nan')
    allowed = bounds.late_fraction + bounds.floor_exposure * floor_late
    if periods.size == 0:
        return PeriodVerdict(0, expected, *([float('nan')] * 6), floor_late, floor_p99, allowed,
                             failures=['no cycle stamped in the window'])
    error = np.abs(periods - period)
    verdict = PeriodVerdict(int(periods.size), expected, float(np.percentile(error, 50)),
                            float(np.percentile(error, 99)), float(error.max()), float(periods.min()),
                            float(periods.mean()), float(np.mean(error > bounds.p99_error)), floor_late,
                            floor_p99, allowed)
    if periods.size < bounds.min_cycles_fraction * expected:
        verdict.failures.append('%d cycles in %.0f s, fewer than %.0f %% of %d'
                                % (periods.size, window, 100 * bounds.min_cycles_fraction, expected))
    if verdict.p50_error >= bounds.p50_error:
        verdict.failures.append('period error p50 %.3f ms (bound %.3f ms)' % (1e3 * verdict.p50_error,
                                                                             1e3 * bounds.p50_error))
    if verdict.shortest_period < min_period - bounds.period_resolution:
        verdict.failures.append('a period of %.3f ms, shorter than the bus needs (%.3f ms)'
                                % (1e3 * verdict.shortest_period, 1e3 * min_period))
    if not floor_late <= bounds.judgeable_floor_fraction:   # NaN (no floor measured) cannot judge either
        verdict.tail_judgeable = False
    elif verdict.late_fraction > allowed:
        verdict.failures.append(
            '%.2f %% of the periods late by more than %.3f ms (p99 %.3f ms), over the %.2f %% allowed: %.0f %% '
            'of its own and %.0f times the floor loop\'s %.2f %%'
            % (100 * verdict.late_fraction, 1e3 * bounds.p99_error, 1e3 * verdict.p99_error, 100 * allowed,
               100 * bounds.late_fraction, bounds.floor_exposure, 100 * floor_late))
    return verdict
