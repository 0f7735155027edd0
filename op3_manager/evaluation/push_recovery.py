"""Push recovery trials (in-process hardware, no ROS), judged on PyBullet's ground truth.

A trial stands the robot up, then either keeps it standing or walks (in place: the straight
walk's steps on the spot; forward: a WalkTo goal), and pushes ``body_link`` at its centre of
mass with a horizontal force in world axes for ``duration`` s (impulse = force x duration) at a
given moment: for a walk, a fraction of the single support of the first step at or after
``from_step`` whose support foot is the given side. The robot starts facing +x: 'left' is +y,
'forward' +x. Survived: no link but the soles ever touches the ground, the torso never tilts 20
degrees or more, and the stand or the walk ends as planned (a walk to a goal: the navigator
succeeds and the feet's true midpoint ends within the navigation tolerances of the goal placed
by their true start). ``largest_survived`` bisects the impulse.
Units: N s, s, m.
"""
import math
from dataclasses import dataclass, field

import numpy as np

from op3_manager import config as cfg
from op3_manager.evaluation.balance import tilt_deg
from op3_manager.evaluation.in_process import InProcessRobot
from op3_manager.modules.navigator import NavigationGoal
from op3_manager.robot.kinematics import wrap_angle, yaw_of

DIRECTIONS = {'left': (0.0, 1.0), 'right': (0.0, -1.0), 'forward': (1.0, 0.0), 'backward': (-1.0, 0.0)}
MAX_TILT_DEG = 20.0
IN_PLACE = {'walking': {'steps_in_place': 12, 'steps_forward': 0}}   # the straight walk, on the spot


@dataclass(frozen=True)
class PushCase:
    name: str
    activity: str              # 'stand', 'walk_in_place' or 'walk_forward'
    direction: str             # a key of DIRECTIONS
    support: str = 'left'      # walks: the support foot of the single support pushed
    fraction: float = 0.3      # walks: the share of that single support at which the push starts
    from_step: int = 4         # walks: the first step considered (the walk is under way by then)


@dataclass
class TrialResult:
    impulse: float
    survived: bool
    reason: str
    max_tilt_deg: float
    goal_error_m: float = None
    goal_error_deg: float = None
    details: dict = field(default_factory=dict)   # 'adapted': (walk id, step) -> the landing's offset (odom
    #                                               m); 'early_touchdowns': the (walk id, step)s held;
    #                                               'counterweight': the swing leg's largest abduction (rad)


def _world_stance(truth):
    soles = truth.sole_poses
    left, right = soles['left'], soles['right']
    yaw = math.atan2(math.sin(yaw_of(left)) + math.sin(yaw_of(right)), math.cos(yaw_of(left)) + math.cos(yaw_of(right)))
    return np.array([0.5 * (left[0, 3] + right[0, 3]), 0.5 * (left[1, 3] + right[1, 3]), yaw])


def run_trial(case, impulse, duration=0.1, walking_overrides=None, forward_goal=0.8, stand_until=9.0,
              observe=3.0, tolerances=(0.03, 3.0)):
    """One push of ``impulse`` N s in ``case``; ``walking_overrides`` (a dict merged into the
    walking config of every module that reads it) selects e.g. the closed loop. The result's
    details hold the landings the step adaptation moved, the early touch-downs it held and the
    swing counterweight's largest abduction."""
    overrides = cfg.merged(walking_overrides or {}, IN_PLACE if case.activity == 'walk_in_place' else {})
    robot = InProcessRobot({'walking.yaml': overrides})
    manager, c, world = robot.manager, robot.controller, robot.world
    walker, navigator = robot.walker, c.modules['navigator']
    max_tilt, touched = 0.0, set()
    adapted, held = {}, set()          # (walk id, step) -> the landing's offset; steps held at an early touch-down
    abducted = 0.0                     # rad: the swing counterweight's largest angle

    def step():
        nonlocal max_tilt, abducted
        robot.step()
        truth = world.ground_truth()
        max_tilt = max(max_tilt, tilt_deg(truth.torso_pose))
        touched.update(truth.non_sole_contacts)
        if walker.walk is not None:
            for k, moved in walker.walk.adapted.items():
                adapted[(walker.walk_id, k)] = [float(v) for v in moved.offset]
            held.update((walker.walk_id, k) for k in walker.walk.early_touchdown)
            if walker.walk.counterweight is not None:
                abducted = max(abducted, walker.walk.counterweight.angle)
        return truth

    def push():
        dx, dy = DIRECTIONS[case.direction]
        force = impulse / duration
        world.push((force * dx, force * dy, 0.0), duration)

    def trial():
            step()
            robot.stand_up()
            while manager.now < stand_until:
                truth = step()
            start = _world_stance(truth)
            if case.activity == 'stand':
                push()
                end_at = manager.now + observe
                while manager.now < end_at and not touched:
                    truth = step()
                if manager.now < end_at:
                    return TrialResult(impulse, False, 'fell: %s touched the ground' % sorted(touched), max_tilt)
                ok = max_tilt < MAX_TILT_DEG
                return TrialResult(impulse, ok, '' if ok else 'tilted %.1f deg' % max_tilt, max_tilt)
            if case.activity == 'walk_in_place':
                manager.submit(lambda: (c.send_command('walking_module', 'start'), c.enable_module('walking_module')))
                goal = None
            else:
                goal = (forward_goal, 0.0, 0.0)
                manager.submit(lambda: c.send_command('navigator', NavigationGoal(*goal, frame='stance')))
            while walker.plan is None and manager.now < stand_until + 5.0:
                step()
            plan = walker.plan
            target = next((p for p in plan.phases if p.kind == 'ss' and p.step_index >= case.from_step
                           and p.support.side == case.support), None)
            if target is None:
                raise ValueError('the walk has no single support on the %s foot from step %d'
                                 % (case.support, case.from_step))
            push_at = target.start + case.fraction * target.duration
            while walker.plan is not None and walker.t < push_at - 1e-9 and not touched:
                step()
            push()
            deadline = manager.now + 60.0
            while manager.now < deadline and not touched:
                running = walker.plan is not None or (goal is not None and navigator.is_running())
                if not running:
                    break
                step()
            settle = manager.now + 0.5
            while manager.now < settle and not touched:
                truth = step()
            if touched:
                return TrialResult(impulse, False, 'fell: %s touched the ground' % sorted(touched), max_tilt)
            if max_tilt >= MAX_TILT_DEG:
                return TrialResult(impulse, False, 'tilted %.1f deg' % max_tilt, max_tilt)
            if goal is None:
                return TrialResult(impulse, True, '', max_tilt)
            end = _world_stance(truth)
            c0, s0 = math.cos(start[2]), math.sin(start[2])
            expected = start[:2] + np.array([c0 * goal[0] - s0 * goal[1], s0 * goal[0] + c0 * goal[1]])
            error = float(np.hypot(*(end[:2] - expected)))
            error_deg = abs(math.degrees(wrap_angle(end[2] - start[2] - goal[2])))
            ok = navigator.state == 'succeeded' and error <= tolerances[0] and error_deg <= tolerances[1]
            reason = '' if ok else 'goal: navigator %s (%s), true end %.1f mm and %.2f deg from it' % (
                navigator.state, navigator.reason, 1e3 * error, error_deg)
            return TrialResult(impulse, ok, reason, max_tilt, error, error_deg)
    try:
        result = trial()
        result.details['adapted'] = adapted
        result.details['early_touchdowns'] = sorted(held)
        result.details['counterweight'] = abducted
        return result
    finally:
        robot.close()


def largest_survived(case, resolution=0.05, ceiling=4.0, **trial_args):
    """(the largest impulse survived, within ``resolution``, up to ``ceiling``; every trial)."""
    trials = []
    top = run_trial(case, ceiling, **trial_args)
    trials.append(top)
    if top.survived:
        return ceiling, trials
    low, high = 0.0, ceiling
    while high - low > resolution + 1e-9:
        middle = round(round(0.5 * (low + high) / resolution) * resolution, 6)
        if middle <= low or middle >= high:
            break
        result = run_trial(case, middle, **trial_args)
        trials.append(result)
        if result.survived:
            low = middle
        else:
            high = middle
    return low, trials
