"""The arms' swing while walking: shoulder pitch at the gait frequency, opposite to the legs.

Over a walk's plan (footsteps.GaitPlan) at time t (s since the walk started): the arms move back
by ``offset`` during the initial double support and swing with ``amplitude`` (rad), ramped in
over the first single support and out over the last, a full period every two steps; the right
arm forward when the left leg steps first. Units: rad, s.
"""
import math


def arm_swing(plan, t, params):
    """(offset, swing) in rad: the right shoulder pitch's goal is its home + offset + swing, the
    left's its home - offset + swing (the shoulders' axes are mirrored)."""
    period = 2.0 * (plan.t_ss + plan.t_ds)
    t_walk = t - plan.phases[0].end
    t_end = plan.duration - plan.t_final_ds - plan.phases[0].end
    ramp = max(0.0, min(1.0, t_walk / plan.t_ss, (t_end - t_walk) / plan.t_ss))
    sign = 1.0 if plan.first_support == 'right' else -1.0   # left leg forward first: right arm forward
    swing = sign * params.amplitude * ramp * math.sin(2.0 * math.pi * max(t_walk, 0.0) / period)
    offset = params.offset * min(1.0, max(0.0, t / plan.phases[0].duration))
    return offset, swing
