"""Leg odometry: where the feet and the torso are in ``odom``, from the encoders and the IMU.

The odom frame is fixed when the robot is first seen: origin between the soles, x along the
left sole, z up, the ground at z = 0; it persists from walk to walk (fixed again after a
simulation reset). The feet (``feet``: side -> 4x4 odom pose of each sole) are placed at each
landing through the measured leg chain from the support sole, whose yaw is re-read from the IMU
(a support foot that turned on the floor); the torso's pose is the chain from the sole on the
ground at its odom pose, with the IMU's orientation, its yaw relative to the IMU's yaw when odom
was fixed. A support foot sliding on the floor, which the chain cannot see, is followed while a
walk runs by the slip observer (slip_observer.py: the IMU's acceleration against the chain),
when one is given. Units: m, rad.
"""
import numpy as np

from op3_manager.modules.footsteps import Footstep, blend_angle
from op3_manager.robot.geometry import pose_matrix, yaw_matrix
from op3_manager.robot.kinematics import matrix_from_quaternion, yaw_of


def flat(pose):
    """A sole pose put flat on the ground: its yaw and x, y only."""
    return pose_matrix([pose[0, 3], pose[1, 3], 0.0], yaw_of(pose))


def footstep(side, pose):
    return Footstep(side, float(pose[0, 3]), float(pose[1, 3]), yaw_of(pose))


class LegOdometry:
    def __init__(self, kinematics, imu_link, slip=None):
        """``kinematics``: robot/kinematics.Kinematics; ``imu_link``: the IMU's link name;
        ``slip``: a SlipObserver (None: the support sole is taken to be fixed)."""
        self.kin = kinematics
        self.imu_link = imu_link
        self.slip = slip
        self.feet = None              # side -> 4x4 odom pose of each sole, as odometry has them
        self.last_q = None            # the last measured joints seen (rad, model order)
        self.last_yaw = None          # rad, odom: the torso's yaw from the last torso_pose (IMU)
        self.last_step = None         # (side, m): the last landing's advance on its support foot, leg chain
        self._imu_yaw_offset = None
        self._reanchor_calls = 0

    def seen(self):
        """Whether the robot has been seen (joints read or feet placed)."""
        return self.last_q is not None or self.feet is not None

    def reset(self, settle_calls=30):
        """The world put the robot somewhere else: odom is fixed again where the feet stand, over
        the next ``settle_calls`` torso_pose calls (the joints read in the cycle of the reset are
        still the old pose's)."""
        self.feet = None
        self._imu_yaw_offset = None
        self._reanchor_calls = int(settle_calls)

    def anchor(self, q):
        """Fix the odom frame: origin between the soles, x along the left sole."""
        right_in_left = self.kin.support_task(q, 'left').swing_pose
        mid = 0.5 * right_in_left[:2, 3]
        odom_from_left = pose_matrix([-mid[0], -mid[1], 0.0], 0.0)
        self.feet = {'left': odom_from_left, 'right': odom_from_left @ flat(right_in_left)}
        self._imu_yaw_offset = None

    def start_feet(self, q):
        """The feet (Footsteps, odom) a new walk starts from: the left sole where odometry last
        had it, the right where the leg chain of joints q puts it from the left (flat)."""
        if self.feet is None:
            self.anchor(q)
        left_pose = self.feet['left']
        if q is None:
            right_pose = self.feet['right']
        else:
            right_pose = left_pose @ flat(self.kin.support_task(q, 'left').swing_pose)
        return footstep('left', left_pose), footstep('right', right_pose)

    def stance(self):
        """(x, y, yaw) in odom of the point between the soles."""
        if self.feet is None:
            if self.last_q is None:
                return 0.0, 0.0, 0.0
            self.anchor(self.last_q)
        left, right = self.feet['left'], self.feet['right']
        return (0.5 * float(left[0, 3] + right[0, 3]), 0.5 * float(left[1, 3] + right[1, 3]),
                blend_angle(yaw_of(left), yaw_of(right), 0.5))

    def torso_pose(self, q, imu_quaternion, side):
        """The torso's (body_link's) 4x4 odom pose from joints q, the IMU's (x, y, z, w) (None:
        the chain's orientation) and the sole on the ground, ``side``."""
        q = np.asarray(q, dtype=float)
        self.last_q = q
        if self.feet is None or self._reanchor_calls > 0:
            self._reanchor_calls = max(self._reanchor_calls - 1, 0)
            self.anchor(q)
        sole = self.feet[side]
        frames = self.kin.frames(q)
        pose = sole @ self.kin.sole_from_base(q, side, frames)
        rotation = self.imu_torso_rotation(q, imu_quaternion, pose, frames)
        if rotation is not None:
            pose[:3, :3] = rotation
        self.last_yaw = yaw_of(pose)
        return pose

    def odom_from_imu_world(self):
        """The rotation (3x3) from the IMU's own world axes to odom's: the yaw offset fixed the
        first time the torso's pose was asked for (the identity before)."""
        return np.eye(3) if self._imu_yaw_offset is None else yaw_matrix(-self._imu_yaw_offset)

    def imu_in_odom(self, imu_quaternion):
        """imu_link's orientation in odom axes (3x3) from the IMU's (x, y, z, w)."""
        return self.odom_from_imu_world() @ matrix_from_quaternion(imu_quaternion)

    def imu_torso_rotation(self, q, imu_quaternion, chain_pose, frames=None):
        """The torso's odom orientation from the IMU (None without one): imu_link's orientation
        turned into body_link's, its yaw made relative by the offset fixed the first time
        (against the chain's odom pose ``chain_pose`` then)."""
        if imu_quaternion is None:
            return None
        imu_in_body = self.kin.link_pose(q, self.imu_link, frames=frames)[:3, :3]
        body_in_imu_world = matrix_from_quaternion(imu_quaternion) @ imu_in_body.T
        if self._imu_yaw_offset is None:
            self._imu_yaw_offset = yaw_of(body_in_imu_world) - yaw_of(chain_pose)
        return self.odom_from_imu_world() @ body_in_imu_world

    def measure_landing(self, q, root, landed, imu_quaternion):
        """A landing: the root sole's odom yaw from the IMU's torso yaw less the chain's torso
        yaw over that sole (a sole that turned on the ground, turned about its centre), then the
        landed sole through the leg chain of joints q from it, flat on the ground."""
        frames = self.kin.frames(q)
        measured = self.kin.support_task(q, root, frames)
        chain = self.feet[root].copy()
        chain[:3, :3] = chain[:3, :3] @ measured.torso_rotation
        rotation = self.imu_torso_rotation(q, imu_quaternion, chain, frames)
        if rotation is not None:
            root_yaw = yaw_of(rotation) - yaw_of(measured.torso_rotation)
            self.feet[root] = pose_matrix(self.feet[root][:3, 3], root_yaw)
        self.feet[landed] = self.feet[root] @ flat(measured.swing_pose)
        self.last_step = (landed, float(measured.swing_pose[0, 3]))

    def restart_slip(self):
        """A walk starts from the feet odometry has now: the slip observer starts again."""
        if self.slip is not None:
            self.slip.restart()

    def allow_slip(self):
        """The walk saw a push: the support sole may slide for a while (slip_observer.py)."""
        if self.slip is not None:
            self.slip.allow()

    def follow_support(self, q, imu_quaternion, specific_force, side):
        """One cycle of a walk, sole ``side`` on the ground (the controller's root): the slip
        observer's estimate of where the support sole is replaces its odom (x, y); when the
        support passes to another sole while a slide is allowed (after a push), that sole is
        placed from the IMU's estimate, otherwise where its landing put it. Needs the
        IMU (its (x, y, z, w) and specific force, m/s^2 in imu_link axes) and its yaw fixed
        against odom (the first torso_pose call); does nothing without them."""
        if self.slip is None or imu_quaternion is None or specific_force is None or self._imu_yaw_offset is None:
            return
        frames = self.kin.frames(q)
        imu_pose = self.kin.link_pose(q, self.imu_link, frames=frames)
        odom_from_imu = self.imu_in_odom(imu_quaternion)
        odom_from_body = odom_from_imu @ imu_pose[:3, :3].T

        def imu_from_sole(s):
            return (odom_from_body @ (imu_pose[:3, 3] - frames[self.kin.sole_index[s], :3, 3]))[:2]

        slip = self.slip
        slip.watch_tilt(odom_from_body[2, 2])
        if slip.side is None:
            slip.start(side, self.feet[side][:2, 3], imu_from_sole(side))
            return
        acceleration = odom_from_imu @ np.asarray(specific_force, dtype=float)
        self.feet[slip.side][:2, 3] = slip.step(acceleration[:2], imu_from_sole(slip.side))
        if side == slip.side:
            return
        if slip.sliding():
            self.feet[side][:2, 3] = slip.switch(side, imu_from_sole(side))
        else:
            slip.rebase(side, self.feet[side][:2, 3], imu_from_sole(side))
