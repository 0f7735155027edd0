#!/usr/bin/env python3
"""rostest node: walking to a goal through the WalkTo action, judged on PyBullet's ground truth.

~mode 'goal': send ~goal = [x, y, yaw_deg] relative to the feet (base_footprint) to the
sitting robot (it stands first), wait for the result, then judge on the physics: no fall
(the manager's judge on /op3/ground_truth/balance: no link but the soles on the ground, torso
tilt under 20 deg), the ZMP inside the support polygon (5 mm) in 98 % of the samples, the feet's
true final midpoint within 3 cm and 3 deg of the goal placed by their true start; and the
odometry's final stance within 5 cm of the truth (bounds: config/evaluation.yaml).
~mode 'cancel_and_invalid': invalid goals are refused with their reason on the action result
and on /robotis/status while the robot stays balanced and the manager keeps cycling; a cancel
mid-walk stops within one step with the feet together.
~mode 'interfaces': a goal on /move_base_simple/goal (rviz's "2D Nav Goal") walks the sitting
robot there; ``rosrun op3_manager walk_to X Y YAW_DEG --relative --sit`` walks, prints its
progress, exits 0 and leaves the robot sitting (sit_at_end); both judged on the physics.
Every verdict is an assertion: in lockstep the physics is deterministic.
"""
import json
import math
import subprocess
import time
import unittest

import actionlib
import numpy as np
import rospy
from geometry_msgs.msg import PoseArray, PoseStamped
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from sensor_msgs.msg import JointState
from std_msgs.msg import String

from op3_manager import config
from op3_manager.msg import JointCtrlModule, StatusMsg, WalkToAction, WalkToActionGoal, WalkToActionResult
from op3_manager.robot.kinematics import wrap_angle
from op3_manager.ros.testing import (Collector, StatusWatcher, run_rostest_case, stance, wait_robot_seconds,
                                     walk_under_way)
from op3_manager.tools.walk_to import goal_message

FEET_TOGETHER_M = 0.01      # the feet side by side: along-foot offset and spacing error under this
SETTLE_S = 1.0              # s of robot time the robot stands after a goal ends before its stance is read
EVALUATION = config.load_yaml('evaluation.yaml')
JUDGE = EVALUATION['evaluation']                   # fall and ZMP bounds, as the manager's judge uses them
TARGETS = EVALUATION['targets']['navigation']      # goal and odometry tolerances


def compose(base, rel):
    c, s = math.cos(base[2]), math.sin(base[2])
    return np.array([base[0] + c * rel[0] - s * rel[1], base[1] + s * rel[0] + c * rel[1],
                     wrap_angle(base[2] + rel[2])])


def relative(base, pose):
    c, s = math.cos(base[2]), math.sin(base[2])
    d = pose[:2] - base[:2]
    return np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1], wrap_angle(pose[2] - base[2])])


def goal_msg(x, y, yaw_deg, frame='base_footprint', qw=None):
    """walk_to's goal, relative to the feet, in another frame or with a spoiled quaternion."""
    goal = goal_message(x, y, yaw_deg, relative=True, sit=False)
    goal.target_pose.header.frame_id = frame
    if qw is not None:
        goal.target_pose.pose.orientation.w = qw
    return goal


class NavigationBase(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.status = StatusWatcher()
        cls.soles = Collector('/op3/ground_truth/soles', PoseArray)
        cls.balance = Collector('/op3/ground_truth/balance', String)
        cls.present = Collector('/robotis/present_joint_states', JointState)
        cls.client = actionlib.SimpleActionClient('/op3/walk_to', WalkToAction)
        assert cls.client.wait_for_server(rospy.Duration(120.0)), 'no /op3/walk_to action server'
        assert cls.soles.wait_count(1, 60.0), 'no ground truth of the soles'
        cls.timeout = float(rospy.get_param('~timeout', 400.0))


class NavigationGoal(NavigationBase):
    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.run_goal()

    @classmethod
    def run_goal(cls):
        gx, gy, gyaw = (float(v) for v in rospy.get_param('~goal'))
        start, _ = stance(cls.soles.last())
        wall = time.monotonic()
        cls.client.send_goal(goal_msg(gx, gy, gyaw))
        finished = cls.client.wait_for_result(rospy.Duration(cls.timeout))
        cls.result = cls.client.get_result()
        assert wait_robot_seconds(cls.soles, SETTLE_S), 'no ground truth of the soles after the goal'
        end, _ = stance(cls.soles.last())
        cls.expected = compose(start, (gx, gy, math.radians(gyaw)))
        cls.true_rel = relative(start, end)
        cls.error = (float(np.hypot(*(end[:2] - cls.expected[:2]))),
                     abs(math.degrees(wrap_angle(end[2] - cls.expected[2]))))
        cls.verdicts = json.loads(cls.balance.last().data)
        # odom was fixed (by the manager, at start-up) where the feet stood when the goal came
        r = cls.result
        cls.odometry_error = None if r is None else float(np.hypot(r.final_pose.x - cls.true_rel[0],
                                                                   r.final_pose.y - cls.true_rel[1]))
        print('navigation: goal (%.2f, %.2f, %.0f deg) finished %s, success %s (%s) in %.1f s wall; true end '
              '(%.3f, %.3f, %.1f deg) relative to the start: %.1f mm and %.2f deg from the goal; odometry %s; '
              'fell %s, max tilt %.1f deg, ZMP inside %.1f %%, steps %s'
              % (gx, gy, gyaw, finished, r and r.success, r and r.reason, time.monotonic() - wall, cls.true_rel[0],
                 cls.true_rel[1], math.degrees(cls.true_rel[2]), 1e3 * cls.error[0], cls.error[1],
                 'n/a' if cls.odometry_error is None else '%.1f mm from the truth' % (1e3 * cls.odometry_error),
                 cls.verdicts['fell'], cls.verdicts['max_torso_tilt_deg'], 100 * cls.verdicts['zmp_inside_ratio'],
                 r and r.steps))

    # ----------------------------------------------------------------- a goal
    def test_goal_answered(self):
        self.assertIsNotNone(self.result, 'no result within %.0f s' % self.timeout)
        self.assertGreater(self.result.steps, 0)

    def test_goal_no_fall(self):
        v = self.verdicts
        self.assertEqual(v['non_sole_ground_contacts'], [])
        self.assertLess(v['max_torso_tilt_deg'], JUDGE['max_tilt_deg'])
        self.assertFalse(v['fell'], 'the robot fell (max tilt %.1f deg)' % v['max_torso_tilt_deg'])

    def test_goal_zmp_inside(self):
        self.assertGreaterEqual(self.verdicts['zmp_inside_ratio'], JUDGE['zmp_inside_ratio'])

    def test_goal_reached(self):
        distance, angle = self.error
        self.assertLess(distance, TARGETS['position_tolerance'], 'the true final stance is %.1f mm from the goal'
                        % (1e3 * distance))
        self.assertLess(angle, TARGETS['yaw_tolerance_deg'], 'the true final stance is %.2f deg from the goal'
                        % angle)

    def test_odometry_error(self):
        self.assertIsNotNone(self.odometry_error)
        self.assertLess(self.odometry_error, TARGETS['odometry_tolerance'],
                        'odometry ends %.1f mm from the truth' % (1e3 * self.odometry_error))


class NavigationRefusalsAndCancel(NavigationBase):
    def _refused(self, goal, phrase):
        start = self.status.count()
        self.client.send_goal(goal)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(60.0)))
        result = self.client.get_result()
        self.assertFalse(result.success)
        self.assertIn(phrase, result.reason)
        self.assertIsNotNone(self.status.wait_for_text(StatusMsg.STATUS_ERROR, phrase, 10.0, start))
        cycles = self.present.count()
        self.assertTrue(self.present.wait_count(cycles + 20, 30.0), 'the manager stopped cycling')

    def test_a_invalid_goals_refused(self):
        self._refused(goal_msg(float('nan'), 0.0, 0.0), 'NaN')
        self._refused(goal_msg(0.5, 0.0, 0.0, frame='map'), "goal frame 'map'")
        self._refused(goal_msg(0.5, 0.0, 0.0, qw=3.0), 'not a unit quaternion')
        self._refused(goal_msg(5.0, 0.0, 0.0), 'beyond')
        self._refused(goal_msg(0.002, 0.0, 0.0), 'no-go margin')
        v = json.loads(self.balance.last().data)
        self.assertFalse(v['fell'])
        self.assertLess(v['max_torso_tilt_deg'], JUDGE['max_tilt_deg'])

    def test_b_cancel_stops_within_one_step_feet_together(self):
        feedback = walk_under_way(self.client, goal_msg(1.0, 0.0, 0.0), 4)
        self.assertIsNotNone(feedback, 'the walk did not get going')
        done_at_cancel = feedback[-1].steps_done
        self.client.cancel_goal()
        self.assertTrue(self.client.wait_for_result(rospy.Duration(120.0)))
        result = self.client.get_result()
        self.assertEqual(self.client.get_state(), actionlib.GoalStatus.PREEMPTED)
        self.assertFalse(result.success)
        # the step under way, then at most one closing step
        self.assertLessEqual(result.steps, done_at_cancel + 2)
        self.assertTrue(wait_robot_seconds(self.soles, SETTLE_S))
        _, ((lx, ly, lyaw), (rx, ry, ryaw)) = stance(self.soles.last())
        c, s = math.cos(lyaw), math.sin(lyaw)
        along, across = c * (rx - lx) + s * (ry - ly), -s * (rx - lx) + c * (ry - ly)
        print('cancel: %d steps done at the cancel, %d in all; right sole %.1f mm along and %.1f mm across the left'
              % (done_at_cancel, result.steps, 1e3 * along, 1e3 * across))
        self.assertLess(abs(along), FEET_TOGETHER_M)
        self.assertLess(abs(-across - 0.095), FEET_TOGETHER_M)
        self.assertFalse(json.loads(self.balance.last().data)['fell'])


class NavigationInterfaces(NavigationBase):
    """The goal topic and the command-line helper, on the same manager (the robot sits first)."""

    def _end_pose(self, start):
        self.assertTrue(wait_robot_seconds(self.soles, SETTLE_S))
        end, _ = stance(self.soles.last())
        return relative(start, end)

    def test_a_move_base_simple_goal_walks_there(self):
        publisher = rospy.Publisher('/move_base_simple/goal', PoseStamped, queue_size=1)
        deadline = time.monotonic() + 30.0
        while publisher.get_num_connections() == 0 and time.monotonic() < deadline:
            time.sleep(0.05)
        start, _ = stance(self.soles.last())
        first = self.status.count()
        pose = PoseStamped()
        pose.header.frame_id = 'odom'       # odom was fixed where the feet stood at start-up
        pose.pose.position.x, pose.pose.orientation.w = 0.12, 1.0
        publisher.publish(pose)
        done = self.status.wait_for_text(StatusMsg.STATUS_INFO, 'succeeded', self.timeout, first)
        self.assertIsNotNone(done, 'the goal from /move_base_simple/goal did not succeed')
        rel = self._end_pose(start)
        print('move_base_simple/goal: true end (%.3f, %.3f, %.2f deg) for (0.120, 0, 0)'
              % (rel[0], rel[1], math.degrees(rel[2])))
        self.assertLess(math.hypot(rel[0] - 0.12, rel[1]), TARGETS['position_tolerance'])
        self.assertFalse(json.loads(self.balance.last().data)['fell'])

    def test_b_walk_to_command_line_sits_at_the_end(self):
        modules = Collector('/robotis/present_joint_ctrl_modules', JointCtrlModule)
        start, _ = stance(self.soles.last())
        run = subprocess.run(['rosrun', 'op3_manager', 'walk_to', '0.1', '0', '0', '--relative', '--sit'],
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=self.timeout)
        print(run.stdout)
        self.assertEqual(run.returncode, 0, run.stdout)
        self.assertIn('walk_to: reached', run.stdout)
        self.assertIn('steps', run.stdout.splitlines()[0])   # progress printed while walking
        rel = self._end_pose(start)
        self.assertLess(math.hypot(rel[0] - 0.1, rel[1]), TARGETS['position_tolerance'])
        # sat down: the sit module owns the legs and the torso is down in the init squat
        self.assertTrue(modules.wait_count(1, 10.0))
        owners = dict(zip(modules.last().joint_name, modules.last().module_name))
        self.assertEqual(owners['l_knee'], 'sit_module')
        verdicts = json.loads(self.balance.last().data)
        self.assertFalse(verdicts['fell'])
        self.assertLess(self.soles.last().poses[0].position.z, 0.01)


def world_pose(x, y, yaw, frame='world'):
    """A PoseStamped at (x, y, yaw) in ``frame``, stamped now."""
    pose = PoseStamped()
    pose.header.frame_id, pose.header.stamp = frame, rospy.Time.now()
    pose.pose.position.x, pose.pose.position.y = x, y
    pose.pose.orientation.z, pose.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
    return pose


class NavigationInWorld(NavigationBase):
    """Goals given in ``world`` (as rviz sends them with its default fixed frame), placed into odom
    through tf, judged against the true poses in the world."""

    def _walk_in_world(self, rel, send):
        start, _ = stance(self.soles.last())
        goal = compose(start, rel)
        first = self.status.count()
        send(world_pose(*goal))
        end = self._end_after(first)
        error = (float(np.hypot(*(end[:2] - goal[:2]))), abs(math.degrees(wrap_angle(end[2] - goal[2]))))
        print('goal in world %s: true end %.1f mm and %.2f deg from it' % (np.round(goal, 3), 1e3 * error[0], error[1]))
        self.assertLess(error[0], TARGETS['position_tolerance'])
        self.assertLess(error[1], TARGETS['yaw_tolerance_deg'])
        self.assertFalse(json.loads(self.balance.last().data)['fell'])

    def _end_after(self, first):
        done = self.status.wait_for_text(StatusMsg.STATUS_INFO, 'succeeded', self.timeout, first)
        self.assertIsNotNone(done, 'the goal did not succeed')
        self.assertTrue(wait_robot_seconds(self.soles, SETTLE_S))
        end, _ = stance(self.soles.last())
        return end

    def test_a_move_base_simple_goal_in_world(self):
        publisher = rospy.Publisher('/move_base_simple/goal', PoseStamped, queue_size=1)
        deadline = time.monotonic() + 30.0
        while publisher.get_num_connections() == 0 and time.monotonic() < deadline:
            time.sleep(0.05)
        self._walk_in_world((0.12, 0.0, 0.0), publisher.publish)

    def test_b_move_base_action_in_world(self):
        client = actionlib.SimpleActionClient('/move_base', MoveBaseAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(60.0)), 'no /move_base action server')
        feedback = []

        def send(pose):
            client.send_goal(MoveBaseGoal(target_pose=pose), feedback_cb=feedback.append)
            self.assertTrue(client.wait_for_result(rospy.Duration(self.timeout)))
            self.assertEqual(client.get_state(), actionlib.GoalStatus.SUCCEEDED, client.get_goal_status_text())
        self._walk_in_world((0.1, 0.05, math.radians(20.0)), send)
        self.assertTrue(feedback and feedback[-1].base_position.header.frame_id == 'odom')

    def test_c_a_frame_tf_does_not_know_is_refused(self):
        client = actionlib.SimpleActionClient('/move_base', MoveBaseAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(60.0)))
        first = self.status.count()
        client.send_goal(MoveBaseGoal(target_pose=world_pose(0.1, 0.0, 0.0, frame='map')))
        self.assertTrue(client.wait_for_result(rospy.Duration(60.0)))
        self.assertEqual(client.get_state(), actionlib.GoalStatus.REJECTED)
        self.assertIn("goal frame 'map'", client.get_goal_status_text())
        self.assertIsNotNone(self.status.wait_for_text(StatusMsg.STATUS_ERROR, "goal frame 'map'", 10.0, first))


class NavigationSequence(NavigationBase):
    """Goal after goal: from new walk_to processes right after the launch is up, then a goal that
    preempts one under way."""

    def test_a_three_walk_to_processes_in_a_row(self):
        for k in range(3):
            start, _ = stance(self.soles.last())
            # walk_to's own bound on the result, under the test's: a goal that goes missing is then
            # reported with where it stood (once, on a fresh Debian root, a walk_to never returned)
            run = subprocess.run(['rosrun', 'op3_manager', 'walk_to', '0.08', '0', '0', '--relative',
                                  '--result-timeout', '%.0f' % (0.75 * self.timeout)],
                                 stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=self.timeout)
            print('walk_to %d: exit %d, %s' % (k + 1, run.returncode, run.stdout.strip().splitlines()[-1:]))
            self.assertEqual(run.returncode, 0, run.stdout)
            self.assertIn('walk_to: reached', run.stdout)
            self.assertTrue(wait_robot_seconds(self.soles, SETTLE_S))
            end, _ = stance(self.soles.last())
            rel = relative(start, end)
            self.assertLess(math.hypot(rel[0] - 0.08, rel[1]), TARGETS['position_tolerance'], 'walk %d' % (k + 1))

    def test_b_a_new_goal_preempts_the_one_under_way(self):
        first = walk_under_way(self.client, goal_msg(1.0, 0.0, 0.0), 3)
        self.assertIsNotNone(first, 'the first walk did not get going')
        second = actionlib.SimpleActionClient('/op3/walk_to', WalkToAction)
        self.assertTrue(second.wait_for_server(rospy.Duration(60.0)))
        start, _ = stance(self.soles.last())
        second.send_goal(goal_msg(0.05, 0.0, 0.0))   # relative to the feet when the navigator takes it
        self.assertTrue(self.client.wait_for_result(rospy.Duration(self.timeout)))
        self.assertEqual(self.client.get_state(), actionlib.GoalStatus.PREEMPTED)
        self.assertIn('preempted by a newer goal', self.client.get_result().reason)
        self.assertTrue(second.wait_for_result(rospy.Duration(self.timeout)))
        self.assertEqual(second.get_state(), actionlib.GoalStatus.SUCCEEDED, second.get_goal_status_text())
        self.assertTrue(second.get_result().success)
        self.assertFalse(json.loads(self.balance.last().data)['fell'])

    def test_c_a_goal_stamped_before_the_last_one_still_runs(self):
        """A client whose clock is behind (on simulated time before its first /clock, or on the
        wall clock against a launch on simulated time) stamps its goal before the last goal's:
        actionlib's simple server recalled such a goal unseen (state 8, no step taken)."""
        results = Collector('/op3/walk_to/result', WalkToActionResult)
        publisher = rospy.Publisher('/op3/walk_to/goal', WalkToActionGoal, queue_size=1)
        deadline = time.monotonic() + 30.0
        while publisher.get_num_connections() == 0 and time.monotonic() < deadline:
            time.sleep(0.05)
        goal = WalkToActionGoal()
        goal.goal_id.id, goal.goal_id.stamp = 'a-client-whose-clock-is-behind', rospy.Time(1.0)
        goal.goal = goal_msg(0.05, 0.0, 0.0)
        publisher.publish(goal)
        done = results.wait_for(lambda m: m.status.goal_id.id == goal.goal_id.id, self.timeout)
        self.assertIsNotNone(done, 'no result for the early-stamped goal')
        self.assertEqual(done.status.status, actionlib.GoalStatus.SUCCEEDED, done.status.text)
        self.assertGreater(done.result.steps, 0)


if __name__ == '__main__':
    rospy.init_node('test_navigation')
    mode = rospy.get_param('~mode', 'goal')
    if mode == 'goal':
        run_rostest_case('op3_manager', 'navigation_goal', NavigationGoal)
    elif mode == 'interfaces':
        run_rostest_case('op3_manager', 'navigation_interfaces', NavigationInterfaces)
    elif mode == 'world':
        run_rostest_case('op3_manager', 'navigation_world', NavigationInWorld)
    elif mode == 'sequence':
        run_rostest_case('op3_manager', 'navigation_sequence', NavigationSequence)
    else:
        run_rostest_case('op3_manager', 'navigation_refusals', NavigationRefusalsAndCancel)
