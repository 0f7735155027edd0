"""fall_guard: detects a fall from the robot's own IMU and stops the robot safely.

A supervisor module (it runs every cycle of motion mode and owns no joint until it must): each
cycle it takes the torso's tilt from the OpenCR's orientation (the angle of the IMU's z axis from
the vertical; the IMU is fixed to the torso). Past ``tilt_deg`` it is a fall: it reports
STATUS_ERROR with what it measured, aborts the navigator's goal with that reason, and takes every
joint at once (no stop-and-wait handshake) to hold it where it is with the low ``safe_gains``.
ROBOTIS' two choices were low gains and hold, or torque off; low gains keep every servo under
control, so that the robot lies compliant on the ground without fighting it and a reset or a
stand-up can follow without switching the torque back on. While fallen, goals are refused.
``clear()`` (after the world put the robot back: /op3/sim/reset) gives the joints up again.
Parameters: the ``fall_guard`` section of the walking config; navigator: its module name.
"""
import math

from op3_manager.framework.module import STATUS_ERROR, STATUS_INFO, DynamixelState, MotionModule
from op3_manager.modules.config_params import apply_servo_gains, check_keys, load_module_config
from op3_manager.modules.navigator import Abort


def imu_tilt(sensors):
    """The tilt (rad) of the IMU's z axis from the vertical, from its quaternion, or None."""
    try:
        x, y = sensors['imu_qx'], sensors['imu_qy']
    except KeyError:
        return None
    z_axis_up = 1.0 - 2.0 * (x * x + y * y)    # the world z component of the IMU's z axis
    return math.acos(max(-1.0, min(1.0, z_axis_up)))


class FallGuardModule(MotionModule):
    supervisor = True

    def __init__(self, name, config='walking.yaml', overrides=None, navigator='navigator'):
        super().__init__(name)
        p = load_module_config(config, overrides)['fall_guard']
        check_keys(p, ('tilt_deg', 'safe_gains', 'settle_time'), 'config/%s fall_guard' % config)
        self.tilt_limit = math.radians(float(p['tilt_deg']))
        self.safe_gains = dict(p['safe_gains'])
        self.settle_time = float(p['settle_time'])
        self.judge_from = 0.0         # s of manager time: the IMU is not judged before
        self.navigator = navigator
        self.fallen = None            # what was measured when the fall was detected (text), or None
        self.fallen_at = None         # s of manager time
        self.joint_names = []
        self.t = 0.0

    def initialize(self, control_cycle_ms, robot):
        super().initialize(control_cycle_ms, robot)
        self.joint_names = list(robot.joint_names)
        self.result = {}              # no joint until a fall

    def is_running(self):
        return self.fallen is not None

    def stop(self):
        """A fallen robot is not handed to another module by a plain request: clear() first."""

    def clear(self, hold=None):
        """The robot is back on its feet in the world (a reset): no longer fallen, so that another
        module may take the joints; until then those it owns hold ``hold`` (joint -> rad)."""
        if self.fallen is not None:
            self.publish_status(STATUS_INFO, 'fall guard: cleared; the robot can be driven again')
        self.fallen = self.fallen_at = None
        self.judge_from = self.t + self.settle_time
        for name, position in (hold or {}).items():
            if name in self.result:
                self.result[name].goal_position = position

    def process(self, dxls, sensors):
        self.t += self.control_cycle
        if self.fallen is not None or self.t < self.judge_from:
            return
        tilt = imu_tilt(sensors)
        if tilt is None or tilt <= self.tilt_limit:
            return
        self.fallen = 'torso tilt %.1f deg (IMU) over %.1f deg' % (math.degrees(tilt), math.degrees(self.tilt_limit))
        self.fallen_at = self.t
        self.result = {n: DynamixelState(dxls[n].present_position) for n in self.joint_names}
        apply_servo_gains(self.result, self.safe_gains)
        self.publish_status(STATUS_ERROR, 'fall detected: %s; every joint holds where it is at P gain %d '
                            '(reset the robot: /op3/sim/reset)' % (self.fallen, int(self.safe_gains['p'])))
        if self.peer(self.navigator) is not None and self.peer_running(self.navigator):
            self.send_command(self.navigator, Abort('the robot fell: %s' % self.fallen))
        self.request_takeover()
