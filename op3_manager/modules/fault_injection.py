"""Motion modules that fail on purpose. fault_injection_module: one that raises, to check that the manager
survives a module that raises (the module is disabled, its joints hold, the loop goes on).

Parameters: joints (list; default all), fail_after (cycles after being enabled, then raises).
"""
import time

from op3_manager.framework.module import DynamixelState, MotionModule


class FaultInjectionModule(MotionModule):
    def __init__(self, name, joints=None, fail_after=5):
        super().__init__(name)
        self.joint_list = joints
        self.fail_after = int(fail_after)
        self.cycles = 0

    def initialize(self, control_cycle_ms, robot):
        super().initialize(control_cycle_ms, robot)
        names = self.joint_list or robot.joint_names
        self.result = {n: DynamixelState() for n in names}

    def on_module_enable(self):
        self.cycles = 0

    def process(self, dxls, sensors):
        self.cycles += 1
        for name, state in self.result.items():
            state.goal_position = dxls[name].goal_position
        if self.cycles > self.fail_after:
            raise RuntimeError('injected fault after %d cycles' % self.fail_after)


class SlowModule(MotionModule):
    """A module that really misses deadlines: its process() sleeps ``sleep_s`` every
    ``every``-th cycle (seconds, cycles). The real-time test runs it to show that its verdict
    fails against a manager that overruns. Holds its joints where they are."""

    def __init__(self, name, joints=None, sleep_s=0.006, every=10):
        super().__init__(name)
        self.joint_list = joints
        self.sleep_s = float(sleep_s)
        self.every = int(every)
        self.cycles = 0

    def initialize(self, control_cycle_ms, robot):
        super().initialize(control_cycle_ms, robot)
        names = self.joint_list or robot.joint_names
        self.result = {n: DynamixelState() for n in names}

    def process(self, dxls, sensors):
        self.cycles += 1
        for name, state in self.result.items():
            state.goal_position = dxls[name].goal_position
        if self.cycles % self.every == 0:
            time.sleep(self.sleep_s)
