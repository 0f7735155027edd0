"""Judging the real-time manager's period from the stamps of its cycles (seconds).

A stamp is the wall-clock time at which a cycle woke up (the clock's own reading), so the
differences of consecutive stamps are the periods the bus saw. Bounds: the ``realtime``
section of config/evaluation.yaml. The p99 bound is judged only where the machine could meet
it: when an idle loop with the same clock, run during the same window, is over the bound too,
the machine (a virtual CPU that stalls) cannot judge it.
"""
from dataclasses import dataclass, field

import numpy as np

from op3_manager.errors import ConfigError


@dataclass(frozen=True)
class RealTimeBounds:
    """Bounds of a real-time run (s; a fraction for ``min_cycles_fraction``)."""
    p50_error: float
    p99_error: float
    min_cycles_fraction: float   # of window / period: the manager kept cycling
    period_resolution: float     # s: what the stamps' rounding may take off a period

    @classmethod
    def from_config(cls, section):
        keys = ('p50_error', 'p99_error', 'min_cycles_fraction', 'period_resolution')
        missing = [k for k in keys if k not in section]
        if missing:
            raise ConfigError('evaluation.yaml realtime: missing %s' % ', '.join(missing))
        return cls(**{k: float(section[k]) for k in keys})


@dataclass
class PeriodVerdict:
    """What a window of stamps says (figures in seconds)."""
    cycles: int
    expected_cycles: int
    p50_error: float
    p99_error: float
    max_error: float
    shortest_period: float
    mean_period: float
    idle_p99_error: float
    failures: list = field(default_factory=list)   # the bounds missed, each a sentence
    p99_judgeable: bool = True   # False: the idle loop misses the p99 bound on this machine too

    def describe(self):
        return ('%d cycles (%d expected): period error p50 %.3f ms, p99 %.3f ms, max %.3f ms; shortest period '
                '%.3f ms, mean %.4f ms; idle loop p99 %.3f ms'
                % (self.cycles, self.expected_cycles, 1e3 * self.p50_error, 1e3 * self.p99_error,
                   1e3 * self.max_error, 1e3 * self.shortest_period, 1e3 * self.mean_period,
                   1e3 * self.idle_p99_error))


def judge_periods(stamps, idle_errors, period, min_period, window, bounds):
    """The verdict on a window of cycle stamps (s) against ``bounds`` (RealTimeBounds).

    idle_errors: |period - nominal| of the idle loop over the same window; min_period: the
    clock's floor (the bus's transfer of one cycle); window: seconds the stamps were taken over.
    """
    periods = np.diff(np.asarray(stamps, dtype=float))
    expected = int(window / period)
    if periods.size == 0:
        return PeriodVerdict(0, expected, *([float('nan')] * 6), failures=['no cycle stamped in the window'])
    error = np.abs(periods - period)
    idle_p99 = float(np.percentile(idle_errors, 99)) if len(idle_errors) else float('nan')
    verdict = PeriodVerdict(int(periods.size), expected, float(np.percentile(error, 50)),
                            float(np.percentile(error, 99)), float(error.max()), float(periods.min()),
                            float(periods.mean()), idle_p99)
    if periods.size < bounds.min_cycles_fraction * expected:
        verdict.failures.append('%d cycles in %.0f s, fewer than %.0f %% of %d'
                                % (periods.size, window, 100 * bounds.min_cycles_fraction, expected))
    if verdict.p50_error >= bounds.p50_error:
        verdict.failures.append('period error p50 %.3f ms (bound %.3f ms)' % (1e3 * verdict.p50_error,
                                                                             1e3 * bounds.p50_error))
    if verdict.shortest_period < min_period - bounds.period_resolution:
        verdict.failures.append('a period of %.3f ms, shorter than the bus needs (%.3f ms)'
                                % (1e3 * verdict.shortest_period, 1e3 * min_period))
    if verdict.p99_error >= bounds.p99_error:
        if idle_p99 >= bounds.p99_error:
            verdict.p99_judgeable = False
        else:
            verdict.failures.append('period error p99 %.3f ms (bound %.3f ms; the idle loop %.3f ms)'
                                    % (1e3 * verdict.p99_error, 1e3 * bounds.p99_error, 1e3 * idle_p99))
    return verdict
