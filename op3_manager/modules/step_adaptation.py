"""Step adaptation: the landing of the step under way moved by the measured disturbance.

A push the ankle cannot absorb moves the DCM away from the plan's. When the disturbance's DCM
(disturbance_observer.py: the measured CoM against the command of the servos' lag) leaves a
dead zone around zero, the swing foot's landing moves along it by ``gain`` x the excess: toward
the side the robot is pushed to, so that the new support catches the DCM there; the MPC
re-plans the CoM over the moved foot. Only in the first ``until`` share of a single support
(a later change cannot be stepped), never back toward the plan within a step (a ratchet: the
DCM's disturbance shrinks as the plan follows it), within the step limits: forward, backward,
outward beyond the landing's own place, and inward no closer to the support foot than the
planner's minimum spacing. The ``rest_steps`` steps after a moved landing are not moved: the
DCM swings back from the recovery (left free, a 1.45 N s push fell with the next two steps moved
3 and 4 cm the other way). The dead zones keep an undisturbed walk's landings as planned: its
disturbance stays within 1.5 cm (x, the torso's pitch each step) and 0.5 cm (y) in the goal
walks, 2.2 cm and 1.0 cm in the quicker steps of a 0.15 m/s walk by velocity. Turning steps
(``max_turn``) are not moved: turning in place at 0.5 rad/s, the soles' slip in yaw alone shows
1.5 cm of sideways DCM.
The walking module also holds a swing sole that touches down early (the robot tipped toward it),
measured from the leg chain and the IMU's vertical (``early_touchdown_*``), in a step the
adaptation has moved far enough: it stays where it is instead of sliding on along its swing.
Frames: odom for the disturbance and the offset; the support sole's axes for the limits. Units: m.
"""
import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class StepAdaptationParams:
    enabled: bool
    dead_zone: tuple        # m, (forward, sideways) of the disturbance's DCM, in the support sole's axes
    gain: float             # m of landing per m of the DCM beyond the dead zone
    until: float            # share of the single support after which the landing is no longer changed
    max_forward: float      # m, the landing moved at most this far forward
    max_backward: float     # m, backward
    max_outward: float      # m, away from the support foot
    max_turn: float         # rad: a step turning more than this is not moved
    rest_steps: int         # steps after a moved landing that are not moved (the DCM swinging back from it)
    early_touchdown_moved: float   # m: in a step the adaptation moved this far at least
    early_touchdown_from: float    # share of the single support from which a touch-down can be early (the swing
    #                                descends; before, the swing sole's lag behind its goal looks the same)
    early_touchdown_below_plan: float   # m: and measured this far below its plan's height
    early_touchdown_height: float  # m: the swing sole measured this close to the support sole's height is down
    early_touchdown_cycles: int    # for this many cycles in a row


@dataclass(frozen=True)
class MovedStep:
    """A landing the adaptation moved (odom frame; m)."""
    planned: object         # the Footstep as planned
    offset: np.ndarray      # (2,) the offset applied so far
    dcm: np.ndarray         # (2,) the disturbance's DCM that first moved it


def landing_offset(dcm_disturbance, support, landing, previous, params, min_spacing):
    """The offset (m, odom (x, y)) of the landing ``landing`` (a Footstep) of the swing foot
    beside ``support`` (a Footstep), from the disturbance's DCM (m, odom (x, y)) and the offset
    already applied in this step (``previous``, odom)."""
    c, s = math.cos(support.yaw), math.sin(support.yaw)
    to_sole = np.array([[c, s], [-s, c]])              # odom axes -> the support sole's
    e = to_sole @ np.asarray(dcm_disturbance, dtype=float)
    zone = np.asarray(params.dead_zone, dtype=float)
    wanted = params.gain * np.sign(e) * np.maximum(np.abs(e) - zone, 0.0)
    before = to_sole @ np.asarray(previous, dtype=float)
    # the ratchet: per axis, only further from the plan, the same way
    keep = (np.abs(wanted) <= np.abs(before)) | (wanted * before < 0.0)
    offset = np.where(keep, before, wanted)
    outward = 1.0 if landing.side == 'left' else -1.0      # +y of the sole is outward for a left landing
    lateral = (to_sole @ (landing.position - support.position))[1] * outward   # m, the landing's spacing
    offset[0] = min(max(offset[0], -params.max_backward), params.max_forward)
    out = offset[1] * outward
    out = min(max(out, -max(0.0, lateral - min_spacing)), params.max_outward)
    offset[1] = out * outward
    return to_sole.T @ offset
