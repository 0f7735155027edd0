"""The ground-truth judge on synthetic snapshots (the rostests feed it the physics)."""
import numpy as np
import pytest

from op3_manager import config as cfg
from op3_manager.evaluation.balance import BalanceJudge
from op3_manager.hardware.ground_truth import FootTruth, GroundTruth

SOLE = (0.127, 0.080)


def pose(x, y, tilt=0.0, z=0.0):
    m = np.eye(4)
    m[0, 3], m[1, 3], m[2, 3] = x, y, z
    c, s = np.cos(tilt), np.sin(tilt)
    m[:3, :3] = [[c, 0, s], [0, 1, 0], [-s, 0, c]]
    return m


def snapshot(left, right, f_left, f_right, zmp, torso_z=0.23, tilt=0.0, others=()):
    torso = pose(0.0, 0.0, tilt)
    torso[2, 3] = torso_z
    feet = {side: FootTruth(np.array([0.0, 0.0, force]), force, None, force)
            for side, force in (('left', f_left), ('right', f_right))}
    return GroundTruth(0.0, torso, (np.zeros(3), np.zeros(3)), {'left': left, 'right': right}, feet,
                       None if zmp is None else np.array(zmp), None, list(others), f_left + f_right, np.zeros(3))


@pytest.fixture
def judge():
    return BalanceJudge(SOLE, cfg.load_yaml('evaluation.yaml')['evaluation'])


def test_a_clean_step_is_judged_good(judge):
    l0, r0 = pose(0.0, 0.05), pose(0.0, -0.05)
    judge.record(0.0, snapshot(l0, r0, 15, 15, [0.0, 0.0]), 'walk')
    judge.record(0.1, snapshot(pose(0.03, 0.05, z=0.03), r0, 0, 30, [0.0, -0.05]), 'walk')   # left swings
    judge.record(0.2, snapshot(pose(0.06, 0.05), r0, 20, 10, [0.03, 0.0]), 'walk')   # lands
    judge.record(0.3, snapshot(pose(0.06, 0.05), r0, 20, 10, [0.03, 0.0]), 'walk')
    out = judge.summary([('left', 0.06, 0.05)], 0.03)
    assert out['steps_taken'] == 1
    assert out['max_landing_error_m'] == pytest.approx(0.0, abs=1e-12)
    assert out['zmp_inside_ratio'] == 1.0
    assert out['distance_walked_m'] == pytest.approx(0.03)
    assert out['verdicts'] == {'no_fall': True, 'zmp_inside': True, 'landings': True, 'distance': True}


def test_a_zmp_outside_and_a_fall_are_caught(judge):
    l0, r0 = pose(0.0, 0.05), pose(0.0, -0.05)
    judge.record(0.0, snapshot(l0, r0, 0, 30, [0.0, 0.05]), 'walk')  # ZMP under the lifted foot
    judge.record(0.1, snapshot(l0, r0, 15, 15, [0.2, 0.0], tilt=0.5, others=['head_tilt_link']), 'walk')
    out = judge.summary([], None)
    assert out['zmp_inside_ratio'] == 0.0
    assert out['zmp_worst_excursion_m'] > 0.1
    assert out['fell'] and out['non_sole_ground_contacts'] == ['head_tilt_link']
    assert not out['verdicts']['no_fall'] and not out['verdicts']['zmp_inside']


def test_a_contact_flicker_is_not_a_landing(judge):
    """A sole that loses contact while lightly loaded in double support, without rising off the
    ground, has not stepped: it is counted apart and the next real landing still meets its own
    footstep."""
    l0, r0 = pose(0.0, 0.05), pose(0.0, -0.05)
    judge.record(0.000, snapshot(l0, r0, 15, 15, [0.0, 0.0]), 'walk')
    judge.record(0.008, snapshot(l0, r0, 0.5, 30, [0.0, -0.05]), 'walk')   # flicker: one cycle off
    judge.record(0.016, snapshot(l0, r0, 8, 22, [0.0, -0.03]), 'walk')
    judge.record(0.100, snapshot(pose(0.03, 0.05, z=0.03), r0, 0, 30, [0.0, -0.05]), 'walk')   # left swings
    judge.record(0.300, snapshot(pose(0.06, 0.05), r0, 20, 10, [0.03, 0.0]), 'walk')   # lands
    judge.record(0.400, snapshot(pose(0.06, 0.05), r0, 20, 10, [0.03, 0.0]), 'walk')
    out = judge.summary([('left', 0.06, 0.05)], 0.03)
    assert out['contact_flickers'] == 1
    assert out['extra_touchdowns'] == 0
    assert out['steps_taken'] == 1
    assert out['max_landing_error_m'] == pytest.approx(0.0, abs=1e-12)


def test_a_sample_without_contact_is_outside_but_leaves_the_worst_excursion_measurable(judge):
    l0, r0 = pose(0.0, 0.05), pose(0.0, -0.05)
    judge.record(0.0, snapshot(l0, r0, 0, 0, None), 'wait')             # before the first physics step
    judge.record(0.1, snapshot(l0, r0, 15, 15, [0.0, 0.0]), 'walk')
    judge.record(0.2, snapshot(l0, r0, 15, 15, [0.0, 0.10]), 'walk')    # 1 cm beyond the left sole's edge
    out = judge.summary([], None)
    assert out['samples_without_zmp'] == 1
    assert out['zmp_inside_ratio'] == pytest.approx(1 / 3)
    assert out['zmp_worst_excursion_m'] == pytest.approx(0.01, abs=1e-9)
