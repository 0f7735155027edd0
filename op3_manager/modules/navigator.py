"""navigator: walk to a goal pose, standing up first if the robot sits, optionally sitting down
at the end; it owns no joint and drives the stand, walking and sit modules through the
manager's ownership interface, as the sequencer does.

A goal (``NavigationGoal``) is the pose (x, y in m, yaw in rad) of the point between the feet,
in the walking module's ``odom`` frame, or relative to the present stance (``frame='stance'``:
x forward, y to the left of the feet's midpoint). The walk ends when the walking module's
odometry puts the feet within the tolerances of the goal; if it does not, up to
``max_corrections`` short correcting walks follow. ``cancel`` stops after the step under way,
feet together. Progress and the outcome are in ``status()`` (read by the action server).

A ``VelocityCommand`` (velocity_walk.py, from /cmd_vel or ROBOTIS' walking interface) goes to
the walking module, after standing up if the robot sits. Goals and velocity commands do not
fight: the later one wins. A velocity command (not zero) ends a goal under way as preempted,
its walk going on by velocity; a goal stops a walk by velocity (after the step under way) and
then walks.
Parameters: the ``navigation`` section of the walking config.
"""
import math
from dataclasses import dataclass

from op3_manager.errors import CommandRefused
from op3_manager.framework.module import STATUS_ERROR, STATUS_INFO, MotionModule, is_finite_number
from op3_manager.modules.config_params import check_keys, load_module_config
from op3_manager.modules.planner import WalkGoal
from op3_manager.modules.velocity_walk import VelocityCommand
from op3_manager.robot.kinematics import wrap_angle

ACTIVE = ('accepted', 'standing', 'walking', 'sitting')


@dataclass(frozen=True)
class Abort:
    """End the goal under way at once, failed, with ``reason`` (a fall: the fall guard sends it)."""
    reason: str


@dataclass(frozen=True)
class NavigationStatus:
    """A snapshot of the navigator for the action servers (odom frame; m, rad)."""
    goal_id: int
    state: str                 # idle, accepted, standing, walking, sitting, succeeded, preempted, failed, aborted
    reason: str
    goal: tuple                # (x, y, yaw) of the goal, or None
    steps_done: int
    steps_remaining: int
    distance_left: float       # m from the stance to the goal, or None
    final: tuple               # (x, y, yaw) of the stance when the goal ended, or None
    corrections: int
    stance: tuple              # (x, y, yaw) of the feet's midpoint now, or None


@dataclass
class NavigationGoal:
    x: float
    y: float
    yaw: float
    frame: str = 'odom'       # 'odom', or 'stance' (relative to the feet's present midpoint)
    sit_at_end: bool = False


class NavigatorModule(MotionModule):
    def __init__(self, name, config='walking.yaml', overrides=None, stand='stand_module', walk='walking_module',
                 sit='sit_module', leg_joint='l_knee', guard='fall_guard'):
        super().__init__(name)
        config_values = load_module_config(config, overrides)
        p = config_values['navigation']
        check_keys(p, ('position_tolerance', 'yaw_tolerance_deg', 'max_corrections'), 'config/%s navigation' % config)
        self.position_tolerance = float(p['position_tolerance'])
        self.yaw_tolerance = math.radians(float(p['yaw_tolerance_deg']))
        self.max_corrections = int(p['max_corrections'])
        self.names = {'stand': stand, 'walk': walk, 'sit': sit}
        self.leg_joint = leg_joint
        self.guard = guard
        self.goal = None              # the goal in odom: (x, y, yaw)
        self.state = 'idle'
        self.reason = ''
        self.goal_id = 0
        self.corrections = 0
        self.steps_before = 0         # steps of the finished walks of this goal
        self._cancel = False
        self._sit_at_end = False
        self._awaiting = None         # the module whose command's answer we wait for
        self.final = None             # (x, y, yaw) of the stance in odom when the goal ended
        self._velocity = None         # a VelocityCommand not yet passed to the walking module
        self._velocity_age = 0.0      # s since it came
        self.velocity_timeout = float(config_values['velocity_walking']['timeout'])

    def initialize(self, control_cycle_ms, robot):
        super().initialize(control_cycle_ms, robot)
        self.result = {}

    # ----------------------------------------------------------------- interface
    def handle_command(self, command):
        if isinstance(command, VelocityCommand):
            return self._velocity_command(command)
        if isinstance(command, Abort):
            if self.state not in ACTIVE:
                raise CommandRefused('no goal to abort')
            walker = self._walker()
            if self.state == 'walking' and walker is not None:   # the steps of the walk cut short count
                self.steps_before += walker.progress()[0]
                self.final = walker.stance()
            self._finish('aborted', command.reason)
            return 'navigation: goal %d aborted' % self.goal_id
        if command == 'cancel':
            if self.state not in ACTIVE:
                raise CommandRefused('no goal to cancel')
            self._cancel = True
            return 'navigation: cancel requested (goal %d)' % self.goal_id
        if not isinstance(command, NavigationGoal):
            raise CommandRefused('unknown navigation command %r (a NavigationGoal or cancel)' % (command,))
        if self.state in ACTIVE:
            raise CommandRefused('goal %d is still running; cancel it first' % self.goal_id)
        guard = self.peer(self.guard)
        if guard is not None and guard.fallen is not None:
            raise CommandRefused('the robot has fallen (%s): reset it first (/op3/sim/reset)' % guard.fallen)
        values = (command.x, command.y, command.yaw)
        if not all(is_finite_number(v) for v in values):
            raise CommandRefused('the goal (%r, %r, %r) is not a finite pose' % values)
        if command.frame not in ('odom', 'stance'):
            raise CommandRefused('goal frame %r: odom or stance' % command.frame)
        walker = self._walker()
        if walker is None:
            raise CommandRefused('no walking module %r' % self.names['walk'])
        x, y, yaw = (float(v) for v in values)
        if self._velocity is not None or walker.velocity is not None:
            self.publish_status(STATUS_INFO, 'navigation: a goal replaces the walk by velocity (%s)'
                                % (self._velocity or walker.velocity).source)
            self._velocity = None
            if walker.velocity is not None:
                self.send_command(self.names['walk'], 'stop')
        if command.frame == 'stance':
            sx, sy, syaw = walker.stance()
            c, s = math.cos(syaw), math.sin(syaw)
            x, y, yaw = sx + c * x - s * y, sy + s * x + c * y, syaw + yaw
        self.goal = (x, y, wrap_angle(yaw))
        self.goal_id += 1
        self.state, self.reason, self.final = 'accepted', '', None
        self.corrections, self.steps_before = 0, 0
        self._cancel, self._sit_at_end, self._awaiting = False, bool(command.sit_at_end), None
        self._enable_self()
        return 'navigation: goal %d (%.3f, %.3f, %.1f deg) in odom' % (self.goal_id, x, y, math.degrees(self.goal[2]))

    def _velocity_command(self, command):
        guard = self.peer(self.guard)
        if guard is not None and guard.fallen is not None:
            raise CommandRefused('the robot has fallen (%s): reset it first (/op3/sim/reset)' % guard.fallen)
        values = (command.vx, command.vy, command.wz)
        if not all(is_finite_number(v) for v in values):
            raise CommandRefused('velocity %r from %s is not finite' % (values, command.source))
        walker = self._walker()
        if walker is None:
            raise CommandRefused('no walking module %r' % self.names['walk'])
        if self.state in ACTIVE:
            if command.is_zero() and command.timeout:
                return ''                # a zero velocity does not end a goal
            if self.state == 'walking':
                self.steps_before += walker.progress()[0]
                self.final = walker.stance()
            self._finish('preempted', 'preempted by a velocity command from %s' % command.source)
        self._velocity, self._velocity_age = command, 0.0
        self._enable_self()
        return ''

    def _drive(self):
        """Pass the velocity command on: at once to a walk under way, or once the robot stands."""
        command = self._velocity
        self._velocity_age += self.control_cycle
        walker = self._walker()
        if walker.is_running():
            self._velocity = None
            self.send_command(self.names['walk'], command)
            return
        if command.timeout and (command.is_zero() or self._velocity_age > self.velocity_timeout + 1e-9):
            if not command.is_zero():
                self.publish_status(STATUS_INFO, 'navigation: the velocity command from %s is %.2f s old: not started'
                                    % (command.source, self._velocity_age))
            self._velocity = None
            return
        if self._awaiting is not None:
            return
        posture = self._posture()
        if posture == 'standing':
            self._velocity = None
            self._ask('walk', command)
        elif posture == 'sitting':
            self.publish_status(STATUS_INFO, 'navigation: the robot sits; standing up first (velocity from %s)'
                                % command.source)
            self._ask('stand', 'stand')

    def _enable_self(self):
        """The navigator runs only while enabled; it enables itself with its first goal."""
        if not self.enabled:
            self.request_enable(self.name)

    def is_running(self):
        return self.state in ACTIVE

    def stop(self):
        if self.state in ACTIVE:
            self._cancel = True

    def status(self):
        """A NavigationStatus for the action servers: state, goal, progress, outcome (m, rad)."""
        walker = self._walker()
        done, total = (0, 0)
        distance = stance = None
        if walker is not None:
            stance = walker.stance()
        if stance is not None and self.goal is not None:
            if self.state == 'walking':
                done, total = walker.progress()
            distance = math.hypot(self.goal[0] - stance[0], self.goal[1] - stance[1])
        return NavigationStatus(self.goal_id, self.state, self.reason, self.goal, self.steps_before + done,
                                max(total - done, 0), distance, self.final, self.corrections, stance)

    def command_result(self, target, command, ok, text):
        if target != self._awaiting:
            return
        self._awaiting = None
        if ok:
            self.request_enable(target)
        elif self.state in ACTIVE:
            self._finish('failed', '%s refused: %s' % (target, text))

    # ----------------------------------------------------------------- the cycle
    def _walker(self):
        return self.peer(self.names['walk'])

    def _running(self, key):
        return self.peer_running(self.names[key])

    def _posture(self):
        """'standing', 'sitting' (the init squat or after a sit) or 'moving', from who drives
        the legs and whether it still runs."""
        owner = self.owner_of(self.leg_joint)
        if self.peer_running(owner):
            return 'moving'           # the base module's init pose, a stand, a walk or a sit under way
        if owner in (self.names['stand'], self.names['walk']):
            return 'standing'
        return 'sitting'

    def _ask(self, key, command):
        self._awaiting = self.names[key]
        self.send_command(self.names[key], command)

    def process(self, dxls, sensors):
        if self._velocity is not None and self.state not in ACTIVE:
            return self._drive()
        if self.state not in ACTIVE or self._awaiting is not None:
            return
        if self.state == 'accepted':
            if self._cancel:
                return self._finish('preempted', 'cancelled before the walk started')
            posture = self._posture()
            if posture == 'sitting':
                self.state = 'standing'
                self.publish_status(STATUS_INFO, 'navigation: the robot sits; standing up first')
                self._ask('stand', 'stand')
            elif posture == 'standing':
                self._walk()
        elif self.state == 'standing':
            if self._cancel:
                return self._finish('preempted', 'cancelled while standing up')
            posture = self._posture()
            if posture == 'standing':
                self._walk()
            elif posture == 'sitting':   # another module (the start-up init pose) took the legs back
                self._ask('stand', 'stand')
        elif self.state == 'walking':
            if self._cancel and not self._stop_sent:
                self._stop_sent = True
                self.send_command(self.names['walk'], 'stop')
            if not self._running('walk'):
                self._walk_ended()
        elif self.state == 'sitting' and not self._running('sit') and self._posture() == 'sitting':
            self._finish('succeeded', '')

    def _walk(self):
        self.state = 'walking'
        self._stop_sent = False
        self._ask('walk', WalkGoal(*self.goal))

    def _walk_ended(self):
        walker = self._walker()
        self.steps_before += walker.progress()[0]
        x, y, yaw = walker.stance()
        self.final = (x, y, yaw)
        if self._cancel:
            return self._finish('preempted', 'cancelled: stopped after the step under way, feet together')
        dx, dy = self.goal[0] - x, self.goal[1] - y
        dyaw = wrap_angle(self.goal[2] - yaw)
        within = math.hypot(dx, dy) <= self.position_tolerance and abs(dyaw) <= self.yaw_tolerance
        if not within and self.corrections < self.max_corrections:
            self.corrections += 1
            self.publish_status(STATUS_INFO, 'navigation: %.1f mm and %.2f deg from the goal; correcting walk %d'
                                % (1e3 * math.hypot(dx, dy), math.degrees(dyaw), self.corrections))
            return self._walk()
        if not within:
            return self._finish('failed', 'ended %.1f mm and %.2f deg from the goal after %d corrections'
                                % (1e3 * math.hypot(dx, dy), math.degrees(dyaw), self.corrections))
        if self._sit_at_end:
            self.state = 'sitting'
            return self._ask('sit', 'sit')
        self._finish('succeeded', '')

    def _finish(self, state, reason):
        self.state, self.reason = state, reason
        level = STATUS_INFO if state in ('succeeded', 'preempted') else STATUS_ERROR
        why = (': ' + reason) if reason else ''
        self.publish_status(level, 'navigation: goal %d %s%s' % (self.goal_id, state, why))
