"""IS-MPC, footstep plans, swing trajectories and polynomials (pure maths, no ROS, no physics)."""
import math

import numpy as np
import piqp
import pytest

from op3_manager import config as cfg
from op3_manager.modules.footsteps import (Footstep, discounted_tails, sampled_zmp_boxes_and_centres,
                                          sampled_zmp_reference, straight_plan)
from op3_manager.modules.lip_mpc import LipModel, LipMpc, anticipative_tail, horizon_blocks
from op3_manager.modules.swing import swing_height_profile, swing_pose
from op3_manager.modules.trajectory import cubic_blend, minimum_jerk
from op3_manager.modules.walking_params import WalkingParams

WALK = cfg.load_yaml('walking.yaml')['walking']
DELTA = 0.008


@pytest.fixture(scope='module')
def plan():
    return straight_plan(Footstep('left', 0.0, 0.0475), Footstep('right', 0.0, -0.0475),
                         WalkingParams.from_config(WALK))


@pytest.fixture(scope='module')
def lip():
    return LipModel(WALK['lip_height'], WALK['gravity'], DELTA)


def test_lip_step_is_the_exact_solution(lip):
    x0, v0, z = 0.01, 0.05, 0.02
    eta = lip.eta
    t = DELTA
    exact_x = z + (x0 - z) * math.cosh(eta * t) + v0 / eta * math.sinh(eta * t)
    exact_v = (x0 - z) * eta * math.sinh(eta * t) + v0 * math.cosh(eta * t)
    assert np.allclose(lip.step(np.array([x0, v0]), z), [exact_x, exact_v], atol=1e-15)
    assert eta == pytest.approx(6.517, abs=1e-3)


def test_plan_of_the_seed(plan):
    assert len(plan.steps) == 10
    assert [s.side for s in plan.steps[:2]] == ['left', 'right']
    stride = WALK['v_x'] * (WALK['t_ss'] + WALK['t_ds'])
    assert stride == pytest.approx(0.06)
    assert plan.final_left.x == pytest.approx(0.36) and plan.final_right.x == pytest.approx(0.36)
    assert plan.steps[0].x == 0.0 and plan.steps[3].x == pytest.approx(0.06)
    assert plan.duration == pytest.approx(0.64 + 10 * 0.40 + 9 * 0.24 + 0.64)
    ss = [p for p in plan.phases if p.kind == 'ss']
    assert len(ss) == 10 and all(p.duration == pytest.approx(0.40) for p in ss)
    # the ZMP reference: on the support foot in single support, between the feet in double support
    first = ss[0]
    assert np.allclose(plan.zmp_reference(first.start + 0.2), first.support.position)
    assert np.allclose(plan.zmp_reference(0.0), [0.0, 0.0])
    assert np.allclose(plan.zmp_reference(plan.duration + 1.0), [0.36, 0.0])


def walk_problems(plan, lip):
    """Every cycle's (z_ref, half sizes, tails) of a walk along the plan, both axes."""
    n = WALK['horizon']
    samples, half = sampled_zmp_boxes_and_centres(plan, DELTA, n + 1, np.asarray(WALK['zmp_box']))
    tails = discounted_tails(samples, math.exp(-lip.eta * DELTA))
    for k in range(int(plan.duration / DELTA)):
        yield samples[k:k + n], half[k:k + n], tails[k + n]


def make_mpc(lip):
    return LipMpc(lip, WALK['horizon'], WALK['mpc_blocks'], WALK['beta'])


def solve_independently(mpc, states, last_zmp, refs, half, tails):
    """The same blocked QP of each axis through PIQP (interior point), to a tight tolerance."""
    g, b, lo, hi = mpc.problem(states, last_zmp, refs, half, tails)
    u = np.empty_like(g)
    for axis in range(2):
        solver = piqp.DenseSolver()
        solver.settings.eps_abs = 1e-11
        solver.settings.eps_rel = 1e-12
        solver.setup(mpc.hessian, g[axis], mpc.stability_row[None, :], b[axis], None, None, None, lo[axis], hi[axis])
        assert solver.solve() == piqp.PIQP_SOLVED
        u[axis] = solver.result.x
    return u


def test_the_horizon_in_blocks():
    assert horizon_blocks(100, [1, 5]) == [1] + [5] * 19 + [4]
    assert horizon_blocks(100, [1]) == [1] * 100
    assert horizon_blocks(100, [1, 1, 2, 3, 4, 5]) == [1, 1, 2, 3, 4] + [5] * 17 + [4]
    assert sum(horizon_blocks(101, [1, 7])) == 101
    with pytest.raises(ValueError):
        horizon_blocks(100, [5])


def test_a_walk_of_qps_solved_bounded_stable_and_matching_an_independent_solver(plan, lip):
    """Every cycle of the plan: solved by the active set (no fallback), every cycle's ZMP inside
    its box, the stability constraint met to 1e-9; every 20th cycle also matches PIQP to 1e-6."""
    mpc = make_mpc(lip)
    states, last = [np.zeros(2), np.zeros(2)], np.zeros(2)
    worst_residual, worst_difference, compared = 0.0, 0.0, 0
    for k, (refs, half, tails) in enumerate(walk_problems(plan, lip)):
        u = mpc.solve(states, last, refs, half, tails)
        assert mpc.solved and mpc.fallbacks == 0, k
        worst_residual = max(worst_residual, mpc.stability_residual(states, tails, u).max())
        z = mpc.zmp_sequence(u)
        assert np.all(z >= refs - half - 1e-9) and np.all(z <= refs + half + 1e-9), k
        if k % 20 == 0:
            reference = solve_independently(mpc, states, last, refs, half, tails)
            worst_difference = max(worst_difference, np.abs(u - reference).max())
            compared += 1
        states = [lip.step(states[axis], u[axis, 0]) for axis in range(2)]
        last = u[:, 0].copy()
    assert compared > 40
    assert worst_difference < 1e-6
    assert worst_residual < 1e-9
    assert abs(states[0][0] - 0.36) < 0.01 and abs(states[1][0]) < 0.05  # the CoM ends over the final feet


def test_the_references_table_gives_every_start_cycles_blocks_to_the_bit(plan, lip):
    """BlockedReferences against the blocks computed one problem at a time (numpy's reduceat):
    the same g, boxes and scaled boxes, every bit, at every start cycle of a walk that turns
    (rotated boxes); and solve_at along the walk (gathered and solved compiled) gives solve's
    block values to the bit."""
    mpc = make_mpc(lip)
    n, nb = WALK['horizon'], mpc.blocks
    samples, half = sampled_zmp_boxes_and_centres(plan, DELTA, n + 1, np.asarray(WALK['zmp_box']))
    half = half * (1.0 + 0.2 * np.sin(np.arange(len(half)) * 0.05))[:, None]   # boxes that change size
    tails = discounted_tails(samples, mpc.decay)
    references = mpc.references(samples, half, tails)
    for k in range(0, len(samples) - n, 7):
        z, h = samples[k:k + n], half[k:k + n]
        g = np.add.reduceat(z, mpc.starts, axis=0).T * -2.0
        lo = np.maximum.reduceat(z - h, mpc.starts, axis=0).T
        hi = np.minimum.reduceat(z + h, mpc.starts, axis=0).T
        lo, hi = np.minimum(lo, hi), np.maximum(lo, hi)
        data, scaled = references.data(k)
        assert np.array_equal(data[:, :nb], g) and np.array_equal(data[:, nb + 1:2 * nb + 1], lo), k
        assert np.array_equal(data[:, 2 * nb + 1:], hi), k
        c = mpc.active_set.penalty
        assert np.array_equal(scaled, np.hstack([c * lo, c * hi])), k
    one, other = make_mpc(lip), make_mpc(lip)
    states, last = [np.zeros(2), np.zeros(2)], np.zeros(2)
    references = one.references(samples, half, tails)
    for k in range(int(plan.duration / DELTA)):
        u = one.solve_at(references, k, states, last)
        alone = other.solve(states, last, samples[k:k + n], half[k:k + n], tails[k + n])
        assert np.array_equal(u.view(np.int64), alone.view(np.int64)), k
        states = [lip.step(states[axis], u[axis, 0]) for axis in range(2)]
        last = u[:, 0].copy()


def test_an_uncapturable_state_is_reported_within_the_iteration_bound(plan, lip):
    mpc = make_mpc(lip)
    refs, half, tails = next(walk_problems(plan, lip))
    # 2 m/s: no ZMP in the box stops that
    mpc.solve([np.array([0.0, 2.0]), np.zeros(2)], np.zeros(2), refs, half, tails)
    assert not mpc.solved and mpc.fallbacks == 1


def test_the_zmp_reference_never_jumps(plan):
    """From cycle to cycle the reference moves at most as fast as a double support carries it
    from one foot to the other (the final one once started from the foot just landed: a 9.4 cm jump)."""
    samples = sampled_zmp_reference(plan, DELTA, 10)
    fastest = math.hypot(0.06, 0.095) / WALK['t_ds'] * DELTA
    assert np.abs(np.diff(samples, axis=0)).max() <= fastest + 1e-9


def test_anticipative_tail_recursion_equals_the_sum(lip):
    decay = math.exp(-lip.eta * DELTA)
    samples = np.sin(np.arange(300) * 0.05)
    tails = discounted_tails(samples, decay)
    for k in (0, 17, 299):
        assert tails[k] == pytest.approx(anticipative_tail(samples[k:], decay), abs=1e-12)


def test_polynomials_meet_their_boundary_conditions():
    for profile in (cubic_blend, minimum_jerk):
        assert profile(0.0, 2.0) == (0.0, 0.0)
        assert profile(2.0, 2.0) == (1.0, 0.0)
        eps = 1e-6
        assert profile(eps, 2.0)[1] == pytest.approx(0.0, abs=1e-4)
        assert profile(2.0 - eps, 2.0)[1] == pytest.approx(0.0, abs=1e-4)
        assert profile(1.0, 2.0)[0] == pytest.approx(0.5)
    z0, dz0 = swing_height_profile(0.0)
    z1, dz1 = swing_height_profile(1.0)
    assert (z0, dz0, z1, dz1) == (0.0, 0.0, 0.0, 0.0)
    assert swing_height_profile(0.5)[0] == pytest.approx(1.0)


def test_swing_pose_from_lift_off_to_touch_down():
    start, target = Footstep('left', 0.0, 0.05, 0.0), Footstep('left', 0.06, 0.05, 0.2)
    pos, vel = swing_pose(start, target, 0.032, 0.0, 0.4)
    assert np.allclose(pos, [0.0, 0.05, 0.0, 0.0]) and np.allclose(vel, 0.0)
    pos, vel = swing_pose(start, target, 0.032, 0.4, 0.4)
    assert np.allclose(pos, [0.06, 0.05, 0.0, 0.2]) and np.allclose(vel, 0.0)
    pos, _ = swing_pose(start, target, 0.032, 0.2, 0.4)
    assert pos[2] == pytest.approx(0.032)


def test_the_deflection_stiffness_follows_the_leg_servos_p_gain():
    """deflection_compensation's stiffness is the XM430 position loop's at the legs' P gain:
    torque per radian = (P / divisor) PWM per tick / full-scale PWM * stall torque / rad per tick."""
    walking = cfg.load_yaml('walking.yaml')
    device = cfg.load_yaml('xm430_w350.yaml')
    p = walking['servo_gains']['legs']['p']
    motor = device['motor']
    per_tick = p / device['firmware']['p_gain_divisor'] / motor['pwm_full_scale'] * motor['stall_torque']
    stiffness = per_tick / device['units']['rad_per_tick']
    assert walking['kinematic_control']['deflection_compensation']['stiffness'] == pytest.approx(stiffness, rel=5e-3)
