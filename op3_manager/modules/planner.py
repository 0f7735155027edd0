"""Footstep planning to a goal pose on flat ground (world or walk frame; m, rad).

From the two feet's current poses to a goal pose (x, y, yaw) of the point between the feet:
a sequence of steps, alternating feet, each within the kinematic limits (stride forward and
back, sideways, turn per step, the minimum distance between the soles, never crossing the
other foot), moving forward, backward, sideways and turning at once where that is shorter,
and ending with the feet side by side at the goal: of the direct omnidirectional plan and the
plan that faces the goal, walks there and turns, the shorter one. Goals it cannot plan (NaN or inf, beyond
the maximum distance, or inside the no-go margin around the robot's own feet) are refused
with the reason.
"""
import math
from dataclasses import dataclass

import numpy as np

from op3_manager.errors import ConfigError, PlanningError  # noqa: F401  (PlanningError: the planner's refusals)
from op3_manager.modules.config_params import check_keys
from op3_manager.modules.footsteps import Footstep
from op3_manager.robot.kinematics import wrap_angle


@dataclass
class WalkGoal:
    """Where to walk: the pose (x, y in m, yaw in rad) of the point between the feet, in the
    walking module's odometry frame (``odom``)."""
    x: float
    y: float
    yaw: float


@dataclass(frozen=True)
class StepLimits:
    forward: float        # m per step, ahead of the support foot
    backward: float       # m per step, behind it
    sideways: float       # m per step, outward beyond the nominal foot spacing
    turn: float           # rad per step
    foot_spacing: float   # m, nominal distance between the sole centres (feet side by side)
    min_spacing: float    # m, never closer than this (sole centre to sole centre, sideways)
    max_distance: float   # m, the farthest goal accepted
    no_go_margin: float   # m: a goal whose feet would land this close to... the current feet, other than at 0
    step_shape: str       # 'box': each motion to its own limit at once; 'ellipsoid': combined steps scaled down

    @classmethod
    def from_config(cls, cfg, where='config/walking.yaml planner'):
        check_keys(cfg, tuple(cls.__dataclass_fields__), where)
        values = {k: float(cfg[k]) for k in cls.__dataclass_fields__ if k != 'step_shape'}
        shape = str(cfg['step_shape'])
        if shape not in ('box', 'ellipsoid'):
            raise ConfigError("planner step_shape must be 'box' or 'ellipsoid', not %r" % shape)
        return cls(step_shape=shape, **values)


def foot_beside(support, side, spacing):
    """The pose of foot ``side`` standing side by side with ``support`` (a Footstep), the
    sole centres ``spacing`` (m) apart."""
    sign = 1.0 if side == 'left' else -1.0
    return Footstep(side, support.x - sign * spacing * math.sin(support.yaw),
                    support.y + sign * spacing * math.cos(support.yaw), support.yaw)


def _foot_at(center, yaw, side, spacing):
    """The sole pose of ``side`` when the feet stand side by side at (center, yaw)."""
    sign = 1.0 if side == 'left' else -1.0
    return Footstep(side, center[0] - sign * 0.5 * spacing * math.sin(yaw),
                    center[1] + sign * 0.5 * spacing * math.cos(yaw), yaw)


def plan_to_goal(left, right, goal, limits, first_swing=None):
    """Steps (Footsteps, in order) taking the feet from ``left``/``right`` to stand side by
    side at ``goal`` = (x, y, yaw). Raises PlanningError for goals it refuses."""
    gx, gy, gyaw = (float(v) for v in goal)
    if not all(math.isfinite(v) for v in (gx, gy, gyaw)):
        raise PlanningError('the goal (%r, %r, %r) is not a finite pose' % (gx, gy, gyaw))
    start = np.array([0.5 * (left.x + right.x), 0.5 * (left.y + right.y)])
    distance = float(np.hypot(gx - start[0], gy - start[1]))
    if distance > limits.max_distance:
        raise PlanningError('the goal is %.2f m away, beyond the %.2f m the planner accepts'
                            % (distance, limits.max_distance))
    if 1e-6 < distance < limits.no_go_margin and abs(wrap_angle(gyaw - left.yaw)) < 1e-6:
        raise PlanningError('the goal is %.3f m away, inside the %.3f m no-go margin (too small a move to step)'
                            % (distance, limits.no_go_margin))
    candidates = [_greedy(left, right, (gx, gy, gyaw), limits, first_swing)]
    if distance > limits.foot_spacing:
        # or face the way to the goal, walk there forwards, and turn on the spot at the end
        heading = math.atan2(gy - start[1], gx - start[0])
        via = _greedy(left, right, (gx, gy, heading), limits, first_swing)
        feet = {'left': left, 'right': right}
        for step in via:
            feet[step.side] = step
        last = via[-1].side if via else None
        turn = _greedy(feet['left'], feet['right'], (gx, gy, gyaw), limits,
                       None if last is None else ('right' if last == 'left' else 'left'))
        candidates.append(via + turn)
    return min(candidates, key=len)


def _greedy(left, right, goal, limits, first_swing=None):
    """Each foot in turn as far towards its goal pose as the limits allow."""
    gx, gy, gyaw = goal
    feet = {'left': left, 'right': right}
    if _at_goal(feet, gx, gy, gyaw, limits):
        return []
    steps = []
    swing = first_swing or _first_swing(left, right, gx, gy, gyaw)
    for _ in range(200):
        support = 'right' if swing == 'left' else 'left'
        target = _foot_at((gx, gy), gyaw, swing, limits.foot_spacing)
        step = limited_step(feet[support], target, swing, limits)
        steps.append(step)
        feet[swing] = step
        if _at_goal(feet, gx, gy, gyaw, limits):
            break
        swing = support
    else:
        raise PlanningError('no plan within 200 steps')
    return steps


def _first_swing(left, right, gx, gy, gyaw):
    """Lead with the foot on the side the robot turns or moves to."""
    yaw = left.yaw
    mid = np.array([0.5 * (left.x + right.x), 0.5 * (left.y + right.y)])
    lateral = -math.sin(yaw) * (gx - mid[0]) + math.cos(yaw) * (gy - mid[1])
    turn = wrap_angle(gyaw - yaw)
    if abs(turn) > 1e-6:
        return 'left' if turn > 0 else 'right'
    return 'left' if lateral >= 0 else 'right'


def limited_step(support, target, side, limits):
    """The swing foot's next pose: towards its goal pose, within the limits, in the support
    foot's frame (x forward, y towards the swing side)."""
    sign = 1.0 if side == 'left' else -1.0
    c, s = math.cos(support.yaw), math.sin(support.yaw)
    dx, dy = target.x - support.x, target.y - support.y
    fx, fy = c * dx + s * dy, -s * dx + c * dy          # target in the support frame
    lateral = sign * fy                                  # outward distance from the support
    fx = min(max(fx, -limits.backward), limits.forward)
    lateral = min(max(lateral, limits.min_spacing), limits.foot_spacing + limits.sideways)
    turn = wrap_angle(target.yaw - support.yaw)
    # turning: the inner foot may open at most ``turn`` beyond the support; never cross it
    turn = min(max(turn, -limits.turn), limits.turn)
    if sign * turn < 0:  # the foot turns towards the support foot: keep it from crossing
        turn = max(turn, -limits.turn / 2.0) if sign > 0 else min(turn, limits.turn / 2.0)
    if limits.step_shape == 'ellipsoid':
        fx, lateral, turn = _within_ellipsoid(fx, lateral, turn, limits)
    fy = sign * lateral
    return Footstep(side, support.x + c * fx - s * fy, support.y + s * fx + c * fy, wrap_angle(support.yaw + turn))


def _within_ellipsoid(fx, lateral, turn, limits):
    """Scale a step that combines forward, sideways and turning motion into the ellipsoid whose
    semi-axes are the single-motion limits (a step along one of them keeps its full limit), by
    moving it towards standing beside the support foot. Lateral is the sole-centre distance
    from the support foot (m); its part is its offset from the nominal spacing."""
    offset = lateral - limits.foot_spacing
    parts = np.array([fx / (limits.forward if fx >= 0.0 else limits.backward),
                      offset / (limits.sideways if offset >= 0.0 else limits.foot_spacing - limits.min_spacing),
                      turn / limits.turn])
    norm = float(np.linalg.norm(parts))
    if norm <= 1.0:
        return fx, lateral, turn
    return fx / norm, limits.foot_spacing + offset / norm, turn / norm


def _at_goal(feet, gx, gy, gyaw, limits, tol=1e-6):
    for side in ('left', 'right'):
        want = _foot_at((gx, gy), gyaw, side, limits.foot_spacing)
        f = feet[side]
        if abs(f.x - want.x) > tol or abs(f.y - want.y) > tol or abs(wrap_angle(f.yaw - want.yaw)) > tol:
            return False
    return True
