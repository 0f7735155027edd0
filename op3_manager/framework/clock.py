"""Clocks of the control loop.

RealTimeClock: sleeps to *absolute* deadlines on the monotonic clock (a sleep, then a short
spin for the last fraction), with the ROBOTIS overrun policy (a late cycle moves the next
deadline instead of running a burst of catch-up cycles; the cycles lost are counted as
skipped), a late wake-up treated as an overrun too, and a floor under every period.

LockstepClock: simulated time advances by exactly one period per cycle, so a run can go much
faster than real time; with real_time_factor > 0 it is paced to sim_time / factor of wall time.
Times are seconds.
"""
import time

from op3_manager.errors import ConfigError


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
    """Absolute deadlines on the monotonic clock, with an overrun policy that never asks the
    bus for a cycle sooner than it can carry one.

    Three rules, checked in this order every cycle:
    1. A cycle whose work ends more than ``overrun_threshold`` after its deadline is an overrun
       (ROBOTIS): the next deadline becomes now + ``overrun_reset``, no burst of catch-up cycles.
    2. No deadline is sooner than ``min_period`` after the last wake-up (the bus's transfer of
       one cycle: a shorter period would start a sync write before the last bulk read ended).
    3. A wake-up more than ``overrun_threshold`` after its deadline (the machine stalled the
       sleep itself) is an overrun too: the grid moves to the late wake-up, so the next deadline
       is one full period after it. Without this rule a wake-up 6.3 ms late kept the old grid
       and the next period was 1.7 ms, while the cycle's work still ended before that deadline,
       so rule 1 never saw it.
    Times are seconds; ``wake_time`` of a cycle is the monotonic time it woke up.
    """
    lockstep = False

    def __init__(self, period, spin=0.0003, overrun_threshold=0.0001, overrun_reset=0.003, min_period=0.0,
                 clock=time.monotonic, sleep=time.sleep):
        self.period = float(period)
        self.spin = float(spin)
        self.overrun_threshold = float(overrun_threshold)
        self.overrun_reset = float(overrun_reset)
        self.min_period = float(min_period)
        if not 0.0 <= self.min_period <= self.period:
            raise ConfigError('min_period %.4f s must be between 0 and the period %.4f s'
                             % (self.min_period, self.period))
        self.clock = clock
        self.sleep = sleep
        self.start = self.clock()
        self.deadline = self.start + self.period
        self.last_wake = self.start
        self.wake_time = self.start

    @classmethod
    def from_config(cls, period, settings):
        """The clock of ``manager.realtime_clock`` (config/manager.yaml): every key required."""
        keys = ('spin', 'overrun_threshold', 'overrun_reset', 'min_period')
        missing = [k for k in keys if k not in settings]
        if missing:
            raise ConfigError('manager.realtime_clock: missing %s (config/manager.yaml)' % ', '.join(missing))
        return cls(period, **{k: float(settings[k]) for k in keys})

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
        self.deadline = max(self.deadline, self.last_wake + self.min_period)
        remaining = self.deadline - self.clock()
        if remaining > self.spin:
            self.sleep(remaining - self.spin)
        wake = self.clock()
        while wake < self.deadline:
            wake = self.clock()
        late = wake - self.deadline
        if late > self.overrun_threshold:
            overrun = True
            skipped += int(late // self.period)
            self.deadline = wake
        timing = CycleTiming(wake - self.start, wake - self.last_wake, late, overrun, skipped)
        self.last_wake = self.wake_time = wake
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
