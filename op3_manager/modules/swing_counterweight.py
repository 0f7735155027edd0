"""The swing leg as a counterweight: its hip roll abducted against a push toward the support foot.

A push toward the support foot in a single support takes the DCM outward of the support sole,
and no landing can catch it there: the swing foot cannot cross over, and the robot rolls over the
support sole's outer edge with the swing foot in the air (docs/design-notes.md, "The swing leg as
a counterweight"). A foot on its edge takes no ankle torque; what is left is the rest of the
body. Abducting the swing leg, away from the support foot, moves its mass to the other side and
its swing's reaction rolls the body back toward the inner side.

While the disturbance's DCM (disturbance_observer.py: what the robot measures, less the command
of the servos' lag) lies further than ``dead_zone`` outward of the support sole, the swing leg's
hip roll is turned by ``gain`` x the excess, at most ``max_angle``; the angle holds while the
push grows (a ratchet) and, once it no longer asks as much, or in double support, decays with
``release_time``, on the leg it was set on (landed too; the choice of 0.15 s against 0.076 and
0.3 s is in the design notes). Undisturbed walks stay inside the dead zone (their sideways
disturbance reaches 0.9-1.0 cm). Pushes toward the swing foot take the DCM inward: nothing
happens.
Frames: odom for the DCM; body_link for the joint's axis. Units: m, rad, s.
"""
import math
from dataclasses import dataclass

import numpy as np

from op3_manager.robot.kinematics import cross


@dataclass(frozen=True)
class SwingCounterweightParams:
    enabled: bool
    dead_zone: float        # m of the disturbance's DCM outward of the support sole that changes nothing
    gain: float             # rad of hip roll per m of DCM beyond it
    max_angle: float        # rad
    release_time: float     # s: the abduction's decay once the push no longer asks for it


def outward_dcm(dcm_disturbance, support_side, support_yaw):
    """How far (m) the disturbance's DCM (odom (x, y)) lies outward of the ``support_side`` sole
    at ``support_yaw`` (rad): along the sole's +y for a left support, -y for a right one."""
    sideways = -math.sin(support_yaw) * float(dcm_disturbance[0]) + math.cos(support_yaw) * float(dcm_disturbance[1])
    return sideways if support_side == 'left' else -sideways


def abduction_sign(axis, hip_to_sole, away):
    """+1 or -1: the sign of the hip roll turn that moves the sole along ``away`` (all in one
    frame): a turn about ``axis`` moves the sole by axis x hip_to_sole."""
    return 1.0 if float(np.dot(cross(np.asarray(axis, dtype=float), np.asarray(hip_to_sole, dtype=float)),
                                np.asarray(away, dtype=float))) >= 0.0 else -1.0


def hip_roll_links(kin, legs):
    """Each side's hip roll joint: {side: (joint name, link index in ``kin``)} from ``legs``
    ({side: the leg's joint names}, the model's)."""
    return {side: next((name, int(link)) for name, link in zip(names, kin.leg_links[side])
                       if name.split('_', 1)[1] == 'hip_roll')
            for side, names in legs.items()}


def abduction_offset(kin, q, leg, hip_roll_link, angle):
    """The goal offset (rad) of ``leg``'s hip roll joint (its link index ``hip_roll_link`` in
    ``kin``, a robot/kinematics.Kinematics) that abducts the leg by ``angle`` (rad, >= 0) at the
    joints ``q``: its sole moves away from the other sole, along the other sole's y axis."""
    other = 'right' if leg == 'left' else 'left'
    frames = kin.frames(q)
    axis = frames[hip_roll_link, :3, :3] @ kin.axis[hip_roll_link]
    away = frames[kin.sole_index[other], :3, 1] * (1.0 if leg == 'left' else -1.0)
    sole = frames[kin.sole_index[leg], :3, 3]
    return abduction_sign(axis, sole - frames[hip_roll_link, :3, 3], away) * float(angle)


class HeldAbduction:
    """An abduction angle that follows what is asked while that grows and otherwise decays with
    ``release_time`` (s), on the leg it was last asked for; ``dt`` (s) the control cycle."""

    def __init__(self, release_time, dt):
        self.decay = math.exp(-float(dt) / float(release_time)) if release_time > 0.0 else 0.0
        self.reset()

    def reset(self):
        self.angle = 0.0          # rad, the abduction applied
        self.leg = None           # 'left' or 'right': the leg it is applied to

    def hold(self, wanted, leg):
        """This cycle's wanted angle (rad, >= 0) for ``leg``; returns (the leg or None, its angle)."""
        held = self.angle * self.decay
        if wanted > held:
            self.leg, self.angle = leg, float(wanted)
        else:
            self.angle = held
        if self.angle < 1e-4:
            self.angle, self.leg = 0.0, None
        return self.leg, self.angle


class SwingCounterweight(HeldAbduction):
    def __init__(self, params, dt):
        """``params`` a SwingCounterweightParams; ``dt`` (s) the control cycle."""
        super().__init__(params.release_time, dt)
        self.dead_zone = float(params.dead_zone)
        self.gain = float(params.gain)
        self.max_angle = float(params.max_angle)

    def update(self, dcm_disturbance, support_side, support_yaw, single_support):
        """This cycle's disturbance DCM (m, odom (x, y)) and the support sole (side, yaw in rad);
        returns (the leg to abduct or None, its angle in rad, >= 0)."""
        wanted = 0.0
        if single_support:
            excess = outward_dcm(dcm_disturbance, support_side, support_yaw) - self.dead_zone
            wanted = min(self.max_angle, self.gain * max(0.0, excess))
        return self.hold(wanted, 'right' if support_side == 'left' else 'left')


@dataclass(frozen=True)
class TiltLawParams:
    """A law on the torso's tilt (the IMU's): nothing within the dead zone, then gain x the excess, capped."""
    enabled: bool
    dead_zone_deg: float    # deg of the tilt (the standing counterweight's roll, the arms' pitch) that changes nothing
    gain: float             # rad of joint per rad of tilt beyond it
    max_angle: float        # rad


@dataclass(frozen=True)
class StandingCounterweightParams(TiltLawParams):
    release_time: float     # s


class StandingCounterweight(HeldAbduction):
    """Standing (both feet down), a sideways push rolls the robot over one sole's outer edge and
    lifts the other: that leg, on the high side, is abducted against the torso's roll as the IMU
    measures it (its body z axis' sideways component in the world), by ``gain`` x the roll beyond
    the dead zone, at most ``max_angle``, held and released as HeldAbduction."""

    def __init__(self, params, dt):
        super().__init__(params.release_time, dt)
        self.dead_zone = math.radians(float(params.dead_zone_deg))
        self.gain = float(params.gain)
        self.max_angle = float(params.max_angle)

    def update(self, world_from_body):
        """This cycle's torso orientation in the world (3x3, from the IMU); returns (the leg to
        abduct or None, its angle in rad). Rolled toward +y (left) the right leg is the high one."""
        roll = math.asin(max(-1.0, min(1.0, float(world_from_body[1][2]))))
        wanted = min(self.max_angle, self.gain * max(0.0, abs(roll) - self.dead_zone))
        return self.hold(wanted, 'right' if roll > 0.0 else 'left')


@dataclass(frozen=True)
class ArmCounterweightParams(TiltLawParams):
    """The arms' shoulder pitch against the torso's pitch (arm_counterweight_angle)."""


def arm_counterweight_angle(world_from_body, params):
    """Standing, a push forward or backward rocks the robot on its toes or heels as one body: the
    arms turn about the torso's y axis with the pitch the IMU measures (pitched forward, the arms
    go back: their mass behind the edge the robot rocks on), by ``gain`` x the pitch beyond the
    dead zone, at most ``max_angle``. ``world_from_body`` (3x3) the torso's orientation; returns
    rad about body_link's +y (positive: the arms' lower ends go backward)."""
    pitch = math.asin(max(-1.0, min(1.0, float(world_from_body[0][2]))))   # + : the torso's top forward
    excess = max(0.0, abs(pitch) - math.radians(float(params.dead_zone_deg)))
    return math.copysign(min(float(params.max_angle), float(params.gain) * excess), pitch) if excess > 0.0 else 0.0
