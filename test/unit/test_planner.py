"""Footstep planning to a goal pose: limits, the final stance, refusals (pure maths)."""
import math

import numpy as np
import pytest

from op3_manager import config as cfg
from op3_manager.modules.footsteps import Footstep
from op3_manager.modules.planner import PlanningError, StepLimits, plan_to_goal

LIMITS = StepLimits.from_config(cfg.load_yaml('walking.yaml')['planner'])
LEFT, RIGHT = Footstep('left', 0.0, 0.0475), Footstep('right', 0.0, -0.0475)


def check_plan(steps, goal):
    feet = {'left': LEFT, 'right': RIGHT}
    for i, step in enumerate(steps):
        support = feet['right' if step.side == 'left' else 'left']
        c, s = math.cos(support.yaw), math.sin(support.yaw)
        dx, dy = step.x - support.x, step.y - support.y
        fx, fy = c * dx + s * dy, -s * dx + c * dy
        sign = 1.0 if step.side == 'left' else -1.0
        assert -LIMITS.backward - 1e-9 <= fx <= LIMITS.forward + 1e-9, i
        assert LIMITS.min_spacing - 1e-9 <= sign * fy <= LIMITS.foot_spacing + LIMITS.sideways + 1e-9, i  # no crossing
        turn = (step.yaw - support.yaw + math.pi) % (2 * math.pi) - math.pi
        assert abs(turn) <= LIMITS.turn + 1e-9, i
        if LIMITS.step_shape == 'ellipsoid':  # combined motions share the limits
            offset = sign * fy - LIMITS.foot_spacing
            parts = [fx / (LIMITS.forward if fx >= 0 else LIMITS.backward),
                     offset / (LIMITS.sideways if offset >= 0 else LIMITS.foot_spacing - LIMITS.min_spacing),
                     turn / LIMITS.turn]
            assert np.linalg.norm(parts) <= 1.0 + 1e-9, i
        if i:
            assert step.side != steps[i - 1].side  # feet alternate
        feet[step.side] = step
    gx, gy, gyaw = goal
    middle = 0.5 * (feet['left'].position + feet['right'].position)
    assert np.allclose(middle, [gx, gy], atol=1e-6)
    for f in feet.values():
        assert abs((f.yaw - gyaw + math.pi) % (2 * math.pi) - math.pi) < 1e-6
    spacing = np.linalg.norm(feet['left'].position - feet['right'].position)
    assert spacing == pytest.approx(LIMITS.foot_spacing, abs=1e-6)


@pytest.mark.parametrize('goal, at_most', [((1.0, 0.0, 0.0), 20), ((0.0, 0.3, 0.0), 24),
                                           ((0.0, 0.0, math.pi / 2), 20), ((0.8, 0.4, math.pi / 2), 32),
                                           ((-0.2, 0.0, 0.0), 8), ((0.3, -0.2, -0.6), 14)])
def test_plans_reach_the_goal_within_the_limits(goal, at_most):
    steps = plan_to_goal(LEFT, RIGHT, goal, LIMITS)
    check_plan(steps, goal)
    assert len(steps) <= at_most


@pytest.mark.parametrize('goal, reason', [((float('nan'), 0.0, 0.0), 'not a finite pose'),
                                          ((0.0, float('inf'), 0.0), 'not a finite pose'),
                                          ((5.0, 0.0, 0.0), 'beyond'),
                                          ((0.002, 0.0, 0.0), 'no-go margin')])
def test_goals_it_cannot_plan_are_refused_with_a_reason(goal, reason):
    with pytest.raises(PlanningError, match=reason):
        plan_to_goal(LEFT, RIGHT, goal, LIMITS)


def test_the_box_shape_lets_each_motion_reach_its_own_limit_at_once():
    box = StepLimits(**dict(vars(LIMITS), step_shape='box'))
    ellipsoid = StepLimits(**dict(vars(LIMITS), step_shape='ellipsoid'))
    goal = (0.8, 0.4, math.pi / 2)
    first_box = plan_to_goal(LEFT, RIGHT, goal, box)[0]
    first_ellipsoid = plan_to_goal(LEFT, RIGHT, goal, ellipsoid)[0]
    assert first_box.x == pytest.approx(box.forward) and first_box.yaw == pytest.approx(box.turn)
    assert first_ellipsoid.x < first_box.x and first_ellipsoid.yaw < first_box.yaw
