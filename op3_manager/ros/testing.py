"""Helpers for the rostest nodes: wait for messages, collect them, watch /robotis/status, and
read the ground truth's poses (world frame; m, rad, degrees where named)."""
import math
import sys
import threading
import time
import unittest
import xml.etree.ElementTree as ET

import numpy as np
import rospy

from op3_manager import config
from op3_manager.msg import StatusMsg
from op3_manager.robot.kinematics import matrix_from_quaternion, yaw_of


def tilt_deg(pose_msg):
    """The tilt (degrees) of a PoseStamped's orientation from upright: its z axis against the vertical."""
    o = pose_msg.pose.orientation
    return math.degrees(math.acos(max(-1.0, min(1.0, 1.0 - 2.0 * (o.x * o.x + o.y * o.y)))))


def _yaw(q):
    return yaw_of(matrix_from_quaternion([q.x, q.y, q.z, q.w]))


def stance(soles_msg):
    """(x, y, yaw) of the true midpoint of the soles, and the two soles' (x, y, yaw), from
    /op3/ground_truth/soles (a PoseArray: left, right; world)."""
    feet = [(p.position.x, p.position.y, _yaw(p.orientation)) for p in soles_msg.poses]
    (lx, ly, lyaw), (rx, ry, ryaw) = feet
    yaw = math.atan2(math.sin(lyaw) + math.sin(ryaw), math.cos(lyaw) + math.cos(ryaw))
    return np.array([0.5 * (lx + rx), 0.5 * (ly + ry), yaw]), feet


class Collector:
    """Keeps every message of a topic (thread-safe), with wall-clock arrival times."""

    def __init__(self, topic, msg_type):
        self.messages = []
        self.arrivals = []
        self.lock = threading.Lock()
        self.sub = rospy.Subscriber(topic, msg_type, self._on, queue_size=1000)

    def _on(self, msg):
        with self.lock:
            self.messages.append(msg)
            self.arrivals.append(time.monotonic())

    def count(self):
        with self.lock:
            return len(self.messages)

    def last(self):
        with self.lock:
            return self.messages[-1] if self.messages else None

    def since(self, index):
        with self.lock:
            return list(self.messages[index:])

    def wait_for(self, predicate, timeout, start=0):
        """The first message (after index start) for which predicate holds, or None."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline and not rospy.is_shutdown():
            for msg in self.since(start):
                if predicate(msg):
                    return msg
            time.sleep(0.01)
        return None

    def wait_count(self, n, timeout):
        deadline = time.monotonic() + timeout
        while self.count() < n and time.monotonic() < deadline and not rospy.is_shutdown():
            time.sleep(0.01)
        return self.count() >= n


def start_up_seconds():
    """Robot time (s) at which the manager's start-up ends: its ini_pose after
    ``ini_pose_delay`` and the base module's move to it (config/manager.yaml)."""
    manager = config.load_yaml('manager.yaml')['manager']
    base = next(m for m in manager['motion_modules'] if m['name'] == 'base_module')
    return float(manager['ini_pose_delay']) + float(base['params']['move_time'])


def wait_for_robot_time(stamped, seconds, timeout):
    """Wait (wall-clock ``timeout``) until a Collector of stamped messages holds one stamped at
    or after ``seconds`` of robot time; True if it came. The stamps grow, so only the messages
    from the last one held on are looked at (not the thousands before it, every 10 ms)."""
    start = max(stamped.count() - 1, 0)
    return stamped.wait_for(lambda m: m.header.stamp.to_sec() >= seconds, timeout, start) is not None


def wait_robot_seconds(stamped, seconds, timeout=60.0):
    """Wait until ``seconds`` of robot time have passed since the last message of ``stamped``
    (a Collector of stamped messages): a settling time that is the same however fast the machine
    runs a lockstep launch, as a wall-clock sleep is not. True if it came within ``timeout``."""
    last = stamped.last()
    since = 0.0 if last is None else last.header.stamp.to_sec()
    return wait_for_robot_time(stamped, since + seconds, timeout)


def walk_under_way(client, goal, steps, timeout=200.0):
    """Send a WalkTo goal through an actionlib client and wait (wall-clock seconds) until its
    feedback counts ``steps`` steps done; returns the feedback messages, or None if it did not get there."""
    feedback = []
    client.send_goal(goal, feedback_cb=feedback.append)
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and not (feedback and feedback[-1].steps_done >= steps):
        time.sleep(0.01)
    return feedback if feedback and feedback[-1].steps_done >= steps else None


class StatusWatcher(Collector):
    """/robotis/status: wait for a report of a level whose text contains a phrase."""

    def __init__(self, topic='/robotis/status'):
        super().__init__(topic, StatusMsg)

    def wait_for_text(self, level, phrase, timeout=10.0, start=0):
        return self.wait_for(lambda m: m.type == level and phrase in m.status_msg, timeout, start)


def run_rostest_case(package, name, case):
    """Run a unittest case as a rostest node, writing JUnit XML that keeps skips as skips
    (rosunit's own writer records a skipped test as passed)."""
    path = None
    for arg in sys.argv:
        if arg.startswith('--gtest_output=xml:'):
            path = arg[len('--gtest_output=xml:'):]
    result = unittest.TextTestRunner(verbosity=2, stream=sys.stdout).run(
        unittest.defaultTestLoader.loadTestsFromTestCase(case))
    if path:
        suite = ET.Element('testsuite', name='%s.%s' % (package, name), tests=str(result.testsRun),
                           failures=str(len(result.failures)), errors=str(len(result.errors)),
                           skipped=str(len(result.skipped)))
        outcome = {}
        for test, text in result.failures:
            outcome[test.id()] = ('failure', text)
        for test, text in result.errors:
            outcome[test.id()] = ('error', text)
        for test, text in result.skipped:
            outcome[test.id()] = ('skipped', text)
        for test in unittest.defaultTestLoader.loadTestsFromTestCase(case):
            element = ET.SubElement(suite, 'testcase', classname=case.__name__, name=test.id().split('.')[-1])
            if test.id() in outcome:
                kind, text = outcome[test.id()]
                ET.SubElement(element, kind, message=text[:200]).text = text
        ET.ElementTree(suite).write(path, encoding='utf-8', xml_declaration=True)
    sys.exit(0 if result.wasSuccessful() else 1)
