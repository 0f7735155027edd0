"""Footstep plans and the gait timeline (world frame, metres, radians, seconds).

A footstep is a sole-centre pose (x, y, yaw) on the ground. A plan is the two initial feet,
then the sequence of steps: each step moves one foot (the swing foot) to a target during a
single-support phase of T_ss, then a double-support phase of T_ds shifts the weight onto it.
Before the first step an initial double support moves the ZMP from between the feet onto the
first support foot; after the last, a final one brings it back between the feet.
"""
import bisect
import math
from dataclasses import dataclass, field, replace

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
    index: int = 0             # the phase's place in its plan's timeline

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

    def replanned(self, keep, steps):
        """This plan with its first ``keep`` steps and then ``steps`` (Footsteps): the walk goes on
        unchanged up to the end of step ``keep - 1``'s single support (those phases are this
        plan's own, shared), the rest of the timeline follows the new steps. Costs the new steps
        only, however long the walk has been."""
        keep = int(keep)
        if keep <= 0:
            return GaitPlan(self.left, self.right, list(steps), self.first_support, self.t_ss, self.t_ds,
                            self.t_initial_ds, self.t_final_ds)
        plan = GaitPlan.__new__(GaitPlan)
        plan.left, plan.right, plan.first_support = self.left, self.right, self.first_support
        plan.t_ss, plan.t_ds = self.t_ss, self.t_ds
        plan.t_initial_ds, plan.t_final_ds = self.t_initial_ds, self.t_final_ds
        plan.steps = list(self.steps[:keep]) + list(steps)
        plan.phases = plan._timeline(self, keep)
        return plan

    def _timeline(self, earlier=None, keep=0):
        """The phases of the steps; with ``earlier`` (a plan with the same first ``keep`` steps),
        its phases up to the end of step ``keep - 1``'s single support are taken as they are."""
        if earlier is None:
            feet = {'left': self.left, 'right': self.right}
            phases, t = [], 0.0
            support_side = self.first_support
            middle = _middle(self.left, self.right)
            phases.append(Phase('ds', t, self.t_initial_ds, middle, next_support=feet[support_side]))
            t += self.t_initial_ds
            first = 0
            zmp_side = support_side       # the foot the ZMP is on at t
        else:
            ss = earlier._single_support(keep - 1)
            phases = earlier.phases[:ss.index + 1]
            feet = {ss.support.side: ss.support, ss.swing_to.side: ss.swing_to}
            support_side = ss.swing_to.side
            if keep < len(self.steps):   # the double support after step keep - 1: the earlier plan's own if it has one
                after = earlier.phases[ss.index + 1]
                phases.append(after if after.step_index == keep - 1 else
                              Phase('ds', ss.end, self.t_ds, ss.support, next_support=ss.swing_to,
                                    step_index=keep - 1, index=len(phases)))
            t = phases[-1].end
            first = keep
            zmp_side = support_side if keep < len(self.steps) else ss.support.side
        self._ss_index = list(earlier._ss_index[:first]) if earlier is not None else []
        for i in range(first, len(self.steps)):
            target = self.steps[i]
            support = feet[support_side]
            swing_side = 'right' if support_side == 'left' else 'left'
            if target.side != swing_side:
                raise ValueError('step %d moves the %s foot, but the %s foot is the swing foot'
                                 % (i, target.side, swing_side))
            self._ss_index.append(len(phases))
            phases.append(Phase('ss', t, self.t_ss, support, swing_from=feet[swing_side], swing_to=target,
                                step_index=i, index=len(phases)))
            t += self.t_ss
            feet[swing_side] = target
            last = i == len(self.steps) - 1
            if not last:
                phases.append(Phase('ds', t, self.t_ds, support, next_support=target, step_index=i, index=len(phases)))
                t += self.t_ds
                zmp_side = swing_side
            support_side = swing_side
        # the final double support moves the ZMP from the foot it is on (the last single support's)
        # to between the feet
        final_middle = _middle(feet['left'], feet['right'])
        phases.append(Phase('ds', t, self.t_final_ds, feet[zmp_side],
                            next_support=final_middle, step_index=-1, index=len(phases)))
        self.final_left, self.final_right = feet['left'], feet['right']
        self._ends = [phase.end for phase in phases]
        return phases

    def feet_after(self, count):
        """The feet (side -> Footstep) once the first ``count`` steps have landed."""
        if count <= 0:
            return {'left': self.left, 'right': self.right}
        ss = self._single_support(count - 1)
        return {ss.support.side: ss.support, ss.swing_to.side: ss.swing_to}

    def _single_support(self, step_index):
        """The single-support phase of step ``step_index``."""
        return self.phases[self._ss_index[step_index]]

    @property
    def duration(self):
        return self.phases[-1].end

    def phase_at(self, t):
        """The phase active at time t (s since the start of the walk); the last after the end."""
        i = bisect.bisect_right(self._ends, t)
        return self.phases[min(i, len(self.phases) - 1)]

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


def _sample_times(plan, delta, extra_samples, start):
    count = int(math.ceil(plan.duration / delta)) + int(extra_samples) + 1
    return np.arange(int(start), count) * delta


def _boxes_between(plan, times):
    """For sample times (s), the (from, to, s) of ``GaitPlan._zmp_box_between`` as arrays:
    from and to (K, 3) of x, y, yaw, and the share s (K,)."""
    first = plan.phase_at(max(float(times[0]), 0.0)).index if len(times) else 0
    phases = plan.phases[first:]     # only the phases the samples reach (a long walk's past is skipped)
    index = np.minimum(np.searchsorted(plan._ends[first:], np.maximum(times, 0.0), side='right'), len(phases) - 1)
    support = np.array([(p.support.x, p.support.y, p.support.yaw) for p in phases])
    other = np.array([(p.next_support.x, p.next_support.y, p.next_support.yaw) if p.kind == 'ds'
                      else (p.support.x, p.support.y, p.support.yaw) for p in phases])
    start = np.array([p.start for p in phases])
    duration = np.array([p.duration for p in phases])
    double = np.array([p.kind == 'ds' for p in phases])
    a, b = support[index], other[index]
    share = np.where(double[index], (times - start[index]) / duration[index], 0.0)
    after = times >= plan.duration
    if after.any():
        end = phases[-1].next_support
        a[after] = b[after] = (end.x, end.y, end.yaw)
        share[after] = 0.0
    return a, b, share


def _centres(a, b, share):
    share = share[:, None]
    return (1.0 - share) * a[:, :2] + share * b[:, :2]


def _half_sizes(a, b, share, half_sizes):
    yaw = a[:, 2] + share * ((b[:, 2] - a[:, 2] + math.pi) % (2.0 * math.pi) - math.pi)
    half_a, half_b = float(half_sizes[0]), float(half_sizes[1])
    c, s = np.abs(np.cos(yaw)), np.abs(np.sin(yaw))
    scale = np.minimum(1.0, np.minimum(half_a / (half_a * c + half_b * s), half_b / (half_a * s + half_b * c)))
    return np.stack([scale * half_a, scale * half_b], axis=1)


def sampled_zmp_reference(plan, delta, extra_samples, start=0):
    """The ZMP box centres at t = k delta for k = start .. duration / delta + extra_samples, (K, 2)
    (``GaitPlan.zmp_reference`` at each sample, computed for all of them at once)."""
    return _centres(*_boxes_between(plan, _sample_times(plan, delta, extra_samples, start)))


def sampled_zmp_boxes_and_centres(plan, delta, extra_samples, half_sizes, start=0):
    """(centres, half sizes) of ``sampled_zmp_reference`` and ``sampled_zmp_boxes`` from one pass
    over the plan (a re-planning walk needs both every phase)."""
    between = _boxes_between(plan, _sample_times(plan, delta, extra_samples, start))
    return _centres(*between), _half_sizes(*between, half_sizes)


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


def sampled_zmp_boxes(plan, delta, extra_samples, half_sizes, start=0):
    """The ZMP box half sizes (K, 2) on the same grid as ``sampled_zmp_reference``: each
    sample's box turned with the support foot (blended in double support), made axis-aligned
    by ``inscribed_box``."""
    return _half_sizes(*_boxes_between(plan, _sample_times(plan, delta, extra_samples, start)), half_sizes)


def discounted_tails(samples, decay):
    """tail[k] = sum_i (1 - decay) decay^i samples[k + i], the last sample held forever
    (the anticipative tail of IS-MPC), for every k, by the backward recursion
    tail[k] = (1 - decay) samples[k] + decay tail[k + 1], column by column in Python floats
    (the same operations, to the bit, as the first-order filter it replaced; scipy.signal
    cost every process that walks 0.9 s of import)."""
    samples = np.asarray(samples, dtype=float)
    tails = np.empty(samples.shape)
    if samples.shape[0] == 0:
        return tails
    keep = 1.0 - decay
    columns, out = samples.reshape(samples.shape[0], -1), tails.reshape(samples.shape[0], -1)
    for j in range(columns.shape[1]):
        backward = columns[::-1, j].tolist()
        tail = backward[0]
        result = [tail]
        for sample in backward[1:]:
            tail = keep * sample + decay * tail
            result.append(tail)
        out[::-1, j] = result
    return tails


def _middle(a, b):
    return Footstep('middle', 0.5 * (a.x + b.x), 0.5 * (a.y + b.y), blend_angle(a.yaw, b.yaw, 0.5))


def blend_angle(a, b, s):
    return a + s * wrap_angle(b - a)


def gait_plan(left, right, steps, params):
    """A GaitPlan of the given landing footsteps with the timing of ``params`` (WalkingParams);
    the first support is the foot that does not take the first step."""
    first_support = params.first_support
    if steps:
        first_support = 'right' if steps[0].side == 'left' else 'left'
    return GaitPlan(left, right, list(steps), first_support, params.t_ss, params.t_ds, params.t_initial_ds,
                    params.t_final_ds)


def straight_plan(left, right, params):
    """The seed's demonstration: ``steps_in_place`` steps on the spot, ``steps_forward``
    advancing steps of stride L_x = v_x (T_ss + T_ds) each landing that far ahead of the support
    foot, and one closing step that brings the feet side by side; first support ``first_support``.
    Lateral positions: each foot keeps its own initial lateral offset."""
    t_ss, t_ds = params.t_ss, params.t_ds
    stride = params.v_x * (t_ss + t_ds)
    feet = {'left': left, 'right': right}
    support = params.first_support
    steps = []
    n_place, n_forward = params.steps_in_place, params.steps_forward
    kinds = ['place'] * n_place + ['forward'] * n_forward + (['close'] if params.closing_step else [])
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
    return GaitPlan(left, right, steps, params.first_support, t_ss, t_ds, params.t_initial_ds, params.t_final_ds)


def straight_walk_references(params, foot_spacing, delta, horizon, half_sizes, decay):
    """The straight walk of ``params`` (straight_plan, the feet ``foot_spacing`` m apart at the
    origin) as the MPC reads it: (plan, ZMP box centres (N, 2), half sizes (N, 2), tails (N, 2)),
    sampled every ``delta`` s with ``horizon`` samples beyond its end."""
    half_spacing = 0.5 * float(foot_spacing)
    plan = straight_plan(Footstep('left', 0.0, half_spacing), Footstep('right', 0.0, -half_spacing), params)
    samples, half = sampled_zmp_boxes_and_centres(plan, delta, horizon + 1, np.asarray(half_sizes, dtype=float))
    return plan, samples, half, discounted_tails(samples, decay)


def warm_up_walks(params, foot_spacing, delta, horizon, decay):
    """``params.mpc_warm_up``'s straight walks (each overrides steps_in_place, steps_forward and
    v_x of ``params``) as lip_mpc.LipMpc.warm_up reads them: (cycles, centres, half sizes, tails)."""
    for walk in params.mpc_warm_up:
        plan, samples, half, tails = straight_walk_references(replace(params, **walk), foot_spacing, delta, horizon,
                                                              params.zmp_box, decay)
        yield int(plan.duration / delta), samples, half, tails
