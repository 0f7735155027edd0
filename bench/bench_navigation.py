"""Benchmark: goal-directed walking and walking by velocity. The footstep planner's time for the
four goals of the navigation tests (from the feet side by side at the origin); the walking
module's MPC (both axes, rotated support boxes) and whole cycle while it turns 90 degrees in place
on the physics; the top speeds walked by velocity (the fastest forward, sideways and turning
commands, saturated to the step limits, for 10 s each): the true torso's displacement over the
time the command lasted, from its first step (in-process hardware, no ROS)."""
import math
import time

import numpy as np

from common import percentiles_us, time_calls, write_result
from op3_manager import config as cfg
from op3_manager.evaluation.in_process import InProcessRobot
from op3_manager.modules.footsteps import Footstep
from op3_manager.modules.navigator import NavigationGoal
from op3_manager.modules.planner import StepLimits, plan_to_goal
from op3_manager.modules.velocity_walk import VelocityCommand
from op3_manager.robot.kinematics import yaw_of

GOALS = {'forward_1m': (1.0, 0.0, 0.0), 'left_0.3m': (0.0, 0.3, 0.0), 'turn_90deg': (0.0, 0.0, math.pi / 2),
         'diagonal_0.8_0.4_90deg': (0.8, 0.4, math.pi / 2)}


def planning():
    limits = StepLimits.from_config(cfg.load_yaml('walking.yaml')['planner'])
    left, right = Footstep('left', 0.0, 0.0475), Footstep('right', 0.0, -0.0475)
    out = {}
    for name, goal in GOALS.items():
        steps = plan_to_goal(left, right, goal, limits)
        out[name] = dict(percentiles_us(time_calls(lambda: plan_to_goal(left, right, goal, limits), 200, warmup=10)),
                         steps=len(steps))
    return out


def turning(goal_deg=90.0):
    robot = InProcessRobot()
    manager, c, walker = robot.manager, robot.controller, robot.walker
    navigator = c.modules['navigator']
    mpc_times = []
    solve = walker._mpc

    def timed_mpc():
        t0 = time.perf_counter()
        out = solve()
        mpc_times.append(time.perf_counter() - t0)
        return out
    walker._mpc = timed_mpc
    cycles, walk_cycle = [], []

    def step():
        robot.step()
        if walker.plan is not None and 'walking_module' in c.module_times:
            walk_cycle.append(c.module_times['walking_module'])
    step()
    manager.submit(lambda: c.send_command('navigator', NavigationGoal(0.0, 0.0, math.radians(goal_deg), 'stance')))
    wall = time.perf_counter()
    while manager.now < 120.0:
        step()
        cycles.append(manager.last_stages['cycle'])
        if navigator.state not in ('accepted', 'standing', 'walking', 'sitting') and manager.now > 1.0:
            break
    truth = robot.world.ground_truth()
    robot.close()
    return {'goal_deg': goal_deg, 'outcome': navigator.state, 'reason': navigator.reason,
            'mpc_both_axes': percentiles_us(mpc_times), 'walking_module_cycle': percentiles_us(walk_cycle),
            'robot_seconds': manager.now, 'wall_seconds': time.perf_counter() - wall,
            'true_final_torso_yaw_deg': math.degrees(yaw_of(truth.torso_pose)),
            'fell': bool(truth.non_sole_contacts)}


def _planar(pose):
    return np.array([pose[0, 3], pose[1, 3], yaw_of(pose)])


def top_speed(vx, vy, wz, seconds=10.0):
    """Walk by velocity at (vx, vy, wz) (saturated by the walking module) from standing for
    ``seconds`` of robot time after the first step; the true torso's mean velocity in the
    start's axes (m/s, m/s, rad/s), unwrapping the yaw cycle by cycle."""
    robot = InProcessRobot()
    manager, c, walker = robot.manager, robot.controller, robot.walker

    def step():
        robot.step()
        return robot.world.ground_truth()
    while manager.now < 5.0:
        truth = step()
    command = VelocityCommand(vx, vy, wz, 'bench')
    start = first_step = None
    turned, last_yaw, fell = 0.0, None, False
    while manager.now < 60.0:
        if first_step is None or manager.now < first_step + seconds:
            manager.submit(lambda: c.send_command('navigator', command))
        truth = step()
        fell = fell or bool(truth.non_sole_contacts)
        pose = _planar(truth.torso_pose)
        if first_step is None and walker.plan is not None and walker.progress()[0] >= 1:
            first_step, start, last_yaw = manager.now, pose, pose[2]
        if first_step is not None:
            turned += math.remainder(pose[2] - last_yaw, 2 * math.pi)
            last_yaw = pose[2]
            if manager.now >= first_step + seconds:
                break
    robot.close()
    c0, s0 = math.cos(start[2]), math.sin(start[2])
    d = pose[:2] - start[:2]
    return {'command': [vx, vy, wz], 'saturated_to': list(walker.velocity_params.max_velocity()),
            'forward_m_s': (c0 * d[0] + s0 * d[1]) / seconds, 'left_m_s': (-s0 * d[0] + c0 * d[1]) / seconds,
            'turn_rad_s': turned / seconds, 'seconds': seconds, 'fell': fell}


def main():
    result = {'planning': planning(), 'turning_in_place': turning(), 'target_mpc_p50_us': 60.0,
              'velocity_top_speeds': {'forward': top_speed(1.0, 0.0, 0.0), 'sideways_left': top_speed(0.0, 1.0, 0.0),
                                      'turn_left': top_speed(0.0, 0.0, 2.0)},
              'target_forward_m_s': 0.15, 'target_turn_rad_s': 0.5}
    result['meets_target'] = result['turning_in_place']['mpc_both_axes']['p50_us'] <= 60.0
    write_result('navigation', result)


if __name__ == '__main__':
    main()
