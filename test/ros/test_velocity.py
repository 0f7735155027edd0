#!/usr/bin/env python3
"""rostest node: walking by velocity, judged on PyBullet's ground truth.

~mode 'cmd_vel' (one robot, the cases in order): 0.15 m/s on /cmd_vel for 8 s of robot time then
zero: 1.2 m (+-15 %) along the heading, stopped within two steps of the zero command, no fall,
the ZMP inside in 98 % of the samples; a sequence forward, turning at 0.5 rad/s, sideways at
0.05 m/s, zero: each phase moves the true torso the way the command says (within 25 %); a command
stream that stops stops the robot (0.5 s); a command beyond the limits is saturated with one
STATUS_WARN; a velocity command preempts a WalkTo goal and a later goal replaces the walk.
~mode 'robotis': a client that knows only ROBOTIS' op3_walking_module_msgs (message classes of that
type name, md5 sums as ROBOTIS' package has them) reads the parameters, sets x_move_amplitude
0.03 and starts: the robot walks with the documented stride (2 x 0.03 m a step); stop stops it.
Every verdict is an assertion: in lockstep the physics is deterministic.
"""
import json
import math
import time
import unittest

import actionlib
import numpy as np
import rospy
from geometry_msgs.msg import PoseArray, PoseStamped, Twist
from std_msgs.msg import String

from op3_manager import config
from op3_manager.msg import StatusMsg, WalkingParam, WalkToAction
from op3_manager.robot.kinematics import matrix_from_quaternion, wrap_angle, yaw_of
from op3_manager.ros.testing import Collector, StatusWatcher, run_rostest_case, walk_under_way
from op3_manager.srv import GetWalkingParam
from op3_manager.tools.walk_to import goal_message

JUDGE = config.load_yaml('evaluation.yaml')['evaluation']
ROBOTIS_WALKING_PARAM_MD5 = 'f136f28fe424a614afd1c68b67d3a9e8'     # op3_walking_module_msgs/WalkingParam
ROBOTIS_GET_WALKING_PARAM_MD5 = 'fa49c3d94c3b9543346b4158f6b0a3fd'  # op3_walking_module_msgs/GetWalkingParam


class RobotisWalkingParam(WalkingParam):
    """What a client built against ROBOTIS' op3_walking_module_msgs sends: its type name."""
    _type = 'op3_walking_module_msgs/WalkingParam'


class RobotisGetWalkingParam(GetWalkingParam):
    _type = 'op3_walking_module_msgs/GetWalkingParam'


def planar(pose):
    """(x, y, yaw) of a geometry_msgs Pose."""
    o = pose.orientation
    return np.array([pose.position.x, pose.position.y, yaw_of(matrix_from_quaternion([o.x, o.y, o.z, o.w]))])


def stance(soles):
    (lx, ly, lyaw), (rx, ry, ryaw) = (planar(p) for p in soles.poses)
    return np.array([0.5 * (lx + rx), 0.5 * (ly + ry),
                     math.atan2(math.sin(lyaw) + math.sin(ryaw), math.cos(lyaw) + math.cos(ryaw))])


def moved(start, end):
    """(forward, left, turn) of ``end`` relative to ``start`` (x, y, yaw), in start's axes."""
    c, s = math.cos(start[2]), math.sin(start[2])
    d = end[:2] - start[:2]
    return np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1], wrap_angle(end[2] - start[2])])


class VelocityBase(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.status = StatusWatcher()
        cls.soles = Collector('/op3/ground_truth/soles', PoseArray)
        cls.torso = Collector('/op3/ground_truth/torso_pose', PoseStamped)
        cls.landings = Collector('/op3/ground_truth/landings', PoseArray)
        cls.balance = Collector('/op3/ground_truth/balance', String)
        cls.cmd_vel = rospy.Publisher('/cmd_vel', Twist, queue_size=10)
        cls.posture = rospy.Publisher('/robotis/posture/command', String, queue_size=1, latch=True)
        assert cls.soles.wait_count(1, 120.0), 'no ground truth of the soles'
        while rospy.get_time() < 5.0 and not rospy.is_shutdown():   # the init pose (0.5 s to 4.5 s)
            time.sleep(0.05)
        start = cls.status.count()
        cls.posture.publish(String('stand'))
        stood = cls.status.wait_for_text(StatusMsg.STATUS_INFO, 'stand finished', 120.0, start)
        assert stood, 'the robot did not stand'

    def landed(self):
        last = self.landings.last()
        return 0 if last is None else len(last.poses)

    def stream(self, vx, vy, wz, seconds, rate=20.0):
        """Publish the command at ``rate`` Hz of robot time for ``seconds`` of robot time."""
        msg = Twist()
        msg.linear.x, msg.linear.y, msg.angular.z = vx, vy, wz
        end = rospy.get_time() + seconds
        pace = rospy.Rate(rate)
        while rospy.get_time() < end and not rospy.is_shutdown():
            self.cmd_vel.publish(msg)
            pace.sleep()

    def wait_stopped(self, start, timeout=120.0):
        done = self.status.wait_for_text(StatusMsg.STATUS_INFO, 'walking: done', timeout, start)
        self.assertIsNotNone(done, 'the walk did not end')
        time.sleep(0.5)

    def assert_balanced(self):
        v = json.loads(self.balance.last().data)
        self.assertEqual(v['non_sole_ground_contacts'], [])
        self.assertFalse(v['fell'], 'the robot fell (max tilt %.1f deg)' % v['max_torso_tilt_deg'])
        self.assertGreaterEqual(v['zmp_inside_ratio'], JUDGE['zmp_inside_ratio'])
        return v


class CmdVel(VelocityBase):
    def test_a_forward_8s(self):
        start_pose = stance(self.soles.last())
        self.stream(0.15, 0.0, 0.0, 8.0)
        landed_at_zero, status_at_zero = self.landed(), self.status.count()
        self.stream(0.0, 0.0, 0.0, 0.3)
        self.wait_stopped(status_at_zero)
        forward, left, turn = moved(start_pose, stance(self.soles.last()))
        steps_after_zero = self.landed() - landed_at_zero
        v = self.assert_balanced()
        print('cmd_vel 0.15 m/s for 8 s: %.3f m forward, %.3f m left, %.1f deg; %d steps after the zero command; '
              'ZMP inside %.1f %%, max tilt %.1f deg' % (forward, left, math.degrees(turn), steps_after_zero,
                                                         100 * v['zmp_inside_ratio'], v['max_torso_tilt_deg']))
        self.assertAlmostEqual(forward, 1.2, delta=0.15 * 1.2)
        self.assertLessEqual(steps_after_zero, 2)

    def _phase(self, vx, vy, wz, seconds):
        start = planar(self.torso.last().pose)
        self.stream(vx, vy, wz, seconds)
        return moved(start, planar(self.torso.last().pose))

    def test_b_sequence(self):
        status_start = self.status.count()
        seconds = 5.0
        phases = [(0.15, 0.0, 0.0), (0.0, 0.0, 0.5), (0.0, 0.05, 0.0)]
        motions = [self._phase(vx, vy, wz, seconds) for vx, vy, wz in phases]
        self.stream(0.0, 0.0, 0.0, 0.3)
        self.wait_stopped(status_start)
        self.assert_balanced()
        for (vx, vy, wz), motion in zip(phases, motions):
            print('cmd_vel (%.2f, %.2f, %.2f) for %.0f s: %.3f m forward, %.3f m left, %.1f deg'
                  % (vx, vy, wz, seconds, motion[0], motion[1], math.degrees(motion[2])))
            for wanted, got, what in zip((vx, vy, wz), motion, ('forward', 'sideways', 'turn')):
                if wanted != 0.0:   # the phase's own motion: its sign and size within 25 %
                    self.assertAlmostEqual(got / (wanted * seconds), 1.0, delta=0.25,
                                           msg='%s: %.3f against %.3f' % (what, got, wanted * seconds))

    def test_c_stream_that_stops_stops_the_robot(self):
        start = self.status.count()
        self.stream(0.1, 0.0, 0.0, 3.0)
        silent_at = rospy.get_time()
        stop = self.status.wait_for_text(StatusMsg.STATUS_INFO, 'no velocity command from /cmd_vel for 0.50 s',
                                         60.0, start)
        self.assertIsNotNone(stop, 'the walk did not stop when the commands stopped')
        self.assertLess(stop.header.stamp.to_sec() - silent_at, 0.5 + 0.2)
        self.wait_stopped(start)
        self.assert_balanced()

    def test_d_beyond_the_limits_saturated_with_one_warning(self):
        start = self.status.count()
        self.stream(0.5, 0.0, 0.0, 2.0)
        self.stream(0.0, 0.0, 0.0, 0.3)
        self.wait_stopped(start)
        warnings = [m for m in self.status.since(start) if m.type == StatusMsg.STATUS_WARN
                    and 'beyond the step limits' in m.status_msg]
        self.assertEqual(len(warnings), 1, [m.status_msg for m in warnings])
        self.assertIn('saturated to (0.179', warnings[0].status_msg)
        self.assert_balanced()

    def test_e_goal_and_velocity_later_wins(self):
        client = actionlib.SimpleActionClient('/op3/walk_to', WalkToAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(60.0)))
        goal = goal_message(1.0, 0.0, 0.0, relative=True, sit=False)
        self.assertIsNotNone(walk_under_way(client, goal, 2), 'the goal did not get going')
        self.stream(0.1, 0.0, 0.0, 1.0)
        self.assertTrue(client.wait_for_result(rospy.Duration(60.0)))
        self.assertEqual(client.get_state(), actionlib.GoalStatus.PREEMPTED)
        self.assertIn('preempted by a velocity command from /cmd_vel', client.get_goal_status_text())
        start = self.status.count()
        client.send_goal(goal_message(0.2, 0.0, 0.0, relative=True, sit=False))
        self.assertIsNotNone(self.status.wait_for_text(StatusMsg.STATUS_INFO, 'a goal replaces the walk by velocity',
                                                       30.0, start))
        self.assertTrue(client.wait_for_result(rospy.Duration(120.0)))
        self.assertEqual(client.get_state(), actionlib.GoalStatus.SUCCEEDED, client.get_goal_status_text())
        self.assert_balanced()


class RobotisClient(VelocityBase):
    def test_robotis_walking_interface(self):
        self.assertEqual(RobotisWalkingParam._md5sum, ROBOTIS_WALKING_PARAM_MD5)
        self.assertEqual(RobotisGetWalkingParam._md5sum, ROBOTIS_GET_WALKING_PARAM_MD5)
        rospy.wait_for_service('/robotis/walking/get_params', 30.0)
        get_params = rospy.ServiceProxy('/robotis/walking/get_params', RobotisGetWalkingParam)
        params = get_params(True).parameters
        set_params = rospy.Publisher('/robotis/walking/set_params', RobotisWalkingParam, queue_size=1, latch=True)
        command = rospy.Publisher('/robotis/walking/command', String, queue_size=1, latch=True)
        params.x_move_amplitude = 0.03
        params.hip_pitch_offset = 0.1    # a field without a meaning here: kept and reported
        deadline = time.monotonic() + 30.0
        while set_params.get_num_connections() == 0 and time.monotonic() < deadline:
            time.sleep(0.05)
        set_params.publish(RobotisWalkingParam(**{f: getattr(params, f) for f in params.__slots__}))
        deadline = time.monotonic() + 30.0
        while abs(get_params(True).parameters.x_move_amplitude - 0.03) > 1e-6 and time.monotonic() < deadline:
            time.sleep(0.05)
        reported = get_params(True).parameters
        self.assertAlmostEqual(reported.x_move_amplitude, 0.03, places=6)
        self.assertAlmostEqual(reported.hip_pitch_offset, 0.1, places=6)
        start_pose, start_status, landed_before = stance(self.soles.last()), self.status.count(), self.landed()
        while command.get_num_connections() == 0 and time.monotonic() < deadline:
            time.sleep(0.05)
        command.publish(String('start'))
        self.assertIsNotNone(self.status.wait_for_text(StatusMsg.STATUS_INFO, 'velocity walk', 30.0, start_status))
        end = rospy.get_time() + 6.0
        while rospy.get_time() < end and not rospy.is_shutdown():   # no timeout: ROBOTIS' start walks until stop
            time.sleep(0.05)
        command.publish(String('stop'))
        self.wait_stopped(start_status)
        forward, left, turn = moved(start_pose, stance(self.soles.last()))
        poses = self.landings.last().poses[landed_before:]
        # the steady steps: each foot's landings two steps apart, half of that is the stride
        by_side = {}
        for p in poses:
            side = 'left' if moved(start_pose, planar(p))[1] > 0 else 'right'
            by_side.setdefault(side, []).append(moved(start_pose, planar(p))[0])
        strides = [0.5 * (b - a) for xs in by_side.values() for a, b in zip(xs[1:-2], xs[2:-1])]
        stride = float(np.median(strides))
        v = self.assert_balanced()
        print('ROBOTIS x_move_amplitude 0.03, start, 6 s, stop: %.3f m forward, %.3f m left, %.1f deg, %d steps, '
              'stride %.4f m (median of %d), ZMP inside %.1f %%' % (forward, left, math.degrees(turn), len(poses),
                                                                    stride, len(strides),
                                                                    100 * v['zmp_inside_ratio']))
        self.assertAlmostEqual(stride, 2 * 0.03, delta=0.15 * 0.06)
        self.assertGreater(forward, 0.5)


if __name__ == '__main__':
    rospy.init_node('test_velocity')
    mode = rospy.get_param('~mode', 'cmd_vel')
    run_rostest_case('op3_manager', 'test_velocity_' + mode, {'cmd_vel': CmdVel, 'robotis': RobotisClient}[mode])
