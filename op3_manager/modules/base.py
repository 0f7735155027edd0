"""base_module: moves every joint to the init pose (or another named pose) in a set time, on
the command ``ini_pose``, as ROBOTIS' base module does on /robotis/base/ini_pose.

Parameters (YAML): move_time (s), poses ({name: {joint: deg}}, default the model's init pose),
profile ('minimum_jerk' or 'cubic').
"""
import math

from op3_manager.errors import CommandRefused
from op3_manager.framework.module import STATUS_INFO, DynamixelState, MotionModule
from op3_manager.modules.trajectory import cubic_blend, minimum_jerk


class BaseModule(MotionModule):
    def __init__(self, name, move_time=4.0, poses=None, profile='minimum_jerk'):
        super().__init__(name)
        self.move_time = float(move_time)
        self.poses_deg = dict(poses or {})
        self.profile = minimum_jerk if profile == 'minimum_jerk' else cubic_blend
        self._motion = None  # (start dict, target dict, elapsed)
        self._requested = None
        self._holding = False

    def initialize(self, control_cycle_ms, robot):
        super().initialize(control_cycle_ms, robot)
        self.result = {j.name: DynamixelState() for j in robot.joints}
        self.poses = {'ini_pose': {j.name: j.init for j in robot.joints}}
        for pose_name, joints in self.poses_deg.items():
            self.poses[pose_name] = {n: math.radians(float(v)) for n, v in joints.items()}

    def handle_command(self, command):
        if command not in self.poses:
            raise CommandRefused('unknown pose %r (known: %s)' % (command, ', '.join(sorted(self.poses))))
        self._requested = command
        return 'moving to %s in %.1f s' % (command, self.move_time)

    def process(self, dxls, sensors):
        if self._requested is not None:
            target = self.poses[self._requested]
            start = {n: d.present_position for n, d in dxls.items()}
            self._motion = (start, {n: target.get(n, start[n]) for n in start}, 0.0)
            self.publish_status(STATUS_INFO, 'start moving to %s' % self._requested)
            self._requested = None
        if self._motion is None:
            if not self._holding:  # just enabled: hold where the joints were going
                for name, state in self.result.items():
                    state.goal_position = dxls[name].goal_position
                self._holding = True
            return
        start, target, elapsed = self._motion
        elapsed += self.control_cycle
        s, _ = self.profile(elapsed, self.move_time)
        for name, state in self.result.items():
            state.goal_position = start[name] + s * (target[name] - start[name])
        if elapsed >= self.move_time:
            self._motion = None
            self._holding = True
            self.publish_status(STATUS_INFO, 'finished moving')
        else:
            self._motion = (start, target, elapsed)

    def on_module_enable(self):
        self._holding = False

    def is_running(self):
        return self._motion is not None or self._requested is not None

    def stop(self):
        self._requested = None
        self._motion = None
