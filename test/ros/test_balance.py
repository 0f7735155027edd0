#!/usr/bin/env python3
"""rostest node: a timed stand-walk-sit run judged on PyBullet's ground truth.

Waits for the manager to finish its timeline and write its summary (the judge of
op3_manager/evaluation/balance.py fed with the physics' contact forces, torso and sole poses
every cycle), then asserts, with every bound from config/evaluation.yaml: the sequence
completed with the expected steps; no fall (no link but the soles on the ground, torso tilt and
height, soles flat during stand-up and sit-down); the measured ZMP inside the support polygon in
the required fraction of samples; the distance walked and every landing within their tolerances
(``evaluation`` for the demo, ``targets.<~targets>`` for other runs, e.g. the long walk).
With ~bus_loss (the probability of a lost status packet): the bus's loss rate on /diagnostics
matches it and /robotis/status carries at most one bus report a second, not one a packet.
Parameters: ~summary_file, ~expected_steps, ~timeout, ~targets, ~bus_loss.
"""
import json
import os
import time
import unittest

import rospy
from diagnostic_msgs.msg import DiagnosticArray

from op3_manager import config
from op3_manager.msg import StatusMsg
from op3_manager.ros.testing import Collector, StatusWatcher, run_rostest_case

EVALUATION = config.load_yaml('evaluation.yaml')


class Balance(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.status = StatusWatcher()
        cls.diagnostics = Collector('/diagnostics', DiagnosticArray)
        cls.bounds = dict(EVALUATION['evaluation'])
        targets = rospy.get_param('~targets', '')
        if targets:
            cls.bounds.update(EVALUATION['targets'][targets])
        path = rospy.get_param('~summary_file')
        started = time.time()
        deadline = time.monotonic() + float(rospy.get_param('~timeout', 600.0))

        def written():  # by this run, not left over from an earlier one
            return os.path.exists(path) and os.path.getmtime(path) >= started
        while not written() and time.monotonic() < deadline:
            time.sleep(0.5)
        time.sleep(0.5)
        with open(path) as f:
            cls.summary = json.load(f)
        cls.balance = cls.summary['balance']
        b = cls.balance
        print('balance: fell %s, max tilt %.1f deg, min torso %.3f m, ZMP inside %.2f %% (worst %.4f m), '
              'distance %.3f m of %.3f m, steps %d, max landing error %s m, real-time factor %.2f, ZMP tracking '
              'error (against the MPC\'s first ZMP) %s'
              % (b['fell'], b['max_torso_tilt_deg'], b['min_torso_height_standing_m'] or -1,
                 100 * b['zmp_inside_ratio'],
                 b['zmp_worst_excursion_m'] or 0.0, b.get('distance_walked_m', -1), b.get('planned_distance_m', -1),
                 b['steps_taken'], b['max_landing_error_m'], cls.summary['real_time_factor'],
                 b.get('zmp_tracking_error_m')))

    def test_sequence_completed(self):
        self.assertIsNotNone(self.status.wait_for_text(StatusMsg.STATUS_INFO, 'sequence: complete', 5.0))
        self.assertEqual(self.balance['steps_taken'], int(rospy.get_param('~expected_steps')))

    def test_no_fall(self):
        b, bounds = self.balance, self.bounds
        self.assertEqual(b['non_sole_ground_contacts'], [])
        self.assertLess(b['max_torso_tilt_deg'], bounds['max_tilt_deg'])
        self.assertGreater(b['min_torso_height_standing_m'], bounds['min_torso_height'])
        # stand-up and sit-down: the soles stay flat (walking lands heel or toe first, reported only)
        for label in ('stand', 'sit'):
            self.assertLess(b['max_sole_tilt_in_contact_deg'].get(label, 0.0), bounds['max_sole_tilt_deg'], label)
        self.assertFalse(b['fell'])

    def test_zmp_inside_support_polygon(self):
        self.assertGreaterEqual(self.balance['zmp_inside_ratio'], self.bounds['zmp_inside_ratio'])

    def test_distance_walked(self):
        b = self.balance
        self.assertLess(abs(b['distance_walked_m'] - b['planned_distance_m']), self.bounds['distance_tolerance'],
                        'walked %.3f m of %.3f m' % (b['distance_walked_m'], b['planned_distance_m']))

    def test_landings(self):
        worst = self.balance['max_landing_error_m']
        self.assertIsNotNone(worst, 'no landing was measured')
        self.assertLessEqual(worst, self.bounds['landing_tolerance'],
                             'the worst landing is %.1f cm from its footstep' % (100 * worst))

    def test_bus_losses_reported_once_a_window(self):
        probability = float(rospy.get_param('~bus_loss', 0.0))
        reports = self.summary['bus_loss']['reports']
        if not probability:
            self.assertEqual((self.summary['bus_loss']['lost'], reports), (0, 0))
            return
        band = EVALUATION['targets']['bus_loss']
        bus = [s for m in self.diagnostics.since(0) for s in m.status if s.name == 'op3_manager: bus']
        self.assertTrue(bus, 'no bus status on /diagnostics')
        rates = [float(next(kv.value for kv in s.values if kv.key == 'loss rate (%)')) / 100.0 for s in bus]
        reported = sum(rates[1:]) / max(len(rates) - 1, 1)   # the first window may close before the bus ran
        self.assertLess(abs(reported - probability), band['rate_band'] * probability,
                        'loss rate %.3f on /diagnostics for a probability of %.3f' % (reported, probability))
        limit = band['statuses_per_second'] * self.summary['robot_seconds']
        seen = [m.status_msg for m in self.status.since(0) if m.module_name == 'bus']
        print('bus: %d status reports in %.1f s of robot time (%d lost in all), mean loss rate %.3f; one: %s'
              % (reports, self.summary['robot_seconds'], self.summary['bus_loss']['lost'], reported, seen[:1]))
        self.assertGreater(reports, 0, 'the losses were never reported')
        self.assertLessEqual(reports, limit)


if __name__ == '__main__':
    rospy.init_node('test_balance')
    run_rostest_case('op3_manager', 'test_balance', Balance)
