"""The framework: controller cycle, ownership handshake, bad input, offsets, clocks (no ROS)."""
import math

import numpy as np
import pytest

from op3_manager.errors import CommandRefused, ConfigError
from op3_manager.framework.clock import LockstepClock, RealTimeClock
from op3_manager.framework.controller import DIRECT_MODE, MOTION_MODE, Controller
from op3_manager.framework.module import STATUS_ERROR, STATUS_INFO, STATUS_WARN, DynamixelState, MotionModule
from op3_manager.framework.registry import ModuleConfigError, build_motion_modules
from op3_manager.hardware.factory import build_hardware, load_hardware_config

CYCLE = 0.008


class Recorder(MotionModule):
    """Drives the given joints to fixed goals; records its calls; can keep running or raise."""

    def __init__(self, name, joints=(), goal=0.1, run_after_stop=0, raise_at=None, log=None):
        super().__init__(name)
        self.joints, self.goal = list(joints), goal
        self.run_after_stop, self.raise_at = run_after_stop, raise_at
        self.log = log if log is not None else []
        self.calls = 0
        self.stopping = None

    def initialize(self, control_cycle_ms, robot):
        super().initialize(control_cycle_ms, robot)
        self.result = {j: DynamixelState() for j in self.joints}

    def process(self, dxls, sensors):
        self.calls += 1
        self.log.append(self.name)
        if self.raise_at is not None and self.calls >= self.raise_at:
            raise RuntimeError('boom')
        for state in self.result.values():
            state.goal_position = self.goal
        if self.stopping is not None:
            self.stopping -= 1

    def stop(self):
        self.log.append(self.name + '.stop')
        self.stopping = self.run_after_stop

    def is_running(self):
        return self.stopping is not None and self.stopping > 0

    def on_module_enable(self):
        self.log.append(self.name + '.enable')

    def on_module_disable(self):
        self.log.append(self.name + '.disable')


def make(model, modules):
    hw = build_hardware(model, load_hardware_config(), backend='memory')
    ctl = Controller(model, hw.bus, hw.servos.units, modules, [], CYCLE)
    return hw, ctl


def cycle(hw, ctl, n=1):
    for _ in range(n):
        ctl.process({})
        hw.bus.cycle(CYCLE)


def goal_ticks(hw, joint):
    return hw.servos.tables[joint].get('goal_position')


def test_modules_run_in_registration_order_and_own_their_joints(model):
    log = []
    a = Recorder('a', ['r_el', 'l_el'], goal=0.2, log=log)
    b = Recorder('b', ['r_el', 'head_pan'], goal=-0.3, log=log)
    hw, ctl = make(model, [a, b])
    ok, _ = ctl.enable_module('a')
    assert ok
    cycle(hw, ctl)  # the flip happens at the start of this cycle
    ctl.set_joint_modules(['head_pan'], ['b'])
    cycle(hw, ctl, 3)
    assert ctl.owner['r_el'] == 'a' and ctl.owner['head_pan'] == 'b' and ctl.owner['r_knee'] == 'none'
    assert [x for x in log if x in ('a', 'b')][-2:] == ['a', 'b']
    units = hw.servos.units
    assert goal_ticks(hw, 'r_el') == units.rad_to_ticks(0.2)
    assert goal_ticks(hw, 'head_pan') == units.rad_to_ticks(-0.3)


def test_none_joints_hold_their_last_goal(model):
    a = Recorder('a', ['r_el'], goal=0.4)
    hw, ctl = make(model, [a])
    ctl.enable_module('a')
    cycle(hw, ctl, 3)
    ctl.enable_module('none')
    cycle(hw, ctl, 3)
    assert ctl.owner['r_el'] == 'none'
    assert goal_ticks(hw, 'r_el') == hw.servos.units.rad_to_ticks(0.4)


def test_ownership_handshake_waits_for_a_running_module(model):
    log = []
    a = Recorder('a', ['r_knee'], run_after_stop=5, log=log)
    b = Recorder('b', ['r_knee'], log=log)
    hw, ctl = make(model, [a, b])
    ctl.enable_module('a')
    cycle(hw, ctl, 2)
    ctl.ownership_changed = False
    ctl.set_joint_modules(['r_knee'], ['b'])
    assert 'a.stop' in log
    cycle(hw, ctl, 3)
    assert ctl.owner['r_knee'] == 'a' and not ctl.ownership_changed  # still waiting
    cycle(hw, ctl, 4)
    assert ctl.owner['r_knee'] == 'b' and ctl.ownership_changed
    assert log.index('a.disable') < log.index('b.enable')
    assert 'a' not in ctl.enabled and 'b' in ctl.enabled


def test_a_module_that_raises_is_disabled_and_its_joints_hold(model):
    a = Recorder('a', ['l_knee'], goal=0.3, raise_at=4)
    hw, ctl = make(model, [a])
    ctl.enable_module('a')
    cycle(hw, ctl, 6)
    statuses = ctl.drain_statuses()
    assert any(level == STATUS_ERROR and module == 'a' and 'raised RuntimeError' in text
               for level, module, text in statuses)
    assert 'a' not in ctl.enabled and ctl.owner['l_knee'] == 'none'
    cycle(hw, ctl, 3)  # still cycling, joint held where it was
    assert a.calls == 4


@pytest.mark.parametrize('bad', [float('nan'), float('inf')])
def test_non_finite_goals_never_reach_the_bus(model, bad):
    a = Recorder('a', ['r_hip_yaw'], goal=0.05)
    hw, ctl = make(model, [a])
    ctl.enable_module('a')
    cycle(hw, ctl, 3)
    before = goal_ticks(hw, 'r_hip_yaw')
    a.goal = bad
    cycle(hw, ctl, 3)
    assert goal_ticks(hw, 'r_hip_yaw') == before
    texts = [t for level, _, t in ctl.drain_statuses() if level == STATUS_ERROR]
    assert sum('r_hip_yaw' in t and 'refused' in t for t in texts) == 1  # reported once, not every cycle


def test_goals_beyond_limits_are_clamped_with_a_warning(model):
    a = Recorder('a', ['l_hip_roll'], goal=3.0)
    hw, ctl = make(model, [a])
    ctl.enable_module('a')
    cycle(hw, ctl, 3)
    upper = model.by_name['l_hip_roll'].upper
    assert goal_ticks(hw, 'l_hip_roll') == hw.servos.units.rad_to_ticks(upper)
    assert any(level == STATUS_WARN and 'clamped' in t for level, _, t in ctl.drain_statuses())


def test_bad_ownership_requests_are_refused(model):
    a = Recorder('a', ['r_el'])
    hw, ctl = make(model, [a])
    for args, reason in [((['r_el'], ['a', 'a']), 'joint names'), ((['nose'], ['a']), 'unknown joint'),
                         ((['r_el'], ['ghost']), 'unknown module'), ((['l_el'], ['a']), 'cannot drive')]:
        ok, text = ctl.set_joint_modules(*args)
        assert not ok and reason in text
    ok, text = ctl.enable_module('os.system')
    assert not ok and 'unknown module' in text
    ok, text = ctl.set_control_mode('TurboMode')
    assert not ok and 'unknown control mode' in text


def test_direct_control_mode(model):
    a = Recorder('a', ['r_el'], goal=0.3)
    hw, ctl = make(model, [a])
    ctl.enable_module('a')
    cycle(hw, ctl, 2)
    assert ctl.set_control_mode(DIRECT_MODE)[0]
    cycle(hw, ctl, 2)
    assert ctl.set_direct_goals(['r_el', 'head_tilt'], [-0.2, 0.1])[0]
    calls = a.calls
    cycle(hw, ctl, 3)
    assert a.calls == calls  # modules do not run in direct mode
    assert goal_ticks(hw, 'r_el') == hw.servos.units.rad_to_ticks(-0.2)
    assert not ctl.set_direct_goals(['r_el'], [float('nan')])[0]
    assert not ctl.set_direct_goals(['r_el', 'l_el'], [0.1])[0]
    assert ctl.set_control_mode(MOTION_MODE)[0]


def test_offsets(model, tmp_path):
    hw, ctl = make(model, [])
    cycle(hw, ctl, 2)
    path = tmp_path / 'offset.yaml'
    path.write_text('offset:\n  r_knee: 0.05\n')
    assert ctl.load_offsets(str(path))[0]
    assert ctl.set_direct_goals(['r_knee'], [0.2])[0]
    cycle(hw, ctl, 2)
    assert goal_ticks(hw, 'r_knee') == hw.servos.units.rad_to_ticks(0.2)
    assert ctl.enable_offsets(True)[0]
    cycle(hw, ctl, 2)
    assert goal_ticks(hw, 'r_knee') == hw.servos.units.rad_to_ticks(0.25)
    assert not ctl.load_offsets(str(tmp_path / 'missing.yaml'))[0]
    path.write_text('offset:\n  knee_of_a_stranger: 0.1\n')
    assert not ctl.load_offsets(str(path))[0]


def test_raw_writes_are_validated(model):
    hw, ctl = make(model, [])
    assert ctl.sync_write_item('position_p_gain', ['r_el', 'l_el'], [700, 700])[0]
    assert not ctl.sync_write_item('position_p_gain', ['r_el'], [700, 1])[0]
    assert not ctl.sync_write_item('warp_drive', ['r_el'], [1])[0]
    assert not ctl.sync_write_item('present_position', ['r_el'], [1])[0]
    assert not ctl.sync_write_item('position_p_gain', ['r_el'], [99999])[0]
    assert ctl.write_control_table('l_el', 'position_p_gain', 2, [0x20, 0x03])[0]
    assert not ctl.write_control_table('l_el', 'position_p_gain', 3, [0x20, 0x03])[0]
    assert not ctl.write_control_table('l_el', 'present_position', 4, [0, 0, 0, 0])[0]
    cycle(hw, ctl, 2)
    assert hw.servos.tables['r_el'].get('position_p_gain') == 700
    assert hw.servos.tables['l_el'].get('position_p_gain') == 800


def test_registry_loads_only_configured_classes():
    modules = build_motion_modules([{'name': 'base_module', 'module': 'op3_manager.modules.base:BaseModule',
                                     'params': {'move_time': 2.0}}])
    assert modules[0].move_time == 2.0
    for bad in ([{'name': 'x', 'module': 'op3_manager.modules.base'}],
                [{'name': 'x', 'module': 'collections:OrderedDict'}],
                [{'name': 'x', 'module': 'op3_manager.modules.nothing:Thing'}],
                [{'name': 'none', 'module': 'op3_manager.modules.base:BaseModule'}]):
        with pytest.raises(ModuleConfigError):
            build_motion_modules(bad)


def test_base_module_reaches_the_init_pose(model):
    base = build_motion_modules([{'name': 'base_module', 'module': 'op3_manager.modules.base:BaseModule',
                                  'params': {'move_time': 1.0}}])[0]
    hw, ctl = make(model, [base])
    ctl.enable_module('base_module')
    base.handle_command('ini_pose')
    cycle(hw, ctl, int(1.6 / CYCLE))
    q, _ = hw.world.joint_states()
    assert np.abs(q - model.init_pose()).max() < math.radians(0.5)
    assert not base.is_running()
    with pytest.raises(CommandRefused):
        base.handle_command('moonwalk')


def test_lockstep_clock_advances_exactly():
    clock = LockstepClock(CYCLE)
    times = [clock.wait().now for _ in range(1000)]
    assert times[-1] == pytest.approx(1000 * CYCLE, abs=1e-12)
    assert np.allclose(np.diff(times), CYCLE)


class FakeTime:
    """A monotonic clock for RealTimeClock: each reading advances 1 us (so a spin ends); a
    sleep advances by what it was asked plus the stall queued for it; work() advances too."""

    def __init__(self):
        self.t = 100.0
        self.stalls = []

    def clock(self):
        self.t += 1e-6
        return self.t

    def sleep(self, seconds):
        self.t += seconds + (self.stalls.pop(0) if self.stalls else 0.0)

    def work(self, seconds):
        self.t += seconds


def fake_clock(fake, **settings):
    values = dict(spin=0.001, overrun_threshold=0.0001, overrun_reset=0.003, min_period=0.0034)
    values.update(settings)
    return RealTimeClock(CYCLE, clock=fake.clock, sleep=fake.sleep, **values)


def test_realtime_clock_overrun_resets_the_deadline():
    """A 30 ms stall of the work (on a fake clock: the same on a loaded machine as on an idle one)
    is an overrun that skips the cycles lost; the next deadline is 3 ms later, on time."""
    fake = FakeTime()
    clock = fake_clock(fake)
    clock.wait()
    fake.work(0.03)   # a 30 ms stall: three and a bit cycles late
    late = clock.wait()
    assert late.overrun and late.skipped >= 2
    after = clock.wait()
    assert not after.overrun


def test_realtime_clock_a_late_wake_up_moves_the_grid_instead_of_shortening_the_next_period():
    fake = FakeTime()
    clock = fake_clock(fake)
    clock.wait()
    fake.work(0.0015)
    fake.stalls.append(0.0073)   # the sleep (due 1 ms before the deadline) ends 6.3 ms after it
    late = clock.wait()
    assert late.overrun and late.deadline_error == pytest.approx(0.0063, abs=5e-5)
    fake.work(0.0015)            # a normal cycle: under the old grid its deadline was 1.7 ms away
    after = clock.wait()
    assert after.period == pytest.approx(CYCLE, abs=5e-5) and not after.overrun


def test_realtime_clock_no_period_under_the_bus_transfer_whatever_the_machine_does():
    rng = np.random.default_rng(7)
    fake = FakeTime()
    clock = fake_clock(fake)
    periods = []
    for _ in range(3000):
        fake.work(float(rng.choice([0.001, 0.002, 0.0079, 0.0085, 0.012])))
        if rng.random() < 0.2:
            fake.stalls.append(float(rng.uniform(0.0, 0.015)))
        periods.append(clock.wait().period)
    assert min(periods) >= 0.0034
    assert np.median(periods) == pytest.approx(CYCLE, abs=1e-4)


def test_realtime_clock_an_overrun_moves_the_next_deadline_to_now_plus_the_reset():
    fake = FakeTime()
    clock = fake_clock(fake)
    clock.wait()
    fake.work(0.010)             # the cycle's work ends 2 ms after its deadline
    ended = fake.t
    late = clock.wait()
    assert late.overrun and fake.t - ended == pytest.approx(0.003, abs=5e-5)


def test_realtime_clock_settings_come_from_the_config():
    from op3_manager import config as cfg
    settings = cfg.load_yaml('manager.yaml')['manager']['realtime_clock']
    clock = RealTimeClock.from_config(CYCLE, settings)
    assert clock.min_period == settings['min_period'] > 0.0
    with pytest.raises(ConfigError, match='min_period'):
        RealTimeClock.from_config(CYCLE, {k: v for k, v in settings.items() if k != 'min_period'})


def test_timing_figures_match_numpys_percentiles():
    from op3_manager.framework.timing import _figures_ms
    rng = np.random.default_rng(3)
    for n in (1, 2, 7, 125, 1001):
        values = rng.random(n) * 0.01
        figures = _figures_ms(list(values))
        ms = values * 1e3
        assert figures['p50'] == pytest.approx(np.percentile(ms, 50), abs=1e-12)
        assert figures['p99'] == pytest.approx(np.percentile(ms, 99), abs=1e-12)
        assert (figures['min'], figures['max'], figures['n']) == (ms.min(), ms.max(), n)
        assert figures['mean'] == pytest.approx(ms.mean(), abs=1e-12)


def test_manager_times_the_hardware_process(model):
    """With the hardware in its own process the manager records that process's own time per
    cycle ('simulation', physics at 1 kHz: never zero) and how long its read waited for it."""
    from op3_manager import config as cfg
    from op3_manager.framework.manager import Manager
    from op3_manager.hardware.factory import build_hardware_process
    hw = build_hardware_process(model, load_hardware_config())
    try:
        manager_cfg = dict(cfg.load_yaml('manager.yaml')['manager'], motion_modules=[], realtime=False)
        manager = Manager(model, hw, manager_cfg)
        for _ in range(20):
            manager.step()
        stages = manager.stats.all['stages']
        assert len(stages['simulation']) >= 19 and min(stages['simulation']) > 0.0
        assert len(stages['simulation_wait']) == len(stages['simulation']) and min(stages['simulation_wait']) >= 0.0
        # the 20th step read the answer of the 19th cycle; the 20th is in flight
        assert manager.hardware.bus.stats.cycles == 19
    finally:
        hw.close()


def test_packet_losses_are_reported_once_a_window_when_the_rate_changes():
    from op3_manager.framework.bus_health import PacketLossMonitor
    joints = ['a', 'b', 'c', 'd']
    monitor = PacketLossMonitor(joints, window_cycles=10, cycle_seconds=0.1, change_ratio=0.5)

    def window(lost_per_cycle):
        news = [monitor.record(lost_per_cycle(k)) for k in range(10)]
        assert all(n is None for n in news[:-1])   # nothing before the window closes
        return news[-1]
    assert window(lambda k: []) is None                            # nothing lost, nothing said
    level, text = window(lambda k: ['a'] if k < 4 else [])         # 4 of 40: 10 %
    assert level == STATUS_WARN and '10.0 %' in text and 'a 4' in text and '1.0 s' in text
    assert window(lambda k: ['b'] if k < 5 else []) is None        # 12.5 %: within half of 10 %
    level, text = window(lambda k: ['a', 'b'] if k < 8 else [])    # 40 %: moved
    assert level == STATUS_WARN and '40.0 %' in text
    level, text = window(lambda k: ['c'])                          # c silent all window: 25 %, c named
    assert level == STATUS_WARN and 'no answer at all from c' in text
    level, text = window(lambda k: [])
    assert level == STATUS_INFO and 'no status packet lost' in text and '35 lost in all' in text
    assert monitor.summary() == {'lost': 35, 'reports': 4, 'last_window_rate': 0.0}


def test_controller_reports_lost_packets_aggregated(model):
    """A bus losing 10 % of its packets: about one status a second, not one a packet."""
    hw = build_hardware(model, load_hardware_config({'bus': {'faults': {'read_loss_probability': 0.1, 'seed': 3}}}),
                        backend='memory')
    controller = Controller(model, hw.bus, hw.servos.units, control_cycle=CYCLE)
    statuses = []
    for _ in range(5 * 125):   # 5 s
        controller.process()
        hw.bus.cycle(CYCLE)
        statuses += [s for s in controller.drain_statuses() if s[1] == 'bus']
    assert 1 <= len(statuses) <= 5
    assert hw.bus.stats.lost_packets > 1000 and controller.loss_monitor.total_lost > 1000


def _tilted(deg):
    """IMU sensor items of an orientation tilted ``deg`` about x."""
    half = math.radians(deg) / 2
    return {'imu_qx': math.sin(half), 'imu_qy': 0.0, 'imu_qz': 0.0, 'imu_qw': math.cos(half)}


def test_the_imu_tilt_is_the_angle_of_its_z_axis_from_the_vertical():
    from op3_manager.modules.fall_guard import imu_tilt
    assert imu_tilt(_tilted(0.0)) == pytest.approx(0.0)
    assert math.degrees(imu_tilt(_tilted(40.0))) == pytest.approx(40.0)
    assert imu_tilt({}) is None


def test_a_fall_takes_every_joint_at_once_at_low_gains_and_a_clear_gives_them_up(model):
    """A walking module that would keep running for seconds after stop(): the fall guard takes
    its joints in the cycle of the fall, reports what it measured, and holds at low gains."""
    from op3_manager.modules.fall_guard import FallGuardModule
    walker = Recorder('walker', model.joint_names, run_after_stop=10000)
    guard = FallGuardModule('fall_guard')
    hw, ctl = make(model, [walker, guard])
    ctl.enable_module('walker')
    cycle(hw, ctl, 3)
    assert set(ctl.owner.values()) == {'walker'}
    for tilt in (10.0, 25.0, 29.0):                    # leaning, not fallen
        ctl.process(_tilted(tilt))
        hw.bus.cycle(CYCLE)
    assert guard.fallen is None and set(ctl.owner.values()) == {'walker'}
    ctl.drain_statuses()
    ctl.process(_tilted(35.0))
    hw.bus.cycle(CYCLE)
    assert set(ctl.owner.values()) == {'fall_guard'}   # in the same cycle, no handshake
    statuses = ctl.drain_statuses()
    assert any(level == STATUS_ERROR and 'fall detected: torso tilt 35.0 deg' in text for level, _, text in statuses)
    assert 'walker' not in ctl.enabled and walker.stopping is not None
    cycle(hw, ctl, 2)
    assert all(hw.servos.tables[j].get('position_p_gain') == 100 for j in model.joint_names)
    ctl.enable_module('walker')                        # nobody takes a fallen robot's joints...
    cycle(hw, ctl, 5)
    assert set(ctl.owner.values()) == {'fall_guard'}
    guard.clear()                                      # ...until the robot is back on its feet
    ctl.process(_tilted(90.0))                         # the reset's cycle still reads the fallen IMU:
    hw.bus.cycle(CYCLE)                                # not judged for guard.settle_time
    cycle(hw, ctl, 2)
    assert guard.fallen is None and set(ctl.owner.values()) == {'walker'}
    cycle(hw, ctl, int(guard.settle_time / CYCLE))
    ctl.process(_tilted(35.0))                         # and then it is guarded again
    hw.bus.cycle(CYCLE)
    assert set(ctl.owner.values()) == {'fall_guard'}


def test_a_refusal_and_a_fault_in_a_command_are_told_apart(model):
    """A module's CommandRefused is a refusal with its reason; anything else it raises while
    handling a command (a numpy ValueError, a bug) is reported as the module's fault."""

    class Picky(MotionModule):
        def handle_command(self, command):
            if command == 'no':
                raise CommandRefused('not today')
            return float('x')    # ValueError: a bug, not a refusal
    picky = Picky('picky')
    hw, ctl = make(model, [picky])
    reports = []
    ctl.report = lambda level, module, text: reports.append((level, module, text))
    ok, reason = ctl.send_command('picky', 'no')
    assert not ok and 'not today' in reason
    ok, reason = ctl.send_command('picky', 'yes')
    assert not ok and 'ValueError' in reason and 'fault of the module' in reason
    assert [r[0] for r in reports] == [STATUS_ERROR, STATUS_ERROR]
