"""External wrenches on the simulated robot: pushes, in the manner of Gazebo's apply_body_wrench.

A ``BodyWrench`` is a force and a torque on one link, expressed in the axes of ``reference_frame``
(``world``, or a link of the robot), the force acting at ``reference_point`` (in the pushed link's
own frame; zero = the link's origin), from ``start`` for ``duration`` seconds of simulated time.
PyBullet forgets an external force after each step, so ``Disturbances.active(t)`` lists those to
apply at a physics step. ``check`` refuses what no simulated push should be: an unknown link or
frame, NaN or infinite values, a force over the configured maximum, a negative or too long
duration. Units: N, N.m, m, s.
"""
import math
from dataclasses import dataclass

import numpy as np

from op3_manager.errors import CommandRefused, ConfigError


class WrenchRefused(CommandRefused):
    """A requested wrench that is not applied; the message says why."""


@dataclass(frozen=True)
class BodyWrench:
    link: str
    reference_frame: str        # 'world' or a link name: the axes of force and torque
    point: tuple                # (x, y, z) m in the pushed link's frame, where the force acts
    force: tuple                # (x, y, z) N
    torque: tuple               # (x, y, z) N.m
    start: float                # s of simulated time
    duration: float             # s

    def acts_at(self, t):
        return self.start <= t + 1e-12 and t < self.start + self.duration - 1e-12

    def impulse(self):
        """|force| x duration (N.s)."""
        return float(np.linalg.norm(self.force)) * self.duration


@dataclass(frozen=True)
class DisturbanceLimits:
    max_force: float            # N
    max_torque: float           # N.m
    max_duration: float         # s

    @classmethod
    def from_config(cls, section):
        keys = ('max_force', 'max_torque', 'max_duration')
        missing = [k for k in keys if k not in section]
        if missing:
            raise ConfigError('hardware.world.disturbances: missing %s (config/hardware.yaml)' % ', '.join(missing))
        return cls(**{k: float(section[k]) for k in keys})


def check(wrench, links, limits):
    """Raise WrenchRefused with the reason when ``wrench`` must not be applied."""
    if wrench.link not in links:
        raise WrenchRefused('unknown link %r (links: %s)' % (wrench.link, ', '.join(sorted(links))))
    if wrench.reference_frame != 'world' and wrench.reference_frame not in links:
        raise WrenchRefused('unknown reference frame %r (world or a link)' % wrench.reference_frame)
    values = list(wrench.point) + list(wrench.force) + list(wrench.torque) + [wrench.start, wrench.duration]
    if not all(math.isfinite(v) for v in values):
        raise WrenchRefused('NaN or infinite values in the wrench: %s' % values)
    force, torque = float(np.linalg.norm(wrench.force)), float(np.linalg.norm(wrench.torque))
    if force > limits.max_force:
        raise WrenchRefused('a force of %.1f N is over the %.0f N a push may have' % (force, limits.max_force))
    if torque > limits.max_torque:
        raise WrenchRefused('a torque of %.1f N.m is over the %.0f N.m a push may have' % (torque, limits.max_torque))
    if wrench.duration < 0.0 or wrench.duration > limits.max_duration:
        raise WrenchRefused('a duration of %.3f s is outside [0, %.1f] s' % (wrench.duration, limits.max_duration))


class Disturbances:
    """The wrenches requested and not over yet."""

    def __init__(self, limits):
        self.limits = limits
        self.pending = []

    def add(self, wrench, links):
        check(wrench, links, self.limits)
        self.pending.append(wrench)

    def active(self, t):
        """The wrenches acting at simulated time t (s); those over are forgotten."""
        self.pending = [w for w in self.pending if t < w.start + w.duration - 1e-12]
        return [w for w in self.pending if w.acts_at(t)]

    def clear(self):
        self.pending = []
