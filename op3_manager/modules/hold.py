"""hold_module: the simplest motion module; holds its joints where they were when enabled.

Useful as a template and for measuring the manager's own overhead. Parameters: joints (list).
"""
from op3_manager.framework.module import DynamixelState, MotionModule


class HoldModule(MotionModule):
    def __init__(self, name, joints=None):
        super().__init__(name)
        self.joint_list = joints
        self._holding = False

    def initialize(self, control_cycle_ms, robot):
        super().initialize(control_cycle_ms, robot)
        self.result = {n: DynamixelState() for n in (self.joint_list or robot.joint_names)}

    def on_module_enable(self):
        self._holding = False

    def process(self, dxls, sensors):
        if not self._holding:
            for name, state in self.result.items():
                state.goal_position = dxls[name].goal_position
            self._holding = True
