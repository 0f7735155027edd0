"""Benchmark: simulated seconds per wall second of the OP3 in PyBullet, 20 XM430-W350 servo
models at 1 kHz, holding the init pose; with the bus model (queue, pipeline, sampling) and
without it (firmware + physics only). Target: at least 10x real time headless."""
import time

from common import write_result
from op3_manager.hardware.factory import build_hardware, load_hardware_config
from op3_manager.robot.model import RobotModel

SIM_SECONDS = 10.0
CYCLE = 0.008
TARGET_RTF = 10.0


def real_time_factor(model, use_bus):
    hw = build_hardware(model, load_hardware_config())
    cycles = int(SIM_SECONDS / CYCLE)
    goals = {n: 2048 for n in model.joint_names}
    for name, table in hw.servos.tables.items():
        goals[name] = table.get('goal_position')
    t0 = time.perf_counter()
    for _ in range(cycles):
        if use_bus:
            hw.bus.sync_write('goal_position', goals)
            hw.bus.bulk_read()
            hw.bus.cycle(CYCLE)
        else:
            hw.servos.run_cycle(CYCLE)
    wall = time.perf_counter() - t0
    hw.close()
    return SIM_SECONDS / wall, wall / cycles


def main():
    model = RobotModel.load()
    with_bus, per_cycle_bus = real_time_factor(model, True)
    without_bus, per_cycle_raw = real_time_factor(model, False)
    write_result('simulation', {
        'simulated_seconds': SIM_SECONDS,
        'physics_hz': 1.0 / load_hardware_config()['world']['physics_dt'],
        'with_bus': {'real_time_factor': with_bus, 'wall_ms_per_8ms_cycle': per_cycle_bus * 1e3},
        'without_bus': {'real_time_factor': without_bus, 'wall_ms_per_8ms_cycle': per_cycle_raw * 1e3},
        'target_real_time_factor': TARGET_RTF,
        'meets_target': min(with_bus, without_bus) >= TARGET_RTF,
    })


if __name__ == '__main__':
    main()
