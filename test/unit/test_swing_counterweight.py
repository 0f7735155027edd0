"""The swing counterweight's law on synthetic DCMs (outward of the support sole, dead zone, gain,
cap, the ratchet and its release, double support), the standing counterweight's on synthetic
torso rolls, the abduction's sign on the OP3's model, and on the physics: a push toward the
support foot while walking, and a sideways push while standing, survived with them and not
without; a push toward the swing foot leaving the swing leg alone."""
import math

import numpy as np

from op3_manager.evaluation.push_recovery import PushCase, run_trial
from op3_manager.modules.swing_counterweight import (ArmCounterweightParams, StandingCounterweight,
                                                     StandingCounterweightParams, arm_counterweight_angle,
                                                     SwingCounterweight, SwingCounterweightParams, abduction_offset,
                                                     hip_roll_links, outward_dcm)
from op3_manager.modules.torso_levelling import axis_angle_matrix

DT = 0.008
RELEASE = 0.15
TOWARD_THE_SUPPORT_FOOT = PushCase('in place, left at 30 % of a left support', 'walk_in_place', 'left', 'left', 0.3)
TOWARD_THE_SWING_FOOT = PushCase('in place, right at 30 % of a left support', 'walk_in_place', 'right', 'left', 0.3)
STANDING_LEFT = PushCase('standing, pushed left', 'stand', 'left')
STANDING_FORWARD = PushCase('standing, pushed forward', 'stand', 'forward')


def _counterweight(dead_zone=0.012, gain=20.0, max_angle=0.5, release_time=RELEASE):
    return SwingCounterweight(SwingCounterweightParams(True, dead_zone, gain, max_angle, release_time), DT)


def test_outward_is_the_support_soles_own_side():
    assert outward_dcm([0.0, 0.02], 'left', 0.0) == 0.02
    assert outward_dcm([0.0, 0.02], 'right', 0.0) == -0.02
    # a sole turned 90 deg: its +y is odom's -x
    assert abs(outward_dcm([-0.03, 0.0], 'left', math.pi / 2) - 0.03) < 1e-12
    assert abs(outward_dcm([-0.03, 0.0], 'right', math.pi / 2) + 0.03) < 1e-12


def test_within_the_dead_zone_or_inward_nothing_moves():
    cw = _counterweight()
    for dcm in ([0.0, 0.0119], [0.05, 0.0], [0.0, -0.05]):
        assert cw.update(dcm, 'left', 0.0, True) == (None, 0.0)


def test_beyond_it_the_swing_leg_turns_by_the_gain_of_the_excess_capped():
    cw = _counterweight()
    leg, angle = cw.update([0.0, 0.022], 'left', 0.0, True)
    assert leg == 'right' and abs(angle - 20.0 * 0.010) < 1e-12
    leg, angle = _counterweight().update([0.0, -0.1], 'right', 0.0, True)
    assert leg == 'left' and angle == 0.5


def test_it_holds_while_the_push_grows_and_releases_with_its_time_constant():
    cw = _counterweight()
    cw.update([0.0, 0.032], 'left', 0.0, True)                  # 0.4 rad
    leg, angle = cw.update([0.0, 0.022], 'left', 0.0, True)     # asks 0.2: the 0.4 decays instead
    assert leg == 'right' and abs(angle - 0.4 * math.exp(-DT / RELEASE)) < 1e-12
    for _ in range(12):                                         # double support: nothing new is asked
        leg, angle = cw.update([0.0, 0.05], 'left', 0.0, False)
    assert leg == 'right' and abs(angle - 0.4 * math.exp(-13 * DT / RELEASE)) < 1e-12
    for _ in range(200):
        leg, angle = cw.update([0.0, 0.0], 'left', 0.0, False)
    assert (leg, angle) == (None, 0.0)


def _standing(dead_zone_deg=1.5, gain=40.0, max_angle=0.7, release_time=RELEASE):
    return StandingCounterweight(StandingCounterweightParams(True, dead_zone_deg, gain, max_angle, release_time), DT)


def _rolled(deg):
    """The torso rolled by ``deg`` about its forward axis: positive takes its top toward +y (left)."""
    return axis_angle_matrix(np.array([-1.0, 0.0, 0.0]), math.radians(deg))


def test_standing_the_high_sides_leg_turns_against_the_roll_beyond_the_dead_zone():
    assert _standing().update(_rolled(1.4)) == (None, 0.0)
    leg, angle = _standing().update(_rolled(2.5))              # rolled left: the right leg is the high one
    assert leg == 'right' and abs(angle - 40.0 * math.radians(1.0)) < 1e-9
    leg, angle = _standing().update(_rolled(-10.0))
    assert leg == 'left' and angle == 0.7
    standing = _standing()
    standing.update(_rolled(2.5))
    leg, angle = standing.update(_rolled(0.0))                 # back upright: released
    assert leg == 'right' and abs(angle - 40.0 * math.radians(1.0) * math.exp(-DT / RELEASE)) < 1e-9


def test_standing_the_arms_turn_with_the_pitch_beyond_the_dead_zone():
    params = ArmCounterweightParams(True, 1.5, 20.0, 1.5)

    def pitched(deg):    # + : the torso's top forward
        return axis_angle_matrix(np.array([0.0, 1.0, 0.0]), math.radians(deg))
    assert arm_counterweight_angle(pitched(1.4), params) == 0.0
    assert abs(arm_counterweight_angle(pitched(4.5), params) - 20.0 * math.radians(3.0)) < 1e-9
    assert abs(arm_counterweight_angle(pitched(-4.5), params) + 20.0 * math.radians(3.0)) < 1e-9
    assert arm_counterweight_angle(pitched(30.0), params) == 1.5
    assert arm_counterweight_angle(_rolled(10.0), params) == 0.0             # a roll is not a pitch


def test_the_abduction_moves_the_sole_away_from_the_other(model, kin):
    """On the OP3's model at its zero pose and in a squat: the hip roll offset moves the sole away
    from the other sole, for either leg."""
    links = hip_roll_links(kin, model.legs)
    for q in (np.zeros(len(model.joint_names)), model.init_pose()):
        frames = kin.frames(q)
        for leg, other in (('left', 'right'), ('right', 'left')):
            name, link = links[leg]
            offset = abduction_offset(kin, q, leg, link, 0.1)
            assert abs(abs(offset) - 0.1) < 1e-12
            turned = np.array(q, dtype=float)
            turned[model.joint_names.index(name)] += offset
            moved = kin.frames(turned)[kin.sole_index[leg], :3, 3] - frames[kin.sole_index[leg], :3, 3]
            away = frames[kin.sole_index[other], :3, 1] * (1.0 if leg == 'left' else -1.0)
            assert float(moved @ away) > 0.01, (leg, offset, moved)


def test_on_the_physics_a_push_toward_the_support_foot_is_survived_with_it():
    """Walking in place, 1.6 N s to the left at 30 % of a left support (the ground truth; 2026-12-22:
    with it survived at 17.4 deg, the swing leg abducted 0.5 rad; without, the robot falls over its
    left side, an elbow on the ground)."""
    with_it = run_trial(TOWARD_THE_SUPPORT_FOOT, 1.6)
    without = run_trial(TOWARD_THE_SUPPORT_FOOT, 1.6,
                        walking_overrides={'walking': {'swing_counterweight': {'enabled': False}}})
    assert with_it.survived, (with_it.reason, with_it.max_tilt_deg)
    assert with_it.details['counterweight'] > 0.2, with_it.details
    assert not without.survived, (without.max_tilt_deg, without.details)
    assert without.details['counterweight'] == 0.0


def test_on_the_physics_a_sideways_push_while_standing_is_survived_with_it():
    """Standing, 2.4 N s to the left (the open loop survives 2.20; the ground truth; 2026-12-22: with
    it survived at 16.5 deg; without, the robot falls over its left side)."""
    with_it = run_trial(STANDING_LEFT, 2.4)
    without = run_trial(STANDING_LEFT, 2.4, walking_overrides={'posture': {'counterweight': {'enabled': False}}})
    assert with_it.survived, (with_it.reason, with_it.max_tilt_deg)
    assert not without.survived, without.max_tilt_deg


def test_on_the_physics_a_push_forward_while_standing_is_survived_with_the_arms():
    """Standing, 1.65 N s forward (the open loop survives 1.50; 2026-12-22: with the arm
    counterweight survived at 16.0 deg; without, the robot falls forward onto its knees)."""
    with_it = run_trial(STANDING_FORWARD, 1.65)
    without = run_trial(STANDING_FORWARD, 1.65,
                        walking_overrides={'posture': {'arm_counterweight': {'enabled': False}}})
    assert with_it.survived, (with_it.reason, with_it.max_tilt_deg)
    assert not without.survived, without.max_tilt_deg


def test_on_the_physics_a_push_toward_the_swing_foot_leaves_the_swing_leg_alone():
    """Walking in place, 1.0 N s to the right at 30 % of a left support: the DCM goes inward of the
    support sole, the landing catches it; the counterweight never turns."""
    result = run_trial(TOWARD_THE_SWING_FOOT, 1.0)
    assert result.survived, result.reason
    assert result.details['counterweight'] == 0.0, result.details
