"""Walking by velocity: online footsteps, saturation, re-planning a plan under way."""
import math

import pytest

from op3_manager import config as cfg
from op3_manager.modules.footsteps import Footstep, GaitPlan, sampled_zmp_reference, straight_plan
from op3_manager.modules.velocity_walk import VelocityCommand, VelocityWalkParams, saturate, velocity_steps
from op3_manager.modules.walking_params import WalkingParams
from op3_manager.robot.kinematics import wrap_angle

CONFIG = cfg.load_yaml('walking.yaml')
PARAMS = VelocityWalkParams.from_config(CONFIG['velocity_walking'], CONFIG['planner'])
LEFT, RIGHT = Footstep('left', 0.0, 0.0475), Footstep('right', 0.0, -0.0475)
WALK = WalkingParams.from_config(CONFIG['walking'])


def _relative(support, step):
    c, s = math.cos(support.yaw), math.sin(support.yaw)
    dx, dy = step.x - support.x, step.y - support.y
    return c * dx + s * dy, -s * dx + c * dy, wrap_angle(step.yaw - support.yaw)


def _walk(command, count=12, swing='left'):
    feet = {'left': LEFT, 'right': RIGHT}
    return velocity_steps(feet, swing, command, PARAMS.period, PARAMS.limits, count), feet


def test_forward_steps_land_one_period_of_velocity_ahead():
    steps, feet = _walk(VelocityCommand(0.12, 0.0, 0.0))
    for step in steps:
        support = feet['right' if step.side == 'left' else 'left']
        fx, fy, turn = _relative(support, step)
        assert fx == pytest.approx(0.12 * PARAMS.period)
        assert abs(fy) == pytest.approx(PARAMS.limits.foot_spacing)
        assert turn == pytest.approx(0.0)
        feet[step.side] = step
    # the midpoint advances vx T a step once walking
    middle = 0.5 * (steps[-1].x + steps[-2].x) - 0.5 * (steps[-3].x + steps[-4].x)
    assert middle == pytest.approx(2 * 0.12 * PARAMS.period)


def test_turning_and_sideways_average_to_the_command():
    wz, vy = 0.4, 0.04
    steps, _ = _walk(VelocityCommand(0.0, 0.0, wz), count=10)
    assert wrap_angle(steps[-1].yaw - steps[-3].yaw) == pytest.approx(2 * wz * PARAMS.period)
    steps, _ = _walk(VelocityCommand(0.0, vy, 0.0), count=10)
    left = [s for s in steps if s.side == 'left']
    assert left[-1].y - left[-2].y == pytest.approx(2 * vy * PARAMS.period)


def test_every_step_within_the_limits_whatever_the_command():
    lim = PARAMS.limits
    for command in (VelocityCommand(1.0, 0.0, 0.0), VelocityCommand(-1.0, 0.3, -2.0), VelocityCommand(0.2, -0.2, 1.0)):
        steps, feet = _walk(saturate(command, PARAMS)[0], count=16)
        for step in steps:
            support = feet['right' if step.side == 'left' else 'left']
            fx, fy, turn = _relative(support, step)
            assert -lim.backward - 1e-9 <= fx <= lim.forward + 1e-9
            assert lim.min_spacing - 1e-9 <= abs(fy) <= lim.foot_spacing + lim.sideways + 1e-9
            assert abs(turn) <= lim.turn + 1e-9
            feet[step.side] = step


def test_saturation_keeps_the_direction_and_says_so():
    command, saturated = saturate(VelocityCommand(0.5, 0.0, 0.0), PARAMS)
    assert saturated and command.vx == pytest.approx(PARAMS.max_velocity()[0])
    command, saturated = saturate(VelocityCommand(0.1, 0.0, 0.2), PARAMS)
    assert not saturated and command == VelocityCommand(0.1, 0.0, 0.2)
    command, saturated = saturate(VelocityCommand(0.3, 0.0, 1.0), PARAMS)
    assert saturated and command.wz / command.vx == pytest.approx(1.0 / 0.3)


def test_top_speeds_meet_the_targets():
    forward, _, _, turn = PARAMS.max_velocity()
    assert forward >= 0.15 and turn >= 0.5


def test_replanned_plan_keeps_its_past_and_samples():
    plan = straight_plan(LEFT, RIGHT, WALK)
    for keep in range(len(plan.steps) + 1):
        again = plan.replanned(keep, plan.steps[keep:])
        assert [(p.kind, p.start, p.step_index, p.index) for p in again.phases] == \
               [(p.kind, p.start, p.step_index, p.index) for p in plan.phases]
        assert (sampled_zmp_reference(again, 0.008, 101, 40) == sampled_zmp_reference(plan, 0.008, 101)[40:]).all()
    # a shorter future: the phases up to the kept steps are the same objects
    shorter = plan.replanned(3, [])
    full = GaitPlan(LEFT, RIGHT, plan.steps[:3], plan.first_support, plan.t_ss, plan.t_ds, plan.t_initial_ds,
                    plan.t_final_ds)
    assert [(p.kind, p.start, p.duration) for p in shorter.phases] == [(p.kind, p.start, p.duration)
                                                                       for p in full.phases]
    assert shorter.phases[plan._ss_index[2]] is plan.phases[plan._ss_index[2]]


def test_phase_at_matches_a_scan():
    plan = straight_plan(LEFT, RIGHT, WALK)
    for k in range(0, int(plan.duration / 0.008) + 20):
        t = k * 0.008
        expected = next((p for p in plan.phases if t < p.end), plan.phases[-1])
        assert plan.phase_at(t) is expected
