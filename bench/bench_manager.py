"""Benchmark: the manager's own overhead per cycle (read, modules, ownership filter, write;
not the physics) with three trivial modules and the PyBullet robot, p50/p99; and the real-time
mode's period error over 60 s (p50/p99/max) beside an idle loop's on the same machine.
Targets: overhead p50 under 0.3 ms; period error p99 under 0.2 ms on an idle machine."""
import sys

import numpy as np

from common import write_result
from op3_manager import config as cfg
from op3_manager.framework.manager import Manager
from op3_manager.framework.platform_jitter import loop_period_error
from op3_manager.hardware.factory import build_hardware, load_hardware_config
from op3_manager.robot.model import RobotModel

TRIVIAL_MODULES = [
    {'name': 'hold_arms', 'module': 'op3_manager.modules.hold:HoldModule',
     'params': {'joints': ['r_sho_pitch', 'l_sho_pitch', 'r_sho_roll', 'l_sho_roll', 'r_el', 'l_el']}},
    {'name': 'hold_legs', 'module': 'op3_manager.modules.hold:HoldModule',
     'params': {'joints': ['r_hip_yaw', 'l_hip_yaw', 'r_hip_roll', 'l_hip_roll', 'r_hip_pitch', 'l_hip_pitch',
                           'r_knee', 'l_knee', 'r_ank_pitch', 'l_ank_pitch', 'r_ank_roll', 'l_ank_roll']}},
    {'name': 'hold_head', 'module': 'op3_manager.modules.hold:HoldModule',
     'params': {'joints': ['head_pan', 'head_tilt']}},
]


def run(model, realtime, seconds):
    manager_cfg = dict(cfg.load_yaml('manager.yaml')['manager'], motion_modules=TRIVIAL_MODULES, realtime=realtime)
    hw = build_hardware(model, load_hardware_config())
    manager = Manager(model, hw, manager_cfg)
    for name in ('hold_arms', 'hold_legs', 'hold_head'):
        manager.controller.enable_module(name)
    for _ in range(int(seconds / manager.period)):
        manager.step()
    hw.close()
    return manager.stats


def ms(values):
    a = np.asarray(values) * 1e3
    return {'p50_ms': float(np.percentile(a, 50)), 'p99_ms': float(np.percentile(a, 99)), 'max_ms': float(a.max())}


def main():
    seconds = float(sys.argv[1]) if len(sys.argv) > 1 else 60.0
    model = RobotModel.load()
    lockstep = run(model, False, 20.0)
    overhead = np.asarray(lockstep.all['stages']['controller'])
    realtime = run(model, True, seconds)
    error = np.abs(np.asarray(realtime.all['deadline_error']))
    clock_settings = cfg.load_yaml('manager.yaml')['manager']['realtime_clock']
    # an idle loop (no work a cycle) with the manager's clock policy
    idle = loop_period_error(0.008, int(seconds / 0.008 / 4), 0.0, **clock_settings)
    write_result('manager', {
        'overhead_three_trivial_modules': ms(overhead),
        'overhead_target_p50_ms': 0.3,
        'realtime_seconds': seconds,
        'realtime_period_error': ms(error),
        'realtime_overruns': realtime.overruns,
        'realtime_skipped_cycles': realtime.skipped,
        'idle_loop_period_error_same_machine': ms(idle),
        'period_error_target_p99_ms': 0.2,
        'meets_overhead_target': float(np.percentile(overhead, 50)) * 1e3 < 0.3,
        'meets_period_target': float(np.percentile(error, 99)) * 1e3 < 0.2,
    })


if __name__ == '__main__':
    main()
