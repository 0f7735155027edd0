"""Timing statistics of the control loop: period, deadline error, compute time per stage and
per module, bus time, overruns and skipped cycles. Seconds in, figures out (milliseconds)."""
import numpy as np


def _percentile(ordered, q):
    """numpy's default (linear) percentile q (0-100) of an ascending array, without its
    per-call overhead: the once-a-second diagnostics take ~20 of these inside the loop."""
    position = q / 100.0 * (ordered.size - 1)
    low = int(position)
    high = min(low + 1, ordered.size - 1)
    return float(ordered[low] + (ordered[high] - ordered[low]) * (position - low))


def _figures_ms(values):
    if len(values) == 0:
        return {'mean': 0.0, 'min': 0.0, 'max': 0.0, 'p50': 0.0, 'p99': 0.0, 'n': 0}
    a = np.sort(np.asarray(values, dtype=float)) * 1e3
    return {'mean': float(a.mean()), 'min': float(a[0]), 'max': float(a[-1]),
            'p50': _percentile(a, 50), 'p99': _percentile(a, 99), 'n': int(a.size)}


class TimingStats:
    """Every cycle's figures since start (for the final summary) and a window (for
    /diagnostics) that ``window_summary`` resets."""

    def __init__(self, period):
        self.period = float(period)
        self.all = self._empty()
        self.window = self._empty()
        self.overruns = 0
        self.skipped = 0
        self.cycles = 0

    @staticmethod
    def _empty():
        return {'period': [], 'deadline_error': [], 'bus': [], 'stages': {}, 'modules': {}}

    def record(self, timing, stages, modules, bus_time):
        """One cycle: timing is a CycleTiming; stages/modules map names to seconds."""
        self.cycles += 1
        self.overruns += int(timing.overrun)
        self.skipped += int(timing.skipped)
        for store in (self.all, self.window):
            store['period'].append(timing.period)
            store['deadline_error'].append(timing.deadline_error)
            store['bus'].append(bus_time)
            for key in ('stages', 'modules'):
                for name, value in (stages if key == 'stages' else modules).items():
                    store[key].setdefault(name, []).append(value)

    def _summary(self, store):
        period = np.asarray(store['period'])
        return {
            'cycles': len(period),
            'period_ms': _figures_ms(period),
            'jitter_ms': float(np.std(period) * 1e3) if len(period) else 0.0,
            'deadline_error_ms': _figures_ms(np.abs(store['deadline_error'])),
            'bus_time_ms': _figures_ms(store['bus']),
            'stages_ms': {k: _figures_ms(v) for k, v in store['stages'].items()},
            'modules_ms': {k: _figures_ms(v) for k, v in store['modules'].items()},
            'overruns': self.overruns,
            'skipped_cycles': self.skipped,
        }

    def summary(self):
        """Figures over the whole run."""
        return self._summary(self.all)

    def window_summary(self):
        """Figures since the last call (for the once-a-second diagnostics)."""
        out = self._summary(self.window)
        self.window = self._empty()
        return out
