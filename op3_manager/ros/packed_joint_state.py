"""sensor_msgs/JointState whose names are packed once: the node's per-cycle JointState messages
(present, goal, /joint_states) always carry the same twenty names, and genpy's serialize encodes
and packs each name anew for every message (about 30 us of a message's 35 here). The bytes are
genpy's, to the bit (test_packed_joint_state.py)."""
import struct

from sensor_msgs.msg import JointState

_HEADER = struct.Struct('<3I')
_LENGTH = struct.Struct('<I')
_KEPT_NAME_LISTS = 16


def _names_block(names):
    """The serialized name list: its length, then each name's length and UTF-8 bytes."""
    encoded = [name.encode('utf-8') for name in names]
    return _LENGTH.pack(len(encoded)) + b''.join(_LENGTH.pack(len(e)) + e for e in encoded)


class PackedJointState(JointState):
    """A JointState (same type, md5 and fields) that serializes its names from a cache kept by
    the list of names."""
    __slots__ = ()
    _blocks = {}   # tuple of names -> _names_block

    def serialize(self, buff):
        try:
            names = tuple(self.name)
            block = self._blocks.get(names)
            if block is None:
                block = _names_block(names)
                if len(self._blocks) < _KEPT_NAME_LISTS:
                    self._blocks[names] = block
            header = self.header
            frame = header.frame_id.encode('utf-8')
            parts = [_HEADER.pack(header.seq, header.stamp.secs, header.stamp.nsecs), _LENGTH.pack(len(frame)), frame,
                     block]
            for values in (self.position, self.velocity, self.effort):
                parts.append(struct.pack('<I%dd' % len(values), len(values), *values))
            buff.write(b''.join(parts))
        except (struct.error, TypeError, AttributeError) as exc:
            self._check_types(exc)   # genpy's error, naming the field
