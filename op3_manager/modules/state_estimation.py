"""The CoM and its divergent component (DCM) from what the OP3 measures: encoders and IMU.

``measured_com``: the whole-body CoM in the sole frame of the foot on the ground, from the leg
chain of the measured joints, turned by the tilt the IMU sees beyond what the chain explains
(a sole rolling on its edge: the chain thinks the sole is flat), then placed in odom by that
sole's odom pose. ``CoMEstimator``: per horizontal axis the CoM position and a low-passed
velocity (first-order filter of the cycle-to-cycle difference), the DCM xi = c + c'/omega, and a
slowly adapting bias: the servos' give under the body's weight puts the measured CoM steadily
ahead of the commanded one (about 1.4 cm in the demonstration), which a loop closed on the raw
measurement turns into a runaway; the bias, a low-pass of (measured - predicted) with time
constant ``bias_time_constant``, absorbs it while a push (a change faster than the bias) shows.
Frames: odom (x, y); units: m, m/s, s.
"""
import functools
import math

import numpy as np

from op3_manager.modules.measured_com_kernel import CompiledMeasuredCom
from op3_manager.robot.kinematics import cross, matrix_from_quaternion, skew


def rotation_between(a, b):
    """The smallest rotation taking unit vector a to unit vector b."""
    v = cross(a, b)
    c = float(np.dot(a, b))
    if np.linalg.norm(v) < 1e-12:
        return np.eye(3)
    k = skew(v)
    return np.eye(3) + k + k @ k / (1.0 + c)


def measured_com(support_com, sole_pose, imu_quaternion=None):
    """The CoM in odom (3-vector) from the measured joints' (CoM, torso rotation) in the sole's
    frame (robot/kinematics.support_com), the sole's 4x4 odom pose and the IMU's (x, y, z, w)
    orientation (None: the chain alone). Through measured_com_kernel.py where it gives this
    function's numpy to the bit on this machine."""
    kernel = compiled_measured_com()
    com_in_sole, torso_rotation = support_com
    if kernel is not None and kernel.handles(com_in_sole, torso_rotation, sole_pose):
        return kernel.measured_com(com_in_sole, torso_rotation, sole_pose, imu_quaternion)
    return numpy_measured_com(support_com, sole_pose, imu_quaternion)


@functools.lru_cache(maxsize=None)
def compiled_measured_com():
    """The compiled measured_com, or None where it cannot be had or does not match numpy here;
    built and checked once a process, at the first call (the walking module makes it when it is
    built)."""
    kernel = CompiledMeasuredCom.build()
    return kernel if kernel is not None and kernel.matches(numpy_measured_com) else None


def numpy_measured_com(support_com, sole_pose, imu_quaternion=None):
    """measured_com in numpy: its reference, and its path for other operand layouts."""
    com_in_sole, torso_rotation = support_com
    if imu_quaternion is not None:
        imu = matrix_from_quaternion(imu_quaternion)
        up_measured = imu.T[:, 2]                    # the vertical in torso axes, from the IMU
        up_chain = torso_rotation.T[:, 2]            # the sole's normal in torso axes, from the chain
        tilt = rotation_between(up_chain, up_measured)
        com_in_sole = torso_rotation @ tilt.T @ torso_rotation.T @ com_in_sole
    return (sole_pose @ np.append(com_in_sole, 1.0))[:3]


class CoMEstimator:
    """Per axis (x, y): position, filtered velocity, DCM and bias of the measured CoM."""

    def __init__(self, omega, dt, velocity_filter, bias_time_constant):
        self.omega = float(omega)
        self.dt = float(dt)
        self.alpha = float(velocity_filter)
        self.bias_rate = 0.0 if bias_time_constant <= 0.0 else min(1.0, dt / float(bias_time_constant))
        self.reset()

    def reset(self):
        self.position = None           # (2,) m
        self.velocity = np.zeros(2)    # (2,) m/s
        self.bias = np.zeros(2)        # (2,) m: measured less predicted, slowly
        self._previous = None

    def update(self, com_xy, predicted_xy=None):
        """One cycle's measured CoM (x, y); ``predicted_xy`` (the controller's own CoM) feeds
        the bias. Returns the bias-corrected (position, velocity)."""
        com_xy = np.asarray(com_xy, dtype=float)[:2]
        if self._previous is not None:
            self.velocity += self.alpha * ((com_xy - self._previous) / self.dt - self.velocity)
        self._previous = com_xy.copy()
        self.position = com_xy
        if predicted_xy is not None:
            self.bias += self.bias_rate * (com_xy - np.asarray(predicted_xy, dtype=float)[:2] - self.bias)
        return self.position - self.bias, self.velocity.copy()

    def dcm(self):
        """The bias-corrected DCM (x, y), m."""
        return self.position - self.bias + self.velocity / self.omega


def lip_omega(height, gravity):
    return math.sqrt(float(gravity) / float(height))
