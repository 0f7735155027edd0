"""Motion modules that fail on purpose, for the tests of the manager's own robustness.

fault_injection_module (FaultInjectionModule): raises in process() ``fail_after`` cycles after it
is enabled, to check that the manager survives a module that raises (the module is disabled,
its joints hold, the loop goes on). SlowModule: sleeps ``sleep_s`` every ``every``-th cycle, a
manager that really misses its deadlines, against which the real-time verdict must fail.
Both hold their joints (``joints``; default all) where they are.
"""
import time

from op3_manager.framework.module import DynamixelState, MotionModule


class _HoldingModule(MotionModule):
    """Owns ``joints`` and holds each at its present goal."""

    def __init__(self, name, joints=None):
        super().__init__(name)
        self.joint_list = joints
        self.cycles = 0

    def initialize(self, control_cycle_ms, robot):
        super().initialize(control_cycle_ms, robot)
        self.result = {n: DynamixelState() for n in self.joint_list or robot.joint_names}

    def process(self, dxls, sensors):
        self.cycles += 1
        for name, state in self.result.items():
            state.goal_position = dxls[name].goal_position


class FaultInjectionModule(_HoldingModule):
    def __init__(self, name, joints=None, fail_after=5):
        super().__init__(name, joints)
        self.fail_after = int(fail_after)

    def on_module_enable(self):
        self.cycles = 0

    def process(self, dxls, sensors):
        super().process(dxls, sensors)
        if self.cycles > self.fail_after:
            raise RuntimeError('injected fault after %d cycles' % self.fail_after)


class SlowModule(_HoldingModule):
    """Sleeps ``sleep_s`` (s) in process() every ``every``-th cycle."""

    def __init__(self, name, joints=None, sleep_s=0.006, every=10):
        super().__init__(name, joints)
        self.sleep_s = float(sleep_s)
        self.every = int(every)

    def process(self, dxls, sensors):
        super().process(dxls, sensors)
        if self.cycles % self.every == 0:
            time.sleep(self.sleep_s)
