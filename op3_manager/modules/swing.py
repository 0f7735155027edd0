"""The swing foot's trajectory over one single-support phase (world frame, m, rad, s).

x, y and yaw: third-order polynomials from lift-off to touch-down with zero velocity at both
ends. z: h * 64 s^3 (1 - s)^3, which rises to the swing height h at mid-swing and has zero
velocity and acceleration at lift-off and touch-down, so the sole lands flat and gently.
"""
import numpy as np

from op3_manager.modules.trajectory import cubic_blend
from op3_manager.robot.kinematics import wrap_angle


def swing_height_profile(s):
    """(z / h, dz/ds / h) of the swing height profile at phase s in [0, 1]."""
    s = min(max(s, 0.0), 1.0)
    return 64.0 * s ** 3 * (1.0 - s) ** 3, 64.0 * (3 * s ** 2 * (1 - s) ** 3 - 3 * s ** 3 * (1 - s) ** 2)


def swing_pose(start, target, height, t, duration, lead=0.0):
    """(x, y, z, yaw) and their rates at time t of a swing from ``start`` to ``target``
    (Footsteps) lasting ``duration``. ``lead`` (s): the horizontal motion (x, y, yaw) ends that
    much before touch-down, so that a servo that lags its goal still arrives over the footstep
    before the sole comes down; the height profile keeps the full duration."""
    horizontal = max(duration - lead, 1e-6)
    s, ds = cubic_blend(t, horizontal)
    d_yaw = wrap_angle(target.yaw - start.yaw)
    pos = np.array([start.x + s * (target.x - start.x), start.y + s * (target.y - start.y), 0.0, start.yaw + s * d_yaw])
    vel = np.array([ds * (target.x - start.x), ds * (target.y - start.y), 0.0, ds * d_yaw])
    phase = min(max(t / duration, 0.0), 1.0) if duration > 0 else 1.0
    z, dz = swing_height_profile(phase)
    pos[2] = height * z
    vel[2] = height * dz / duration if duration > 0 and 0.0 < t < duration else 0.0
    return pos, vel
