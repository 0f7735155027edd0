"""The ZMP tracking error of a walk (in-process hardware, no ROS), as the node judges it.

The robot stands up, then walks the walking module's straight walk (the demonstration's). Each
walking cycle the ground truth's ZMP (the contact forces averaged over the cycle's substeps) is
compared with the MPC's first ZMP, placed in the world through odom as the node's tf places it
(world <- odom from the true torso and the odometry's). With the ankle ZMP control on, the ZMP the
controller estimated from the IMU and its measured CoM (ankle_zmp_control.estimated_zmp) is
compared with the contact ZMP the same way, raw and both low-passed by a five-cycle moving average.
Units: m, s.
"""
from dataclasses import dataclass

import numpy as np

from op3_manager.evaluation.balance import tilt_deg
from op3_manager.evaluation.in_process import InProcessRobot
from op3_manager.robot.kinematics import inverse_transform


@dataclass(frozen=True)
class ZmpTracking:
    mean: float                  # m: the mean distance, contact ZMP to the MPC's first ZMP
    p95: float                   # m
    single_support_mean: float   # m
    double_support_mean: float   # m
    std: tuple                   # (x, y) m, world axes
    estimate_mean: float         # m: the estimated ZMP to the contact ZMP (None: the control off)
    estimate_smoothed_mean: float   # m: the same, both over five cycles
    max_tilt_deg: float          # the torso's largest tilt (ground truth)
    cycles: int


def _moving_average(values, cycles=5):
    kernel = np.ones(cycles) / cycles
    return np.column_stack([np.convolve(values[:, i], kernel, mode='same') for i in range(values.shape[1])])


def walk_zmp_tracking(overrides=None, stand_until=9.0):
    """Stand until ``stand_until`` s, walk the straight walk to its end; ``overrides`` {module or
    config file: values} as InProcessRobot takes them."""
    with InProcessRobot(overrides) as robot:
        manager, c, world, walker = robot.manager, robot.controller, robot.world, robot.walker

        def step():
            robot.step(odometry=False)
            q = np.array([c.dxls[n].present_position for n in robot.model.joint_names])
            return walker.odometry(q, manager.imu['orientation']), world.ground_truth()
        step()
        robot.stand_up()
        while robot.now < stand_until:
            step()
        manager.submit(lambda: (c.send_command('walking_module', 'start'), c.enable_module('walking_module')))
        while walker.plan is None:
            step()
        rows, tilt = [], 0.0
        while walker.plan is not None:
            odom_pose, truth = step()
            tilt = max(tilt, tilt_deg(truth.torso_pose))
            if walker.plan is None or truth.zmp is None:
                continue
            world_from_odom = truth.torso_pose @ inverse_transform(odom_pose)
            sample = walker.log[-1]
            command = (world_from_odom @ np.array([sample.zmp_command[0], sample.zmp_command[1], 0.0, 1.0]))[:2]
            control = walker.walk.ankle_zmp
            estimate = np.full(2, np.nan) if control is None or control.estimate is None else \
                (world_from_odom @ np.array([control.estimate[0], control.estimate[1], 0.0, 1.0]))[:2]
            rows.append(np.concatenate([truth.zmp[:2], command, estimate, [sample.phase == 'ss']]))
    a = np.array(rows)
    error = a[:, 0:2] - a[:, 2:4]
    distance = np.hypot(error[:, 0], error[:, 1])
    single = a[:, 6] > 0.5
    estimate_mean = smoothed_mean = None
    if np.isfinite(a[:, 4]).all():
        estimate_mean = float(np.hypot(*(a[:, 4:6] - a[:, 0:2]).T).mean())
        smoothed = _moving_average(a[:, 4:6]) - _moving_average(a[:, 0:2])
        smoothed_mean = float(np.hypot(*smoothed[2:-2].T).mean())
    return ZmpTracking(float(distance.mean()), float(np.percentile(distance, 95)), float(distance[single].mean()),
                       float(distance[~single].mean()), tuple(float(v) for v in error.std(axis=0)), estimate_mean,
                       smoothed_mean, tilt, len(a))
