"""What only a simulated robot has: pushes (``/op3/sim/apply_body_wrench``, the fields and meaning
of Gazebo's ``gazebo_msgs/ApplyBodyWrench``), recorded on ``/op3/sim/pushes`` and drawn as an
arrow on ``/op3/markers``, and ``/op3/sim/reset`` (std_srvs/Empty: the robot back at its start in
the init pose, without restarting the launch). They belong to the world (hardware/disturbances.py),
never to the robot's controller. A refused request gets its reason in the reply, on
``/robotis/status`` and in the log. Units: N, N.m, m, s; the wrench's axes are ``world``'s or a link's.
"""
import math

import numpy as np
import rospy
from visualization_msgs.msg import MarkerArray

from op3_manager.framework.module import STATUS_INFO
from op3_manager.hardware.disturbances import WrenchRefused
from op3_manager.msg import Push
from op3_manager.ros.visualization import push_arrow
from op3_manager.srv import ApplyBodyWrench, ApplyBodyWrenchResponse
from std_srvs.srv import Empty, EmptyResponse


def _vector(v):
    return (v.x, v.y, v.z)


class SimulationInterface:
    """The simulation's services and topics of a ManagerNode (``ros.simulation`` of manager.yaml)."""

    def __init__(self, node, cfg):
        self.node = node
        self.world_frame = node.ros_cfg['world_frame_id']
        self.base_link = node.model.base_link
        self.pushes = rospy.Publisher(cfg['pushes_topic'], Push, queue_size=10, latch=True)
        self.markers = rospy.Publisher(cfg['markers_topic'], MarkerArray, queue_size=10)
        self.guard = cfg['fall_guard']
        self.resets = 0
        rospy.Service(cfg['apply_body_wrench'], ApplyBodyWrench, self._on_apply_body_wrench)
        rospy.Service(cfg['reset'], Empty, self._on_reset)

    def _on_reset(self, req):
        answer = self.node.manager.submit(self._reset).wait(self.node.timeout)
        if not (isinstance(answer, tuple) and answer[0]):
            raise rospy.ServiceException('reset failed: %s' % (answer,))
        return EmptyResponse()

    def _reset(self):
        """In the loop: the world puts the robot back at its start in the init pose (the servos
        hold it); the fall guard lets go, the goal under way ends, the odometry and the judge
        start again, and the base module holds the init pose, as at start-up."""
        q = self.node.model.init_pose()
        self.node.hardware.world.reset(q)
        controller = self.node.controller
        guard = controller.modules.get(self.guard)
        if guard is not None:
            guard.clear(dict(zip(self.node.model.joint_names, q)))
        self.node.restart_episode()
        self.resets += 1
        controller.report(STATUS_INFO, 'simulation', 'reset %d: the robot is back at its start in the init pose'
                          % self.resets)
        return True, 'ok'

    def _on_apply_body_wrench(self, req):
        """A service request (rospy's thread): the wrench is queued in the loop, which owns the world."""
        link = req.body_name or self.base_link
        frame = req.reference_frame.lstrip('/') or self.world_frame
        if frame == self.world_frame:
            frame = 'world'
        delay = 0.0 if req.start_time.is_zero() else req.start_time.to_sec() - self.node.manager.now
        args = (link, frame, _vector(req.reference_point), _vector(req.wrench.force), _vector(req.wrench.torque),
                delay, req.duration.to_sec())
        answer = self.node.manager.submit(lambda: self._apply(*args)).wait(self.node.timeout)
        ok, text = answer if isinstance(answer, tuple) else (False, 'no answer from the manager')
        return ApplyBodyWrenchResponse(success=bool(ok), status_message=text)

    def _apply(self, link, frame, point, force, torque, delay, duration):
        """In the loop: queue the wrench in the world, record and draw it; (ok, text)."""
        world = self.node.hardware.world
        if not all(math.isfinite(v) for v in (delay, duration)):
            return self.node.controller.refuse('apply_body_wrench: NaN or infinite start time or duration')
        try:
            wrench = world.apply_body_wrench(link, frame, point, force, torque, delay, duration)
        except WrenchRefused as exc:
            return self.node.controller.refuse('apply_body_wrench: %s' % exc)
        start = self.node.manager.now + max(delay, 0.0)
        text = ('push: %.1f N (%.2f N.s) and %.1f N.m on %s for %.3f s from t = %.3f s, %s axes'
                % (np.linalg.norm(force), wrench.impulse(), np.linalg.norm(torque), link, duration, start, frame))
        self.node.controller.report(STATUS_INFO, 'simulation', text)
        self._record(wrench, start)
        return True, text

    def _record(self, wrench, start):
        msg = Push()
        msg.header.stamp = rospy.Time.from_sec(start)
        msg.header.frame_id = self.world_frame if wrench.reference_frame == 'world' else wrench.reference_frame
        msg.body_name = wrench.link
        msg.reference_point.x, msg.reference_point.y, msg.reference_point.z = wrench.point
        msg.wrench.force.x, msg.wrench.force.y, msg.wrench.force.z = wrench.force
        msg.wrench.torque.x, msg.wrench.torque.y, msg.wrench.torque.z = wrench.torque
        msg.duration = rospy.Duration.from_sec(wrench.duration)
        msg.impulse = wrench.impulse()
        self.pushes.publish(msg)
        point, force, _ = self.node.hardware.world.wrench_in_world(wrench)
        arrow = push_arrow(self.world_frame, msg.header.stamp, point, force, wrench.duration + 0.5)
        self.markers.publish(MarkerArray(markers=[arrow]))
