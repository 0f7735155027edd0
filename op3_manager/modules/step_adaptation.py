"""Step adaptation: the landing of the step under way moved by the measured disturbance.

A push the ankle cannot absorb moves the DCM away from the plan's. When the disturbance's DCM
(disturbance_observer.py: the measured CoM against the command of the servos' lag) leaves a
dead zone around zero, the swing foot's landing moves along it by ``gain`` x the excess: toward
the side the robot is pushed to, so that the new support catches the DCM there; the MPC
re-plans the CoM over the moved foot. Only in the first ``until`` share of a single support
(a later change cannot be stepped); after ``late_from`` of it only a landing not moved yet, and
only for a push still arriving (``LatePushGate``: the sideways DCM growing faster than
``late_rate``). A push late in a swing is caught by moving its landing while the foot comes
down; a moderate push that the DCM shows only late is caught by the landing as planned (moved
late, it tilts the torso twice as much), and a landing a push moved early settles as before
(moved on late, a 2.0 N s push at 55 % of a support falls). Never back toward the plan within a
step (a ratchet: the DCM's disturbance shrinks as the plan follows it), within the step limits:
forward, backward, outward beyond the landing's own place, and inward no closer to the support
foot than the planner's minimum spacing. The ``rest_steps`` steps after a moved landing are not moved: the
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
    late_from: float        # share of the single support after which only a landing not moved yet moves, for a
    #                         push still arriving
    late_rate: float        # m/s: the sideways DCM's size growing faster than this (LatePushGate)
    late_rate_cycles: int   # control cycles over which that growth is measured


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


class LatePushGate:
    """Whether a push is still arriving: the size of the disturbance's sideways DCM (the support
    sole's y axis) growing faster than ``rate`` (m/s) over the last ``cycles`` control cycles of
    ``dt`` s. A push late in a swing shows so (walking forward, 2.0 N s at 80 % of a support:
    0.7 m/s), a moderate earlier one only as a slow growth toward the landing (1.0 N s at 55 %:
    0.28 m/s)."""

    def __init__(self, rate, cycles, dt):
        self.rate = float(rate)
        self.cycles = max(int(cycles), 1)
        self.dt = float(dt)
        self._sizes = []          # m: the last cycles + 1 sideways sizes, oldest first

    def observe(self, dcm_disturbance, support_yaw):
        """This cycle's disturbance DCM (m, odom (x, y)), the support sole at ``support_yaw`` (rad)."""
        x, y = float(dcm_disturbance[0]), float(dcm_disturbance[1])
        sideways = -math.sin(support_yaw) * x + math.cos(support_yaw) * y
        self._sizes.append(abs(sideways))
        del self._sizes[:-self.cycles - 1]

    def arriving(self):
        """Whether the sideways DCM grew faster than the rate over the window (False until it is full)."""
        if len(self._sizes) <= self.cycles:
            return False
        return (self._sizes[-1] - self._sizes[0]) / (self.cycles * self.dt) > self.rate
