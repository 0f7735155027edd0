#!/usr/bin/env python3
"""rostest node: a stand sent on /robotis/posture/command before the start-up's ini_pose.

The manager schedules the base module's ini_pose ``ini_pose_delay`` s after start (6 s here, at
wall-clock pace); the stand module takes the joints before that. Asserted: the stand runs once
to its end, the ini_pose is skipped with a status naming the module that had the joints, the
legs stay with the stand module, and the robot stands on the ground truth (the torso at least
the judge's standing height above the ground).
"""
import time
import unittest

import rospy
from geometry_msgs.msg import PoseStamped
from std_msgs.msg import String

from op3_manager import config
from op3_manager.msg import JointCtrlModule, StatusMsg
from op3_manager.ros.testing import Collector, StatusWatcher, run_rostest_case

INFO = StatusMsg.STATUS_INFO
MIN_TORSO_HEIGHT = float(config.load_yaml('evaluation.yaml')['evaluation']['min_torso_height'])


class StartUp(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.status = StatusWatcher()
        cls.torso = Collector('/op3/ground_truth/torso_pose', PoseStamped)
        cls.modules = Collector('/robotis/present_joint_ctrl_modules', JointCtrlModule)
        cls.posture = rospy.Publisher('/robotis/posture/command', String, queue_size=1, latch=True)
        # every connection made before the command: the status of its start is not latched
        deadline = time.monotonic() + 60.0
        while time.monotonic() < deadline and not (cls.posture.get_num_connections() > 0 and
                                                   cls.status.sub.get_num_connections() > 0 and cls.torso.count() > 0):
            time.sleep(0.01)
        assert cls.posture.get_num_connections() > 0, 'the manager does not read /robotis/posture/command'
        assert cls.status.sub.get_num_connections() > 0, 'no connection to /robotis/status'

    def test_a_stand_before_the_start_up_pose_runs_to_its_end(self):
        delay = float(rospy.get_param('/op3_manager/manager/ini_pose_delay'))
        self.posture.publish(String('stand'))
        started = self.status.wait_for_text(INFO, 'stand started', 30.0)
        self.assertIsNotNone(started, 'the stand did not start')
        self.assertLess(started.header.stamp.to_sec(), delay,
                        'the stand started at %.3f s, after the ini_pose was due (%.1f s): nothing to judge'
                        % (started.header.stamp.to_sec(), delay))
        skipped = self.status.wait_for_text(INFO, 'ini_pose skipped: stand_module', 30.0)
        self.assertIsNotNone(skipped, 'no status saying the ini_pose was skipped')
        self.assertIsNotNone(self.status.wait_for_text(INFO, 'stand finished', 30.0), 'the stand did not finish')
        texts = [m.status_msg for m in self.status.since(0)]
        self.assertEqual(sum('stand started' in t for t in texts), 1, texts)
        self.assertFalse(any('start moving to ini_pose' in t for t in texts), texts)
        owners = dict(zip(self.modules.last().joint_name, self.modules.last().module_name))
        self.assertEqual(owners['l_knee'], 'stand_module')
        self.assertGreater(self.torso.last().pose.position.z, MIN_TORSO_HEIGHT)


if __name__ == '__main__':
    rospy.init_node('start_up_test')
    run_rostest_case('op3_manager', 'start_up', StartUp)
