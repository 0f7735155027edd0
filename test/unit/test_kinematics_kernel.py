"""The compiled kinematics (kinematics_kernel.py) against the numpy it stands for, to the bit: the
walking verdicts and every figure measured with numpy's kinematics rest on it."""
import json
import subprocess
import sys

import numpy as np
import pytest

from op3_manager.robot import dls
from op3_manager.robot.kinematics import Kinematics
from op3_manager.robot.kinematics_kernel import numpy_blas, same_bits

TASK_FIELDS = ('com', 'torso_rotation', 'torso_position', 'swing_pose', 'jacobian', 'support_pose_in_base')


def _fma_cpu():
    with open('/proc/cpuinfo') as info:
        return any(line.startswith('flags') and ' fma ' in line + ' ' for line in info)


@pytest.fixture(scope='module')
def numpy_kin(model):
    return Kinematics(model, compiled=False)


def test_the_kernels_are_used_where_numpy_runs_on_openblas_on_a_cpu_with_fma(kin, numpy_kin):
    """Where numpy's products run on OpenBLAS's FMA kernels (this project's machines), the kernels
    match them and are used; numpy's path is kept for the rest and on request."""
    assert numpy_kin.compiled is None
    gemv = numpy_blas('dgemv')
    if gemv is not None and _fma_cpu() and 'openblas' in np.__config__.CONFIG['Build Dependencies']['blas']['name']:
        assert kin.compiled is not None
        assert dls.compiled_kernel() is not None


def test_frames_and_support_task_equal_numpys_to_the_bit(model, kin, numpy_kin):
    """Every link's frame and both supports' tasks on joints drawn over the whole range and near
    the walking poses (the sign of a zero included)."""
    assert kin.compiled is not None
    rng = np.random.default_rng(21)
    lo, hi = model.lower_limits(), model.upper_limits()
    poses = [lo + (hi - lo) * rng.random(len(lo)) for _ in range(150)]
    poses += [model.init_pose() + rng.normal(0.0, 0.05, len(lo)) for _ in range(150)]
    poses += [np.zeros(len(lo)), model.init_pose()]
    for q in poses:
        assert same_bits(kin.frames(q), numpy_kin.frames(q))
        for support in ('left', 'right'):
            compiled, reference = kin.support_task(q, support), numpy_kin.support_task(q, support)
            for field in TASK_FIELDS:
                assert same_bits(getattr(compiled, field), getattr(reference, field)), (field, support)


def test_dls_step_equals_numpys_to_the_bit(model, kin):
    """The usual case through the kernel, joint limits within the step through numpy's passes:
    both give numpy's qdot, with gains and rate bounds as scalars or arrays."""
    assert dls.compiled_kernel() is not None
    rng = np.random.default_rng(22)
    leg = np.array([model.joint_index[n] for n in model.leg_joints])
    lo, hi = model.lower_limits(model.leg_joints), model.upper_limits(model.leg_joints)
    solved = limited = 0
    for k in range(400):
        q = model.init_pose() + rng.normal(0.0, 0.03 if k % 4 else 0.5, len(model.joint_names))
        q[leg] = np.clip(q[leg], lo, hi)
        task = kin.support_task(q, 'left' if k % 2 else 'right')
        v_ref, error = rng.normal(0.0, 0.05, 12), rng.normal(0.0, 0.01, 12)
        gains = 50.0 if k % 3 else rng.uniform(10.0, 80.0, 12)
        max_rate = (None, 6.0, rng.uniform(1.0, 8.0, 12))[k % 3]
        args = (task.jacobian, v_ref, error, gains, q[leg], lo, hi, 0.008, 1e-3)
        qdot = dls.dls_step(*args, max_rate=max_rate)
        assert same_bits(qdot, dls.numpy_dls_step(*args, max_rate=max_rate))
        q_next = q[leg] + 0.008 * dls.damped_pseudo_inverse_solve(task.jacobian, v_ref + gains * error, 1e-3)
        if ((q_next <= hi) & (q_next >= lo)).all():
            solved += 1
        else:
            limited += 1
    assert solved > 100 and limited > 20, (solved, limited)


def test_the_deflections_leg_torques_equal_numpys_to_the_bit(model, kin):
    """The deflection feed-forward's torques through deflection_kernel.py: numpy's, on joints near
    the walking poses, every share of the support, forces with accelerations and CoPs or none."""
    from op3_manager.modules.deflection_kernel import CompiledLegTorques, numpy_leg_torques
    compiled = CompiledLegTorques.build(kin)
    assert compiled is not None
    rng = np.random.default_rng(23)
    for k in range(300):
        q = model.init_pose() + rng.normal(0.0, 0.05, len(model.joint_names))
        frames = kin.frames(q)
        support = ('left', 'right')[k % 2]
        weight = (1.0, 0.0, rng.uniform(), 1.0, 1e-7)[k % 5]
        force = rng.normal([0.0, 0.0, 30.9], 2.0)
        cop = (rng.normal(0.0, 0.02, 3), None)[k % 3 == 0]
        assert same_bits(compiled.leg_torques(frames, support, weight, force, cop),
                         numpy_leg_torques(kin, frames, support, weight, force, cop)), k


WALK_SCRIPT = """
import json
from op3_manager.evaluation.in_process import InProcessRobot
from op3_manager.modules.deflection_kernel import leg_torques_kernel
from op3_manager.modules.measured_com_kernel import measured_com_kernel
from op3_manager.modules.navigator import NavigationGoal
from op3_manager.robot.kinematics_kernel import dls_kernel, frames_kernel, support_task_kernel
from op3_manager.modules.box_qp_kernel import add_set
from op3_manager.modules.lip_mpc_kernel import cycle_kernel
from op3_manager.hardware import firmware_kernel, pybullet_c_api as c_api
kernels = (frames_kernel, support_task_kernel, dls_kernel, measured_com_kernel, leg_torques_kernel, cycle_kernel,
           add_set, firmware_kernel.write_goals, firmware_kernel.present_items, c_api.substeps, c_api.read_state,
           c_api.imu_cycle_end, c_api.truth_floats)
with InProcessRobot() as robot:
    built = [len(kernel.signatures) for kernel in kernels]
    manager, controller = robot.manager, robot.controller
    robot.step()
    robot.stand_up()
    while manager.now < 9.0:
        robot.step()
    manager.submit(lambda: controller.send_command('navigator', NavigationGoal(0.2, 0.0, 0.0, frame='stance')))
    for _ in range(400):
        robot.step()
    walker = controller.modules['walking_module']
    compiled = walker.kin.compiled is not None and walker.ik.leg_torques is not None
    after = [len(kernel.signatures) for kernel in kernels]
    print(json.dumps({'walking': walker.walk is not None, 'compiled': compiled, 'built': built, 'after': after}))
"""


def test_a_walk_loads_no_kernel_specialization_its_modules_did_not_load_when_built():
    """numba compiles (or loads from its cache) one specialization per argument layout, at the
    first call that needs it: 5-20 ms from the cache, seconds for a first compile. The checks at
    construction (and the MPC's start-up walks, the hardware's ``precompile``) make every
    specialization the cycle uses, so none is made inside the loop (the first walking cycle took
    10-12 ms when one was; the hardware's first cycle 5 s on a first run after installing). In a
    process of its own: the other tests here have made specializations already."""
    run = subprocess.run([sys.executable, '-c', WALK_SCRIPT], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr[-2000:]
    counts = json.loads(run.stdout.strip().splitlines()[-1])
    assert counts['walking'] and counts['compiled'], counts
    assert all(counts['built']) and counts['after'] == counts['built'], counts
