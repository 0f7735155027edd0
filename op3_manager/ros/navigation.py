"""The navigation interface of the node: the ``WalkTo`` action, ``/move_base_simple/goal`` (rviz's
"2D Nav Goal") and the odometry (``/odom``, tf ``odom -> body_link``).

Goals are PoseStamped in ``odom`` (or an empty frame id) or ``base_footprint`` (relative to
the feet's present midpoint); other frames are refused: the robot has no localization, only
its odometry. The navigator module runs the goal in the manager's loop; this server passes
goals and cancels to it and reports its progress (``navigator.status()``). Units: m, rad.
"""
import math

import actionlib
import numpy as np
import rospy
from geometry_msgs.msg import Pose2D, PoseStamped
from nav_msgs.msg import Odometry

from op3_manager.modules.navigator import ACTIVE, NavigationGoal
from op3_manager.msg import WalkToAction, WalkToFeedback, WalkToResult
from op3_manager.robot.kinematics import (inverse_transform, matrix_from_quaternion, quaternion_from_matrix,
                                          rotation_error, wrap_angle, yaw_of)

RELATIVE_FRAME = 'base_footprint'


def navigation_goal(pose_stamped, odom_frame, sit_at_end=False):
    """A NavigationGoal from a PoseStamped; raises ValueError with the reason it is refused."""
    frame = pose_stamped.header.frame_id.lstrip('/') or odom_frame
    if frame not in (odom_frame, RELATIVE_FRAME):
        raise ValueError('goal frame %r: goals are in %r (odometry) or %r (relative to the feet); '
                         'there is no localization to place other frames' % (frame, odom_frame, RELATIVE_FRAME))
    p, o = pose_stamped.pose.position, pose_stamped.pose.orientation
    values = [p.x, p.y, o.x, o.y, o.z, o.w]
    if not all(math.isfinite(v) for v in values):
        raise ValueError('the goal pose has NaN or infinite values: %s' % values)
    norm = math.sqrt(o.x ** 2 + o.y ** 2 + o.z ** 2 + o.w ** 2)
    if abs(norm - 1.0) > 1e-2:
        raise ValueError('the goal orientation is not a unit quaternion (norm %.4f)' % norm)
    yaw = yaw_of(matrix_from_quaternion([o.x, o.y, o.z, o.w]))
    return NavigationGoal(float(p.x), float(p.y), yaw, 'odom' if frame == odom_frame else 'stance', bool(sit_at_end))


class NavigationInterface:
    """Owns the action server, the goal topic and the odometry publisher of a ManagerNode."""

    def __init__(self, node, cfg):
        self.node = node
        self.navigator = cfg.get('navigator', 'navigator')
        self.walker = cfg.get('walker', 'walking_module')
        self.odom_frame = node.ros_cfg['odom_frame_id']
        self.period = float(cfg.get('feedback_period', 0.1))
        self.timeout = float(cfg.get('goal_timeout', 300.0))
        self.available = self.navigator in node.controller.modules and self.walker in node.controller.modules
        self.odom_pub = node._publisher(cfg.get('odom_topic', '/odom'), Odometry)
        self._last_odom = None
        if not self.available:
            return
        rospy.Subscriber(cfg.get('goal_topic', '/move_base_simple/goal'), PoseStamped, self._on_goal_topic)
        self.server = actionlib.SimpleActionServer(cfg.get('action', '/op3/walk_to'), WalkToAction,
                                                   execute_cb=self._execute, auto_start=False)
        self.server.start()

    # ----------------------------------------------------------------- goals
    def _send(self, goal):
        """Hand a NavigationGoal (or 'cancel') to the navigator in the loop; (ok, reason)."""
        controller = self.node.controller
        return self.node.manager.submit(lambda: controller.send_command(self.navigator, goal)).wait(self.node.timeout)

    def _status(self):
        navigator = self.node.controller.modules[self.navigator]
        status = self.node.manager.submit(navigator.status).wait(self.node.timeout)
        return status if isinstance(status, dict) else None

    def _on_goal_topic(self, msg):
        try:
            goal = navigation_goal(msg, self.odom_frame)
        except ValueError as exc:
            reason = str(exc)
            self.node.command(lambda: self.node.controller.refuse('move_base_simple/goal: %s' % reason))
            return
        self.node.command(lambda: self.node.controller.send_command(self.navigator, goal))

    def _execute(self, request):
        result = WalkToResult()
        try:
            goal = navigation_goal(request.target_pose, self.odom_frame, request.sit_at_end)
        except ValueError as exc:
            result.reason = str(exc)
            self.node.command(lambda: self.node.controller.refuse('walk_to: %s' % result.reason))
            self.server.set_aborted(result, result.reason)
            return
        ok, reason = self._send(goal)
        if not ok:
            result.reason = reason
            self.server.set_aborted(result, reason)
            return
        status = self._status()
        goal_id = status['goal_id'] if status else None
        cancelled = False
        deadline = rospy.get_time() + self.timeout
        rate = rospy.Rate(1.0 / self.period)
        while not rospy.is_shutdown():
            status = self._status()
            if status is None or status['goal_id'] != goal_id:
                result.reason = 'the navigator lost the goal'
                break
            if status['state'] not in ACTIVE:
                break
            if not cancelled and (self.server.is_preempt_requested() or rospy.get_time() > deadline):
                cancelled = True
                self._send('cancel')
            self.server.publish_feedback(WalkToFeedback(
                steps_done=status['steps_done'], steps_remaining=status['steps_remaining'],
                distance_left=float('nan') if status['distance_left'] is None else status['distance_left'],
                state=status['state']))
            try:
                rate.sleep()
            except rospy.ROSInterruptException:
                break
        self._finish(result, status)

    def _finish(self, result, status):
        if status is not None:
            result.success = status['state'] == 'succeeded'
            result.reason = result.reason or status['reason']
            result.steps = status['steps_done']
            if status['final'] is not None:
                x, y, yaw = status['final']
                gx, gy, gyaw = status['goal']
                result.final_pose = Pose2D(x, y, yaw)
                result.position_error = math.hypot(gx - x, gy - y)
                result.yaw_error = wrap_angle(gyaw - yaw)
        if result.success:
            self.server.set_succeeded(result)
        elif status is not None and status['state'] == 'preempted':
            self.server.set_preempted(result, result.reason)
        else:
            self.server.set_aborted(result, result.reason or 'failed')

    # ----------------------------------------------------------------- odometry
    def odometry(self, stamp, q, imu_quaternion):
        """The walking module's odom pose of body_link; publishes /odom (twist in body_link
        axes, from the pose's change since the last call) and returns the 4x4 pose."""
        walker = self.node.controller.modules.get(self.walker)
        if walker is None:
            return None
        pose = walker.odometry(q, imu_quaternion)
        msg = Odometry()
        msg.header.stamp, msg.header.frame_id = stamp, self.odom_frame
        msg.child_frame_id = self.node.frame_id
        position = msg.pose.pose.position
        position.x, position.y, position.z = (float(v) for v in pose[:3, 3])
        qx, qy, qz, qw = quaternion_from_matrix(pose)
        o = msg.pose.pose.orientation
        o.x, o.y, o.z, o.w = qx, qy, qz, qw
        t = stamp.to_sec()
        if self._last_odom is not None and t > self._last_odom[0]:
            dt = t - self._last_odom[0]
            delta = inverse_transform(self._last_odom[1]) @ pose
            linear = delta[:3, 3] / dt
            angle = rotation_error(delta[:3, :3], np.eye(3)) / dt
            v, w = msg.twist.twist.linear, msg.twist.twist.angular
            v.x, v.y, v.z = (float(a) for a in linear)
            w.x, w.y, w.z = (float(a) for a in angle)
        self._last_odom = (t, pose)
        self.odom_pub.publish(msg)
        return pose
