#!/usr/bin/env python3
"""rostest node: a push far beyond what the robot survives, while it walks to a goal.

A 6 N.s lateral push (60 N for 0.1 s at the torso's centre of mass) in the middle of a WalkTo
walk: the fall is detected by the robot's own IMU (STATUS_ERROR 'fall detected') within 0.2 s of
the true torso tilt (the ground truth, published every cycle for this test) passing the fall
guard's threshold, the goal ends aborted
with the reason, every joint goes to the fall guard (the safe state: holding at low gains), a
new goal is refused while the robot lies fallen, and the manager keeps cycling. Then
/op3/sim/reset puts the robot back at its start and a following goal succeeds on the physics.
"""
import json
import math
import unittest

import actionlib
import rospy
from geometry_msgs.msg import Point, PoseStamped, Vector3, Wrench
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from std_srvs.srv import Empty

from op3_manager import config
from op3_manager.msg import JointCtrlModule, StatusMsg, WalkToAction
from op3_manager.ros.testing import (Collector, StatusWatcher, run_rostest_case, tilt_deg, wait_for_robot_time,
                                     wait_robot_seconds, walk_under_way)
from op3_manager.srv import ApplyBodyWrench, ApplyBodyWrenchRequest
from op3_manager.tools.push import link_com
from op3_manager.tools.walk_to import goal_message

TILT_LIMIT_DEG = float(config.load_yaml('walking.yaml')['fall_guard']['tilt_deg'])
DETECTION_S = 0.2
TIMEOUT = 300.0


class Fall(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.status = StatusWatcher()
        cls.present = Collector('/robotis/present_joint_states', JointState)
        cls.torso = Collector('/op3/ground_truth/torso_pose', PoseStamped)
        cls.modules = Collector('/robotis/present_joint_ctrl_modules', JointCtrlModule)
        cls.balance = Collector('/op3/ground_truth/balance', String)
        cls.client = actionlib.SimpleActionClient('/op3/walk_to', WalkToAction)
        assert cls.client.wait_for_server(rospy.Duration(120.0)), 'no /op3/walk_to action server'
        rospy.wait_for_service('/op3/sim/apply_body_wrench', 60.0)
        cls.push = rospy.ServiceProxy('/op3/sim/apply_body_wrench', ApplyBodyWrench)
        cls.reset = rospy.ServiceProxy('/op3/sim/reset', Empty)
        assert cls.torso.wait_count(10, 60.0)

    def test_a_a_push_far_beyond_is_a_detected_fall_and_a_safe_stop(self):
        walking = walk_under_way(self.client, goal_message(0.5, 0.0, 0.0, relative=True, sit=False), 3)
        self.assertIsNotNone(walking, 'the walk did not get going')
        first_status, first_pose = self.status.count(), self.torso.count()
        answer = self.push(ApplyBodyWrenchRequest(body_name='body_link', reference_frame='world',
                                                  reference_point=Point(*link_com('body_link')),
                                                  wrench=Wrench(force=Vector3(0.0, 60.0, 0.0)),
                                                  duration=rospy.Duration.from_sec(0.1)))
        self.assertTrue(answer.success, answer.status_message)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(TIMEOUT)))
        self.assertEqual(self.client.get_state(), actionlib.GoalStatus.ABORTED)
        self.assertIn('the robot fell', self.client.get_result().reason)
        self.assertGreaterEqual(self.client.get_result().steps, 3)   # the steps before the fall count
        detected = self.status.wait_for_text(StatusMsg.STATUS_ERROR, 'fall detected', 10.0, first_status)
        self.assertIsNotNone(detected, 'no fall reported')
        crossed = next((m for m in self.torso.since(first_pose) if tilt_deg(m) > TILT_LIMIT_DEG), None)
        self.assertIsNotNone(crossed, 'the true torso never passed %.0f deg' % TILT_LIMIT_DEG)
        delay = detected.header.stamp.to_sec() - crossed.header.stamp.to_sec()
        print('fall: the true tilt passed %.0f deg at %.3f s, detected at %.3f s (%.3f s later): %s'
              % (TILT_LIMIT_DEG, crossed.header.stamp.to_sec(), detected.header.stamp.to_sec(), delay,
                 detected.status_msg))
        self.assertLessEqual(delay, DETECTION_S)
        self.assertTrue(wait_robot_seconds(self.torso, 1.0))   # the safe state taken
        self.assertEqual(set(self.modules.last().module_name), {'fall_guard'})
        start = self.present.count()
        self.assertTrue(self.present.wait_count(start + 100, 30.0), 'the manager stopped cycling')
        first = self.status.count()
        self.client.send_goal(goal_message(0.1, 0.0, 0.0, relative=True, sit=False))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(60.0)))
        self.assertFalse(self.client.get_result().success)
        self.assertIn('the robot has fallen', self.client.get_result().reason)
        self.assertIsNotNone(self.status.wait_for_text(StatusMsg.STATUS_ERROR, 'the robot has fallen', 10.0, first))

    def test_b_after_a_reset_a_following_goal_succeeds(self):
        first = self.status.count()
        self.reset()
        back = self.status.wait_for_text(StatusMsg.STATUS_INFO, 'back at its start', 10.0, first)
        self.assertIsNotNone(back)
        # the base module's move to the init pose (4 s of robot time) and a second at rest
        self.assertTrue(wait_for_robot_time(self.torso, back.header.stamp.to_sec() + 5.0, TIMEOUT))
        start = self.torso.last().pose.position
        self.assertLess(math.hypot(start.x, start.y), 0.05, 'the reset did not bring the robot to its start')
        self.client.send_goal(goal_message(0.1, 0.0, 0.0, relative=True, sit=False))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(TIMEOUT)))
        self.assertEqual(self.client.get_state(), actionlib.GoalStatus.SUCCEEDED, self.client.get_goal_status_text())
        self.assertTrue(wait_robot_seconds(self.torso, 1.0))
        end = self.torso.last().pose.position
        print('after the reset: the torso moved %.1f mm forward, %.1f mm sideways'
              % (1e3 * (end.x - start.x), 1e3 * (end.y - start.y)))
        self.assertLess(math.hypot(end.x - start.x - 0.1, end.y - start.y), 0.03)
        self.assertFalse(json.loads(self.balance.last().data)['fell'])


if __name__ == '__main__':
    rospy.init_node('test_fall')
    run_rostest_case('op3_manager', 'test_fall', Fall)
