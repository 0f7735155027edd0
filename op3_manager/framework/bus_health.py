"""Lost status packets, counted and reported once a window instead of once a packet.

A real bus loses a packet now and then; a user wants the rate and which servos, not a line
per packet. ``PacketLossMonitor.record`` takes each cycle's list of joints whose status packet
did not arrive; at the end of every window (a whole number of cycles) it closes the window's
figures (``LossWindow``) and returns a status (level, text) when the picture changed: losses
started, their rate moved by more than ``change_ratio`` of the last reported rate, the set of
servos that did not answer at all changed, or the losses stopped. Rates are fractions of the
packets expected (joints x cycles).
"""
from dataclasses import dataclass, field

from op3_manager.errors import ConfigError
from op3_manager.framework.module import STATUS_INFO, STATUS_WARN


@dataclass(frozen=True)
class LossWindow:
    """One window's figures: packets lost, expected, by joint, and the servos that never answered."""
    lost: int
    expected: int
    seconds: float
    by_joint: dict = field(default_factory=dict)
    silent: tuple = ()

    @property
    def rate(self):
        return self.lost / self.expected if self.expected else 0.0

    def describe(self):
        worst = sorted(self.by_joint.items(), key=lambda kv: (-kv[1], kv[0]))[:3]
        text = ('status packets lost: %.1f %% over the last %.1f s (%d of %d; most from %s); the last values are kept'
                % (100.0 * self.rate, self.seconds, self.lost, self.expected,
                   ', '.join('%s %d' % kv for kv in worst)))
        if self.silent:
            text += '; no answer at all from %s' % ', '.join(self.silent)
        return text


class PacketLossMonitor:
    def __init__(self, joint_names, window_cycles, cycle_seconds, change_ratio):
        if int(window_cycles) < 1 or float(change_ratio) <= 0.0:
            raise ConfigError('bus loss report: window_cycles >= 1 and change_ratio > 0')
        self.joint_names = list(joint_names)
        self.window_cycles = int(window_cycles)
        self.cycle_seconds = float(cycle_seconds)
        self.change_ratio = float(change_ratio)
        self.total_lost = 0
        self.reports = 0   # statuses returned so far
        self.last_window = LossWindow(0, 0, 0.0)
        self._reported = LossWindow(0, 0, 0.0)
        self._cycles = 0
        self._by_joint = {}

    @classmethod
    def from_config(cls, section, joint_names, cycle_seconds):
        """From ``manager.bus_loss_report`` (config/manager.yaml): window (s), change_ratio."""
        missing = [k for k in ('window', 'change_ratio') if k not in section]
        if missing:
            raise ConfigError('manager.bus_loss_report: missing %s (config/manager.yaml)' % ', '.join(missing))
        return cls(joint_names, round(float(section['window']) / cycle_seconds), cycle_seconds,
                   float(section['change_ratio']))

    def record(self, lost):
        """One cycle's joints without a status packet; (level, text) when a window closes with news."""
        self._cycles += 1
        for name in lost:
            self._by_joint[name] = self._by_joint.get(name, 0) + 1
        self.total_lost += len(lost)
        if self._cycles < self.window_cycles:
            return None
        silent = tuple(n for n in self.joint_names if self._by_joint.get(n, 0) == self._cycles)
        window = LossWindow(sum(self._by_joint.values()), self._cycles * len(self.joint_names),
                            self._cycles * self.cycle_seconds, dict(self._by_joint), silent)
        self.last_window = window
        self._cycles, self._by_joint = 0, {}
        return self._news(window)

    def summary(self):
        """The run's figures: packets lost in all, statuses reported, the last window's rate."""
        return {'lost': self.total_lost, 'reports': self.reports, 'last_window_rate': self.last_window.rate}

    def _news(self, window):
        before = self._reported
        if window.lost == 0:
            if before.lost == 0:
                return None
            self._reported = window
            self.reports += 1
            return STATUS_INFO, 'no status packet lost over the last %.1f s (%d lost in all)' % (window.seconds,
                                                                                                self.total_lost)
        moved = before.lost == 0 or abs(window.rate - before.rate) > self.change_ratio * before.rate
        if not moved and window.silent == before.silent:
            return None
        self._reported = window
        self.reports += 1
        return STATUS_WARN, window.describe()
