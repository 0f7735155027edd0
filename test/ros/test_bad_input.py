#!/usr/bin/env python3
"""rostest node: bad input on every interface of op3_manager.

Each case sends one malformed or inconsistent request and checks (1) the StatusMsg it must
produce (level and a phrase of its text), (2) for services, the refusal, and (3) that the
manager is still cycling afterwards at exactly one message per 8 ms of its time.
"""
import math
import os
import tempfile
import time
import unittest

import rospy
from sensor_msgs.msg import JointState
from std_msgs.msg import String

from op3_manager.msg import JointCtrlModule, StatusMsg, SyncWriteItem, WriteControlTable
from op3_manager.ros.testing import Collector, StatusWatcher, run_rostest_case
from op3_manager.srv import LoadOffset, SetJointModule, SetModule

ERROR, WARN = StatusMsg.STATUS_ERROR, StatusMsg.STATUS_WARN
TIMEOUT = 20.0
CYCLE = 0.008


class BadInput(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.status = StatusWatcher()
        cls.present = Collector('/robotis/present_joint_states', JointState)
        cls.modules = Collector('/robotis/present_joint_ctrl_modules', JointCtrlModule)
        topics = {'enable': ('/robotis/enable_ctrl_module', String),
                  'joints': ('/robotis/set_joint_ctrl_modules', JointCtrlModule),
                  'mode': ('/robotis/set_control_mode', String), 'states': ('/robotis/set_joint_states', JointState),
                  'sync': ('/robotis/sync_write_item', SyncWriteItem),
                  'table': ('/robotis/write_control_table', WriteControlTable),
                  'pose': ('/robotis/base/ini_pose', String)}
        cls.pub = {k: rospy.Publisher(t, m, queue_size=5) for k, (t, m) in topics.items()}
        for name in ('set_present_ctrl_modules', 'set_present_joint_ctrl_modules', 'load_offset'):
            rospy.wait_for_service('/robotis/' + name, 60.0)
        assert cls.present.wait_count(100, 60.0)
        time.sleep(1.0)  # publishers connected; the base module has the joints

    def expect(self, level, phrase, send):
        """Send, then require the status and a manager that keeps cycling."""
        start = self.status.count()
        send()
        got = self.status.wait_for_text(level, phrase, TIMEOUT, start)
        self.assertIsNotNone(got, 'no status of level %d containing %r' % (level, phrase))
        self.assert_still_cycling()
        return got

    def assert_still_cycling(self):
        start = self.present.count()
        self.assertTrue(self.present.wait_count(start + 50, TIMEOUT), 'the manager stopped cycling')
        stamps = [m.header.stamp.to_sec() for m in self.present.since(start)[:50]]
        self.assertTrue(all(abs(b - a - CYCLE) < 1e-6 for a, b in zip(stamps, stamps[1:])))

    def motion_mode(self):
        self.pub['mode'].publish(String('MotionModuleMode'))

    # --- ownership
    def test_01_unknown_module_by_topic(self):
        self.expect(ERROR, "unknown module 'os.system'", lambda: self.pub['enable'].publish(String('os.system')))

    def test_02_unknown_module_by_service(self):
        set_module = rospy.ServiceProxy('/robotis/set_present_ctrl_modules', SetModule)
        self.expect(ERROR, "unknown module 'ghost'", lambda: self.assertFalse(set_module('ghost').result))

    def test_03_ctrl_modules_length_mismatch(self):
        msg = JointCtrlModule(joint_name=['r_knee', 'l_knee'], module_name=['base_module'])
        self.expect(ERROR, '2 joint names but 1 module names', lambda: self.pub['joints'].publish(msg))

    def test_04_ctrl_modules_unknown_joint(self):
        srv = rospy.ServiceProxy('/robotis/set_present_joint_ctrl_modules', SetJointModule)
        self.expect(ERROR, "unknown joint 'tail'", lambda: self.assertFalse(srv(['tail'], ['base_module']).result))

    def test_05_module_cannot_drive_joint(self):
        msg = JointCtrlModule(joint_name=['r_knee'], module_name=['fault_injection_module'])
        self.expect(ERROR, 'cannot drive r_knee', lambda: self.pub['joints'].publish(msg))

    # --- control mode and direct goals
    def test_06_unknown_control_mode(self):
        self.expect(ERROR, "unknown control mode 'TurboMode'", lambda: self.pub['mode'].publish(String('TurboMode')))

    def test_07_joint_state_for_an_owned_joint(self):
        msg = JointState(name=['r_knee'], position=[-0.5])
        self.expect(ERROR, 'owned by base_module', lambda: self.pub['states'].publish(msg))

    def test_08_joint_state_nan(self):
        self.pub['mode'].publish(String('DirectControlMode'))
        self.expect(ERROR, 'position of head_pan is nan', lambda: self.pub['states'].publish(
            JointState(name=['head_pan'], position=[float('nan')])))

    def test_09_joint_state_inf(self):
        self.expect(ERROR, 'position of head_pan is inf', lambda: self.pub['states'].publish(
            JointState(name=['head_pan'], position=[float('inf')])))

    def test_10_joint_state_length_mismatch(self):
        self.expect(ERROR, '2 names but 1 positions', lambda: self.pub['states'].publish(
            JointState(name=['head_pan', 'head_tilt'], position=[0.1])))

    def test_11_joint_state_unknown_joint(self):
        self.expect(ERROR, "unknown joint 'antenna'", lambda: self.pub['states'].publish(
            JointState(name=['antenna'], position=[0.1])))

    def test_12_joint_state_beyond_limits_is_clamped(self):
        got = self.expect(WARN, 'clamped', lambda: self.pub['states'].publish(
            JointState(name=['head_pan'], position=[5.0])))
        self.assertIn('head_pan', got.status_msg)
        limit = 0.5 * math.pi
        reached = self.present.wait_for(lambda m: m.position[m.name.index('head_pan')] > limit - 0.05, TIMEOUT)
        self.assertIsNotNone(reached)
        self.assertLess(max(m.position[m.name.index('head_pan')] for m in self.present.since(0)), limit + 0.01)
        self.motion_mode()

    # --- raw writes
    def test_13_sync_write_unknown_item(self):
        self.expect(ERROR, "unknown control table item 'warp'", lambda: self.pub['sync'].publish(
            SyncWriteItem(item_name='warp', joint_name=['r_el'], value=[1])))

    def test_14_sync_write_length_mismatch(self):
        self.expect(ERROR, '2 joints but 1 values', lambda: self.pub['sync'].publish(
            SyncWriteItem(item_name='position_p_gain', joint_name=['r_el', 'l_el'], value=[700])))

    def test_15_sync_write_out_of_range(self):
        self.expect(ERROR, 'outside', lambda: self.pub['sync'].publish(
            SyncWriteItem(item_name='position_p_gain', joint_name=['r_el'], value=[40000])))

    def test_16_sync_write_read_only(self):
        self.expect(ERROR, 'present_position is read-only', lambda: self.pub['sync'].publish(
            SyncWriteItem(item_name='present_position', joint_name=['r_el'], value=[2048])))

    def test_17_eeprom_write_with_torque_on(self):
        self.expect(ERROR, 'EEPROM', lambda: self.pub['sync'].publish(
            SyncWriteItem(item_name='operating_mode', joint_name=['r_el'], value=[1])))

    def test_18_write_control_table_unknown_joint(self):
        self.expect(ERROR, "unknown joint 'wing'", lambda: self.pub['table'].publish(
            WriteControlTable(joint_name='wing', start_item_name='goal_position', data_length=4, data=[0, 8, 0, 0])))

    def test_19_write_control_table_length_mismatch(self):
        self.expect(ERROR, 'data_length 4 but 2 bytes', lambda: self.pub['table'].publish(
            WriteControlTable(joint_name='r_el', start_item_name='goal_position', data_length=4, data=[0, 8])))

    def test_20_write_control_table_partial_item(self):
        self.expect(ERROR, 'do not cover goal_position', lambda: self.pub['table'].publish(
            WriteControlTable(joint_name='r_el', start_item_name='goal_position', data_length=2, data=[0, 8])))

    # --- offsets and poses
    def test_21_offset_file_missing(self):
        load = rospy.ServiceProxy('/robotis/load_offset', LoadOffset)
        self.expect(ERROR, 'No such file', lambda: self.assertFalse(load('/nonexistent/offset.yaml').result))

    def test_22_offset_file_with_nan(self):
        path = os.path.join(tempfile.mkdtemp(), 'offset.yaml')
        with open(path, 'w') as f:
            f.write('offset:\n  r_knee: .nan\n')
        load = rospy.ServiceProxy('/robotis/load_offset', LoadOffset)
        self.expect(ERROR, 'offset of r_knee is nan', lambda: self.assertFalse(load(path).result))

    def test_23_unknown_pose(self):
        self.expect(ERROR, "unknown pose 'moonwalk'", lambda: self.pub['pose'].publish(String('moonwalk')))

    # --- a module that raises
    def test_24_module_that_raises_is_disabled(self):
        self.motion_mode()
        got = self.expect(ERROR, 'injected fault', lambda: self.pub['enable'].publish(String('fault_injection_module')))
        self.assertIn('module disabled', got.status_msg)
        owners = self.modules.wait_for(lambda m: dict(zip(m.joint_name, m.module_name)).get('head_pan') == 'none',
                                       TIMEOUT)
        self.assertIsNotNone(owners, 'the failed module kept its joints')


if __name__ == '__main__':
    rospy.init_node('test_bad_input')
    run_rostest_case('op3_manager', 'test_bad_input', BadInput)
