#!/usr/bin/env python3
"""rostest node: the real-time manager's period from header stamps of present_joint_states.

Each stamp is the wall time at which a cycle woke up (the clock's own reading), so the stamp
differences are the periods the bus saw. The verdict (op3_manager/evaluation/realtime.py, bounds
in config/evaluation.yaml ``realtime``): the manager kept cycling, median period error, no period
shorter than the bus's transfer of a cycle (the clock's ``min_period``), and the p99 period
error, judged where an idle loop with the same clock, run in its own process during the same
window, meets the bound; where it does not (a virtual CPU that stalls) the p99 is reported as
skipped with both figures, never as passed.

~expect: 'pass' (the default manager must meet every bound) or 'miss' (a manager with a module
that sleeps 9 ms every tenth cycle: the verdict must fail; a judge that passes it is broken).
~window: seconds of stamps.
"""
import multiprocessing
import time
import unittest

import numpy as np
import rospy
from sensor_msgs.msg import JointState

from op3_manager import config
from op3_manager.evaluation.realtime import RealTimeBounds, judge_periods
from op3_manager.framework.platform_jitter import idle_loop_period_error
from op3_manager.ros.testing import Collector, run_rostest_case


class Jitter(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.present = Collector('/robotis/present_joint_states', JointState)
        assert cls.present.wait_count(100, 60.0), 'no present_joint_states'
        manager = rospy.get_param('/op3_manager/manager')
        period = float(manager['control_cycle_ms']) / 1e3
        clock_settings = manager['realtime_clock']
        window = float(rospy.get_param('~window', 30.0))
        cls.expect = rospy.get_param('~expect', 'pass')
        with multiprocessing.get_context('spawn').Pool(1) as pool:
            idle = pool.apply_async(idle_loop_period_error, (period, int(window / period)), clock_settings)
            start = cls.present.count()
            time.sleep(window)
            stamps = np.array([m.header.stamp.to_sec() for m in cls.present.since(start)])
            idle_errors = idle.get(timeout=10.0 * window)
        bounds = RealTimeBounds.from_config(config.load_yaml('evaluation.yaml')['realtime'])
        cls.verdict = judge_periods(stamps, idle_errors, period, float(clock_settings['min_period']), window, bounds)
        print('real-time manager (%s expected): %s; failures: %s'
              % (cls.expect, cls.verdict.describe(), cls.verdict.failures or 'none'))

    def test_verdict(self):
        v = self.verdict
        if self.expect == 'pass':
            self.assertEqual(v.failures, [], v.describe())
        if not v.failures and not v.p99_judgeable:
            self.skipTest('this machine moves an idle loop\'s period by %.2f ms at p99 (the manager: %.2f ms): the '
                          '1 ms bound cannot be judged here' % (1e3 * v.idle_p99_error, 1e3 * v.p99_error))
        if self.expect == 'miss':
            self.assertNotEqual(v.failures, [], 'a manager that overruns passed the verdict: ' + v.describe())

if __name__ == '__main__':
    rospy.init_node('test_jitter')
    run_rostest_case('op3_manager', 'test_jitter', Jitter)
