"""stand_module and sit_module: the CoM rises from the init squat to the walking height, or
sinks back, along a third-order polynomial (zero velocity at both ends), both feet fixed,
through the kinematic controller; the sit ends in the init pose.

Frames: the left sole is the root; the right sole holds the pose it had relative to it when
the motion started. The CoM moves to the middle of the soles (plus ``com_x_offset``) at
``height`` above the left sole; the torso stays upright. Arms and head hold their goals.
Commands: ``stand`` (stand_module) and ``sit`` (sit_module). While either runs (its motion and
the hold after it) the legs' D gain is lowered as long as the IMU is calm (``QuietHold``), and a
sideways push that rolls the robot onto one sole's edge abducts the other leg against the roll
(``StandingCounterweight``, swing_counterweight.py). Parameters come from config/walking.yaml
(``posture``, ``servo_gains`` and ``kinematic_control``).
"""
import math

import numpy as np

from op3_manager.errors import CommandRefused
from op3_manager.framework.module import STATUS_INFO, DynamixelState, MotionModule
from op3_manager.modules.config_params import apply_servo_gains, check_keys, load_module_config, typed_values
from op3_manager.modules.kinematic_control import KinematicController, TaskTargets
from op3_manager.modules.swing_counterweight import (ArmCounterweightParams, StandingCounterweight,
                                                     StandingCounterweightParams, abduction_offset,
                                                     arm_counterweight_angle, hip_roll_links)
from op3_manager.modules.trajectory import cubic_blend
from op3_manager.robot.kinematics import Kinematics, matrix_from_quaternion, rotation_error, skew


class CoMHeightMotion(MotionModule):
    """Moves the CoM along a cubic between two points, feet fixed (the shared part)."""

    command = None

    def __init__(self, name, duration, height, kinematic_control, com_x_offset=0.0, settle_time=0.5, servo_gains=None,
                 quiet_hold=None, counterweight=None, arm_counterweight=None):
        super().__init__(name)
        self.duration = float(duration)
        self.height = float(height)
        self.com_x_offset = float(com_x_offset)
        self.settle_time = float(settle_time)
        self.kc_params = kinematic_control
        self.servo_gains = servo_gains
        self.quiet_hold = quiet_hold   # {d, gyro_threshold, disturbed_time}: QuietHold's, or None
        self._quiet = None
        self.counterweight_params = counterweight   # a StandingCounterweightParams, or None
        self._counterweight = None
        self.arm_counterweight = arm_counterweight  # an ArmCounterweightParams, or None
        self._abducted = {}            # joint -> the counterweight's goal offset (rad) applied last cycle
        self._imu_rotation = None
        self._motion = None
        self._requested = False
        self._holding = False

    def initialize(self, control_cycle_ms, robot):
        super().initialize(control_cycle_ms, robot)
        self.result = {j.name: DynamixelState() for j in robot.joints}
        self.kin = Kinematics(robot)
        self.ik = KinematicController(robot, self.kc_params, self.kin)
        self.leg_joints = robot.leg_joints
        if self.servo_gains:
            apply_servo_gains(self.result, self.servo_gains['legs'], self.leg_joints)
            if self.quiet_hold:
                self._quiet = QuietHold(self.servo_gains['legs'], self.control_cycle, **self.quiet_hold)
        if self.counterweight_params is not None and self.counterweight_params.enabled:
            self._counterweight = StandingCounterweight(self.counterweight_params, self.control_cycle)
            self._hip_roll_links = hip_roll_links(self.kin, robot.legs)
        # the arm counterweight: each shoulder pitch joint (name, link index)
        self._shoulder_pitch_links = [(name, int(np.nonzero(self.kin.q_index == robot.joint_index[name])[0][0]))
                                      for name in robot.joint_names if name.split('_', 1)[-1] == 'sho_pitch']

    def handle_command(self, command):
        if command != self.command:
            raise CommandRefused('%s understands only %r' % (self.name, self.command))
        self._requested = True
        return '%s: %s in %.1f s' % (self.name, self.command, self.duration)

    def on_module_enable(self):
        self._holding = False
        if self._quiet is not None:
            self._quiet.restart()
        if self._counterweight is not None:
            self._counterweight.reset()
        self._abducted = {}

    def is_running(self):
        return self._requested or self._motion is not None

    def stop(self):
        self._requested = False
        self._motion = None

    def targets(self, q):
        """(CoM target in the left sole frame, torso rotation target) for this motion."""
        raise NotImplementedError

    def final_pose(self, q):
        """Joint goals to blend into after the CoM motion (None: keep the controller's)."""
        return None

    def process(self, dxls, sensors):
        if self._quiet is not None:
            apply_servo_gains(self.result, self._quiet.gains(sensors), self.leg_joints)
        for name, offset in self._abducted.items():    # the motion's own goals, without last cycle's abduction
            self.result[name].goal_position -= offset
        q = np.array([dxls[n].present_position for n in self.robot.joint_names])
        self._move(dxls, q)
        self._abducted = {}
        if sensors and 'imu_qw' in sensors:
            self._counter(q, sensors)

    def _commanded(self, dxls, name):
        """The goal ``name`` was last sent, less the counterweight's offset in it (rad)."""
        return dxls[name].goal_position - self._abducted.get(name, 0.0)

    def _counter(self, q, sensors):
        """The counterweights: the high side's hip roll against the torso's roll, the arms'
        shoulder pitch against its pitch."""
        imu = matrix_from_quaternion([sensors['imu_qx'], sensors['imu_qy'], sensors['imu_qz'], sensors['imu_qw']])
        if self._imu_rotation is None:    # the IMU's axes in body_link's (fixed to the torso: any q gives them)
            self._imu_rotation = self.kin.link_pose(q, self.robot.config['imu_link'])[:3, :3]
        world_from_body = imu @ self._imu_rotation.T
        offsets = {}
        if self._counterweight is not None:
            leg, angle = self._counterweight.update(world_from_body)
            if leg is not None:
                name, link = self._hip_roll_links[leg]
                offsets[name] = abduction_offset(self.kin, q, leg, link, angle)
        if self.arm_counterweight is not None and self.arm_counterweight.enabled and self._motion is None:
            # in the hold only: the stand-up's own pitch would move the arms
            angle = arm_counterweight_angle(world_from_body, self.arm_counterweight)
            if angle != 0.0:
                frames = self.kin.frames(q)
                for name, link in self._shoulder_pitch_links:     # turned about body_link's +y by angle
                    offsets[name] = angle * float((frames[link, :3, :3] @ self.kin.axis[link])[1])
        for name, offset in offsets.items():
            self.result[name].goal_position += offset
            self._abducted[name] = offset

    def _move(self, dxls, q):
        """The motion's goals this cycle (the CoM cubic, the final blend, the hold)."""
        if self._requested:
            self._requested = False
            for name, state in self.result.items():  # arms and head hold where they were going
                state.goal_position = self._commanded(dxls, name)
            task = self.kin.support_task(q, 'left')
            com_goal, torso_goal = self.targets(q)
            self.ik.reset(np.array([dxls[n].goal_position for n in self.robot.joint_names]))
            self._motion = {'t': 0.0, 'com0': task.com.copy(), 'com1': com_goal, 'torso0': task.torso_rotation.copy(),
                            'torso1': torso_goal, 'right': task.swing_pose.copy(), 'final': None}
            self.publish_status(STATUS_INFO, '%s started: CoM height %.3f -> %.3f m'
                                % (self.command, task.com[2], com_goal[2]))
        if self._motion is None:
            if not self._holding:
                for name, state in self.result.items():
                    state.goal_position = self._commanded(dxls, name)
                self._holding = True
            return
        m = self._motion
        m['t'] += self.control_cycle
        if m['t'] <= self.duration:
            s, ds = cubic_blend(m['t'], self.duration)
            com = m['com0'] + s * (m['com1'] - m['com0'])
            vel = ds * (m['com1'] - m['com0'])
            torso = _slerp_rotation(m['torso0'], m['torso1'], s)
            legs = self.ik.step(q, self.control_cycle, TaskTargets('left', np.eye(4), com, vel, m['right'], np.zeros(4),
                                                                   torso_rotation=torso, support_weight=0.5))
            for name, value in zip(self.leg_joints, legs):
                self.result[name].goal_position = float(value)
            return
        final = self.final_pose(q)
        if final is not None and m['t'] <= self.duration + self.settle_time:
            if m['final'] is None:
                m['final'] = {n: self.result[n].goal_position for n in self.leg_joints}
            s, _ = cubic_blend(m['t'] - self.duration, self.settle_time)
            for name in self.leg_joints:
                start = m['final'][name]
                self.result[name].goal_position = start + s * (final[name] - start)
            return
        self._motion = None
        self._holding = True
        self.publish_status(STATUS_INFO, '%s finished' % self.command)


class QuietHold:
    """The legs' gains while a posture module runs: D lowered to ``d`` while the IMU is calm, the
    configured gains (``legs``, {p, i, d} in Dynamixel units) for ``disturbed_time`` s after the
    gyro's norm (rad/s, imu_link axes) last exceeded ``gyro_threshold``. Standing still, the legs'
    D on the encoders' single-tick flips makes the servos buzz (the ground's push scatters by
    2 mm); a push needs the full D at once (a backward push of 1.6 N s is survived with D 3000,
    not with 2000 throughout). The gyro sees a push within a cycle or two. Lowered for the module's
    motion too: a buzz that started at the full D goes on at the lower one."""

    def __init__(self, legs, control_cycle, d, gyro_threshold, disturbed_time):
        self.disturbed = dict(legs)
        self.quiet = dict(legs, d=int(d))
        self.gyro_threshold = float(gyro_threshold)
        self.disturbed_cycles = max(int(round(float(disturbed_time) / float(control_cycle))), 1)
        self.restart()

    def restart(self):
        """A new hold: calm until the gyro says otherwise."""
        self._disturbed_left = 0   # cycles of the configured gains still to come

    def gains(self, sensors):
        """This cycle's leg gains from the IMU's gyro (``sensors``: gyro_x, gyro_y, gyro_z rad/s);
        without a gyro reading, the configured gains (calm cannot be told from disturbed)."""
        try:
            rate = math.sqrt(sensors['gyro_x'] ** 2 + sensors['gyro_y'] ** 2 + sensors['gyro_z'] ** 2)
        except KeyError:
            return self.disturbed
        if rate > self.gyro_threshold:
            self._disturbed_left = self.disturbed_cycles
        elif self._disturbed_left:
            self._disturbed_left -= 1
        return self.disturbed if self._disturbed_left else self.quiet


def _posture_params(config, overrides, which):
    c = load_module_config(config, overrides)
    p = c['posture']
    check_keys(p, ('stand_duration', 'sit_duration', 'settle_time', 'com_x_offset', 'quiet_hold', 'counterweight',
                   'arm_counterweight'), 'config/%s posture' % config)
    quiet = p['quiet_hold']
    if quiet is not None:
        check_keys(quiet, ('d', 'gyro_threshold', 'disturbed_time'), 'config/%s posture.quiet_hold' % config)
    return dict(duration=p['%s_duration' % which], height=c['walking']['lip_height'],
                kinematic_control=c['kinematic_control'], com_x_offset=p['com_x_offset'], settle_time=p['settle_time'],
                servo_gains=c['servo_gains'], quiet_hold=quiet,
                counterweight=StandingCounterweightParams(**typed_values(
                    StandingCounterweightParams, p['counterweight'], 'config/%s posture.counterweight' % config)),
                arm_counterweight=ArmCounterweightParams(**typed_values(
                    ArmCounterweightParams, p['arm_counterweight'], 'config/%s posture.arm_counterweight' % config)))


class StandModule(CoMHeightMotion):
    """Parameters: config (a YAML file of config/, default walking.yaml), overrides (dict)."""
    command = 'stand'

    def __init__(self, name, config='walking.yaml', overrides=None):
        super().__init__(name, **_posture_params(config, overrides, 'stand'))

    def targets(self, q):
        task = self.kin.support_task(q, 'left')
        middle = 0.5 * task.swing_pose[:3, 3]
        return np.array([middle[0] + self.com_x_offset, middle[1], self.height]), np.eye(3)


class SitModule(CoMHeightMotion):
    """Parameters: config (a YAML file of config/, default walking.yaml), overrides (dict)."""
    command = 'sit'

    def __init__(self, name, config='walking.yaml', overrides=None):
        super().__init__(name, **_posture_params(config, overrides, 'sit'))

    def targets(self, q):
        init = self.robot.init_pose()
        task = self.kin.support_task(init, 'left')
        return task.com.copy(), task.torso_rotation.copy()

    def final_pose(self, q):
        init = self.robot.init_pose()
        return {n: init[self.robot.joint_index[n]] for n in self.leg_joints}


def _slerp_rotation(r0, r1, s):
    """Rotation s of the way from r0 to r1 (geodesic)."""
    w = rotation_error(r1, r0) * s
    angle = np.linalg.norm(w)
    if angle < 1e-12:
        return r0.copy()
    k = w / angle
    kx = skew(k)
    return (np.eye(3) + np.sin(angle) * kx + (1 - np.cos(angle)) * kx @ kx) @ r0
