"""The manager loop: clock -> controller cycle -> hardware (bus) cycle -> statistics.

Commands from other threads (ROS callbacks) go through ``submit``: they run at the start of
the next cycle, in the loop's thread, so modules never see concurrent changes. The OpenCR's
IMU reaches the controller one cycle late, as over the real bus. With the hardware in its own
process (hardware/process.py) the 'hardware' stage only sends the cycle and the 'simulation'
stage is that process's own time for the cycle read ('simulation_wait': how long the read
waited for it, inside 'controller'); it simulates the next cycle while this
process publishes and computes, and the next cycle's read waits for it if it is not done.
"""
import queue
import threading
import time

from op3_manager.errors import ConfigError
from op3_manager.framework.clock import LockstepClock, RealTimeClock
from op3_manager.framework.bus_health import PacketLossMonitor
from op3_manager.framework.controller import Controller
from op3_manager.framework.module import STATUS_ERROR
from op3_manager.framework.registry import build_motion_modules, build_sensor_modules
from op3_manager.framework.timing import TimingStats


class Command:
    """A call to run in the loop thread; ``wait`` blocks the caller until it ran."""

    def __init__(self, fn):
        self.fn = fn
        self.done = threading.Event()
        self.result = None

    def wait(self, timeout):
        if not self.done.wait(timeout):
            return False, 'the manager did not run the command within %.1f s' % timeout
        return self.result


class Manager:
    def __init__(self, model, hardware, manager_cfg, clock=None):
        period = float(manager_cfg['control_cycle_ms']) / 1000.0
        self.period = period
        self.model = model
        self.hardware = hardware
        motion = build_motion_modules(manager_cfg.get('motion_modules'))
        sensors = build_sensor_modules(manager_cfg.get('sensor_modules'))
        loss_monitor = PacketLossMonitor.from_config(manager_cfg['bus_loss_report'], model.joint_names, period)
        self.controller = Controller(model, hardware.bus, hardware.units, motion, sensors, period,
                                     float(manager_cfg.get('ownership_timeout', 3.0)), loss_monitor=loss_monitor)
        if clock is None:
            if manager_cfg.get('realtime', False):
                clock = RealTimeClock.from_config(period, manager_cfg['realtime_clock'])
            else:
                clock = LockstepClock(period, float(manager_cfg.get('real_time_factor', 0.0)))
        self.clock = clock
        for name in manager_cfg.get('enable_at_start', []) or []:
            ok, reason = self.controller.enable_module(name)
            if not ok:
                raise ConfigError('enable_at_start: %s' % reason)
        self.stats = TimingStats(period)
        self.commands = queue.Queue()
        self.imu = None
        self.cycle_index = 0
        self.now = 0.0
        # the wall-clock time of the clock's zero: a cycle's stamp is its wake-up as the clock
        # measured it, not a later reading that a preemption after the wake-up would delay
        self.wall_origin = time.time() - self.clock.now()
        self.wake_wall = self.wall_origin
        self._last_wake = None     # perf_counter() at the last cycle's start
        self.last_stages = {}

    def close(self):
        """End of the run: every module releases its resources, then the hardware closes."""
        for module in self.controller.modules.values():
            try:
                module.close()
            except Exception as exc:  # one module's clean-up failing must not keep the hardware open
                self.controller.report(STATUS_ERROR, module.name, 'close() raised %s: %s' % (type(exc).__name__, exc))
        self.hardware.close()

    def _read_imu(self):
        return self.hardware.world.imu()

    def sensors_in(self):
        """The OpenCR's readings (as sensor items) from the end of the previous cycle."""
        if self.imu is None:
            return {}
        g, a = self.imu['gyro'], self.imu['acc']
        q = self.imu['orientation']
        return {'gyro_x': g[0], 'gyro_y': g[1], 'gyro_z': g[2], 'acc_x': a[0], 'acc_y': a[1], 'acc_z': a[2],
                'imu_qx': q[0], 'imu_qy': q[1], 'imu_qz': q[2], 'imu_qw': q[3]}

    def submit(self, fn):
        """Run fn() at the start of the next cycle; returns a Command to wait on."""
        command = Command(fn)
        self.commands.put(command)
        return command

    def _run_commands(self):
        while True:
            try:
                command = self.commands.get_nowait()
            except queue.Empty:
                return
            try:
                command.result = command.fn()
            except Exception as exc:  # a bad command must not stop the loop
                command.result = (False, 'command failed: %r' % exc)
            command.done.set()

    def step(self, publish=None):
        """One control cycle; ``publish`` (optional) runs after the hardware step and is timed
        as the 'publish' stage. Returns the cycle's CycleTiming."""
        timing = self.clock.wait()
        self.now = timing.now
        self.wake_wall = self.wall_origin + timing.now  # the cycle's wake-up on the wall clock (real-time stamps)
        t0 = time.perf_counter()
        # the wall time since the last cycle began (in lockstep the cycle's true cost; the
        # clock's period is the simulated one)
        wall_period, self._last_wake = (None if self._last_wake is None else t0 - self._last_wake), t0
        self._run_commands()
        t_wait = time.perf_counter()
        self.imu = self._read_imu()  # what the OpenCR sent with last cycle's bulk read
        waited = time.perf_counter() - t_wait  # a hardware process not done with the cycle yet
        self.controller.process(self.sensors_in())
        t1 = time.perf_counter()
        self.hardware.bus.cycle(self.period)  # may run on in the hardware process while we publish
        t2 = time.perf_counter()
        if publish is not None:
            publish(self)
        t3 = time.perf_counter()
        stages = dict(self.controller.stage_times)
        stages['controller'] = t1 - t0
        stages['hardware'] = t2 - t1
        stages['publish'] = t3 - t2
        stages['cycle'] = t3 - t0
        # the hardware process's own time for the cycle just read: with the manager's 'cycle'
        # it says which side sets the pace of a lockstep run (in-process hardware has none)
        simulated = self.hardware.compute_time()
        if simulated is not None:
            stages['simulation'] = simulated
            stages['simulation_wait'] = waited
        physics = self.hardware.physics_time()
        if physics is not None:    # PyBullet's own steps in that cycle: the floor of a lockstep cycle
            stages['physics'] = physics
        if wall_period is not None:
            stages['wall_period'] = wall_period
        self.last_stages = stages
        self.stats.record(timing, stages, self.controller.module_times, self.hardware.bus.stats.last_cycle_bus_time)
        self.cycle_index += 1
        return timing
