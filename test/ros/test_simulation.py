#!/usr/bin/env python3
"""rostest node: the simulation's push interface, /op3/sim/apply_body_wrench (Gazebo's fields).

Bad requests (an unknown link or frame, NaN, a force over 100 N, a negative or too long duration)
are refused with the reason in the reply and on /robotis/status, the manager still cycling; a
push through ``rosrun op3_manager push`` moves the torso (judged on the ground truth), is recorded
on /op3/sim/pushes and drawn as an arrow on /op3/markers; a push with a start time begins then.
"""
import math
import subprocess
import unittest

import rospy
from geometry_msgs.msg import Point, PoseStamped, Vector3, Wrench
from sensor_msgs.msg import JointState
from visualization_msgs.msg import MarkerArray

from op3_manager.msg import Push, StatusMsg
from op3_manager.ros.testing import (Collector, StatusWatcher, run_rostest_case, start_up_seconds, wait_for_robot_time,
                                     wait_robot_seconds)
from op3_manager.srv import ApplyBodyWrench, ApplyBodyWrenchRequest

SERVICE = '/op3/sim/apply_body_wrench'
TIMEOUT = 30.0


def request(link='body_link', frame='world', force=(10.0, 0.0, 0.0), duration=0.1, start=0.0):
    return ApplyBodyWrenchRequest(body_name=link, reference_frame=frame, reference_point=Point(0.0, 0.0, 0.05),
                                  wrench=Wrench(force=Vector3(*force), torque=Vector3(0.0, 0.0, 0.0)),
                                  start_time=rospy.Time.from_sec(start), duration=rospy.Duration.from_sec(duration))


class Simulation(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.status = StatusWatcher()
        cls.present = Collector('/robotis/present_joint_states', JointState)
        cls.torso = Collector('/op3/ground_truth/torso_pose', PoseStamped)
        cls.pushes = Collector('/op3/sim/pushes', Push)
        cls.markers = Collector('/op3/markers', MarkerArray)
        rospy.wait_for_service(SERVICE, 60.0)
        cls.apply = rospy.ServiceProxy(SERVICE, ApplyBodyWrench)
        assert cls.torso.wait_count(10, 60.0), 'no ground truth of the torso'
        # the base module has moved to the init pose and holds it (half a second after, as test_push)
        assert wait_for_robot_time(cls.torso, start_up_seconds() + 0.5, 60.0), 'the init pose never held'

    def _still_cycling(self):
        start = self.present.count()
        self.assertTrue(self.present.wait_count(start + 50, TIMEOUT), 'the manager stopped cycling')

    def test_a_bad_requests_are_refused_with_the_reason(self):
        cases = [(request(link='tail_link'), "unknown link 'tail_link'"),
                 (request(frame='map'), "unknown reference frame 'map'"),
                 (request(force=(float('nan'), 0.0, 0.0)), 'NaN'),
                 (request(force=(150.0, 0.0, 0.0)), 'over the 100 N'),
                 (request(duration=-0.5), 'outside [0, 5.0] s'),
                 (request(duration=6.0), 'outside [0, 5.0] s')]
        pushes = self.pushes.count()
        for req, phrase in cases:
            first = self.status.count()
            answer = self.apply(req)
            self.assertFalse(answer.success, phrase)
            self.assertIn(phrase, answer.status_message)
            self.assertIsNotNone(self.status.wait_for_text(StatusMsg.STATUS_ERROR, phrase, TIMEOUT, first), phrase)
            self._still_cycling()
        self.assertEqual(self.pushes.count(), pushes, 'a refused push was recorded')

    def test_b_the_command_line_push_moves_the_torso_and_is_recorded(self):
        x0 = self.torso.last().pose.position.x
        first = self.pushes.count()
        run = subprocess.run(['rosrun', 'op3_manager', 'push', '15', '0', '--duration', '0.1'], stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, text=True, timeout=60)
        print(run.stdout)
        self.assertEqual(run.returncode, 0, run.stdout)
        self.assertIn('push: 15.0 N (1.50 N.s)', run.stdout)
        self.assertTrue(self.pushes.wait_count(first + 1, TIMEOUT))
        push = self.pushes.last()
        self.assertEqual((push.body_name, push.header.frame_id), ('body_link', 'world'))
        self.assertAlmostEqual(push.impulse, 1.5, places=6)
        self.assertGreater(push.reference_point.z, 0.0)    # at the torso's centre of mass, not its origin
        self.assertTrue(wait_robot_seconds(self.torso, 0.5))
        moved = max(m.pose.position.x for m in self.torso.since(0)) - x0
        print('torso moved %.1f mm forward' % (1e3 * moved))
        self.assertGreater(moved, 0.003)
        arrows = [mk for m in self.markers.since(0) for mk in m.markers if mk.ns == 'push']
        self.assertTrue(arrows and len(arrows[-1].points) == 2)
        self._still_cycling()

    def test_c_a_push_with_a_start_time_begins_then(self):
        now = self.present.last().header.stamp.to_sec()
        first = self.pushes.count()
        answer = self.apply(request(force=(0.0, 5.0, 0.0), start=now + 2.0))
        self.assertTrue(answer.success, answer.status_message)
        self.assertTrue(self.pushes.wait_count(first + 1, TIMEOUT))
        self.assertTrue(math.isclose(self.pushes.last().header.stamp.to_sec(), now + 2.0, abs_tol=0.02))


if __name__ == '__main__':
    rospy.init_node('test_simulation')
    run_rostest_case('op3_manager', 'test_simulation', Simulation)
