"""How far this machine moves the period of an idle loop that runs the manager's clock (seconds).

The floor under any real-time figure of the manager: on a virtual machine whose vCPU is
sometimes descheduled for tens of milliseconds, no loop can do better than this.
"""
import numpy as np

from op3_manager.framework.clock import RealTimeClock


def idle_loop_period_error(period=0.008, cycles=625, **clock_settings):
    """|period - nominal| (s) of each cycle of an empty loop on a RealTimeClock with the
    manager's settings (spin, overrun_threshold, overrun_reset, min_period)."""
    clock = RealTimeClock(period, **clock_settings)
    periods = np.array([clock.wait().period for _ in range(int(cycles))])
    return np.abs(periods - period)
