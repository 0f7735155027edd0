"""The disturbance observer and the step adaptation's law on synthetic data, and a push on the
physics (in-process PyBullet, judged on the ground truth) that only the adaptation survives."""
import math

import numpy as np
import pytest

from op3_manager.evaluation.push_recovery import PushCase, run_trial
from op3_manager.modules.disturbance_observer import DisturbanceObserver
from op3_manager.modules.footsteps import Footstep
from op3_manager.modules.step_adaptation import LatePushGate, StepAdaptationParams, landing_offset

OMEGA, DT, LAG = math.sqrt(9.81 / 0.231), 0.008, 6


def _observer(bias_time_constant=0.0):
    return DisturbanceObserver(OMEGA, DT, LAG, 1.0, bias_time_constant)


def _command(k):
    """A CoM command swaying 2 cm at 1.5 Hz in y, advancing 0.1 m/s in x."""
    w = 2 * math.pi * 1.5
    return np.array([0.1 * k * DT, 0.02 * math.sin(w * k * DT)]), np.array([0.1, 0.02 * w * math.cos(w * k * DT)])


def test_a_robot_that_follows_its_command_late_by_the_lag_shows_no_disturbance():
    obs = _observer()
    worst = 0.0
    for k in range(300):
        measured = _command(k - LAG)[0]      # the command of lag_cycles ago
        d = obs.update(measured, *_command(k))
        if k > LAG + 2:
            worst = max(worst, float(np.max(np.abs(d.position))))
    assert worst < 1e-12


def test_a_push_shows_at_once_in_position_and_dcm_and_a_steady_offset_goes_into_the_bias():
    obs = _observer(bias_time_constant=1.0)
    pushed = None
    for k in range(400):
        shift = np.array([0.0, 0.01]) if k >= 200 else np.zeros(2)
        d = obs.update(_command(k - LAG)[0] + shift, *_command(k))
        if k == 200:
            pushed = d
    assert pushed.position[1] == pytest.approx(0.01, abs=1e-4)   # the bias has had one cycle: 0.8 % of it
    assert pushed.dcm[1] > pushed.position[1] + 0.01             # the jump's velocity: the DCM runs ahead
    assert abs(d.position[1]) < 0.01 * math.exp(-200 * DT / 1.0) + 1e-4   # 1.6 s later: the bias holds most


def test_a_new_root_sole_does_not_show_as_a_disturbance():
    """The same robot measured through a chain that jumps at cycle 30 (rebased) and through one
    that does not: the same disturbance."""
    jumped, steady = _observer(), _observer()
    for k in range(50):
        jump = np.array([0.005, -0.003]) if k >= 30 else np.zeros(2)
        if k == 30:
            jumped.rebase(jump)
        measured = _command(k - LAG)[0]
        d = jumped.update(measured + jump, *_command(k))
        expected = steady.update(measured, *_command(k))
    assert np.max(np.abs(d.position - expected.position)) < 1e-12
    assert np.max(np.abs(d.velocity - expected.velocity)) < 1e-9


PARAMS = StepAdaptationParams(True, (0.02, 0.008), 2.0, 0.7, 0.0, 0.0, 0.04, 0.05, 1, 0.01, 0.5, 0.008, 0.005, 3,
                              0.7, 0.45, 3)
SUPPORT = Footstep('left', 0.30, 0.0475)
LANDING = Footstep('right', 0.36, -0.0475)


def test_inside_the_dead_zone_the_landing_stays_as_planned():
    for e in ([0.019, 0.0], [0.0, 0.0079], [-0.019, -0.0079]):
        assert np.all(landing_offset(e, SUPPORT, LANDING, np.zeros(2), PARAMS, 0.085) == 0.0)


def test_a_push_toward_the_swing_foot_moves_the_landing_outward_by_the_gain_up_to_the_limit():
    offset = landing_offset([0.0, -0.018], SUPPORT, LANDING, np.zeros(2), PARAMS, 0.085)
    assert offset == pytest.approx([0.0, -0.02])
    offset = landing_offset([0.0, -0.1], SUPPORT, LANDING, np.zeros(2), PARAMS, 0.085)
    assert offset == pytest.approx([0.0, -0.04])                 # max_outward


def test_a_push_toward_the_support_foot_moves_it_inward_no_closer_than_the_minimum_spacing():
    offset = landing_offset([0.0, 0.05], SUPPORT, LANDING, np.zeros(2), PARAMS, 0.085)
    assert offset == pytest.approx([0.0, 0.095 - 0.085])


def test_the_landing_never_moves_back_toward_the_plan_within_a_step():
    first = landing_offset([0.0, -0.02], SUPPORT, LANDING, np.zeros(2), PARAMS, 0.085)
    later = landing_offset([0.0, -0.01], SUPPORT, LANDING, first, PARAMS, 0.085)
    assert later == pytest.approx(first)
    further = landing_offset([0.0, -0.025], SUPPORT, LANDING, first, PARAMS, 0.085)
    assert further[1] < first[1]


def test_forward_limits_and_a_turned_support_foot():
    params = StepAdaptationParams(True, (0.02, 0.008), 2.0, 0.7, 0.03, 0.01, 0.04, 0.05, 1, 0.01, 0.5, 0.008, 0.005, 3,
                                  0.7, 0.45, 3)
    yaw = math.pi / 2                                            # the support foot faces +y of odom
    support = Footstep('left', 0.0, 0.0, yaw)
    landing = Footstep('right', 0.0475 * 2, 0.06, yaw)           # to its right (+x of odom), ahead
    offset = landing_offset([0.0, 0.1], support, landing, np.zeros(2), params, 0.085)   # odom +y: forward
    assert offset == pytest.approx([0.0, 0.03])
    offset = landing_offset([0.1, 0.0], support, landing, np.zeros(2), params, 0.085)   # odom +x: outward
    assert offset == pytest.approx([0.04, 0.0])
    offset = landing_offset([0.0, -0.1], support, landing, np.zeros(2), params, 0.085)  # backward
    assert offset == pytest.approx([0.0, -0.01])


ADAPTATION_OFF = {'walking': {'step_adaptation': {'enabled': False}}}
IN_PLACE_RIGHT = PushCase('walking in place, pushed right at 30 % of a left support', 'walk_in_place', 'right',
                          'left', 0.3)


def test_a_push_toward_the_swing_foot_is_survived_by_stepping_out_and_not_without():
    """2.0 N s: 1.29x the 1.55 N s survived without the adaptation (bisected, 2026-12-15)."""
    closed = run_trial(IN_PLACE_RIGHT, 2.0)
    assert closed.survived, closed.reason
    assert closed.details['adapted'], 'no landing was moved'
    moved = max(abs(offset[1]) for offset in closed.details['adapted'].values())
    assert moved > 0.01
    without = run_trial(IN_PLACE_RIGHT, 2.0, walking_overrides=ADAPTATION_OFF)
    assert not without.survived
    assert not without.details['adapted']


WALKING_TOWARD_THE_SWING_FOOT = (
    PushCase('walking forward, pushed right at 30 % of a left support', 'walk_forward', 'right', 'left', 0.3),
    PushCase('walking forward, pushed left at 30 % of a right support', 'walk_forward', 'left', 'right', 0.3))


@pytest.mark.parametrize('case', WALKING_TOWARD_THE_SWING_FOOT, ids=('left_support', 'right_support'))
def test_a_one_newton_second_push_toward_the_swing_foot_tilts_the_torso_under_six_degrees(case):
    """The balance issue's 1.0 N s sideways target while walking, in its two worst cases of the 24
    (2026-12-22: 5.75 and 5.79 deg; 6.66 and 6.36 while the early touch-down went unseen, the swing
    sole measured 6.8 mm below its plan where 8 mm were asked): the swing sole that the roll puts
    down early is held there, and the walk ends at its goal."""
    result = run_trial(case, 1.0)
    assert result.survived, result.reason
    assert result.max_tilt_deg < 6.0, result.max_tilt_deg
    assert result.details['adapted'] and result.details['early_touchdowns'], result.details
    assert result.goal_error_m < 0.03


def test_the_late_push_gate_opens_for_a_fast_growing_sideways_dcm_only():
    """A push late in a swing grows the sideways DCM at about 0.7 m/s, a moderate one seen late at 0.3."""
    dt = 0.008
    for speed, arriving in ((0.7, True), (0.3, False), (-0.7, True)):   # either way: its size grows
        gate = LatePushGate(0.45, 3, dt)
        for k in range(3):
            gate.observe([0.0, speed * k * dt], 0.0)
            assert not gate.arriving()                   # not before the window is full
        gate.observe([0.0, speed * 3 * dt], 0.0)
        assert gate.arriving() is arriving, speed
    gate = LatePushGate(0.45, 3, dt)                     # the support sole's y axis: odom -x at +90 deg
    for k in range(4):
        gate.observe([-0.7 * k * dt, 0.0], math.pi / 2)
    assert gate.arriving()
    gate = LatePushGate(0.45, 3, dt)                     # growing forward only: not a sideways push
    for k in range(4):
        gate.observe([0.7 * k * dt, 0.0], 0.0)
    assert not gate.arriving()


LATE_TOWARD_THE_SWING_FOOT = PushCase('walking forward, pushed right at 80 % of a left support', 'walk_forward',
                                      'right', 'left', 0.8)


def test_a_push_late_in_a_swing_is_survived_by_moving_the_landing_while_the_foot_comes_down():
    """2.0 N s at 80 % of a left support, toward the swing foot (the open loop survives 1.70): with
    the landing free to move until 95 % of the support it lands further out and the walk reaches
    its goal; with the landing settled at 70 %, as before (2026-12-22), the robot falls over it."""
    closed = run_trial(LATE_TOWARD_THE_SWING_FOOT, 2.0)
    assert closed.survived, closed.reason
    assert closed.goal_error_m < 0.03
    moved = closed.details['adapted'].get((1, 4))
    assert moved is not None and moved[1] < -0.01, closed.details
    settled = run_trial(LATE_TOWARD_THE_SWING_FOOT, 2.0,
                        walking_overrides={'walking': {'step_adaptation': {'until': 0.7}}})
    assert not settled.survived


MODERATE_AT_55 = PushCase('walking forward, pushed right at 55 % of a left support', 'walk_forward', 'right', 'left',
                          0.55)


def test_a_moderate_push_seen_late_is_caught_by_the_landing_as_planned():
    """1.0 N s at 55 % of a support: its sideways DCM leaves the dead zone only after 70 % of the
    support and grows slowly. The gate keeps the landing as planned (the torso tilts about 3 deg);
    with the gate always open the landing moves 4 cm late and the torso tilts over 6 deg."""
    gated = run_trial(MODERATE_AT_55, 1.0)
    assert gated.survived, gated.reason
    assert not gated.details['adapted'], gated.details
    assert gated.max_tilt_deg < 4.0, gated.max_tilt_deg
    open_gate = run_trial(MODERATE_AT_55, 1.0,
                          walking_overrides={'walking': {'step_adaptation': {'late_rate': -1.0}}})
    assert open_gate.details['adapted'], open_gate.details
    assert open_gate.max_tilt_deg > 6.0, open_gate.max_tilt_deg


def test_a_landing_a_push_moved_early_settles_as_before():
    """2.0 N s at 55 % of a left support, toward the swing foot: the push moves the landing before
    70 % of the support, and it settles there (about 1.8 cm out) and the walk reaches its goal.
    Moved on until 95 % (to its 6 cm), the robot fell backward at the next step (2026-12-22)."""
    result = run_trial(MODERATE_AT_55, 2.0)
    assert result.survived, result.reason
    moved = result.details['adapted'][(1, 4)]
    assert -0.03 < moved[1] < -0.01, result.details
    assert result.goal_error_m < 0.03
