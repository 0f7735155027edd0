"""Publishers of the node's per-cycle topics."""
import rospy


def per_cycle_publisher(topic, msg_type, synchronous):
    """A publisher of a per-cycle topic. rospy's queued publishers hand every message to a
    sender thread and yield the GIL to it, which costs ~0.1 ms a message here; a synchronous one
    (``ros.publish_synchronously: true``, the default) writes to the sockets in the loop. rospy's
    synchronous mode is a queue size of None, which its constructor warns about as if it were
    forgotten: the publisher is made with a queue size and then set to synchronous through its
    topic's ``set_queue_size`` (read when each subscriber connects)."""
    publisher = rospy.Publisher(topic, msg_type, queue_size=10)
    if synchronous:
        publisher.impl.set_queue_size(None)
    return publisher
