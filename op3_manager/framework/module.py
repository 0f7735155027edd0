"""The ROBOTIS motion- and sensor-module contracts, and the per-joint Dynamixel state.

A motion module sees ``dxls`` (joint name -> DynamixelState, present values in SI units: rad,
rad/s, N.m) and ``sensors`` (name -> float) and fills ``result`` (joint name -> DynamixelState
whose goal_* fields it sets). The controller takes each joint's goal from the one module that
owns it. Modules never touch the bus, ROS or PyBullet.
"""
import math
from typing import Any, Callable, Dict, List, Optional, Tuple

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

    def __init__(self, modules: Dict[str, 'MotionModule'], owner_of: Callable[[str], str]):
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

    def __init__(self, name: str, **params: Any):
        self.name = name
        self.params = params
        self.result: Dict[str, DynamixelState] = {}
        self.enabled = False
        self.control_cycle = 0.008
        self.robot = None
        self._statuses: List[Tuple[int, str]] = []
        self._requests: List[Tuple[str, str, Any]] = []
        self.directory = ModuleDirectory({}, lambda joint: 'none')   # the controller's, once attached

    def attach(self, directory: ModuleDirectory) -> None:
        """The controller gives the module its ModuleDirectory before initialize()."""
        self.directory = directory

    def peer(self, name: str) -> Optional['MotionModule']:
        """Another module of the controller by name (to ask whether it runs).

        Returns:
            The module, or None if there is none of that name.
        """
        return self.directory.modules.get(name)

    def peer_running(self, name: str) -> bool:
        """Whether the module ``name`` exists and still runs a motion."""
        module = self.directory.modules.get(name)
        return module is not None and module.is_running()

    def owner_of(self, joint: str) -> str:
        """The module that drives ``joint`` now ('none' if none does)."""
        return self.directory.owner_of(joint)

    def initialize(self, control_cycle_ms: float, robot) -> None:
        """Called once before the first cycle.

        Args:
            control_cycle_ms: the control cycle in milliseconds (ROBOTIS' unit).
            robot: the RobotModel (joints, limits, links).
        """
        self.control_cycle = control_cycle_ms / 1000.0
        self.robot = robot

    def process(self, dxls: Dict[str, DynamixelState], sensors: Dict[str, float]) -> None:
        """One control cycle.

        Args:
            dxls: joint name -> DynamixelState, present values in SI units (rad, rad/s, N.m).
            sensors: sensor item -> value (IMU: gyro_x.. rad/s, acc_x.. m/s^2, imu_qx..qw).
        The module writes its goals into ``self.result``.
        """
        raise NotImplementedError

    def stop(self) -> None:
        """Asked to stop (it is about to lose joints); finish gracefully."""

    def is_running(self) -> bool:
        """True while the module is still executing a motion it must finish."""
        return False

    def on_module_enable(self) -> None:
        """The module became enabled (owns joints, or was enabled explicitly)."""

    def on_module_disable(self) -> None:
        """The module was disabled."""

    def close(self) -> None:
        """The manager shuts down: release what lives outside Python's heap (solvers, files).
        Default: nothing to release."""

    def handle_command(self, command: Any) -> str:
        """A command addressed to this module from outside.

        Args:
            command: a string (ROBOTIS' topics) or a typed command (WalkGoal, VelocityCommand...).
        Returns:
            A status text for /robotis/status ('' for none).
        Raises:
            CommandRefused: with the reason the command is refused. Default: none understood.
        """
        raise CommandRefused('%s takes no commands' % self.name)

    def publish_status(self, level: int, text: str) -> None:
        """Queue a status report (STATUS_INFO / WARN / ERROR) for /robotis/status."""
        self._statuses.append((level, text))

    def drain_statuses(self) -> List[Tuple[int, str]]:
        """The reports queued since the last call, (level, text) each."""
        out, self._statuses = self._statuses, []
        return out

    def request_takeover(self) -> None:
        """Take every joint in ``result`` at once, without the stop-and-wait handshake (a
        safety stop: the modules losing joints are disabled in the same cycle)."""
        self._requests.append(('takeover', self.name, None))

    def request_enable(self, module_name: str) -> None:
        """Ask the controller to give ``module_name`` its joints (as ROBOTIS modules do by
        publishing on /robotis/enable_ctrl_module); carried out after this cycle's modules."""
        self._requests.append(('enable', module_name, None))

    def send_command(self, module_name: str, command: Any) -> None:
        """Ask the controller to pass a command to another module after this cycle."""
        self._requests.append(('command', module_name, command))

    def command_result(self, target: str, command: Any, ok: bool, text: str) -> None:
        """What became of a ``send_command`` request (called after this cycle's modules).

        Args:
            target: the module the command went to.
            command: the command.
            ok: whether it was taken.
            text: the target's answer, or the reason it refused.
        """

    def drain_requests(self) -> List[Tuple[str, str, Any]]:
        """The requests queued since the last call: (kind, module, command)."""
        out, self._requests = self._requests, []
        return out


class SensorModule:
    """Base class of sensor modules: ``process`` fills ``result`` (name -> float)."""

    def __init__(self, name: str, **params: Any):
        self.name = name
        self.params = params
        self.result: Dict[str, float] = {}
        self.robot = None

    def initialize(self, control_cycle_ms: float, robot) -> None:
        """Called once before the first cycle (control_cycle_ms: milliseconds; robot: RobotModel)."""
        self.control_cycle = control_cycle_ms / 1000.0
        self.robot = robot

    def process(self, dxls: Dict[str, DynamixelState], sensors: Dict[str, float]) -> None:
        """One cycle: read dxls and the sensor items so far, fill ``self.result``."""
        raise NotImplementedError


def is_finite_number(value: Any) -> bool:
    """Whether value is a number that is neither NaN nor infinite."""
    try:
        return math.isfinite(float(value))
    except (TypeError, ValueError):
        return False
