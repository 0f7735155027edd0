"""Ankle ZMP control: the stance ankles' goals turned so that the centre of pressure follows the
MPC's ZMP.

The OP3 has no foot force sensors. What it can know of its ZMP is the linear inverted pendulum's
ZMP of what it measures (``estimated_zmp``): the whole-body CoM c from the leg chain of the
support sole and the IMU (state_estimation.measured_com) and the IMU's acceleration a, in odom
axes, p = c - h a / g (h the LIP's height). Walking undisturbed, that estimate low-passed follows
the contact forces' ZMP to 0.7 cm (mean distance; docs/design-notes.md, "Ankle ZMP control on
the estimated ZMP").

``AnkleZmpControl`` low-passes the error p - p_mpc (``time_constant``) and asks the stance soles
for a centre-of-pressure shift of ``-gain`` x that error (per axis of the support sole: forward,
sideways), at most ``max_shift``. A position-controlled ankle realizes a shift directly: a goal
offset dq on an ankle joint of axis u (world) changes its torque on the sole by k dq (k the
legs' stiffness), which the ground answers by moving the sole's centre of pressure by s with
s x z = -(k dq / F) u (F the weight the sole carries). So each stance ankle joint gets
dq = -(F / k) u . (s x z), F its sole's share of the weight (the double support's share from
where the MPC's ZMP is). It acts at once, where a CoM correction would wait for the servos' lag.
Frames: odom for the ZMPs and the shift, the support sole's yaw for the gains' axes, body_link
for the joints' axes. Units: m, s, N, N.m/rad, rad.
"""
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class AnkleZmpControlParams:
    enabled: bool
    gain: tuple             # (forward, sideways): m of centre-of-pressure shift per m of ZMP error
    time_constant: float    # s: the ZMP error's first-order low-pass
    max_shift: tuple        # m, (forward, sideways)
    double_support: bool    # also in double support (both soles, each by its share of the weight)


def estimated_zmp(com, specific_force, odom_from_imu, height, gravity):
    """The LIP's ZMP (x, y in odom, m) of the measured CoM ``com`` (odom, m) and the IMU's
    ``specific_force`` (m/s^2, imu_link axes; +g up at rest), with the IMU's orientation in odom
    ``odom_from_imu`` (3x3): c - height a / gravity, a the acceleration in odom (gravity removed)."""
    acceleration = odom_from_imu @ np.asarray(specific_force, dtype=float) - np.array([0.0, 0.0, gravity])
    return np.asarray(com, dtype=float)[:2] - (float(height) / float(gravity)) * acceleration[:2]


def _rotate(vector, yaw):
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([c * vector[0] - s * vector[1], s * vector[0] + c * vector[1]])


class AnkleZmpControl:
    def __init__(self, params, dt, stiffness):
        """``params`` an AnkleZmpControlParams, ``dt`` (s) the control cycle, ``stiffness``
        (N.m/rad) the leg servos' (kinematic_control.deflection_compensation's)."""
        self.gain = np.asarray(params.gain, dtype=float)
        self.max_shift = np.asarray(params.max_shift, dtype=float)
        self.rate = 1.0 if params.time_constant <= 0.0 else min(1.0, float(dt) / float(params.time_constant))
        self.stiffness = float(stiffness)
        self.estimate = None       # (2,) m, odom: the last estimated ZMP
        self.error = None          # (2,) m, odom: the low-passed error of the estimated ZMP
        self.shift = np.zeros(2)   # (2,) m, odom: the centre-of-pressure shift of the last update

    def update(self, estimated, commanded, yaw):
        """This cycle's shift (m, (2,) odom) from the estimated ZMP and the MPC's (odom x, y),
        the support sole at ``yaw`` (rad)."""
        self.estimate = np.asarray(estimated, dtype=float)[:2].copy()
        error = self.estimate - np.asarray(commanded, dtype=float)[:2]
        self.error = error if self.error is None else self.error + self.rate * (error - self.error)
        local = np.clip(-self.gain * _rotate(self.error, -yaw), -self.max_shift, self.max_shift)
        self.shift = _rotate(local, yaw)
        return self.shift

    def joint_offsets(self, shift, odom_from_body, ankle_axes, weight):
        """{joint: goal offset (rad)} for the ``shift`` (m, (2,) odom): ``ankle_axes`` {joint:
        its axis in body_link axes} of one stance sole, which carries ``weight`` N;
        ``odom_from_body`` (3x3) the torso's orientation."""
        shift_cross_up = np.array([shift[1], -shift[0], 0.0])   # s x z, odom
        scale = -float(weight) / self.stiffness
        return {name: scale * float((odom_from_body @ axis) @ shift_cross_up) for name, axis in ankle_axes.items()}
