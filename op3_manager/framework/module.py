"""The ROBOTIS motion- and sensor-module contracts, and the per-joint Dynamixel state.

A motion module sees ``dxls`` (joint name -> DynamixelState, present values in SI units: rad,
rad/s, N.m) and ``sensors`` (name -> float) and fills ``result`` (joint name -> DynamixelState
whose goal_* fields it sets). The controller takes each joint's goal from the one module that
owns it. Modules never touch the bus, ROS or PyBullet.
"""
import math

from op3_manager.errors import CommandRefused

STATUS_INFO = 1
STATUS_WARN = 2
STATUS_ERROR = 3

CONTROL_MODES = ('position', 'velocity', 'torque')


class DynamixelState:
    """One joint as the controller knows it (SI units; gains in Dynamixel gain units)."""
    __slots__ = ('present_position', 'present_velocity', 'present_torque', 'goal_position', 'goal_velocity',
                 'goal_torque', 'position_p_gain', 'position_i_gain', 'position_d_gain', 'velocity_p_gain',
                 'velocity_i_gain')

    def __init__(self, position=0.0, p_gain=800, i_gain=0, d_gain=0):
        self.present_position = position
        self.present_velocity = 0.0
        self.present_torque = 0.0
        self.goal_position = position
        self.goal_velocity = 0.0
        self.goal_torque = 0.0
        self.position_p_gain = p_gain
        self.position_i_gain = i_gain
        self.position_d_gain = d_gain
        self.velocity_p_gain = 100
        self.velocity_i_gain = 1920

    def copy(self):
        other = DynamixelState()
        for name in self.__slots__:
            setattr(other, name, getattr(self, name))
        return other


class ModuleDirectory:
    """What a motion module may know of the others (read only): the modules by name, and who
    drives each joint now. The controller makes one and attaches it to every module."""

    def __init__(self, modules, owner_of):
        self.modules = modules
        self.owner_of = owner_of


class MotionModule:
    """Base class of motion modules (the ROBOTIS MotionModule contract).

    Subclasses set ``self.result`` (joint name -> DynamixelState) in ``initialize`` for every
    joint they can drive, and update the goals in ``process``. Parameters come from the
    module's YAML entry as keyword arguments.
    A ``supervisor`` module (a safety monitor) runs every cycle of motion mode, whether or not it
    owns joints.
    """

    control_mode = 'position'
    supervisor = False

    def __init__(self, name, **params):
        self.name = name
        self.params = params
        self.result = {}
        self.enabled = False
        self.control_cycle = 0.008
        self.robot = None
        self._statuses = []
        self._requests = []
        self.directory = ModuleDirectory({}, lambda joint: 'none')   # the controller's, once attached

    def attach(self, directory):
        """The controller gives the module its ModuleDirectory before initialize()."""
        self.directory = directory

    def peer(self, name):
        """Another module of the controller by name (to ask whether it runs), or None."""
        return self.directory.modules.get(name)

    def peer_running(self, name):
        """Whether the module ``name`` exists and still runs a motion."""
        module = self.directory.modules.get(name)
        return module is not None and module.is_running()

    def owner_of(self, joint):
        """The module that drives ``joint`` now ('none' if none does)."""
        return self.directory.owner_of(joint)

    def initialize(self, control_cycle_ms, robot):
        """Called once before the first cycle; control_cycle_ms in milliseconds."""
        self.control_cycle = control_cycle_ms / 1000.0
        self.robot = robot

    def process(self, dxls, sensors):
        """One control cycle: read dxls/sensors, write goals into self.result."""
        raise NotImplementedError

    def stop(self):
        """Asked to stop (it is about to lose joints); finish gracefully."""

    def is_running(self):
        """True while the module is still executing a motion it must finish."""
        return False

    def on_module_enable(self):
        """The module became enabled (owns joints, or was enabled explicitly)."""

    def on_module_disable(self):
        """The module was disabled."""

    def close(self):
        """The manager shuts down: release what lives outside Python's heap (solvers, files).
        Default: nothing to release."""

    def handle_command(self, command):
        """A command addressed to this module from outside (a string); return a status text
        or raise CommandRefused with the reason it is refused. Default: none understood."""
        raise CommandRefused('%s takes no commands' % self.name)

    def publish_status(self, level, text):
        """Queue a status report (STATUS_INFO / WARN / ERROR) for /robotis/status."""
        self._statuses.append((level, text))

    def drain_statuses(self):
        out, self._statuses = self._statuses, []
        return out

    def request_takeover(self):
        """Take every joint in ``result`` at once, without the stop-and-wait handshake (a
        safety stop: the modules losing joints are disabled in the same cycle)."""
        self._requests.append(('takeover', self.name, None))

    def request_enable(self, module_name):
        """Ask the controller to give ``module_name`` its joints (as ROBOTIS modules do by
        publishing on /robotis/enable_ctrl_module); carried out after this cycle's modules."""
        self._requests.append(('enable', module_name, None))

    def send_command(self, module_name, command):
        """Ask the controller to pass a command to another module after this cycle."""
        self._requests.append(('command', module_name, command))

    def command_result(self, target, command, ok, text):
        """What became of a ``send_command`` request (called after this cycle's modules):
        ok, and the target's answer or the reason it refused."""

    def drain_requests(self):
        out, self._requests = self._requests, []
        return out


class SensorModule:
    """Base class of sensor modules: ``process`` fills ``result`` (name -> float)."""

    def __init__(self, name, **params):
        self.name = name
        self.params = params
        self.result = {}
        self.robot = None

    def initialize(self, control_cycle_ms, robot):
        self.control_cycle = control_cycle_ms / 1000.0
        self.robot = robot

    def process(self, dxls, sensors):
        raise NotImplementedError


def is_finite_number(value):
    try:
        return math.isfinite(float(value))
    except (TypeError, ValueError):
        return False
