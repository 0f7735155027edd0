"""The torso levelling's law on synthetic sole normals (dead zone, gain, cap, the axis that levels
the normal), and on the physics a lower tilt under a sideways push while walking."""
import math

import numpy as np

from op3_manager.evaluation.push_recovery import PushCase, run_trial
from op3_manager.modules.torso_levelling import TorsoLevelling, TorsoLevellingParams, axis_angle_matrix

# walking in place, pushed toward the swing foot early in a left support (the roll of the push)
TOWARD_THE_SWING_FOOT = PushCase('in place, right at 30 % of a left support', 'walk_in_place', 'right', 'left', 0.3)


def _levelling(gain=0.5, dead_zone_deg=1.0, cap_deg=1.0):
    return TorsoLevelling(TorsoLevellingParams(True, gain, dead_zone_deg, cap_deg))


def _tilted(deg, about):
    """The vertical turned by ``deg`` about the horizontal unit ``about``."""
    return axis_angle_matrix(np.asarray(about, dtype=float), math.radians(deg)) @ np.array([0.0, 0.0, 1.0])


def _angle_deg(a, b):
    return math.degrees(math.acos(min(1.0, float(np.dot(a, b)))))


def test_within_the_dead_zone_nothing_turns():
    assert np.array_equal(_levelling().correction(_tilted(0.99, [1.0, 0.0, 0.0])), np.eye(3))
    assert np.array_equal(_levelling().correction([0.0, 0.0, 1.0]), np.eye(3))


def test_beyond_it_the_gain_of_the_excess_turns_the_normal_toward_the_vertical():
    up = np.array([0.0, 0.0, 1.0])
    for about in ([1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [math.sqrt(0.5), math.sqrt(0.5), 0.0]):
        normal = _tilted(2.5, about)
        turn = _levelling(gain=0.5, cap_deg=10.0).correction(normal)
        assert np.allclose(turn @ turn.T, np.eye(3))
        assert abs(_angle_deg(turn @ normal, up) - (2.5 - 0.5 * 1.5)) < 1e-9   # 0.75 deg of the 1.5 beyond
        axis_turned = np.cross(normal, turn @ normal)
        assert np.dot(axis_turned, np.cross(normal, up)) > 0.0                 # toward the vertical, not away


def test_the_turn_is_capped():
    normal = _tilted(12.0, [0.0, 1.0, 0.0])
    turn = _levelling(gain=0.5, cap_deg=1.0).correction(normal)
    assert abs(_angle_deg(turn @ normal, [0.0, 0.0, 1.0]) - 11.0) < 1e-9


def test_on_the_physics_it_lowers_the_tilt_of_a_sideways_push():
    """Walking in place, 1.0 N s to the right at 30 % of a left support (the ground truth's tilt;
    2026-12-19: 6.28 deg without, 5.58 with the configured law)."""
    without = run_trial(TOWARD_THE_SWING_FOOT, 1.0,
                        walking_overrides={'walking': {'torso_levelling': {'enabled': False}}})
    with_it = run_trial(TOWARD_THE_SWING_FOOT, 1.0)
    assert without.survived and with_it.survived, (without.reason, with_it.reason)
    assert with_it.max_tilt_deg < without.max_tilt_deg - 0.4, (with_it.max_tilt_deg, without.max_tilt_deg)
