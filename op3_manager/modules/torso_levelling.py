"""Torso levelling: the torso's target turned back against the support sole's measured tilt.

The kinematic controller keeps the torso upright relative to the support sole, which a push rolls
onto its edge: the torso then leans with the sole. What the robot can measure of that tilt is
the sole's normal in the world from the IMU's orientation and the leg chain of the measured
joints. Beyond ``dead_zone_deg``, ``gain`` of the tilt, at most ``cap_deg``, turns the torso's
target back about the horizontal axis that levels the normal. Undisturbed walks stay inside the
dead zone. What it does to pushes (every 1.0 N s sideways push while walking tilts less; the
largest pushes survived move within one bisection step; uncapped it loses half of them) is in
docs/design-notes.md, "Levelling against the support sole's measured tilt".
Frames: world (the IMU's); units: rad.
"""
import math
from dataclasses import dataclass

import numpy as np

from op3_manager.robot.kinematics import cross, skew

_UP = np.array([0.0, 0.0, 1.0])


@dataclass(frozen=True)
class TorsoLevellingParams:
    enabled: bool
    gain: float             # share of the sole's tilt beyond the dead zone turned back
    dead_zone_deg: float    # deg of the sole's tilt that changes nothing
    cap_deg: float          # deg: the largest turn


def axis_angle_matrix(axis, angle):
    """The rotation of ``angle`` (rad) about the unit ``axis`` (Rodrigues)."""
    k = skew(axis)
    return np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)


class TorsoLevelling:
    def __init__(self, params):
        """``params`` a TorsoLevellingParams."""
        self.gain = float(params.gain)
        self.dead_zone = math.radians(float(params.dead_zone_deg))
        self.cap = math.radians(float(params.cap_deg))

    def correction(self, sole_normal):
        """The world rotation (3x3) to put before the torso's target, from the support sole's
        normal in the world (a unit 3-vector): about the horizontal axis that takes the normal
        to the vertical, by min(gain x (tilt - dead zone), cap); the identity within the dead zone."""
        normal = np.asarray(sole_normal, dtype=float)
        axis = cross(normal, _UP)
        sine = float(np.linalg.norm(axis))
        tilt = math.atan2(sine, float(normal @ _UP))
        if tilt <= self.dead_zone or sine < 1e-12:
            return np.eye(3)
        return axis_angle_matrix(axis / sine, min(self.gain * (tilt - self.dead_zone), self.cap))
