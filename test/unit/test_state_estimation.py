"""The CoM / DCM estimator on synthetic data."""
import math

import numpy as np
import pytest

from op3_manager.modules.state_estimation import CoMEstimator, measured_com, rotation_between


def _rot_x(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def test_velocity_follows_a_ramp_and_the_dcm_is_c_plus_velocity_over_omega():
    est = CoMEstimator(omega=6.5, dt=0.008, velocity_filter=0.3, bias_time_constant=0.0)
    for k in range(200):
        est.update([0.1 * k * 0.008, -0.05 * k * 0.008])
    assert est.velocity == pytest.approx([0.1, -0.05], abs=1e-9)
    assert est.dcm() == pytest.approx(est.position + est.velocity / 6.5)


def test_the_bias_absorbs_a_steady_offset_but_not_a_push():
    est = CoMEstimator(omega=6.5, dt=0.008, velocity_filter=0.3, bias_time_constant=1.0)
    predicted = np.zeros(2)
    for _ in range(int(6.0 / 0.008)):             # 6 s with the measurement 1.4 cm ahead of the prediction
        position, _ = est.update([0.014, 0.0], predicted)
    assert position[0] == pytest.approx(0.0, abs=1e-4)
    for _ in range(int(0.1 / 0.008)):             # a push: 2 cm more within 0.1 s
        position, velocity = est.update([0.034, 0.0], predicted)
    assert position[0] > 0.017                    # most of it shows
    assert velocity[0] > 0.0


def test_without_bias_feedback_the_estimate_is_the_measurement():
    est = CoMEstimator(omega=6.5, dt=0.008, velocity_filter=0.3, bias_time_constant=1.0)
    for _ in range(100):
        position, _ = est.update([0.02, 0.01])
    assert position == pytest.approx([0.02, 0.01])


def test_measured_com_turns_the_chain_by_the_tilt_the_imu_sees():
    com = [0.0, 0.0, 0.2]
    flat = (np.asarray(com, dtype=float), np.eye(3))   # Kinematics.support_com's (CoM, torso rotation)
    sole = np.eye(4)
    assert measured_com(flat, sole) == pytest.approx(com)
    # the IMU sees the torso rolled 0.1 rad while the chain says the sole is flat: the sole rolls
    # on its edge, the CoM 0.2 m up swings 0.2 sin(0.1) sideways
    imu = _rot_x(0.1)
    w = math.cos(0.05)
    quaternion = [math.sin(0.05), 0.0, 0.0, w]
    assert np.allclose(rotation_between(np.array([0, 0, 1.0]), imu.T[:, 2]) @ np.array([0, 0, 1.0]), imu.T[:, 2])
    moved = measured_com(flat, sole, quaternion)
    assert moved[1] == pytest.approx(-0.2 * math.sin(0.1), abs=1e-9)
    assert moved[2] == pytest.approx(0.2 * math.cos(0.1), abs=1e-9)


def test_the_compiled_measured_com_equals_numpys_to_the_bit(model, kin):
    """measured_com through its kernel (where numpy runs on OpenBLAS, as here) gives its numpy's
    CoM to the bit, on the support tasks of joints near the walking poses and random IMU tilts
    and sole poses; other operand layouts go through numpy."""
    from op3_manager.modules import state_estimation
    from op3_manager.modules.measured_com_kernel import CompiledMeasuredCom
    from op3_manager.robot.kinematics_kernel import same_bits
    measured_com(kin.support_com(model.init_pose(), 'left'), np.eye(4), (0.0, 0.0, 0.0, 1.0))
    kernel = state_estimation.compiled_measured_com()
    if kin.compiled is not None:      # the same BLAS that the kinematics' kernels match
        assert kernel is not None
    rng = np.random.default_rng(31)
    for k in range(200):
        q = model.init_pose() + rng.normal(0.0, 0.05, len(model.joint_names))
        support = kin.support_com(q, 'left' if k % 2 else 'right')
        pose = np.eye(4)
        pose[:3, :3], pose[:3, 3] = _rot_x(rng.normal(0.0, 0.5)), rng.normal(0.0, 1.0, 3)
        axis = rng.normal(0.0, 1.0, 3)
        half = rng.normal(0.0, 0.05)
        imu = None if k % 5 == 0 else tuple(np.append(math.sin(half) * axis / np.linalg.norm(axis), math.cos(half)))
        assert CompiledMeasuredCom.handles(support[0], support[1], pose)
        assert same_bits(measured_com(support, pose, imu), state_estimation.numpy_measured_com(support, pose, imu))
    assert not CompiledMeasuredCom.handles(support[0], support[1], np.asfortranarray(pose))
