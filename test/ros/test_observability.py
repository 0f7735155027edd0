#!/usr/bin/env python3
"""rostest node: what a user sees of a run.

While the demonstration runs (recording its bag): every topic docs/interface.md lists carries data.
When it is done: the bag is closed; the report tool writes its PNGs, and what it plotted
matches the bag (footsteps planned and landed, cycles); then the bag is played back on a
master of its own under Xvfb with rviz, a screenshot is taken, and the 3D view must show the
robot (its white links) and the markers (their colours), not only the background and grid.
Parameters: ~results_dir.
"""
import os
import subprocess
import time
import unittest

import numpy as np
import rosbag
import rospy
import rostopic
from PIL import Image

from op3_manager.ros.screenshot import grab
from op3_manager.ros.testing import run_rostest_case
from op3_manager.tools.report import make_report

README_TOPICS = [
    '/robotis/present_joint_states', '/robotis/goal_joint_states', '/joint_states', '/robotis/open_cr/imu',
    '/robotis/present_joint_ctrl_modules', '/robotis/status', '/diagnostics', '/clock',
    '/op3/ground_truth/torso_pose', '/op3/ground_truth/zmp', '/op3/ground_truth/com', '/op3/walking/zmp_reference',
    '/op3/walking/zmp_command', '/op3/walking/com_reference', '/op3/walking/phase', '/op3/walking/footsteps',
    '/op3/ground_truth/landings', '/op3/markers', '/op3/manager/cycle_time', '/tf', '/odom', '/op3/ground_truth/soles',
    '/op3/ground_truth/balance',
]
DISPLAY = ':97'
PLAYBACK_PORT = '11397'


class Observability(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.results = rospy.get_param('~results_dir')
        cls.seen = {}
        subs = []
        deadline = time.monotonic() + 60.0
        for topic in README_TOPICS:
            while time.monotonic() < deadline:
                msg_class, real, _ = rostopic.get_topic_class(topic)
                if msg_class is not None:
                    break
                time.sleep(0.2)
            if msg_class is None:
                continue
            subs.append(rospy.Subscriber(topic, msg_class,
                                         lambda m, t=topic: cls.seen.__setitem__(t, cls.seen.get(t, 0) + 1)))
        summary = os.path.join(cls.results, 'summary.json')
        started = time.time()
        def summary_written():
            return os.path.exists(summary) and os.path.getmtime(summary) >= started - 60
        while not summary_written() and time.monotonic() < deadline + 240:
            time.sleep(0.5)
        for s in subs:
            s.unregister()
        subprocess.run(['rosnode', 'kill', '/recorder'], capture_output=True)
        bag = os.path.join(cls.results, 'demo.bag')
        end = time.monotonic() + 30.0
        while not os.path.exists(bag) and time.monotonic() < end:
            time.sleep(0.2)
        time.sleep(1.0)
        cls.bag = bag

    def test_1_every_readme_topic_carries_data(self):
        missing = [t for t in README_TOPICS if self.seen.get(t, 0) == 0]
        self.assertEqual(missing, [], 'no data on %s' % missing)

    def test_2_report_matches_the_bag(self):
        out = os.path.join(self.results, 'report')
        figures = make_report(self.bag, out)
        for name in ('zmp', 'com', 'top_view', 'cycle_time', 'summary'):
            path = figures['files'][name]
            self.assertTrue(os.path.getsize(path) > 10000, path)
            self.assertGreater(np.asarray(Image.open(path).convert('L')).std(), 5.0, path)  # not a blank page
        with rosbag.Bag(self.bag) as bag:
            planned = [m for _, m, _ in bag.read_messages(topics=['/op3/walking/footsteps'])][-1]
            landed = [m for _, m, _ in bag.read_messages(topics=['/op3/ground_truth/landings'])][-1]
            cycles = bag.get_message_count(topic_filters=['/op3/manager/cycle_time'])
        self.assertEqual(figures['planned_footsteps'], len(planned.poses))
        self.assertEqual(figures['planned_footsteps'], 10)
        self.assertEqual(figures['landed_footsteps'], len(landed.poses))
        self.assertEqual(figures['cycles'], cycles)

    def test_3_playback_in_rviz_shows_robot_and_markers(self):
        env = dict(os.environ, DISPLAY=DISPLAY, ROS_MASTER_URI='http://localhost:%s' % PLAYBACK_PORT,
                   LIBGL_ALWAYS_SOFTWARE='1')
        xvfb = subprocess.Popen(['Xvfb', DISPLAY, '-screen', '0', '1280x800x24', '-nolisten', 'tcp'],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        play = None
        try:
            time.sleep(1.0)
            play = subprocess.Popen(['roslaunch', '-p', PLAYBACK_PORT, 'op3_manager', 'playback.launch',
                                     'bag:=%s' % self.bag, 'loop:=true'], env=env,
                                    stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            best = None
            for _ in range(14):  # rviz starts, then the walk comes round in the looping bag
                time.sleep(2.0)
                shot = grab(DISPLAY)
                robot, markers = self.count(shot)
                if best is None or (robot > 3000, markers) > (best[1] > 3000, best[2]):
                    best = (shot, robot, markers)
                if robot > 3000 and markers > 500:
                    break
            shot, robot, markers = best
            Image.fromarray(shot).save(os.path.join(self.results, 'rviz_playback.png'))
            print('rviz screenshot: %d robot pixels, %d marker pixels' % (robot, markers))
            self.assertGreater(robot, 3000, "the robot is not in the 3D view")
            self.assertGreater(markers, 500, "no markers in the 3D view")
        finally:
            if play is not None:
                play.terminate()
                play.wait(20)
            xvfb.terminate()

    @staticmethod
    def count(shot):
        """Pixels of the robot's grey-white links and of saturated marker colours."""
        img = shot.astype(int)
        r = img[..., 0]
        spread = img.max(axis=2) - img.min(axis=2)
        # the window's own widgets are light grey too: look inside the 3D view only (the
        # panel right of the displays list), at near-white, grey-free robot links
        view = np.zeros(r.shape, bool)
        view[70:760, 280:940] = True
        grey = view & (img.min(axis=2) > 110) & (spread < 25)  # the lit links (the background is 48)
        # the grid's lines are grey too but one pixel wide: keep the pixels whose 5x5 block is grey
        solid = grey.copy()
        for dy in range(-2, 3):
            for dx in range(-2, 3):
                solid &= np.roll(np.roll(grey, dy, axis=0), dx, axis=1)
        markers = view & (spread > 80)
        return int(solid.sum()), int(markers.sum())


if __name__ == '__main__':
    rospy.init_node('test_observability')
    run_rostest_case('op3_manager', 'test_observability', Observability)
