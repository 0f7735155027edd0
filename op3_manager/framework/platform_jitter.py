"""How far this machine moves the period of a loop that runs the manager's clock (seconds).

The floor under any real-time figure of the manager: on a virtual machine whose vCPU is
sometimes taken away for tens of milliseconds, no loop can do better than this. A loop that
only waits sees little of it (it is rarely running when the vCPU is taken); a loop that
computes through part of each cycle, as the manager does, is exposed in proportion, so the
floor loop can be given a fixed amount of computation per cycle (``work``).
"""
import time

import numpy as np

from op3_manager.framework.clock import RealTimeClock

_CALIBRATION_ROUNDS = 30
_CALIBRATION_STEPS = 5000


def _fixed_job(steps):
    """A fixed amount of arithmetic: the same instructions however the machine is loaded."""
    total = 0
    for i in range(steps):
        total += i * i
    return total


def steps_for(work):
    """How many steps of the fixed job take ``work`` seconds on this machine when it is not
    disturbed (the fastest of several timings: a stall only ever makes a timing longer)."""
    fastest = float('inf')
    for _ in range(_CALIBRATION_ROUNDS):
        start = time.perf_counter()
        _fixed_job(_CALIBRATION_STEPS)
        fastest = min(fastest, time.perf_counter() - start)
    return max(1, int(round(_CALIBRATION_STEPS * work / fastest)))


def loop_period_error(period=0.008, cycles=625, work=0.0, **clock_settings):
    """|period - nominal| (s) of each cycle of a loop on a RealTimeClock with the manager's
    settings (spin, overrun_threshold, overrun_reset, min_period) that computes a fixed job of
    ``work`` seconds (as timed undisturbed) after each wake-up; ``work`` 0: an idle loop."""
    steps = steps_for(work) if work > 0.0 else 0
    clock = RealTimeClock(period, **clock_settings)
    periods = np.empty(int(cycles))
    for i in range(periods.size):
        periods[i] = clock.wait().period
        if steps:
            _fixed_job(steps)
    return np.abs(periods - period)
