"""The DCM stabilizer (off by default): the CoM task's target moved by the measured disturbance.

It sits between the IS-MPC's reference and the kinematic controller, at the 8 ms cycle. The
disturbance observer (disturbance_observer.py) gives the measured CoM's deviation from the
command it follows, lag included, and that deviation's DCM ``e`` (m). Beyond a dead zone, ``e``
drives an offset of the CoM target along it (an admittance: the CoM gives way to the push
instead of the stiff servos resisting it until the soles roll), ``gain`` m per m, per axis of
the support sole (forward, sideways), first order with ``time_constant`` s, at most
``max_offset`` m. The MPC's own state is left alone (a plan that follows a stiff robot's push
chases its rebound: docs/design-notes.md). The walking module hands the observer the command
with the offset in it, so that what the observer measures stays the push, not this law's own
action. What it does to pushes (it lowers the torso's tilt under a 1 N s push and lowers the
largest push survived in several cases) is in docs/design-notes.md, "The DCM stabilizer".
Frames: odom for the disturbance and the offset, the support sole's yaw for the axes.
Units: m, m/s, s, rad.
"""
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class DcmStabilizerParams:
    enabled: bool
    gain: tuple             # (forward, sideways) m of CoM target per m of DCM beyond the dead zone
    dead_zone: tuple        # m, (forward, sideways) of the disturbance's DCM that changes nothing
    time_constant: float    # s: the offset follows its target this quickly (0: at once)
    max_offset: tuple       # m, (forward, sideways)


def _rotate(vector, yaw):
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([c * vector[0] - s * vector[1], s * vector[0] + c * vector[1]])


class DcmStabilizer:
    def __init__(self, params, dt):
        """``params`` a DcmStabilizerParams, ``dt`` (s) the control cycle."""
        self.dt = float(dt)
        self.rate = 1.0 if params.time_constant <= 0.0 else min(1.0, self.dt / float(params.time_constant))
        self.gain = np.asarray(params.gain, dtype=float)
        self.dead_zone = np.asarray(params.dead_zone, dtype=float)
        self.max_offset = np.asarray(params.max_offset, dtype=float)
        self.offset = np.zeros(2)     # m, odom: the CoM target's offset of the last update
        self.velocity = np.zeros(2)   # m/s, odom: its rate

    def target(self, dcm, yaw):
        """The offset (m, (2,) odom) the law asks for a disturbance's DCM (m, (2,) odom) with the
        support sole at ``yaw`` (rad): along the excess over the dead zone, per sole axis."""
        local = _rotate(np.asarray(dcm, dtype=float), -yaw)
        excess = np.sign(local) * np.maximum(np.abs(local) - self.dead_zone, 0.0)
        return _rotate(np.clip(self.gain * excess, -self.max_offset, self.max_offset), yaw)

    def update(self, dcm, yaw):
        """This cycle's offset (m, (2,) odom) and its rate (m/s), from the disturbance's DCM."""
        previous = self.offset
        self.offset = previous + self.rate * (self.target(dcm, yaw) - previous)
        self.velocity = (self.offset - previous) / self.dt
        return self.offset, self.velocity
