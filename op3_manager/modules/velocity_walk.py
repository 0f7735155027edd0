"""Walking by velocity: footsteps generated online from a commanded planar velocity.

A ``VelocityCommand`` is a body velocity in ``base_footprint`` (the feet's midpoint, x forward,
y to the left; m/s, and rad/s counter-clockwise about z), as geometry_msgs/Twist carries it on
/cmd_vel. Each step of period T = t_ss + t_ds realises one period of that velocity, relative to
the support foot (x forward, y towards the swing side):

- forward: the swing foot lands ``vx T`` ahead of the support foot (the feet's midpoint then
  advances ``vx T`` a step);
- sideways: the foot on the side of the motion steps out ``2 |vy| T`` beyond the nominal foot
  spacing, the other one closes to the spacing (the midpoint moves ``|vy| T`` a step on average);
- turning: the foot on the side of the turn opens by ``a``, the other one follows turned
  ``b`` beyond it (toes in), ``a + b = 2 |wz| T``, ``b`` at most half the turn limit (the
  planner's rule against crossing feet).

Each step is then clipped to the step limits (planner.limited_step). A command the limits
cannot realise is scaled down as a whole, keeping its direction (``saturate``): with the
ellipsoid step shape, the three parts' shares of their limits have a norm of at most 1.
Parameters: the ``velocity_walking`` section of the walking config.
"""
import math
from dataclasses import dataclass, replace

from op3_manager.modules.config_params import check_keys
from op3_manager.modules.footsteps import Footstep
from op3_manager.modules.planner import StepLimits, limited_step
from op3_manager.robot.kinematics import wrap_angle


@dataclass(frozen=True)
class VelocityCommand:
    """vx, vy (m/s) and wz (rad/s) in base_footprint. ``source`` names the sender in messages;
    ``timeout`` False: the walk goes on until a stop even without new commands and a zero
    command walks in place (ROBOTIS' walking interface); True: /cmd_vel's rules (a zero command,
    or none for the configured timeout, stops the walk)."""
    vx: float
    vy: float
    wz: float
    source: str = '/cmd_vel'
    timeout: bool = True

    def is_zero(self):
        return self.vx == 0.0 and self.vy == 0.0 and self.wz == 0.0

    def scaled(self, factor):
        return replace(self, vx=self.vx * factor, vy=self.vy * factor, wz=self.wz * factor)

    def describe(self):
        return '(%.3f m/s, %.3f m/s, %.3f rad/s)' % (self.vx, self.vy, self.wz)


@dataclass(frozen=True)
class VelocityWalkParams:
    t_ss: float            # s, single support of a velocity walk's steps
    t_ds: float            # s, double support
    t_initial_ds: float    # s, before the first step
    t_final_ds: float      # s, after the closing step
    timeout: float         # s without a command after which a /cmd_vel walk stops
    heading_hold: dict     # p (1/s), i (1/s^2): turn rate added for the heading lost while not turning (IMU yaw)
    stride_feedback: dict  # min_step (m), max_gain, filter: the forward velocity scaled by planned / measured steps
    limits: StepLimits     # the steps' limits (the planner's, with this section's own strides)

    @property
    def period(self):
        return self.t_ss + self.t_ds

    @classmethod
    def from_config(cls, section, planner_section):
        """From the ``velocity_walking`` section and the planner's (spacing, shape); every key
        of the section is required."""
        where = 'config/walking.yaml velocity_walking'
        check_keys(section, tuple(cls.__dataclass_fields__), where)
        check_keys(section['limits'], ('forward', 'backward', 'sideways', 'turn'), where + '.limits')
        check_keys(section['heading_hold'], ('p', 'i'), where + '.heading_hold')
        check_keys(section['stride_feedback'], ('min_step', 'max_gain', 'filter'), where + '.stride_feedback')
        limits = dict(planner_section)
        limits.update(section['limits'])
        gains = {name: {k: float(v) for k, v in section[name].items()} for name in ('heading_hold', 'stride_feedback')}
        return cls(float(section['t_ss']), float(section['t_ds']), float(section['t_initial_ds']),
                   float(section['t_final_ds']), float(section['timeout']), gains['heading_hold'],
                   gains['stride_feedback'], StepLimits.from_config(limits))

    def max_velocity(self):
        """The largest (forward, backward, sideways, turn) speeds the limits allow, each alone
        (m/s, m/s, m/s, rad/s)."""
        t, lim = self.period, self.limits
        return lim.forward / t, lim.backward / t, lim.sideways / (2.0 * t), 1.5 * lim.turn / (2.0 * t)


def saturate(command, params):
    """(the command within the step limits, whether it had to be scaled down)."""
    t, lim = params.period, params.limits
    parts = [command.vx * t / (lim.forward if command.vx >= 0.0 else lim.backward),
             2.0 * abs(command.vy) * t / lim.sideways,
             2.0 * abs(command.wz) * t / (1.5 * lim.turn)]
    if lim.step_shape == 'ellipsoid':
        norm = math.sqrt(sum(p * p for p in parts))
    else:
        norm = max(abs(p) for p in parts)
    if norm <= 1.0 + 1e-9:
        return command, False
    return command.scaled(1.0 / norm), True


def first_swing(command, default='left'):
    """The foot that leads: the one on the side of the turn, else of the sideways motion."""
    if command.wz != 0.0:
        return 'left' if command.wz > 0.0 else 'right'
    if command.vy != 0.0:
        return 'left' if command.vy > 0.0 else 'right'
    return default


def next_step(support, swing_side, command, period, limits):
    """The landing Footstep of ``swing_side`` realising one step of ``command`` from ``support``."""
    sign = 1.0 if swing_side == 'left' else -1.0
    fx = command.vx * period
    lateral = limits.foot_spacing
    if command.vy * sign > 0.0:
        lateral += 2.0 * abs(command.vy) * period
    total = 2.0 * command.wz * period          # the turn of two steps
    inner = math.copysign(min(abs(total) / 2.0, limits.turn / 2.0), total)
    turn = (total - inner) if command.wz * sign > 0.0 else inner
    # the lateral offset is taken half-way through the turn: the feet turn about their midpoint
    heading = support.yaw + 0.5 * turn
    c, s = math.cos(heading), math.sin(heading)
    fy = sign * lateral
    wanted = Footstep(swing_side, support.x + c * fx - s * fy, support.y + s * fx + c * fy,
                      wrap_angle(support.yaw + turn))
    return limited_step(support, wanted, swing_side, limits)


def velocity_steps(feet, swing_side, command, period, limits, count):
    """``count`` landing Footsteps, alternating from ``swing_side``, from ``feet`` (side ->
    Footstep, the feet as they stand before the first of them)."""
    feet = dict(feet)
    steps = []
    for _ in range(int(count)):
        support = feet['right' if swing_side == 'left' else 'left']
        step = next_step(support, swing_side, command, period, limits)
        steps.append(step)
        feet[swing_side] = step
        swing_side = support.side
    return steps
