#!/usr/bin/env python3
"""rostest node: the real-time manager's period from header stamps of present_joint_states.

Each stamp is the wall time at which a cycle woke up; the period error is |consecutive stamp
difference - 8 ms|. Prints p50 / p99 / max. The median period error and the absence of catch-up bursts are asserted (the mean period is
printed: on a machine that stalls, the overrun policy lengthens it). The p99
bound (1 ms) is asserted when the manager meets it, or when this machine could: an idle loop
with the same clock policy runs in its own process during the same window, and if the manager
misses the bound while *that loop's* p99 is over it too (a virtual machine that stalls its
vCPU), the check is reported as skipped with both figures (the results file records the skip,
so the closing line counts it), never as passed.
"""
import multiprocessing
import time
import unittest

import numpy as np
import rospy
from sensor_msgs.msg import JointState

from op3_manager.framework.platform_jitter import idle_loop_lateness
from op3_manager.ros.testing import Collector, run_rostest_case

CYCLE = 0.008
WINDOW_S = 30.0          # s: 3750 cycles, so that the p99 rests on 37 of them
P99_LIMIT_S = 0.001
P50_LIMIT_S = 0.0002
OVERRUN_RESET_S = 0.003


class Jitter(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.present = Collector('/robotis/present_joint_states', JointState)
        assert cls.present.wait_count(100, 60.0), 'no present_joint_states'
        # the idle loop (the manager's clock policy, its busy-wait before each deadline) runs in a
        # process of its own during the same window, so that the machine's stalls hit both
        spin = float(rospy.get_param('/op3_manager/manager/realtime_clock/spin', 0.0003))
        with multiprocessing.get_context('spawn').Pool(1) as pool:
            idle = pool.apply_async(idle_loop_lateness, (CYCLE, int(WINDOW_S / CYCLE)), {'spin': spin})
            start = cls.present.count()
            time.sleep(WINDOW_S)
            stamps = np.array([m.header.stamp.to_sec() for m in cls.present.since(start)])
            cls.idle = idle.get(timeout=10.0 * WINDOW_S)
        cls.periods = np.diff(stamps)
        cls.error = np.abs(cls.periods - CYCLE)
        print('real-time period error over %d cycles: p50 %.3f ms, p99 %.3f ms, max %.3f ms (mean period %.4f ms); '
              'idle-loop lateness on this machine: p50 %.3f ms, p99 %.3f ms, max %.3f ms'
              % (len(cls.periods), np.percentile(cls.error, 50) * 1e3, np.percentile(cls.error, 99) * 1e3,
                 cls.error.max() * 1e3, cls.periods.mean() * 1e3, np.percentile(cls.idle, 50) * 1e3,
                 np.percentile(cls.idle, 99) * 1e3, cls.idle.max() * 1e3))

    def test_median_period_error(self):
        self.assertGreater(len(self.periods), 0.8 * WINDOW_S / CYCLE)
        self.assertLess(np.percentile(self.error, 50), P50_LIMIT_S)

    def test_no_catch_up_burst(self):
        # after an overrun the ROBOTIS policy sets the next deadline 3 ms after the late wake-up:
        # no period is shorter than that (less 1 ms of wake-up jitter), never a burst of cycles
        self.assertGreater(self.periods.min(), OVERRUN_RESET_S - P99_LIMIT_S)

    def test_p99_period_error(self):
        idle_p99 = np.percentile(self.idle, 99)
        if np.percentile(self.error, 99) >= P99_LIMIT_S and idle_p99 >= P99_LIMIT_S:
            self.skipTest('this machine stalls an idle loop by %.2f ms at p99 (the manager: %.2f ms): the 1 ms bound '
                          'cannot be judged here' % (idle_p99 * 1e3, np.percentile(self.error, 99) * 1e3))
        self.assertLess(np.percentile(self.error, 99), P99_LIMIT_S)


if __name__ == '__main__':
    rospy.init_node('test_jitter')
    run_rostest_case('op3_manager', 'test_jitter', Jitter)
