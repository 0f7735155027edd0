"""The ankle ZMP control on synthetic data: the ZMP estimated from the IMU and the measured CoM,
the error's low-pass, the gain along the support sole's axes and the cap, and the ankle goal
offsets that realize a centre-of-pressure shift; on the physics, a walk's ZMP follows the MPC's
closer with it."""
import math

import numpy as np

from op3_manager.evaluation.zmp_tracking import walk_zmp_tracking
from op3_manager.modules.ankle_zmp_control import AnkleZmpControl, AnkleZmpControlParams, estimated_zmp
from op3_manager.robot.geometry import yaw_matrix

DT = 0.008
G = 9.81
H = 0.231
STIFFNESS = 37.74


def _control(gain=(1.5, 0.3), time_constant=0.0, max_shift=(0.03, 0.02)):
    return AnkleZmpControl(AnkleZmpControlParams(True, gain, time_constant, max_shift, True), DT, STIFFNESS)


def _tilt(deg_about_x, deg_about_y):
    a, b = math.radians(deg_about_x), math.radians(deg_about_y)
    rx = np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])
    ry = np.array([[math.cos(b), 0, math.sin(b)], [0, 1, 0], [-math.sin(b), 0, math.cos(b)]])
    return rx @ ry


def test_at_rest_the_estimate_is_under_the_com_whatever_the_imu_orientation():
    com = np.array([0.012, -0.034, 0.23])
    for orientation in (np.eye(3), _tilt(5.0, -3.0), yaw_matrix(0.7) @ _tilt(-8.0, 2.0)):
        at_rest = orientation.T @ np.array([0.0, 0.0, G])    # the accelerometer feels +g up, in its own axes
        assert np.allclose(estimated_zmp(com, at_rest, orientation, H, G), com[:2], atol=1e-12)


def test_an_acceleration_moves_the_estimate_against_it_by_h_over_g():
    com = np.array([0.01, 0.02, 0.23])
    orientation = yaw_matrix(0.3) @ _tilt(4.0, 6.0)
    acceleration = np.array([1.2, -0.5, 0.0])
    felt = orientation.T @ (acceleration + np.array([0.0, 0.0, G]))
    assert np.allclose(estimated_zmp(com, felt, orientation, H, G), com[:2] - H / G * acceleration[:2], atol=1e-12)


def test_the_shift_is_against_the_error_by_the_gain_of_each_sole_axis_and_capped():
    control = _control()
    assert np.allclose(control.update([0.01, 0.02], [0.0, 0.0], 0.0), [-0.015, -0.006])
    assert np.allclose(control.update([0.05, -0.2], [0.0, 0.0], 0.0), [-0.03, 0.02])     # capped on each axis
    turned = _control()
    # the sole faces +y: its forward axis is odom's y (gain 1.5), its sideways odom's -x (gain 0.3)
    assert np.allclose(turned.update([0.01, 0.01], [0.0, 0.0], math.pi / 2), [-0.003, -0.015])


def test_the_error_is_low_passed_from_its_first_value():
    control = _control(time_constant=0.08)
    control.update([0.01, 0.0], [0.0, 0.0], 0.0)
    assert np.allclose(control.error, [0.01, 0.0])
    control.update([0.02, 0.0], [0.0, 0.0], 0.0)
    assert np.allclose(control.error, [0.01 + 0.1 * 0.01, 0.0])    # dt / time constant = 0.1


def test_the_offsets_turn_each_ankle_by_the_torque_that_moves_the_pressure_so_far():
    """An ankle joint of axis u turned by dq pushes its sole with k dq about u; the ground answers
    at the centre of pressure moved by s with s x z = -(k dq / F) u."""
    control = _control()
    weight = 30.0
    axes = {'pitch': np.array([0.0, 1.0, 0.0]), 'roll': np.array([1.0, 0.0, 0.0])}
    for shift, body in (([0.01, 0.0], np.eye(3)), ([0.0, -0.008], np.eye(3)), ([0.006, 0.004], yaw_matrix(0.4))):
        shift = np.array(shift)
        offsets = control.joint_offsets(shift, body, axes, weight)
        ground_torque = -sum(STIFFNESS * offsets[name] * (body @ axes[name]) for name in axes)   # on the sole, odom
        moved = np.cross(np.array([0.0, 0.0, weight]), ground_torque) / weight ** 2        # r = (F x tau) / |F|^2
        assert np.allclose(moved[:2], shift, atol=1e-12), (moved, shift)
    # the toes pressed for a shift forward: the pitch joint turns about +y (x toward -z)
    assert control.joint_offsets(np.array([0.01, 0.0]), np.eye(3), axes, weight)['pitch'] > 0.0


def test_on_the_physics_the_walk_follows_the_mpcs_zmp_closer():
    """The straight walk (the demonstration's), the contact ZMP against the MPC's first ZMP
    (2026-12-22, the walk at D 2000: mean 1.57 cm without, 1.30 cm with the configured law; at D 3000
    1.74 and 1.49)."""
    without = walk_zmp_tracking({'walking.yaml': {'walking': {'ankle_zmp_control': {'enabled': False}}}})
    with_it = walk_zmp_tracking({'walking.yaml': {'walking': {'ankle_zmp_control': {'enabled': True}}}})
    assert with_it.max_tilt_deg < 6.0 and without.max_tilt_deg < 6.0
    assert with_it.mean < without.mean - 0.0015, (with_it.mean, without.mean)
    assert with_it.estimate_smoothed_mean < 0.01, with_it.estimate_smoothed_mean
