"""The node's JointState messages (ros/packed_joint_state.py): genpy's bytes, to the bit."""
import io

import pytest
import rospy
from genpy import SerializationError
from sensor_msgs.msg import JointState

from op3_manager.ros.conversions import joint_state
from op3_manager.ros.packed_joint_state import PackedJointState


def serialized(msg):
    buff = io.BytesIO()
    msg.serialize(buff)
    return buff.getvalue()


def plain_copy(msg):
    plain = JointState()
    for slot in JointState.__slots__:
        setattr(plain, slot, getattr(msg, slot))
    return plain


@pytest.mark.parametrize('names, values, frame', [
    (['l_hip_pitch', 'r_knee', 'head_pan'], ([0.1, -2.5e-9, 3.0], [1.0, 2.0, -3.0], [0.0, -0.0, 1e300]), 'body_link'),
    (['l_hip_pitch', 'r_knee', 'head_pan'], ([0.4, 0.5, 0.6], [], []), ''),
    (['épaule', 'x'], ([float('nan'), float('inf')], [0.0, 1.0], [2.0, 3.0]), 'bâti'),
    ([], ([], [], []), 'world'),
])
def test_the_bytes_are_genpys(names, values, frame):
    for seq in (0, 7, 2 ** 32 - 1):
        msg = joint_state(rospy.Time(12, 345678901), names, *values, frame_id=frame)
        assert isinstance(msg, PackedJointState) and msg._md5sum == JointState._md5sum
        msg.header.seq = seq
        assert serialized(msg) == serialized(plain_copy(msg))
        back = JointState()
        back.deserialize(serialized(msg))
        assert back.name == list(names) and back.header.frame_id == frame


def test_the_names_packed_once_follow_a_changed_list():
    first = joint_state(rospy.Time(1), ['a', 'b'], [1.0, 2.0])
    second = joint_state(rospy.Time(1), ['a', 'c'], [1.0, 2.0])
    assert serialized(first) != serialized(second) == serialized(plain_copy(second))


def test_a_bad_value_is_genpys_error():
    msg = joint_state(rospy.Time(1), ['a'], ['not a number'])
    with pytest.raises(SerializationError):
        serialized(msg)
