"""Whole-body kinematics of the OP3 for the control loop, batched in numpy.

Frames: ``frames(q)`` gives every link's frame in the base frame (``body_link``);
``support_task`` expresses the task quantities (whole-body CoM, torso orientation, swing sole
pose) and their Jacobians in the *support sole's* frame, as the walking controller needs them:
the support sole is taken as fixed and the robot as a tree rooted there.
Units: metres, radians, kilograms. Joint vectors ``q`` are in RobotModel.joint_names order.

Why not KDL here: KdlChains (kdl_tree.py) gives the same poses through PyKDL, but its Python
object overhead (a few microseconds per frame) is too slow for an 8 ms cycle that needs all
27 link frames; this module does the same tree walk level by level on stacked arrays.
"""
import math
from dataclasses import dataclass

import numpy as np

from op3_manager.robot.kinematics_kernel import CompiledKinematics


def cross(a, b):
    """a x b of 3-vectors or (n, 3) rows: np.cross's own products and differences (the same to
    the bit) without its per-call cost, which for a few vectors is most of the time."""
    a, b = np.asarray(a), np.asarray(b)
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[..., 0] = a1 * b2 - a2 * b1
    out[..., 1] = a2 * b0 - a0 * b2
    out[..., 2] = a0 * b1 - a1 * b0
    return out


def skew(v):
    """The cross-product matrix of a 3-vector: skew(a) @ b = a x b."""
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def _origin_matrix(origin):
    """4x4 of a urdf_parser_py Pose (xyz, rpy with R = Rz(yaw) Ry(pitch) Rx(roll))."""
    m = np.eye(4)
    if origin is None:
        return m
    roll, pitch, yaw = origin.rpy if origin.rpy is not None else (0.0, 0.0, 0.0)
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw)
    m[:3, :3] = [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                 [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                 [-sp, cp * sr, cp * cr]]
    m[:3, 3] = origin.xyz if origin.xyz is not None else (0.0, 0.0, 0.0)
    return m


def inverse_transform(t):
    """Inverse of a 4x4 rigid transform."""
    out = np.eye(4)
    out[:3, :3] = t[:3, :3].T
    out[:3, 3] = -t[:3, :3].T @ t[:3, 3]
    return out


@dataclass
class SupportTask:
    """Task quantities in the support sole's frame, Jacobian columns in leg-joint order
    (left leg then right leg, RobotModel.leg_joints).

    com: whole-body CoM (m); torso_rotation: body_link orientation (3x3);
    swing_pose: the swing sole's pose (4x4); jacobian: 12x12 stacked
    [CoM velocity; torso angular velocity; swing sole linear; swing sole angular].
    """
    support: str
    com: np.ndarray
    torso_rotation: np.ndarray
    torso_position: np.ndarray
    swing_pose: np.ndarray
    jacobian: np.ndarray
    support_pose_in_base: np.ndarray

    @property
    def com_jacobian(self):
        return self.jacobian[0:3]

    @property
    def torso_jacobian(self):
        return self.jacobian[3:6]

    @property
    def swing_jacobian(self):
        return self.jacobian[6:12]


class Kinematics:
    """Precomputed tree of the model's URDF; all per-cycle work is array arithmetic: compiled
    (kinematics_kernel.py) where the kernels give this numpy's results to the bit on this
    machine, checked when it is built (``compiled``), else this module's numpy."""

    def __init__(self, model, compiled=True):
        robot = model.urdf
        children = {}
        for joint in robot.joints:
            children.setdefault(joint.parent, []).append(joint)
        links_by_name = {link.name: link for link in robot.links}
        root = robot.get_root()
        order, parent, joint_of = [root], [-1], [None]
        i = 0
        while i < len(order):  # breadth first: parents before children
            for joint in children.get(order[i], []):
                order.append(joint.child)
                parent.append(i)
                joint_of.append(joint)
            i += 1
        n = len(order)
        self.model = model
        self.link_names = order
        self.link_index = {name: k for k, name in enumerate(order)}
        self.parent = np.array(parent)
        self.origin = np.tile(np.eye(4), (n, 1, 1))
        self.axis = np.zeros((n, 3))
        self.q_index = -np.ones(n, dtype=int)
        for k, joint in enumerate(joint_of):
            if joint is None:
                continue
            self.origin[k] = _origin_matrix(joint.origin)
            if joint.type in ('revolute', 'continuous'):
                self.axis[k] = np.asarray(joint.axis, dtype=float) / np.linalg.norm(joint.axis)
                if joint.name in model.joint_index:
                    self.q_index[k] = model.joint_index[joint.name]
        self.revolute = np.nonzero(self.q_index >= 0)[0]
        self._k1 = np.array([skew(a) for a in self.axis])
        self._k2 = self._k1 @ self._k1
        # the forward kinematics' constants: the revolute links' joint indices, Rodrigues terms
        # and fixed rotations
        self._revolute_q = self.q_index[self.revolute]
        self._eye3, self._eye4 = np.eye(3), np.eye(4)
        self._k1_revolute = self._k1[self.revolute]
        self._k2_revolute = self._k2[self.revolute]
        self._origin_rotation_revolute = self.origin[self.revolute, :3, :3]
        # the tree's products by pointer jumping: each round every link not yet expressed in the
        # base takes its pointer's accumulated transform on its left and points to that link's
        # pointer, so a depth of d takes ceil(log2 d) rounds (7 levels: 3 rounds, not 7)
        self._jumps = []
        pointer = self.parent.copy()
        while (pointer > 0).any():
            links = np.nonzero(pointer > 0)[0]
            self._jumps.append((links, pointer[links].copy()))
            pointer[links] = pointer[pointer[links]]
        self.mass = np.zeros(n)
        self.cog = np.zeros((n, 4))
        self.cog[:, 3] = 1.0
        for k, name in enumerate(order):
            inertial = links_by_name[name].inertial
            if inertial is not None:
                self.mass[k] = inertial.mass
                self.cog[k, :3] = inertial.origin.xyz if inertial.origin is not None else 0.0
        self.total_mass = float(self.mass.sum())
        self._cog_columns = self.cog[:, :, None]
        self._mass_column = self.mass[:, None]
        # distal[k, l] = 1 when link l is in the subtree of link k (k included)
        self.distal = np.zeros((n, n))
        for k in range(n):
            j = k
            while j >= 0:
                self.distal[j, k] = 1.0
                j = self.parent[j]
        # each leg: link indices of its joints (the joint moving link k), base to foot
        self.leg_links = {side: np.array([self.link_index[_child_of(robot, name)] for name in names])
                          for side, names in model.legs.items()}
        # Jacobian columns: the leg joints' links, left leg then right leg
        self.leg_cols = np.concatenate([self.leg_links['left'], self.leg_links['right']])
        self.support_mask = {'left': np.arange(12) < 6, 'right': np.arange(12) >= 6}
        # the support task's constants: the columns' subtrees and axes; per support, the mass each
        # column moves and the sign of its axis (a support joint moves all but its distal part)
        self._distal_cols = self.distal[self.leg_cols]
        self._axis_cols = self.axis[self.leg_cols, :, None]
        sub_mass = self._distal_cols @ self.mass
        self._moving_mass = {side: np.where(mask, self.total_mass - sub_mass, sub_mass)[:, None]
                             for side, mask in self.support_mask.items()}
        self._axis_sign = {side: np.where(mask, -1.0, 1.0)[:, None] for side, mask in self.support_mask.items()}
        self._support_columns = {side: mask[:, None] for side, mask in self.support_mask.items()}
        self.sole_index = {side: self.link_index[link] for side, link in model.sole_links.items()}
        self.base_index = self.link_index[model.base_link]
        self._frames_kept, self._tasks_kept = {}, {}  # the last results, by joints (and support)
        kernels = CompiledKinematics.build(self) if compiled else None
        if kernels is not None and not kernels.matches(self, self._numpy_frames, self._numpy_support_task):
            kernels = None
        self.compiled = kernels

    # ------------------------------------------------------------------ forward kinematics
    def frames(self, q):
        """(n_links, 4, 4) frame of every link in the base frame, for joint vector q (rad).
        Read-only: the last results are kept and given again for the same q (a cycle asks for
        the measured joints' frames several times: the walking module, the kinematic control,
        the odometry)."""
        q = np.asarray(q, dtype=float)
        return self._frames_of(q, q.tobytes())

    def _frames_of(self, q, key):
        out = self._frames_kept.get(key)
        if out is None:
            out = self._compute_frames(q)
            out.flags.writeable = False
            self._keep(self._frames_kept, key, out)
        return out

    KEPT = 4  # results kept per kind: a walking cycle asks for the measured, commanded and task joints'

    def _keep(self, kept, key, value):
        kept[key] = value
        if len(kept) > self.KEPT:
            del kept[next(iter(kept))]  # the oldest

    def _compute_frames(self, q):
        return self._numpy_frames(q) if self.compiled is None else self.compiled.frames(q)

    def _numpy_frames(self, q):
        # Rodrigues' rotation of each revolute joint (a fixed joint's frame is its origin)
        theta = q[self._revolute_q]
        s = np.sin(theta)[:, None, None]
        c = np.cos(theta)[:, None, None]
        rot = self._eye3 + s * self._k1_revolute + (1.0 - c) * self._k2_revolute
        rel = self.origin.copy()
        rel[self.revolute, :3, :3] = self._origin_rotation_revolute @ rot
        for links, pointers in self._jumps:
            rel[links] = rel[pointers] @ rel[links]
        return rel             # the root's origin is the identity

    def link_pose(self, q, link, reference=None, frames=None):
        """Pose (4x4) of link in the frame of reference (default: the base link)."""
        frames = self.frames(q) if frames is None else frames
        pose = frames[self.link_index[link]]
        if reference is None or reference == self.link_names[0]:
            return pose.copy()
        return inverse_transform(frames[self.link_index[reference]]) @ pose

    def link_coms(self, frames):
        """(n_links, 3) every link's centre of mass in the base frame."""
        return (frames[:, :3, :] @ self._cog_columns)[:, :, 0]

    def com(self, q=None, frames=None):
        """Whole-body CoM (m) in the base frame, all links (arms and head included)."""
        frames = self.frames(q) if frames is None else frames
        return self.mass @ self.link_coms(frames) / self.total_mass

    # ------------------------------------------------------------------ support-rooted task
    def support_task(self, q, support, frames=None):
        """Task quantities and their 12x12 Jacobian in the frame of the support sole
        ('left' or 'right'); the other sole is the swing sole. Read-only, and kept for the
        same q and support as one of the last calls (as ``frames``)."""
        q = np.asarray(q, dtype=float)
        q_key = q.tobytes()
        key = (q_key, support)
        task = self._tasks_kept.get(key)
        if task is None:
            task = self._compute_support_task(q, support, self._frames_of(q, q_key) if frames is None else frames)
            # read-only (support_pose_in_base is a view of the read-only frames)
            for value in (task.com, task.torso_rotation, task.torso_position, task.swing_pose, task.jacobian):
                value.flags.writeable = False
            self._keep(self._tasks_kept, key, task)
        return task

    def sole_from_base(self, q, support, frames=None):
        """The base link's 4x4 pose in the ``support`` sole's frame: the torso over that sole
        (support_task's torso_rotation and torso_position, without the Jacobian)."""
        support_pose = (self.frames(q) if frames is None else frames)[self.sole_index[support]]
        rot_sb = support_pose[:3, :3].T
        pose = self._eye4.copy()   # inverse_transform(support_pose), its transpose reused
        pose[:3, :3] = rot_sb
        pose[:3, 3] = -rot_sb @ support_pose[:3, 3]
        return pose

    def support_com(self, q, support, frames=None):
        """(CoM (3,), torso rotation (3x3)) in the ``support`` sole's frame: support_task's com and
        torso_rotation, to the bit, without its Jacobian in numpy (a kept support_task is used as
        it is; with the compiled kernels, where the Jacobian costs little, support_task itself)."""
        q = np.asarray(q, dtype=float)
        q_key = q.tobytes()
        task = self._tasks_kept.get((q_key, support))
        if task is not None:
            return task.com, task.torso_rotation
        if self.compiled is not None and frames is None:
            task = self.support_task(q, support)
            return task.com, task.torso_rotation
        frames = self._frames_of(q, q_key) if frames is None else frames
        total_moment = (self._mass_column * self.link_coms(frames)).sum(axis=0)
        sole_from_base = self.sole_from_base(q, support, frames)
        return self._com_in_sole(total_moment, sole_from_base), sole_from_base[:3, :3]

    def _com_in_sole(self, total_moment, sole_from_base):
        """The whole-body CoM in a sole's frame, from the links' mass moment in the base frame."""
        return sole_from_base[:3, :3] @ (total_moment / self.total_mass) + sole_from_base[:3, 3]

    def _compute_support_task(self, q, support, frames):
        if self.compiled is None:
            return self._numpy_support_task(q, support, frames)
        com, sole_from_base, swing_pose, jacobian = self.compiled.support_task(frames, support)
        return SupportTask(support=support, com=com, torso_rotation=sole_from_base[:3, :3],
                           torso_position=sole_from_base[:3, 3], swing_pose=swing_pose, jacobian=jacobian,
                           support_pose_in_base=frames[self.sole_index[support]])

    def _numpy_support_task(self, q, support, frames):
        swing = 'right' if support == 'left' else 'left'
        weighted = self._mass_column * self.link_coms(frames)
        total_moment = weighted.sum(axis=0)
        cols = self.leg_cols
        is_support = self._support_columns[support]
        sub_moment = self._distal_cols @ weighted
        col_frames = frames[cols]
        signed_axes = self._axis_sign[support] * (col_frames[:, :3, :3] @ self._axis_cols)[:, :, 0]
        points = col_frames[:, :3, 3]
        swing_sole = frames[self.sole_index[swing]]
        # a support joint moves everything *but* its distal part (the support foot), the
        # other way round; a swing joint moves its distal part
        moving_moment = np.where(is_support, total_moment - sub_moment, sub_moment)
        # each column's axis crossed with its two levers: to the moving CoM and to the swing sole
        levers = np.stack([moving_moment - self._moving_mass[support] * points, swing_sole[:3, 3] - points])
        a0, a1, a2 = signed_axes[:, 0], signed_axes[:, 1], signed_axes[:, 2]
        b0, b1, b2 = levers[:, :, 0], levers[:, :, 1], levers[:, :, 2]
        jac_base = np.empty((4, 3, 12))
        crossed = jac_base[0::2]             # rows 0 (CoM, scaled below) and 2 (swing sole linear)
        crossed[:, 0] = a1 * b2 - a2 * b1
        crossed[:, 1] = a2 * b0 - a0 * b2
        crossed[:, 2] = a0 * b1 - a1 * b0
        jac_base[0] /= self.total_mass
        jac_base[1] = np.where(is_support, signed_axes, 0.0).T
        jac_base[3] = signed_axes.T

        support_pose = frames[self.sole_index[support]]
        sole_from_base = self.sole_from_base(q, support, frames)
        jacobian = (sole_from_base[:3, :3] @ jac_base).reshape(12, 12)
        torso_rotation, torso_position = sole_from_base[:3, :3], sole_from_base[:3, 3]
        com = self._com_in_sole(total_moment, sole_from_base)
        return SupportTask(support=support, com=com, torso_rotation=torso_rotation, torso_position=torso_position,
                           swing_pose=sole_from_base @ swing_sole, jacobian=jacobian,
                           support_pose_in_base=support_pose)


def _child_of(robot, joint_name):
    for joint in robot.joints:
        if joint.name == joint_name:
            return joint.child
    raise ValueError('no joint %r in the URDF' % joint_name)


def rotation_error(reference, actual):
    """Rotation vector (rad, in the common frame) taking actual to reference: log(Rr Ra^T)."""
    r = reference @ actual.T
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = r.tolist()   # Python floats: the same arithmetic, quicker
    cos_angle = min(1.0, max(-1.0, (r00 + r11 + r22 - 1.0) / 2.0))
    angle = math.acos(cos_angle)
    vee = np.array([r21 - r12, r02 - r20, r10 - r01])
    if angle < 1e-9:
        return 0.5 * vee
    if math.pi - angle < 1e-6:  # half-turn: the axis is any non-zero column of R + I
        sym = r + np.eye(3)
        axis = sym[:, np.argmax(np.linalg.norm(sym, axis=0))]
        return angle * axis / np.linalg.norm(axis)
    return (angle / (2.0 * math.sin(angle))) * vee


def quaternion_from_matrix(r):
    """(x, y, z, w) unit quaternion of a rotation matrix (the top-left 3x3 of r)."""
    r = np.asarray(r)[:3, :3]
    w = math.sqrt(max(0.0, 1.0 + r[0, 0] + r[1, 1] + r[2, 2])) / 2.0
    x = math.copysign(math.sqrt(max(0.0, 1.0 + r[0, 0] - r[1, 1] - r[2, 2])) / 2.0, r[2, 1] - r[1, 2])
    y = math.copysign(math.sqrt(max(0.0, 1.0 - r[0, 0] + r[1, 1] - r[2, 2])) / 2.0, r[0, 2] - r[2, 0])
    z = math.copysign(math.sqrt(max(0.0, 1.0 - r[0, 0] - r[1, 1] + r[2, 2])) / 2.0, r[1, 0] - r[0, 1])
    return [x, y, z, w]


def matrix_from_quaternion(q):
    """The rotation matrix of an (x, y, z, w) unit quaternion."""
    x, y, z, w = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def yaw_of(pose):
    """The heading (rad) of a rotation matrix or 4x4 pose: the angle of its x axis about z."""
    return math.atan2(pose[1][0], pose[0][0])


def wrap_angle(a):
    """An angle (rad) brought into [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi
