#!/usr/bin/env python3
"""rostest node: the real-time manager's period from header stamps of present_joint_states.

Each stamp is the wall time at which a cycle woke up (the clock's own reading), so the stamp
differences are the periods the bus saw. The verdict (op3_manager/evaluation/realtime.py, bounds
in config/evaluation.yaml ``realtime``): the manager kept cycling, median period error, no period
shorter than the bus's transfer of a cycle (the clock's ``min_period``), and the late periods
(more than 1 ms off): 1 % of its own plus twice what a floor loop with the same clock and 2 ms
of computation a cycle, run in its own process during the same window, suffers from the
machine. Where the floor loop itself is late too often (a virtual CPU that stalls) the tail is
reported as skipped with both figures, never as passed.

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
from op3_manager.framework.platform_jitter import loop_period_error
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
        bounds = RealTimeBounds.from_config(config.load_yaml('evaluation.yaml')['realtime'])
        with multiprocessing.get_context('spawn').Pool(1) as pool:
            floor = pool.apply_async(loop_period_error, (period, int(window / period), bounds.floor_work),
                                     clock_settings)
            start = cls.present.count()
            time.sleep(window)
            stamps = np.array([m.header.stamp.to_sec() for m in cls.present.since(start)])
            floor_errors = floor.get(timeout=10.0 * window)
        cls.bounds = bounds
        cls.verdict = judge_periods(stamps, floor_errors, period, float(clock_settings['min_period']), window,
                                    bounds)
        print('real-time manager (%s expected): %s; failures: %s'
              % (cls.expect, cls.verdict.describe(), cls.verdict.failures or 'none'))

    def test_verdict(self):
        v = self.verdict
        if self.expect == 'pass':
            self.assertEqual(v.failures, [], v.describe())
        if not v.failures and not v.tail_judgeable:
            self.skipTest('this machine makes a loop with %.1f ms of work a cycle late in %.2f %% of its periods (p99 '
                          '%.2f ms), more than a verdict on the tail can stand on; the manager: %.2f %% late, p99 '
                          '%.2f ms' % (1e3 * self.bounds.floor_work, 100 * v.floor_late_fraction,
                                       1e3 * v.floor_p99_error, 100 * v.late_fraction, 1e3 * v.p99_error))
        if self.expect == 'miss':
            self.assertNotEqual(v.failures, [], 'a manager that overruns passed the verdict: ' + v.describe())

if __name__ == '__main__':
    rospy.init_node('test_jitter')
    run_rostest_case('op3_manager', 'test_jitter', Jitter)
