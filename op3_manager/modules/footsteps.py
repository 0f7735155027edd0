"""Footstep plans and the gait timeline (world frame, metres, radians, seconds).

A footstep is a sole-centre pose (x, y, yaw) on the ground. A plan is the two initial feet,
then the sequence of steps: each step moves one foot (the swing foot) to a target during a
single-support phase of T_ss, then a double-support phase of T_ds shifts the weight onto it.
Before the first step an initial double support moves the ZMP from between the feet onto the
first support foot; after the last, a final one brings it back between the feet.
"""
import math
from dataclasses import dataclass, field

import numpy as np

from op3_manager.robot.kinematics import wrap_angle


@dataclass
class Footstep:
    side: str          # 'left' or 'right': the foot that stands here
    x: float
    y: float
    yaw: float = 0.0

    @property
    def position(self):
        return np.array([self.x, self.y])

    def pose(self):
        """4x4 world pose of this sole on the ground."""
        c, s = np.cos(self.yaw), np.sin(self.yaw)
        m = np.eye(4)
        m[:2, :2] = [[c, -s], [s, c]]
        m[0, 3], m[1, 3] = self.x, self.y
        return m


@dataclass
class Phase:
    """One phase of the gait: single support on ``support`` while ``swing`` moves from
    ``swing_from`` to ``swing_to``, or double support from ``support`` to ``next_support``."""
    kind: str                  # 'ss' or 'ds'
    start: float
    duration: float
    support: Footstep
    swing_from: Footstep = None
    swing_to: Footstep = None
    next_support: Footstep = None
    step_index: int = -1       # the step this phase belongs to (-1: initial / final double support)

    @property
    def end(self):
        return self.start + self.duration


@dataclass
class GaitPlan:
    left: Footstep
    right: Footstep
    steps: list                 # the landing footsteps, in order
    first_support: str
    t_ss: float
    t_ds: float
    t_initial_ds: float
    t_final_ds: float
    phases: list = field(default_factory=list)

    def __post_init__(self):
        self.phases = self._timeline()

    def _timeline(self):
        feet = {'left': self.left, 'right': self.right}
        phases, t = [], 0.0
        support_side = self.first_support
        middle = _middle(self.left, self.right)
        phases.append(Phase('ds', t, self.t_initial_ds, middle, next_support=feet[support_side]))
        t += self.t_initial_ds
        for i, target in enumerate(self.steps):
            support = feet[support_side]
            swing_side = 'right' if support_side == 'left' else 'left'
            if target.side != swing_side:
                raise ValueError('step %d moves the %s foot, but the %s foot is the swing foot'
                                 % (i, target.side, swing_side))
            phases.append(Phase('ss', t, self.t_ss, support, swing_from=feet[swing_side], swing_to=target,
                                step_index=i))
            t += self.t_ss
            feet[swing_side] = target
            last = i == len(self.steps) - 1
            if not last:
                phases.append(Phase('ds', t, self.t_ds, support, next_support=target, step_index=i))
                t += self.t_ds
            support_side = swing_side
        final_middle = _middle(feet['left'], feet['right'])
        phases.append(Phase('ds', t, self.t_final_ds, feet[support_side if self.steps else self.first_support],
                            next_support=final_middle, step_index=-1))
        self.final_left, self.final_right = feet['left'], feet['right']
        return phases

    @property
    def duration(self):
        return self.phases[-1].end

    def phase_at(self, t):
        """The phase active at time t (s since the start of the walk); the last after the end."""
        for phase in self.phases:
            if t < phase.end:
                return phase
        return self.phases[-1]

    def _zmp_box_between(self, t):
        """(from, to, s): the ZMP box at time t lies a share s of the way from Footstep
        ``from`` to ``to``: the support foot in single support (s = 0), moving linearly between
        the feet in double support; after the end, the middle of the final feet."""
        if t >= self.duration:
            end = self.phases[-1].next_support
            return end, end, 0.0
        phase = self.phase_at(max(t, 0.0))
        if phase.kind == 'ss':
            return phase.support, phase.support, 0.0
        return phase.support, phase.next_support, (t - phase.start) / phase.duration

    def zmp_reference(self, t):
        """The centre of the ZMP box at time t (world x, y)."""
        a, b, s = self._zmp_box_between(t)
        return (1.0 - s) * a.position + s * b.position

    def zmp_reference_yaw(self, t):
        """Orientation (rad) of the ZMP box at time t (the support foot's, blended in DS)."""
        a, b, s = self._zmp_box_between(t)
        return blend_angle(a.yaw, b.yaw, s)


def sampled_zmp_reference(plan, delta, extra_samples):
    """The ZMP box centres at t = k delta for k = 0 .. duration / delta + extra_samples, (K, 2)."""
    count = int(math.ceil(plan.duration / delta)) + int(extra_samples) + 1
    return np.array([plan.zmp_reference(k * delta) for k in range(count)])


def inscribed_box(half_sizes, yaw):
    """Half sizes (x, y) of the largest world-axis-aligned box, scaled from ``half_sizes``,
    that fits inside a box of ``half_sizes`` (its own axes) turned by ``yaw`` (rad) about the
    same centre: the conservative, axis-aligned form of a rotated support polygon. A corner
    (s a, s b) of the aligned box lies inside the turned one when, in the turned box's axes,
    s (a |c| + b |s|) <= a and s (a |s| + b |c|) <= b."""
    a, b = float(half_sizes[0]), float(half_sizes[1])
    c, s = abs(math.cos(yaw)), abs(math.sin(yaw))
    scale = min(1.0, a / (a * c + b * s), b / (a * s + b * c))
    return np.array([scale * a, scale * b])


def sampled_zmp_boxes(plan, delta, extra_samples, half_sizes):
    """The ZMP box half sizes (K, 2) on the same grid as ``sampled_zmp_reference``: each
    sample's box turned with the support foot (blended in double support), made axis-aligned
    by ``inscribed_box``."""
    count = int(math.ceil(plan.duration / delta)) + int(extra_samples) + 1
    return np.array([inscribed_box(half_sizes, plan.zmp_reference_yaw(k * delta)) for k in range(count)])


def discounted_tails(samples, decay):
    """tail[k] = sum_i (1 - decay) decay^i samples[k + i], the last sample held forever
    (the anticipative tail of IS-MPC), for every k, by the backward recursion
    tail[k] = (1 - decay) samples[k] + decay tail[k + 1]."""
    samples = np.asarray(samples, dtype=float)
    tails = np.empty_like(samples)
    tails[-1] = samples[-1]
    for k in range(len(samples) - 2, -1, -1):
        tails[k] = (1.0 - decay) * samples[k] + decay * tails[k + 1]
    return tails


def _middle(a, b):
    return Footstep('middle', 0.5 * (a.x + b.x), 0.5 * (a.y + b.y), blend_angle(a.yaw, b.yaw, 0.5))


def blend_angle(a, b, s):
    return a + s * wrap_angle(b - a)


def gait_plan(left, right, steps, params):
    """A GaitPlan of the given landing footsteps with the timing of ``params`` (the walking
    section); the first support is the foot that does not take the first step."""
    first_support = params.get('first_support', 'right')
    if steps:
        first_support = 'right' if steps[0].side == 'left' else 'left'
    return GaitPlan(left, right, list(steps), first_support, float(params['t_ss']), float(params['t_ds']),
                    float(params.get('t_initial_ds', params['t_ds'])), float(params.get('t_final_ds', params['t_ds'])))


def straight_plan(left, right, params):
    """The seed's demonstration: ``steps_in_place`` steps on the spot, ``steps_forward``
    advancing steps of stride L_x = v_x (T_ss + T_ds) each landing that far ahead of the support
    foot, and one closing step that brings the feet side by side; first support ``first_support``.
    Lateral positions: each foot keeps its own initial lateral offset."""
    t_ss, t_ds = float(params['t_ss']), float(params['t_ds'])
    stride = float(params['v_x']) * (t_ss + t_ds)
    feet = {'left': left, 'right': right}
    support = params.get('first_support', 'right')
    steps = []
    n_place, n_forward = int(params['steps_in_place']), int(params['steps_forward'])
    kinds = ['place'] * n_place + ['forward'] * n_forward + (['close'] if params.get('closing_step', True) else [])
    for kind in kinds:
        swing = 'right' if support == 'left' else 'left'
        base = feet[support]
        own = feet[swing]
        if kind == 'place':
            x = own.x
        elif kind == 'forward':
            x = base.x + stride
        else:
            x = base.x
        target = Footstep(swing, x, own.y, own.yaw)
        steps.append(target)
        feet[swing] = target
        support = swing
    return GaitPlan(left, right, steps, params.get('first_support', 'right'), t_ss, t_ds,
                    float(params.get('t_initial_ds', t_ds)), float(params.get('t_final_ds', t_ds)))
