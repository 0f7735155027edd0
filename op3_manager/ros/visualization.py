"""rviz markers of a walk: CoM and ZMP (reference and measured), the support polygon, planned
and landed footsteps, the swing foot's path. Frames: ``odom`` for what the walking module
plans (the walk frame), ``world`` for PyBullet's ground truth."""
import numpy as np
from geometry_msgs.msg import Point, Pose, PoseArray, Quaternion
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from op3_manager.modules.swing import swing_pose
from op3_manager.robot.support import support_polygon

COLORS = {
    'com_ref': (0.1, 0.6, 1.0, 1.0), 'com': (0.0, 0.2, 0.9, 1.0), 'zmp_ref': (1.0, 0.6, 0.0, 1.0),
    'zmp': (0.9, 0.1, 0.1, 1.0), 'support': (0.1, 0.9, 0.2, 1.0), 'planned': (0.8, 0.8, 0.2, 0.5),
    'landed': (0.2, 0.9, 0.9, 0.8), 'swing': (0.9, 0.2, 0.9, 1.0), 'push': (1.0, 0.1, 0.6, 1.0),
}


def _marker(ns, mid, kind, frame, stamp, color, scale):
    m = Marker()
    m.header.frame_id, m.header.stamp = frame, stamp
    m.ns, m.id, m.type, m.action = ns, mid, kind, Marker.ADD
    m.pose.orientation.w = 1.0
    m.scale.x, m.scale.y, m.scale.z = scale
    m.color = ColorRGBA(*COLORS[ns])
    return m


def _point(p):
    return Point(float(p[0]), float(p[1]), float(p[2]) if len(p) > 2 else 0.0)


def sphere(ns, frame, stamp, position, size=0.03):
    m = _marker(ns, 0, Marker.SPHERE, frame, stamp, COLORS[ns], (size, size, size))
    m.pose.position = _point(position)
    return m


def footstep_boxes(ns, frame, stamp, poses, sole_size):
    """One flat box per footstep (4x4 poses)."""
    out = []
    for i, pose in enumerate(poses):
        m = _marker(ns, i, Marker.CUBE, frame, stamp, COLORS[ns], (sole_size[0], sole_size[1], 0.004))
        m.pose = pose_msg(pose)
        out.append(m)
    return out


def pose_msg(pose):
    from op3_manager.robot.kinematics import quaternion_from_matrix
    msg = Pose()
    msg.position = _point(pose[:3, 3])
    msg.orientation = Quaternion(*quaternion_from_matrix(pose))
    return msg


def pose_array(frame, stamp, poses):
    msg = PoseArray()
    msg.header.frame_id, msg.header.stamp = frame, stamp
    msg.poses = [pose_msg(p) for p in poses]
    return msg


def walk_markers(stamp, truth, walker, sole_size, landed_world, contact_force, world='world', odom='odom'):
    """The MarkerArray of one instant."""
    markers = []
    if truth is not None:
        markers.append(sphere('com', world, stamp, truth.com))
        if truth.zmp is not None:
            markers.append(sphere('zmp', world, stamp, list(truth.zmp) + [0.0]))
        contact = [truth.sole_poses[s] for s in ('left', 'right')
                   if truth.feet[s].normal_force > contact_force]
        if contact:
            hull = support_polygon(contact, sole_size)
            line = _marker('support', 0, Marker.LINE_STRIP, world, stamp, COLORS['support'], (0.005, 0.0, 0.0))
            line.points = [_point(p) for p in list(hull) + [hull[0]]]
            markers.append(line)
    markers += footstep_boxes('landed', world, stamp, landed_world, sole_size)
    plan = None if walker is None else (walker.plan or walker.finished_plan)
    if plan is not None:
        markers += footstep_boxes('planned', odom, stamp, [s.pose() for s in plan.steps], sole_size)
    if walker is not None and walker.plan is not None and walker.log:
        sample = walker.log[-1]
        zmp_ref, com_ref = sample.zmp_reference, sample.com_reference
        markers.append(sphere('zmp_ref', odom, stamp, list(zmp_ref) + [0.0]))
        markers.append(sphere('com_ref', odom, stamp, com_ref))
        phase = walker.plan.phase_at(walker.t)
        if phase.kind == 'ss':
            line = _marker('swing', 0, Marker.LINE_STRIP, odom, stamp, COLORS['swing'], (0.002, 0.0, 0.0))
            height, lead = walker.p.swing_height, walker.p.swing_lead
            line.points = [_point(swing_pose(phase.swing_from, phase.swing_to, height, t, phase.duration, lead)[0])
                           for t in np.linspace(0.0, phase.duration, 20)]
            markers.append(line)
    return MarkerArray(markers=markers)


def push_arrow(frame, stamp, point, force, lifetime, metres_per_newton=0.01):
    """An arrow ending at ``point`` (world, m) along ``force`` (world, N), shown ``lifetime`` s."""
    m = _marker('push', 0, Marker.ARROW, frame, stamp, COLORS['push'], (0.01, 0.02, 0.03))
    tail = np.asarray(point, dtype=float) - metres_per_newton * np.asarray(force, dtype=float)
    m.points = [_point(tail), _point(point)]
    m.lifetime.secs, m.lifetime.nsecs = int(lifetime), int(round((lifetime % 1.0) * 1e9))
    return m
