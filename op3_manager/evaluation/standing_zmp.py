"""The measured ZMP's noise while the robot stands still (in-process hardware, no ROS).

The robot stands up (the stand module) and stands for a while; over the standing window each
cycle's ground truth gives the ZMP two ways: the cycle's (the contact forces averaged over its
physics substeps: what the judge uses) and the last substep's contact solve alone. A static
robot's ZMP is under its whole-body CoM; the scatter around it is the measurement's noise.
Units: m, s.
"""
from dataclasses import dataclass

import numpy as np

from op3_manager.evaluation.in_process import InProcessRobot


@dataclass(frozen=True)
class StandingZmpNoise:
    cycle_std: tuple            # (x, y) m: the cycle-averaged ZMP's standard deviation
    last_substep_std: tuple     # (x, y) m: the last substep's contact ZMP's
    cycle_mean_from_com: tuple  # (x, y) m: the cycle-averaged ZMP's mean less the CoM's
    com_std: tuple              # (x, y) m: how much the CoM itself moved
    torso_angular_speed: float  # rad/s, median: the servos' buzz shows here
    cycles: int


def standing_zmp_noise(stand_until=12.0, window=3.0, leg_gains=None, quiet_hold=True):
    """Stand up, then measure over ``window`` s of standing (robot time). ``leg_gains``
    ({p, i, d}, Dynamixel units): the stand module's leg servo gains instead of the config's, and
    then throughout (no quiet hold); ``quiet_hold`` False: the configured gains throughout."""
    module = {}
    if leg_gains is not None:
        module['servo_gains'] = {'legs': dict(leg_gains)}
    if leg_gains is not None or not quiet_hold:
        module['posture'] = {'quiet_hold': None}
    overrides = {'stand_module': module} if module else {}
    with InProcessRobot(overrides) as robot:
        robot.step(odometry=False)
        robot.stand_up()
        while robot.now < stand_until:
            robot.step(odometry=False)
        rows = []
        while robot.now < stand_until + window:
            robot.step(odometry=False)
            truth = robot.world.ground_truth()
            rows.append(np.concatenate([truth.zmp, truth.zmp_last_substep, truth.com[:2],
                                        [np.linalg.norm(truth.torso_twist[1])]]))
    a = np.array(rows)

    def pair(values):
        return tuple(float(v) for v in values)
    return StandingZmpNoise(pair(a[:, 0:2].std(axis=0)), pair(a[:, 2:4].std(axis=0)),
                            pair(a[:, 0:2].mean(axis=0) - a[:, 4:6].mean(axis=0)), pair(a[:, 4:6].std(axis=0)),
                            float(np.median(a[:, 6])), len(a))
