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


def stop_reading_own_clock():
    """The lockstep node is the source of /clock: rospy's own subscription to it (made at
    init_node when /use_sim_time is set) would receive every cycle's message back in a thread of
    its own that takes the GIL from the loop in the middle of its publishing. The node drops it
    and sets its ROS time itself (``set_own_time``), at the instant it publishes the clock."""
    from rospy.impl import simtime
    subscriber = getattr(simtime, '_clock_sub', None)  # set by rospy only when /use_sim_time is true
    if subscriber is not None:
        subscriber.unregister()
        simtime._clock_sub = None


def set_own_time(stamp):
    """rospy.Time.now() of this node is ``stamp`` from now (what its /clock subscription did)."""
    from rospy.rostime import _set_rostime
    _set_rostime(stamp)


def listened(publisher):
    """Whether a per-cycle message for ``publisher`` has anyone to go to: rospy drops a message
    without subscribers after it was built; the loop does not build it (a latched topic is
    always built: its last message waits for later subscribers)."""
    return publisher.impl.is_latch or publisher.get_num_connections() > 0
