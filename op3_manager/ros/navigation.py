"""The navigation interface of the node: the ``WalkTo`` and ``move_base`` actions,
``/move_base_simple/goal`` (rviz's "2D Nav Goal") and the odometry (``/odom``, tf ``odom -> body_link``).

Goals are PoseStamped in ``odom`` (or an empty frame id), ``base_footprint`` (relative to the
feet's present midpoint), or any frame tf can transform into ``odom`` at the goal's stamp
(``world`` included: the node publishes world -> odom); a frame tf cannot place is refused with
tf's reason. They come through the ``WalkTo`` action, the ``move_base`` action
(move_base_msgs/MoveBase, for clients of the ROS navigation stack) and the goal topic; the latest
goal wins. The navigator module runs the goal in the manager's loop; the runner here passes
goals and cancels to it and reports its progress (``navigator.status()``). Units: m, rad.
"""
import math
import threading

import actionlib
import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import Pose, Pose2D, PoseStamped
from move_base_msgs.msg import MoveBaseAction, MoveBaseFeedback, MoveBaseResult
from nav_msgs.msg import Odometry

from op3_manager.errors import CommandRefused
from op3_manager.framework.module import STATUS_INFO
from op3_manager.modules.navigator import ACTIVE, NavigationGoal, NavigationStatus
from op3_manager.msg import WalkToAction, WalkToFeedback, WalkToResult
from op3_manager.ros.publishers import listened, per_cycle_publisher
from op3_manager.robot.kinematics import (inverse_transform, matrix_from_quaternion, quaternion_from_matrix,
                                          rotation_error, wrap_angle, yaw_of)

RELATIVE_FRAME = 'base_footprint'


def navigation_goal(pose_stamped, odom_frame, sit_at_end=False):
    """A NavigationGoal from a PoseStamped; raises CommandRefused with the reason it is refused."""
    frame = pose_stamped.header.frame_id.lstrip('/') or odom_frame
    if frame not in (odom_frame, RELATIVE_FRAME):
        raise CommandRefused('goal frame %r: goals are in %r (odometry) or %r (relative to the feet); '
                         'there is no localization to place other frames' % (frame, odom_frame, RELATIVE_FRAME))
    p, o = pose_stamped.pose.position, pose_stamped.pose.orientation
    values = [p.x, p.y, o.x, o.y, o.z, o.w]
    if not all(math.isfinite(v) for v in values):
        raise CommandRefused('the goal pose has NaN or infinite values: %s' % values)
    norm = math.sqrt(o.x ** 2 + o.y ** 2 + o.z ** 2 + o.w ** 2)
    if abs(norm - 1.0) > 1e-2:
        raise CommandRefused('the goal orientation is not a unit quaternion (norm %.4f)' % norm)
    yaw = yaw_of(matrix_from_quaternion([o.x, o.y, o.z, o.w]))
    return NavigationGoal(float(p.x), float(p.y), yaw, 'odom' if frame == odom_frame else 'stance', bool(sit_at_end))


def transformed_pose(transform, pose):
    """geometry_msgs Pose ``pose`` (in frame B) expressed in frame A, ``transform`` the
    geometry_msgs Transform of B in A (what tf's lookup_transform(A, B) gives)."""
    t, r = transform.translation, transform.rotation
    a_from_b = np.eye(4)
    a_from_b[:3, :3] = matrix_from_quaternion([r.x, r.y, r.z, r.w])
    a_from_b[:3, 3] = (t.x, t.y, t.z)
    o = pose.orientation
    b_pose = np.eye(4)
    b_pose[:3, :3] = matrix_from_quaternion([o.x, o.y, o.z, o.w])
    b_pose[:3, 3] = (pose.position.x, pose.position.y, pose.position.z)
    m = a_from_b @ b_pose
    out = Pose()
    out.position.x, out.position.y, out.position.z = (float(v) for v in m[:3, 3])
    out.orientation.x, out.orientation.y, out.orientation.z, out.orientation.w = quaternion_from_matrix(m)
    return out


class GoalRequest:
    """One goal from an action client (``handle``: an actionlib ServerGoalHandle) or from the goal
    topic (``handle`` None), with the channel it came through and the NavigationGoal it asks for."""

    def __init__(self, channel, handle, goal):
        self.channel = channel
        self.handle = handle
        self.goal = goal
        self.cancel_requested = False
        self.preempted_by = None     # the source of the goal that replaced this one

    def finish(self, status, reason):
        """End the request: status the navigator's last status (or None), reason a sentence."""
        if self.handle is not None:
            self.channel.finish(self.handle, status, reason, self.preempted_by is not None or self.cancel_requested)


class WalkToChannel:
    """op3_manager/WalkTo: the richer feedback (steps, distance left, state) and result."""
    name = 'walk_to'
    action = WalkToAction

    @staticmethod
    def target(goal):
        return goal.target_pose, goal.sit_at_end

    @staticmethod
    def feedback(status, stance):
        return WalkToFeedback(steps_done=status.steps_done, steps_remaining=status.steps_remaining,
                              distance_left=(float('nan') if status.distance_left is None
                                             else status.distance_left),
                              state=status.state)

    @staticmethod
    def result(status, reason):
        result = WalkToResult(reason=reason)
        if status is not None:
            result.success = status.state == 'succeeded'
            result.steps = status.steps_done
            if status.final is not None:
                x, y, yaw = status.final
                gx, gy, gyaw = status.goal
                result.final_pose = Pose2D(x, y, yaw)
                result.position_error = math.hypot(gx - x, gy - y)
                result.yaw_error = wrap_angle(gyaw - yaw)
        return result


class MoveBaseChannel:
    """move_base_msgs/MoveBase, as the ROS navigation stack's clients expect it: the feedback is
    the feet's midpoint in odom, the result empty (its status text says why)."""
    name = 'move_base'
    action = MoveBaseAction

    def __init__(self, odom_frame):
        self.odom_frame = odom_frame

    @staticmethod
    def target(goal):
        return goal.target_pose, False

    def feedback(self, status, stance):
        pose = PoseStamped()
        pose.header.stamp, pose.header.frame_id = rospy.Time.now(), self.odom_frame
        if stance is not None:
            pose.pose.position.x, pose.pose.position.y = stance[0], stance[1]
            pose.pose.orientation.z, pose.pose.orientation.w = math.sin(stance[2] / 2), math.cos(stance[2] / 2)
        return MoveBaseFeedback(base_position=pose)

    @staticmethod
    def result(status, reason):
        return MoveBaseResult()


class ActionChannel:
    """One action server (actionlib.ActionServer, not the simple one: it cancels a goal whose
    client stamp is older than the last one's, which a new process on simulated time, whose
    clock starts at zero, always sends) whose goals go to the interface's single runner."""

    def __init__(self, interface, topic, kind):
        self.interface = interface
        self.kind = kind
        self.server = actionlib.ActionServer(topic, kind.action, self._on_goal, self._on_cancel, auto_start=False)

    def start(self):
        self.server.start()

    def _on_goal(self, handle):
        pose, sit = self.kind.target(handle.get_goal())
        try:
            goal = self.interface.goal_in_odom(pose, sit)
        except CommandRefused as exc:
            # rejected from the loop, a cycle later, never inside actionlib's goal callback: a
            # SimpleActionClient notes its goal handle only after send_goal returns, and drops a
            # transition that arrives before that ("a goal handle that we're not tracking"), so an
            # answer that fast left its wait_for_result hanging (seen once in about thirteen runs)
            reason = '%s: %s' % (self.kind.name, exc)
            self.interface.node.manager.submit(lambda: self._reject(handle, reason))
            return
        handle.set_accepted('accepted')
        self.interface.submit(GoalRequest(self, handle, goal))

    def _reject(self, handle, reason):
        """In the loop: the refusal on /robotis/status and in the log, and the goal rejected."""
        self.interface.node.controller.refuse(reason)
        handle.set_rejected(self.kind.result(None, reason), reason)
        return True, reason

    def _on_cancel(self, handle):
        self.interface.cancel(handle)

    def publish_feedback(self, handle, status, stance):
        handle.publish_feedback(self.kind.feedback(status, stance))

    def finish(self, handle, status, reason, preempted):
        result = self.kind.result(status, reason)
        state = None if status is None else status.state
        if state == 'succeeded':
            handle.set_succeeded(result, 'succeeded')
        elif preempted or state == 'preempted':
            handle.set_canceled(result, reason)
        else:
            handle.set_aborted(result, reason or 'failed')


class NavigationInterface:
    """Owns the action servers (WalkTo, move_base), the goal topic and the odometry publisher of a
    ManagerNode. Every goal, whatever it came through, goes to one runner thread: the latest goal
    wins; a goal under way is cancelled (the walk stops after the step under way, feet together)
    and ends preempted with the reason, then the new one starts."""

    def __init__(self, node, cfg):
        self.node = node
        self.navigator = cfg['navigator']
        self.walker = cfg['walker']
        self.odom_frame = node.ros_cfg['odom_frame_id']
        self.period = float(cfg.get('feedback_period', 0.1))
        self.timeout = float(cfg.get('goal_timeout', 300.0))
        self.transform_timeout = float(cfg.get('transform_timeout', 1.0))
        self.available = self.navigator in node.controller.modules and self.walker in node.controller.modules
        self.odom_pub = per_cycle_publisher(cfg['odom_topic'], Odometry, node.ros_cfg['publish_synchronously'])
        self._last_odom = None
        if not self.available:
            return
        self.tf_buffer = tf2_ros.Buffer()
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        self._lock = threading.Condition()
        self._pending = None          # the latest goal not started yet
        self._current = None          # the goal the navigator runs
        rospy.Subscriber(cfg.get('goal_topic', '/move_base_simple/goal'), PoseStamped, self._on_goal_topic)
        self.channels = [ActionChannel(self, cfg.get('action', '/op3/walk_to'), WalkToChannel),
                         ActionChannel(self, cfg.get('move_base_action', '/move_base'),
                                       MoveBaseChannel(self.odom_frame))]
        threading.Thread(target=self._run, name='navigation goals', daemon=True).start()
        for channel in self.channels:
            channel.start()

    # ----------------------------------------------------------------- goals in
    def goal_in_odom(self, pose_stamped, sit_at_end=False):
        """A NavigationGoal from a PoseStamped in odom, base_footprint, or any frame tf can transform
        into odom at the goal's stamp (zero: the latest); raises CommandRefused with the reason."""
        frame = pose_stamped.header.frame_id.lstrip('/') or self.odom_frame
        if frame in (self.odom_frame, RELATIVE_FRAME):
            return navigation_goal(pose_stamped, self.odom_frame, sit_at_end)
        try:
            transform = self.tf_buffer.lookup_transform(self.odom_frame, frame, pose_stamped.header.stamp,
                                                        rospy.Duration(self.transform_timeout))
        except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException,
                tf2_ros.TransformException) as exc:
            raise CommandRefused('goal frame %r: tf cannot transform it into %r at the goal\'s stamp (%.3f s): %s'
                             % (frame, self.odom_frame, pose_stamped.header.stamp.to_sec(), exc))
        moved = PoseStamped()
        moved.header.frame_id = self.odom_frame
        moved.pose = transformed_pose(transform.transform, pose_stamped.pose)
        return navigation_goal(moved, self.odom_frame, sit_at_end)

    def refuse(self, reason):
        self.node.command(lambda: self.node.controller.refuse(reason))

    def _on_goal_topic(self, msg):
        try:
            goal = self.goal_in_odom(msg)
        except CommandRefused as exc:
            self.refuse('move_base_simple/goal: %s' % exc)
            return
        self.submit(GoalRequest(None, None, goal))

    def submit(self, request):
        """The latest goal: it replaces a pending one and preempts the one under way."""
        with self._lock:
            source = request.channel.kind.name if request.channel else 'move_base_simple/goal'
            if self._pending is not None:
                self._pending.preempted_by = source
                self._pending.finish(None, 'replaced by a newer goal (%s) before it started' % source)
            if self._current is not None:
                self._current.preempted_by = source
            self._pending = request
            self._lock.notify_all()

    def cancel(self, handle):
        with self._lock:
            for request in (self._pending, self._current):
                if request is not None and request.handle is not None and \
                        request.handle.get_goal_id().id == handle.get_goal_id().id:
                    request.cancel_requested = True
            if self._pending is not None and self._pending.cancel_requested:
                self._pending.finish(None, 'cancelled before it started')
                self._pending = None
            self._lock.notify_all()

    # ----------------------------------------------------------------- the runner
    def _send(self, command):
        """Hand a NavigationGoal (or 'cancel') to the navigator in the loop; (ok, reason)."""
        controller = self.node.controller
        sent = self.node.manager.submit(lambda: controller.send_command(self.navigator, command))
        return sent.wait(self.node.timeout)

    def _status(self):
        navigator = self.node.controller.modules[self.navigator]
        status = self.node.manager.submit(navigator.status).wait(self.node.timeout)
        return status if isinstance(status, NavigationStatus) else None

    def _run(self):
        while not rospy.is_shutdown():
            with self._lock:
                while self._pending is None and not rospy.is_shutdown():
                    self._lock.wait(0.5)
                request, self._pending = self._pending, None
                if request is None:
                    return
                self._current = request
            try:
                self._execute(request)
            except Exception as exc:  # a failure here must not end the runner
                request.finish(None, 'navigation failed: %r' % exc)
            with self._lock:
                self._current = None

    def _execute(self, request):
        ok, reason = self._send(request.goal)
        if not ok:
            return request.finish(None, reason)
        status = self._status()
        goal_id = status.goal_id if status else None
        cancelled = False
        deadline = rospy.get_time() + self.timeout
        rate = rospy.Rate(1.0 / self.period)
        reason = ''
        while not rospy.is_shutdown():
            status = self._status()
            if status is None or status.goal_id != goal_id:
                reason = 'the navigator lost the goal'
                break
            if status.state not in ACTIVE:
                break
            wanted = request.cancel_requested or request.preempted_by is not None
            if not cancelled and (wanted or rospy.get_time() > deadline):
                cancelled = True
                self._send('cancel')
            if request.handle is not None:
                request.channel.publish_feedback(request.handle, status, status.stance)
            try:
                rate.sleep()
            except rospy.ROSInterruptException:
                break
        if request.preempted_by is not None:
            why = (': ' + status.reason) if status and status.reason else ''
            reason = 'preempted by a newer goal (%s)%s' % (request.preempted_by, why)
            self.node.command(lambda: self.node.controller.report(STATUS_INFO, 'navigator', 'navigation: ' + reason))
        request.finish(status, reason or (status.reason if status else 'failed'))

    # ----------------------------------------------------------------- odometry
    def odometry(self, stamp, q, imu_quaternion):
        """The walking module's odom pose of body_link; publishes /odom (twist in body_link
        axes, from the pose's change since the last call) and returns the 4x4 pose."""
        walker = self.node.controller.modules.get(self.walker)
        if walker is None:
            return None
        pose = walker.odometry(q, imu_quaternion)
        if not listened(self.odom_pub):
            self._last_odom = (stamp.to_sec(), pose)
            return pose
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
