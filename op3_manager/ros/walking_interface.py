"""Walking by velocity from ROS: ``/cmd_vel`` and ROBOTIS' walking interface.

- ``/cmd_vel`` (geometry_msgs/Twist): linear.x, linear.y (m/s) and angular.z (rad/s) in
  ``base_footprint``; the other components are ignored. A zero command, or none for the walking
  config's ``velocity_walking.timeout`` (robot time), stops the walk.
- ROBOTIS' op3_walking_module interface, with its messages' fields (md5 sums equal to
  op3_walking_module_msgs'): ``/robotis/walking/set_params`` (WalkingParam),
  ``/robotis/walking/get_params`` (GetWalkingParam), ``/robotis/walking/command`` (std_msgs/String:
  ``start``, ``stop``, ``balance on``, ``balance off``; ``save`` is refused: the parameters live
  in config/walking.yaml). ``start`` walks with the amplitudes set until ``stop``, as ROBOTIS'
  module does; a new set_params during the walk changes the steps not yet begun.

ROBOTIS' amplitudes are per step of its gait (op3_walking_module: each foot swings from
-x_move_amplitude to +x_move_amplitude about the hip, so a step lands 2 x_move_amplitude ahead of
the support foot; the lead foot opens by y_move_amplitude, and by angle_move_amplitude, once in
each period of two steps). They map onto the velocity walking at its own step period T
(t_ss + t_ds of ``velocity_walking``): vx = 2 x_move_amplitude / T, vy = y_move_amplitude / (2 T),
wz = angle_move_amplitude / (2 T). The other fields are accepted, kept and reported by
get_params, and change nothing: the gait's timing, height and balance are the IS-MPC's.
Units: m, rad, s.
"""
import copy
import threading

import rospy
from geometry_msgs.msg import Twist
from std_msgs.msg import String

from op3_manager.modules.velocity_walk import VelocityCommand
from op3_manager.msg import WalkingParam
from op3_manager.srv import GetWalkingParam, GetWalkingParamResponse

ROBOTIS_SOURCE = "ROBOTIS' walking interface"


def velocity_from_amplitudes(params, period):
    """The VelocityCommand (no timeout) of ROBOTIS' amplitudes at a step period (s)."""
    return VelocityCommand(2.0 * params.x_move_amplitude / period, params.y_move_amplitude / (2.0 * period),
                           params.angle_move_amplitude / (2.0 * period), ROBOTIS_SOURCE, timeout=False)


def initial_parameters(velocity_params, swing_height):
    """WalkingParam with what the velocity walking does: its period of two steps, the share of
    double support, the swing height (m); no motion; everything else zero."""
    params = WalkingParam()
    params.period_time = 2.0 * velocity_params.period
    params.dsp_ratio = velocity_params.t_ds / velocity_params.period
    params.z_move_amplitude = float(swing_height)
    return params


class WalkingInterface:
    """The subscribers and the service of a ManagerNode's walking by velocity."""

    def __init__(self, node, topics, navigator, walker):
        """``navigator`` and ``walker``: the names of the navigator and walking modules."""
        self.node = node
        self.navigator = navigator
        self.walker = walker
        module = node.controller.modules[walker]
        self.period = module.velocity_params.period
        self._lock = threading.Lock()
        self.params = initial_parameters(module.velocity_params, module.p.swing_height)
        self._robotis_walking = False    # a ROBOTIS start not yet stopped
        rospy.Subscriber(topics['cmd_vel'], Twist, self._on_cmd_vel)
        rospy.Subscriber(topics['walking_command'], String, self._on_command)
        rospy.Subscriber(topics['walking_set_params'], WalkingParam, self._on_set_params)
        rospy.Service(topics['walking_get_params'], GetWalkingParam, self._on_get_params)

    def _send(self, command):
        controller = self.node.controller
        self.node.command(lambda: controller.send_command(self.navigator, command))

    def _on_cmd_vel(self, msg):
        with self._lock:
            self._robotis_walking = False
        self._send(VelocityCommand(float(msg.linear.x), float(msg.linear.y), float(msg.angular.z), '/cmd_vel'))

    def _on_set_params(self, msg):
        with self._lock:
            self.params = copy.deepcopy(msg)
            walking = self._robotis_walking
        if walking:
            self._send(velocity_from_amplitudes(msg, self.period))

    def _on_get_params(self, request):
        with self._lock:
            return GetWalkingParamResponse(copy.deepcopy(self.params))

    def _on_command(self, msg):
        command = msg.data.strip()
        controller = self.node.controller
        if command == 'start':
            with self._lock:
                self._robotis_walking = True
                velocity = velocity_from_amplitudes(self.params, self.period)
            self._send(velocity)
        elif command == 'stop':
            with self._lock:
                self._robotis_walking = False
            self.node.command(lambda: controller.send_command(self.walker, 'stop'))
        elif command in ('balance on', 'balance off'):
            with self._lock:
                self.params.balance_enable = command == 'balance on'
        elif command == 'save':
            self.node.command(lambda: controller.refuse(
                'walking command save: not supported (the walking parameters live in config/walking.yaml)'))
        else:
            self.node.command(lambda: controller.refuse(
                'walking command %r: start, stop, balance on, balance off' % command))
