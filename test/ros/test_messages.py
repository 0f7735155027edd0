#!/usr/bin/env python3
"""rostest node: every op3_manager message and service round-trips through rospy.

Each message is published on a latched topic and read back by a subscriber of this node;
each service is served here and called through a ServiceProxy. Fields must come back equal.
"""
import threading
import unittest

import rospy
from std_msgs.msg import Header

from op3_manager.msg import JointCtrlModule, StatusMsg, SyncWriteItem, WriteControlTable
from op3_manager.ros.testing import run_rostest_case
from op3_manager.srv import (GetJointModule, GetJointModuleResponse, LoadOffset, LoadOffsetResponse,
                             SetJointModule, SetJointModuleResponse, SetModule, SetModuleResponse)

TIMEOUT_S = 10.0


def round_trip(topic, msg_type, msg):
    """Publish msg on topic and return what a subscriber of the same topic received."""
    got = {}
    done = threading.Event()

    def on_msg(m):
        got['msg'] = m
        done.set()
    sub = rospy.Subscriber(topic, msg_type, on_msg)
    pub = rospy.Publisher(topic, msg_type, queue_size=1, latch=True)
    pub.publish(msg)
    done.wait(TIMEOUT_S)
    sub.unregister()
    pub.unregister()
    return got.get('msg')


class MessageRoundTrip(unittest.TestCase):
    def test_status_msg(self):
        sent = StatusMsg(header=Header(stamp=rospy.Time(12, 345), frame_id='world'),
                         type=StatusMsg.STATUS_ERROR, module_name='walking_module',
                         status_msg='unknown joint "x"')
        got = round_trip('/test/status', StatusMsg, sent)
        self.assertIsNotNone(got)
        self.assertEqual((StatusMsg.STATUS_UNKNOWN, StatusMsg.STATUS_INFO, StatusMsg.STATUS_WARN,
                          StatusMsg.STATUS_ERROR), (0, 1, 2, 3))
        self.assertEqual(got.type, 3)
        self.assertEqual(got.module_name, 'walking_module')
        self.assertEqual(got.status_msg, 'unknown joint "x"')
        self.assertEqual(got.header.stamp, rospy.Time(12, 345))

    def test_joint_ctrl_module(self):
        sent = JointCtrlModule(joint_name=['r_knee', 'l_knee'], module_name=['base_module', 'none'])
        got = round_trip('/test/ctrl', JointCtrlModule, sent)
        self.assertEqual(list(got.joint_name), ['r_knee', 'l_knee'])
        self.assertEqual(list(got.module_name), ['base_module', 'none'])

    def test_sync_write_item(self):
        sent = SyncWriteItem(item_name='position_p_gain', joint_name=['r_el'], value=[4294967295])
        got = round_trip('/test/sync', SyncWriteItem, sent)
        self.assertEqual(got.item_name, 'position_p_gain')
        self.assertEqual(list(got.value), [4294967295])

    def test_write_control_table(self):
        sent = WriteControlTable(joint_name='head_pan', start_item_name='goal_position', data_length=4,
                                 data=[0, 8, 0, 0])
        got = round_trip('/test/wct', WriteControlTable, sent)
        self.assertEqual(got.data_length, 4)
        self.assertEqual(bytes(got.data), bytes([0, 8, 0, 0]))

    def test_services(self):
        rospy.Service('/test/get_joint_module', GetJointModule,
                      lambda req: GetJointModuleResponse(req.joint_name, ['none'] * len(req.joint_name)))
        rospy.Service('/test/set_joint_module', SetJointModule,
                      lambda req: SetJointModuleResponse(len(req.joint_name) == len(req.module_name)))
        rospy.Service('/test/set_module', SetModule, lambda req: SetModuleResponse(req.module_name == 'base_module'))
        rospy.Service('/test/load_offset', LoadOffset, lambda req: LoadOffsetResponse(req.file_path.endswith('.yaml')))
        for name in ('get_joint_module', 'set_joint_module', 'set_module', 'load_offset'):
            rospy.wait_for_service('/test/' + name, TIMEOUT_S)
        got = rospy.ServiceProxy('/test/get_joint_module', GetJointModule)(['r_knee', 'l_el'])
        self.assertEqual((list(got.joint_name), list(got.module_name)), (['r_knee', 'l_el'], ['none', 'none']))
        self.assertTrue(rospy.ServiceProxy('/test/set_joint_module', SetJointModule)(['a'], ['b']).result)
        self.assertFalse(rospy.ServiceProxy('/test/set_joint_module', SetJointModule)(['a'], []).result)
        self.assertTrue(rospy.ServiceProxy('/test/set_module', SetModule)('base_module').result)
        self.assertFalse(rospy.ServiceProxy('/test/load_offset', LoadOffset)('offset.txt').result)


if __name__ == '__main__':
    rospy.init_node('test_messages')
    run_rostest_case('op3_manager', 'test_messages', MessageRoundTrip)
