"""Clocks of the control loop.

RealTimeClock: sleeps to *absolute* deadlines on the monotonic clock (a sleep, then a short
spin for the last fraction), with the ROBOTIS overrun policy: a cycle that ends more than
``overrun_threshold`` after its deadline moves the next deadline to now + ``overrun_reset``
instead of running a burst of catch-up cycles; the cycles lost that way are counted as skipped.

LockstepClock: simulated time advances by exactly one period per cycle, so a run can go much
faster than real time; with real_time_factor > 0 it is paced to sim_time / factor of wall time.
Times are seconds.
"""
import time


class CycleTiming:
    """What a clock reports for one cycle."""
    __slots__ = ('now', 'period', 'deadline_error', 'overrun', 'skipped')

    def __init__(self, now, period, deadline_error, overrun, skipped):
        self.now = now
        self.period = period
        self.deadline_error = deadline_error
        self.overrun = overrun
        self.skipped = skipped


class RealTimeClock:
    lockstep = False

    def __init__(self, period, spin=0.0003, overrun_threshold=0.0001, overrun_reset=0.003, clock=time.monotonic):
        self.period = float(period)
        self.spin = float(spin)
        self.overrun_threshold = float(overrun_threshold)
        self.overrun_reset = float(overrun_reset)
        self.clock = clock
        self.start = self.clock()
        self.deadline = self.start + self.period
        self.last_wake = self.start

    def now(self):
        """Seconds since the clock started."""
        return self.clock() - self.start

    def wait(self):
        """Sleep until the next deadline; return that cycle's CycleTiming."""
        now = self.clock()
        overrun = now > self.deadline + self.overrun_threshold
        skipped = 0
        if overrun:
            skipped = int((now - self.deadline) // self.period)
            self.deadline = now + self.overrun_reset
        remaining = self.deadline - self.clock()
        if remaining > self.spin:
            time.sleep(remaining - self.spin)
        while self.clock() < self.deadline:
            pass
        wake = self.clock()
        timing = CycleTiming(wake - self.start, wake - self.last_wake, wake - self.deadline, overrun, skipped)
        self.last_wake = wake
        self.deadline += self.period
        return timing


class LockstepClock:
    lockstep = True

    def __init__(self, period, real_time_factor=0.0, clock=time.monotonic):
        self.period = float(period)
        self.factor = float(real_time_factor)
        self.clock = clock
        self.sim_time = 0.0
        self.cycles = 0
        self.wall_start = self.clock()

    def now(self):
        return self.sim_time

    def wait(self):
        """Advance simulated time by one period (pacing wall time if a factor is set)."""
        self.cycles += 1
        self.sim_time = self.cycles * self.period
        if self.factor > 0.0:
            target = self.wall_start + self.sim_time / self.factor
            remaining = target - self.clock()
            if remaining > 0:
                time.sleep(remaining)
        return CycleTiming(self.sim_time, self.period, 0.0, False, 0)
