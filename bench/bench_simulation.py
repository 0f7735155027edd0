"""Benchmark: simulated seconds per wall second of the OP3 in PyBullet, 20 XM430-W350 servo
models at 1 kHz, holding the init pose; with the bus model (queue, pipeline, sampling) and
without it (firmware + physics only), with PyBullet's own share of the time; and the hardware
process (one cycle ahead, with the IMU and ground-truth reply a lockstep manager reads) driven
by a manager that does nothing else: the fastest a lockstep run of the node can go here. The
floor ratio of each: a cycle's wall time over PyBullet's own eight steps (stepSimulation) in the
same run. Targets: at least 10x real time headless; the hardware process's floor ratio at most 1.5
(the node's, with its publishing, is on /diagnostics and in the manager_interface test); the
hardware process's own Python a cycle (its time less PyBullet's steps: the firmware, the bus, the
ground truth's sample, the reply) under 0.2 ms. The substeps go through PyBullet's C API
(hardware/pybullet_c_api.py, the configured default); the hardware process is run through the
pybullet module's calls too, in the same run, for the ratio of the two."""
import os
import time

import numpy as np

from common import write_result
from op3_manager.hardware.factory import build_hardware, build_hardware_process, load_hardware_config
from op3_manager.robot.model import RobotModel

SIM_SECONDS = 10.0
CYCLE = 0.008
TARGET_RTF = 10.0
TARGET_FLOOR_RATIO = 1.5
TARGET_PROCESS_PYTHON_MS = 0.2


def hardware_config(compiled=True):
    cfg = load_hardware_config()
    cfg['world']['compiled_substeps'] = compiled
    return cfg


def real_time_factor(model, use_bus):
    """(real-time factor, wall s per cycle, the cycle's substeps s (the firmware, the torques,
    PyBullet's steps, the contact sums), PyBullet's stepSimulation s per cycle, whether the
    substeps went through the C API)."""
    hw = build_hardware(model, hardware_config())
    compiled = hw.world.compiled
    cycles = int(SIM_SECONDS / CYCLE)
    goals = {n: 2048 for n in model.joint_names}
    for name, table in hw.servos.tables.items():
        goals[name] = table.get('goal_position')
    run_firmware, stepped = hw.world.run_firmware, [0.0]

    def timed_substeps(bank, steps):
        start = time.perf_counter()
        run_firmware(bank, steps)
        stepped[0] += time.perf_counter() - start
    hw.world.run_firmware = timed_substeps
    physics = 0.0
    t0 = time.perf_counter()
    for _ in range(cycles):
        if use_bus:
            hw.bus.sync_write('goal_position', goals)
            hw.bus.bulk_read()
            hw.bus.cycle(CYCLE)
        else:
            hw.servos.run_cycle(CYCLE)
        physics += hw.physics_time()
    wall = time.perf_counter() - t0
    hw.close()
    return SIM_SECONDS / wall, wall / cycles, stepped[0] / cycles, physics / cycles, compiled


def process_ceiling(model, compiled=True):
    """The hardware process driven by a manager that only reads, writes the goals back and asks
    for the next cycle: (real-time factor, wall s per cycle, the process's own s per cycle,
    PyBullet's stepSimulation s per cycle)."""
    hw = build_hardware_process(model, hardware_config(compiled))
    cycles = int(SIM_SECONDS / CYCLE)
    goals = {n: v['present_position'] for n, v in hw.bus.bulk_read().values.items()}
    own, physics = [], []
    t0 = time.perf_counter()
    for _ in range(cycles):
        hw.bus.bulk_read()
        hw.world.imu()
        hw.bus.sync_write('goal_position', goals)
        hw.bus.cycle(CYCLE)
        if hw.compute_time() is not None:
            own.append(hw.compute_time())
            physics.append(hw.physics_time())
    wall = time.perf_counter() - t0
    hw.close()
    return SIM_SECONDS / wall, wall / cycles, float(np.mean(own)), float(np.mean(physics))


def main():
    os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')  # as the node runs (the process inherits it)
    model = RobotModel.load()
    with_bus, per_cycle_bus, substep_bus, physics_bus, compiled = real_time_factor(model, True)
    without_bus, per_cycle_raw, substep_raw, physics_raw, _ = real_time_factor(model, False)
    ceiling, per_cycle_process, own_process, physics_process = process_ceiling(model)
    floor_ratio = per_cycle_process / physics_process
    process_python_ms = (own_process - physics_process) * 1e3
    module_ceiling, module_per_cycle, module_own, module_physics = process_ceiling(model, compiled=False)
    module_python_ms = (module_own - module_physics) * 1e3
    write_result('simulation', {
        'simulated_seconds': SIM_SECONDS,
        'physics_hz': 1.0 / load_hardware_config()['world']['physics_dt'],
        'with_bus': {'real_time_factor': with_bus, 'wall_ms_per_8ms_cycle': per_cycle_bus * 1e3,
                     'substeps_ms_per_cycle': substep_bus * 1e3,
                     'pybullet_step_ms_per_cycle': physics_bus * 1e3,
                     'floor_ratio': per_cycle_bus / physics_bus},
        'without_bus': {'real_time_factor': without_bus, 'wall_ms_per_8ms_cycle': per_cycle_raw * 1e3,
                        'substeps_ms_per_cycle': substep_raw * 1e3,
                        'pybullet_step_ms_per_cycle': physics_raw * 1e3,
                        'floor_ratio': per_cycle_raw / physics_raw},
        'hardware_process_with_a_do_nothing_manager': {
            'real_time_factor': ceiling, 'wall_ms_per_8ms_cycle': per_cycle_process * 1e3,
            'process_own_ms_per_cycle': own_process * 1e3,
            'pybullet_step_ms_per_cycle': physics_process * 1e3,
            'process_python_ms_per_cycle': process_python_ms,
            'floor_ratio': floor_ratio},
        'substeps_through_the_c_api': compiled,
        'hardware_process_through_the_pybullet_module': {
            'real_time_factor': module_ceiling, 'wall_ms_per_8ms_cycle': module_per_cycle * 1e3,
            'process_own_ms_per_cycle': module_own * 1e3, 'pybullet_step_ms_per_cycle': module_physics * 1e3,
            'process_python_ms_per_cycle': module_python_ms, 'floor_ratio': module_per_cycle / module_physics},
        'process_python_c_api_over_module': process_python_ms / module_python_ms,
        'target_real_time_factor': TARGET_RTF,
        'target_floor_ratio': TARGET_FLOOR_RATIO,
        'target_process_python_ms': TARGET_PROCESS_PYTHON_MS,
        'meets_target': min(with_bus, without_bus) >= TARGET_RTF,
        'meets_floor_ratio_target': floor_ratio <= TARGET_FLOOR_RATIO,
        'meets_process_python_target': process_python_ms < TARGET_PROCESS_PYTHON_MS,
    })


if __name__ == '__main__':
    main()
