"""Benchmark: the demonstration in lockstep (wait, stand, ten steps, sit; 22 s of robot time),
headless, as `make demo` runs it, without its bag and with it: the real-time factor (robot time
over the wall time of the loop, from the first cycle to the last; start-up reported apart), the
floor ratio (a cycle's wall time over PyBullet's own steps) and the walking module's whole cycle
(kinematics + the MPC + kinematic control). Targets: the demo with its bag at least 4x faster
than real time; walking cycle p99 under 2 ms."""
import json
import os
import subprocess
import tempfile

from common import write_result

TARGET_RTF_WITH_BAG = 4.0


def run_demo(record):
    """summary.json of one headless lockstep demonstration (``record``: with its bag)."""
    out = tempfile.mkdtemp(prefix='op3_bench_demo_')
    env = dict(os.environ, ROS_HOME=os.path.join(out, 'ros_home'))
    subprocess.run(['roslaunch', 'op3_manager', 'demo.launch', 'results_dir:=%s' % out,
                    'record:=%s' % ('true' if record else 'false'), 'output:=log'],
                   check=True, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(os.path.join(out, 'summary.json')) as f:
        return json.load(f)


def floor_ratio(summary):
    """The loop's mean wall time per cycle over PyBullet's mean stepSimulation time per cycle."""
    stages = summary['timing']['stages_ms']
    physics, wall = stages.get('physics'), stages.get('wall_period')
    return wall['mean'] / physics['mean'] if physics and wall and physics['mean'] > 0 else None


def main():
    summary = run_demo(record=False)
    with_bag = run_demo(record=True)
    modules = summary['timing']['modules_ms']
    stages = summary['timing']['stages_ms']
    walking = modules['walking_module']
    write_result('demo', {
        'robot_seconds': summary['robot_seconds'], 'wall_seconds': summary['wall_seconds'],
        'real_time_factor': summary['real_time_factor'],
        'real_time_factor_with_bag': with_bag['real_time_factor'],
        'target_real_time_factor_with_bag': TARGET_RTF_WITH_BAG,
        'floor_ratio': floor_ratio(summary), 'floor_ratio_with_bag': floor_ratio(with_bag),
        'walking_cycle_ms': {k: walking[k] for k in ('p50', 'p99', 'max', 'mean')}, 'target_walking_p99_ms': 2.0,
        'startup_seconds': summary['startup_seconds'],
        'manager_cycle_ms': {k: stages['cycle'][k] for k in ('p50', 'p99', 'max', 'mean')},
        # the hardware process's own time per cycle, and the manager's wait for it: which side sets the pace
        'hardware_process_cycle_ms': {k: stages['simulation'][k] for k in ('p50', 'p99', 'mean')},
        'manager_wait_for_hardware_ms': {k: stages['simulation_wait'][k] for k in ('p50', 'p99', 'mean')},
        'pybullet_steps_ms': {k: stages['physics'][k] for k in ('p50', 'p99', 'mean')},
        'meets_targets': with_bag['real_time_factor'] >= TARGET_RTF_WITH_BAG and walking['p99'] < 2.0,
        'balance_verdicts': summary['balance']['verdicts'],
        # the measured ZMP (the cycle's, PyBullet's contact forces) against the MPC's first ZMP, walking
        'zmp_tracking_error_m': summary['balance'].get('zmp_tracking_error_m'),
    })


if __name__ == '__main__':
    main()
