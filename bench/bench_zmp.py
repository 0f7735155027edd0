"""Benchmark: the measured ZMP standing still, the judge's measurement (in-process hardware, no
ROS). The cycle's ZMP (the contact forces averaged over its eight physics substeps) against the
last substep's contact solve alone; with the configuration (the stand module's quiet hold: the
legs' D 2000 while the IMU is calm, 3000 once disturbed), with D 3000 throughout, and with the
legs' D gain at 0, which shows where the noise comes from (the D term on single-tick flips of
the encoders: a 500 Hz buzz). Target: std under 2 mm standing. And walking (the straight walk, in
process, evaluation/zmp_tracking.py): the contact ZMP against the MPC's first ZMP with the ankle ZMP
control and without it, and the ZMP the control estimates against the contact ZMP. Target: a
tracking mean under 1 cm."""
import dataclasses

from common import write_result
from op3_manager.evaluation.standing_zmp import standing_zmp_noise
from op3_manager.evaluation.zmp_tracking import walk_zmp_tracking

TARGET_STD_M = 0.002
TARGET_TRACKING_MEAN_M = 0.01
WITHOUT_ANKLE_CONTROL = {'walking.yaml': {'walking': {'ankle_zmp_control': {'enabled': False}}}}


def main():
    configured = standing_zmp_noise()
    full_d = standing_zmp_noise(quiet_hold=False)
    without_d = standing_zmp_noise(leg_gains={'p': 1600, 'i': 0, 'd': 0})
    walking = walk_zmp_tracking()
    walking_without_control = walk_zmp_tracking(WITHOUT_ANKLE_CONTROL)
    write_result('zmp', {
        'configured_leg_gains': dataclasses.asdict(configured),
        'legs_d_gain_3000_throughout': dataclasses.asdict(full_d),
        'legs_d_gain_0': dataclasses.asdict(without_d),
        'target_std_m': TARGET_STD_M,
        'meets_target': bool(max(configured.cycle_std) < TARGET_STD_M),
        'walking_tracking': dataclasses.asdict(walking),
        'walking_tracking_without_ankle_control': dataclasses.asdict(walking_without_control),
        'target_tracking_mean_m': TARGET_TRACKING_MEAN_M,
        'meets_tracking_target': bool(walking.mean < TARGET_TRACKING_MEAN_M),
    })


if __name__ == '__main__':
    main()
