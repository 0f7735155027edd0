"""Benchmark: one control cycle's kinematics (FK of all links + stacked 12x12 Jacobian in the
support sole's frame + one damped-least-squares step), p50/p99 in microseconds, each call on
joints it has not seen in its last calls (Kinematics keeps its last few results; a cycle's
first call for the measured joints always computes). Target: p50 at most 100 us.

Both paths in the same run: the compiled kernels the cycle uses (kinematics_kernel.py, the same
results to the bit) and kinematics.py's and dls.py's numpy, and their ratio."""
import itertools

import numpy as np

from common import percentiles_us, time_calls, write_result
from op3_manager.robot import dls
from op3_manager.robot.kinematics import Kinematics, rotation_error
from op3_manager.robot.model import RobotModel

TARGET_P50_US = 100.0


def stages(model, kin, dls_step):
    """The three stages' percentiles (us) through ``kin`` and ``dls_step``."""
    leg = np.array([model.joint_index[n] for n in model.leg_joints])
    lo, hi = model.lower_limits(model.leg_joints), model.upper_limits(model.leg_joints)
    rng = np.random.default_rng(0)
    poses = itertools.cycle(model.init_pose() * 0.5 + rng.normal(0.0, 0.01, (997, len(model.joint_names))))
    gains = np.full(12, 50.0)
    eye = np.eye(3)

    def cycle():
        q = next(poses)
        task = kin.support_task(q, 'left')
        err = np.concatenate([-task.com * 0.01, rotation_error(eye, task.torso_rotation),
                              -task.swing_pose[:3, 3] * 0.01, rotation_error(eye, task.swing_pose[:3, :3])])
        return dls_step(task.jacobian, np.zeros(12), err, gains, q[leg], lo, hi, 0.008, 1e-3)

    return {
        'fk_all_links': percentiles_us(time_calls(lambda: kin.frames(next(poses)), 5000)),
        'support_task_with_fk': percentiles_us(time_calls(lambda: kin.support_task(next(poses), 'left'), 5000)),
        'cycle_fk_jacobian_dls': percentiles_us(time_calls(cycle, 5000)),
    }


def main():
    model = RobotModel.load()
    kin = Kinematics(model)
    compiled = kin.compiled is not None and dls.compiled_kernel() is not None
    used = stages(model, kin, dls.dls_step)
    numpy = stages(model, Kinematics(model, compiled=False), dls.numpy_dls_step)
    p50 = used['cycle_fk_jacobian_dls']['p50_us']
    write_result('kinematics', {
        'compiled': compiled, 'stages': used, 'stages_numpy': numpy,
        'cycle_p50_numpy_over_used': numpy['cycle_fk_jacobian_dls']['p50_us'] / p50,
        'target_p50_us': TARGET_P50_US, 'meets_target': p50 < TARGET_P50_US})


if __name__ == '__main__':
    main()
