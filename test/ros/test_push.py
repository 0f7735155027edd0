#!/usr/bin/env python3
"""rostest node: a lateral push toward the swing foot while walking, survived by stepping out.

A WalkTo goal 0.8 m forward; at a fraction of the first single support on the ``support`` foot
from step 4 on, a push of ``impulse`` N s (a 0.1 s force at body_link's centre of mass, world
axes) toward the other (swinging) foot, scheduled at that instant of robot time through
/op3/sim/apply_body_wrench's start_time. Asserted on the ground truth: no link but the soles
touched the ground (the judge's verdict) and the torso never tilted 20 degrees; the footsteps
topic shows the pushed step's landing moved outward by more than 1 cm; the goal succeeds and
the feet's true midpoint ends within 3 cm / 3 degrees of the goal placed by their true start.
"""
import json
import math
import unittest

import actionlib
import rospy
from geometry_msgs.msg import Point, PointStamped, PoseArray, PoseStamped, Vector3, Wrench
from std_msgs.msg import String

from op3_manager import config
from op3_manager.msg import Push, WalkToAction
from op3_manager.ros.testing import (Collector, run_rostest_case, stance, start_up_seconds, tilt_deg,
                                     wait_for_robot_time)
from op3_manager.srv import ApplyBodyWrench, ApplyBodyWrenchRequest
from op3_manager.tools.push import link_com
from op3_manager.tools.walk_to import goal_message

TIMEOUT = 300.0
DURATION = 0.1
MAX_TILT_DEG = float(config.load_yaml('evaluation.yaml')['evaluation']['max_tilt_deg'])
GOAL_X = 0.8
CYCLE = 0.008


class WalkingPush(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.impulse = float(rospy.get_param('~impulse'))
        cls.support = rospy.get_param('~support')
        cls.fraction = float(rospy.get_param('~fraction'))
        cls.com_reference = Collector('/op3/walking/com_reference', PointStamped)
        cls.footsteps = Collector('/op3/walking/footsteps', PoseArray)
        cls.torso = Collector('/op3/ground_truth/torso_pose', PoseStamped)
        cls.soles = Collector('/op3/ground_truth/soles', PoseArray)
        cls.balance = Collector('/op3/ground_truth/balance', String)
        cls.pushes = Collector('/op3/sim/pushes', Push)
        cls.client = actionlib.SimpleActionClient('/op3/walk_to', WalkToAction)
        assert cls.client.wait_for_server(rospy.Duration(120.0)), 'no /op3/walk_to action server'
        rospy.wait_for_service('/op3/sim/apply_body_wrench', 60.0)
        cls.push = rospy.ServiceProxy('/op3/sim/apply_body_wrench', ApplyBodyWrench)
        assert cls.soles.wait_count(10, 60.0)
        # the goal after the start-up's init pose, on a robot at rest: the walk and the push then
        # meet the same robot whenever the goal's message arrives
        assert wait_for_robot_time(cls.soles, start_up_seconds() + 0.5, 60.0), 'the start-up did not end'

    def test_a_push_toward_the_swing_foot_is_survived_with_a_moved_footstep(self):
        walking = config.load_yaml('walking.yaml')['walking']
        first_steps = self.footsteps.count()
        self.client.send_goal(goal_message(GOAL_X, 0.0, 0.0, relative=True, sit=False))
        first = self.com_reference.wait_for(lambda m: True, 120.0)
        self.assertIsNotNone(first, 'the walk did not start')
        start, _ = stance(self.soles.last())
        plan = self.footsteps.wait_for(lambda m: True, 10.0, first_steps)
        self.assertIsNotNone(plan, 'no footsteps published')
        steps = plan.poses
        # the walk's clock: its first cycle (t = 8 ms) is the first reference's stamp
        walk_start = first.header.stamp.to_sec() - CYCLE
        index = next(k for k in range(4, len(steps) - 1)
                     if (steps[k].position.y < steps[k + 1].position.y) == (self.support == 'left'))
        # step `index` lands the swing foot (the other one): its single support starts after the
        # initial double support and `index` whole steps
        ss_start = walking['t_initial_ds'] + index * (walking['t_ss'] + walking['t_ds'])
        push_at = walk_start + ss_start + self.fraction * walking['t_ss']
        toward = -1.0 if self.support == 'left' else 1.0          # toward the swing foot
        first_pose = self.torso.count()
        answer = self.push(ApplyBodyWrenchRequest(
            body_name='body_link', reference_frame='world', reference_point=Point(*link_com('body_link')),
            wrench=Wrench(force=Vector3(0.0, toward * self.impulse / DURATION, 0.0)),
            start_time=rospy.Time.from_sec(push_at), duration=rospy.Duration.from_sec(DURATION)))
        self.assertTrue(answer.success, answer.status_message)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(TIMEOUT)))
        result = self.client.get_result()
        rospy.sleep(1.0)
        verdicts = json.loads(self.balance.last().data)
        tilt = max(tilt_deg(m) for m in self.torso.since(first_pose))
        print('push: %.2f N s toward the swing foot at %.0f %% of a %s support (step %d, t = %.3f s): %s'
              % (self.impulse, 100 * self.fraction, self.support, index, push_at, answer.status_message))
        self.assertFalse(verdicts['fell'], 'the robot fell: %s' % verdicts)
        self.assertLess(tilt, MAX_TILT_DEG)
        moved = 0.0
        for msg in self.footsteps.since(first_steps):
            if len(msg.poses) > index:
                moved = max(moved, toward * (msg.poses[index].position.y - steps[index].position.y))
        print('push: the pushed step landed %.1f mm outward of its plan; torso tilt %.1f deg; %s'
              % (1e3 * moved, tilt, result.reason or 'goal reached'))
        self.assertGreater(moved, 0.01, 'the pushed step was not moved outward')
        self.assertEqual(self.client.get_state(), actionlib.GoalStatus.SUCCEEDED, result.reason)
        end, _ = stance(self.soles.last())
        c, s = math.cos(start[2]), math.sin(start[2])
        error = math.hypot(end[0] - start[0] - c * GOAL_X, end[1] - start[1] - s * GOAL_X)
        error_deg = abs(math.degrees(math.atan2(math.sin(end[2] - start[2]), math.cos(end[2] - start[2]))))
        print('push: the feet ended %.1f mm and %.2f deg from the goal (ground truth)' % (1e3 * error, error_deg))
        self.assertLessEqual(error, 0.03)
        self.assertLessEqual(error_deg, 3.0)
        self.assertEqual(len(self.pushes.since(0)), 1)


if __name__ == '__main__':
    rospy.init_node('test_push')
    run_rostest_case('op3_manager', 'test_push', WalkingPush)
