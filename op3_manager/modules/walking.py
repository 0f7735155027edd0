"""walking_module: IS-MPC gait generation, swing-foot trajectories and kinematic control.

Frames: the odometry frame (``odom``) is fixed when the module first sees the robot: origin
between the feet, x along the left sole, z up, the ground at z = 0; it persists from walk to
walk. Footsteps, ZMP and CoM references are expressed there; the kinematic controller works
in the support sole's frame, using the support foot's odom pose. Units: m, rad, s.

Each cycle: the ZMP box of the horizon from the plan (the support foot's box in single support,
moving between the feet in double support), the IS-MPC of both axes (lip_mpc.py), the LIP
integrated over one sample with the first ZMP -> the CoM reference (position, velocity); the
swing foot's pose from swing.py; the kinematic controller -> leg goals; the arms swing at the
gait frequency, opposite to the legs. With the IMU: gyro damping on the leg goals
(gyro_damping.py), and the step adaptation (step_adaptation.py): before the MPC, the disturbance
(disturbance_observer.py) may move the landing under way, and a swing sole measured on the
ground early is held there; a push toward the support foot abducts the swing leg
(swing_counterweight.py).
Commands: ``start`` (the configured straight walk from the current stance: the sequencer's
demonstration), ``stop`` (finish the current step, close the feet, stop); a ``WalkGoal``
(planner.py: walk to a pose in odom), refused with the planner's reason when it cannot be
planned; a ``VelocityCommand`` (velocity_walk.py: footsteps generated online from a velocity in
base_footprint, re-planned at every phase so that a new command shapes the next step not yet
begun; a zero command, or none for ``velocity_walking.timeout``, stops the walk; a velocity
command during a walk to a goal replaces the goal's remaining steps).
Odometry (``odometry``, leg_odometry.py): the torso's odom pose from the leg chain of the foot
on the ground (at its odom pose as measured when it landed) and the IMU's orientation, its yaw
taken relative to the IMU's yaw when odom was fixed; each cycle of a walk the support sole's
position from the slip observer (slip_observer.py), which lets it slide only after a push.
"""
import math
from dataclasses import dataclass, field, replace

import numpy as np

from op3_manager.errors import CommandRefused
from op3_manager.framework.module import STATUS_INFO, STATUS_WARN, DynamixelState, MotionModule
from op3_manager.modules.ankle_zmp_control import AnkleZmpControl, estimated_zmp
from op3_manager.modules.arm_swing import arm_swing
from op3_manager.modules.config_params import apply_servo_gains, load_module_config
from op3_manager.modules.dcm_stabilizer import DcmStabilizer
from op3_manager.modules.disturbance_observer import DisturbanceObserver
from op3_manager.modules.footsteps import (GaitPlan, blend_angle, discounted_tails, gait_plan,
                                           sampled_zmp_boxes_and_centres, straight_plan, warm_up_walks)
from op3_manager.modules.gyro_damping import GyroDamping
from op3_manager.modules.kinematic_control import KinematicController, TaskTargets
from op3_manager.modules.leg_odometry import LegOdometry
from op3_manager.modules.lip_mpc import LipModel, LipMpc
from op3_manager.modules.planner import PlanningError, StepLimits, WalkGoal, foot_beside, plan_to_goal
from op3_manager.modules.slip_observer import SlipObserver
from op3_manager.modules.swing_counterweight import SwingCounterweight, abduction_offset, hip_roll_links
from op3_manager.modules.step_adaptation import LatePushGate, MovedStep, landing_offset
from op3_manager.modules.state_estimation import CoMEstimator, compiled_measured_com, measured_com
from op3_manager.modules.swing import swing_pose
from op3_manager.modules.torso_levelling import TorsoLevelling
from op3_manager.modules.velocity_walk import (VelocityCommand, VelocityWalkParams, first_swing, saturate,
                                               velocity_steps)
from op3_manager.modules.walking_params import WalkingParams
from op3_manager.robot.geometry import pose_matrix, yaw_matrix
from op3_manager.robot.kinematics import Kinematics, matrix_from_quaternion, wrap_angle, yaw_of


@dataclass(frozen=True)
class WalkingSample:
    """One cycle of a walk, for the summary and the topics (odom frame; m, s)."""
    t: float                   # s since the walk started
    zmp_reference: np.ndarray  # (2,) the ZMP box's centre
    zmp_command: np.ndarray    # (2,) the MPC's first ZMP
    com_reference: np.ndarray  # (3,) the LIP's CoM
    phase: str                 # 'ss' or 'ds'
    step: int                  # the step the phase belongs to (-1: before the first, after the last)


@dataclass
class WalkState:
    """The state of one walk, made when it starts (odom frame; m, s, rad)."""
    arm_home: dict                  # the shoulders' pitch goals when the walk started
    t: float = 0.0                  # s since the walk started
    cycle: int = 0
    feet: dict = None               # side -> 4x4 odom pose of each sole the controller works from
    lip_state: list = None          # per axis (x, y): the MPC's LIP state (position, velocity)
    last_zmp: np.ndarray = None     # (2,) the last ZMP applied
    com_height: float = 0.0         # m
    unsolved: int = 0               # MPC solves that did not converge
    estimator: CoMEstimator = None
    estimated: tuple = None         # this cycle's estimate (position, velocity), when one is used
    observer: DisturbanceObserver = None   # with step adaptation, the DCM stabilizer or the counterweight
    observed_root: str = None       # the sole the observer's measured CoM was last rooted at
    disturbance: object = None      # this cycle's Disturbance (the observer's)
    stabilizer: DcmStabilizer = None   # with dcm_stabilizer
    ankle_zmp: AnkleZmpControl = None  # with ankle_zmp_control
    counterweight: SwingCounterweight = None   # with swing_counterweight
    measured_com: tuple = None      # ((cycle, root side), (3,) odom m): the measured CoM, once a cycle
    adapted: dict = field(default_factory=dict)          # step index -> its MovedStep
    late_push: LatePushGate = None  # with step adaptation: whether a push is still arriving
    late_steps: set = field(default_factory=set)         # the steps a late push opened after late_from
    early_touchdown: dict = field(default_factory=dict)  # step index -> the swing sole's odom pose (4x4) held
    #                                                      from its early touch-down
    down_cycles: int = 0            # consecutive cycles the swing sole has been measured down early
    reported: set = field(default_factory=set)           # the moved steps told on /robotis/status
    touchdown: tuple = None         # (the double support, the landed sole's pose) once it began
    done_at: float = None           # s: when the plan's time ran out (the settle before done)
    sample_base: int = 0            # the cycle of the first ZMP sample kept
    zmp_references: object = None   # lip_mpc.BlockedReferences: the plan's ZMP boxes and tails from sample_base on
    replanned_phase: int = None     # walks by velocity: the phase whose first cycle last re-planned
    plan_velocity: object = None    # the VelocityCommand the steps not yet begun were made from
    heading_goal: float = None      # rad, the heading held while no turn is commanded
    heading_integral: float = 0.0   # rad s
    stride_gain: float = 1.0        # planned over measured advance of the steps


class WalkingModule(MotionModule):
    """Parameters: config (a YAML file of config/, default walking.yaml), overrides (dict)."""

    def __init__(self, name, config='walking.yaml', overrides=None):
        super().__init__(name)
        c = load_module_config(config, overrides)
        self.p = WalkingParams.from_config(c['walking'])
        self.kc_params = c['kinematic_control']
        self.servo_gains = c.get('servo_gains')
        self.limits = StepLimits.from_config(c['planner'])
        self.velocity_params = VelocityWalkParams.from_config(c['velocity_walking'], c['planner'])
        self.velocity = None          # the VelocityCommand the walk follows (None: a planned walk)
        self._pending_velocity = None
        self._velocity_age = 0.0      # s of robot time since the last velocity command
        self._saturated = False       # the last velocity command was beyond the step limits
        self.plan = None
        self.walk = None           # the WalkState of the walk under way (or the last one)
        self.finished_plan = None  # the last walk's plan once it is done
        self.walk_id = 0           # counts the walks started (a stop's shortened plan keeps its walk's id)
        # odometry's feet: side -> 4x4 odom pose of each sole, each landing measured (leg chain and
        # IMU yaw) whatever feet the controller works from; kept from walk to walk
        self.odom = None              # LegOdometry (initialize), kept from walk to walk
        self.mpc = None               # LipMpc (initialize)
        self._pending_plan = None
        self._start_requested = False
        self._stop_requested = False
        self.log = []             # a WalkingSample per cycle (for the summary and the topics)

    def initialize(self, control_cycle_ms, robot):
        super().initialize(control_cycle_ms, robot)
        self.result = {j.name: DynamixelState() for j in robot.joints}
        self.kin = Kinematics(robot)
        compiled_measured_com()   # its kernel built, checked and loaded here, not in the first walking cycle
        p = self.p
        slip = SlipObserver(p.slip_observer, self.control_cycle) if p.slip_observer.enabled else None
        self.odom = LegOdometry(self.kin, robot.config['imu_link'], slip)
        self.ik = KinematicController(robot, self.kc_params, self.kin)
        if self.servo_gains:   # the legs' gains, the walk's own over them
            apply_servo_gains(self.result, dict(self.servo_gains['legs'], **(self.servo_gains.get('walking') or {})),
                              robot.leg_joints)
        self.lip = LipModel(p.lip_height, p.gravity, self.control_cycle)
        self.horizon = p.horizon
        self.mpc = LipMpc(self.lip, self.horizon, p.mpc_blocks, p.beta, max_iter=p.mpc_max_iter,
                          max_iter_inner=p.mpc_max_iter_inner)
        self.mpc.warm_up(warm_up_walks(p, self.limits.foot_spacing, self.control_cycle, self.horizon, self.mpc.decay))
        self.box = np.asarray(p.zmp_box, dtype=float)
        self.gyro_damping = GyroDamping(self.kin, p.gyro_damping.gains) if p.gyro_damping.enabled else None
        self.torso_levelling = TorsoLevelling(p.torso_levelling) if p.torso_levelling.enabled else None
        # ankle ZMP control: each side's ankle joints (name, link index), the robot's weight (N)
        self._ankle_links = {side: [(name, int(link)) for name, link in zip(names, self.kin.leg_links[side])
                                    if name.split('_', 1)[1] in ('ank_pitch', 'ank_roll')]
                             for side, names in robot.legs.items()}
        # the swing counterweight: each side's hip roll joint (name, link index)
        self._hip_roll_links = hip_roll_links(self.kin, robot.legs)
        self._weight = robot.total_mass * p.gravity
        self._imu_rotation = None     # 3x3: imu_link's axes in body_link's (fixed to it)

    @property
    def t(self):
        """s since the walk under way (or the last one) started."""
        return self.walk.t if self.walk is not None else 0.0

    def on_module_disable(self):
        """The module lost its joints (a safety stop took them at once): the walk is abandoned."""
        if self.plan is not None:
            done, total = self.progress()
            self.publish_status(STATUS_WARN, 'walking: abandoned after %d of %d steps: the module lost its joints'
                                % (done, total))
            self.finished_plan, self.plan = self.plan, None
        self._start_requested = self._stop_requested = False
        self.velocity = self._pending_velocity = None

    def reset_odometry(self, settle_calls=30):
        """The world put the robot somewhere else (a simulation reset): odom is fixed again where
        the feet stand, as at start-up, over the next ``settle_calls`` odometry calls (the joints
        read in the cycle of the reset are still the old pose's)."""
        self.odom.reset(settle_calls)

    def close(self):
        """Free the QP solver (a compiled object) before the interpreter ends."""
        if self.mpc is not None:
            self.mpc.close()
        self.mpc = None

    # ----------------------------------------------------------------- interface
    def handle_command(self, command):
        if isinstance(command, WalkGoal):
            return self._walk_to(command)
        if isinstance(command, VelocityCommand):
            return self._velocity_command(command)
        if command == 'start':
            if self.plan is not None or self._start_requested:
                raise CommandRefused('already walking')
            self._start_requested = True
            self._pending_plan = self._pending_velocity = None
            return 'walking: start'
        if command == 'stop':
            if self.plan is None and not self._start_requested:
                raise CommandRefused('not walking')
            if self.plan is None:          # asked to start and to stop in the same cycle
                self._start_requested = False
                self._pending_plan = self._pending_velocity = None
                return 'walking: the walk asked for is not started'
            self._stop_requested = True
            self.velocity = None
            return 'walking: stop after the current step'
        raise CommandRefused('unknown walking command %r (start, stop)' % command)

    def is_running(self):
        return self.plan is not None or self._start_requested

    def stop(self):
        if self.plan is not None:
            self._stop_requested = True
            self.velocity = None

    def _velocity_command(self, command):
        """Start, steer or stop a walk by velocity (see the module's docstring)."""
        values = (command.vx, command.vy, command.wz)
        if not all(isinstance(v, (int, float)) and math.isfinite(v) for v in values):
            raise CommandRefused('velocity %r is not finite' % (values,))
        command, saturated = saturate(command, self.velocity_params)
        if saturated and not self._saturated:
            vx, vb, vy, wz = self.velocity_params.max_velocity()
            self.publish_status(STATUS_WARN, 'walking: %s velocity beyond the step limits (forward %.3f, backward '
                                '%.3f, sideways %.3f m/s, turning %.3f rad/s, combined within their ellipsoid): '
                                'saturated to %s' % (command.source, vx, vb, vy, wz, command.describe()))
        self._saturated = saturated
        stops = command.is_zero() and command.timeout
        if self.plan is None:
            if self._start_requested and self._pending_plan is None and self._pending_velocity is not None:
                if stops:                  # the walk asked for has not begun: it will not
                    self._start_requested, self._pending_velocity = False, None
                else:
                    self._pending_velocity = command
                return ''
            if self._start_requested:
                raise CommandRefused('a walk is about to start')
            if stops:
                return ''
            if not self.odom.seen():
                raise CommandRefused('the robot has not been seen yet (no odometry)')
            self._pending_velocity, self._pending_plan = command, None
            self._start_requested = True
            self._velocity_age = 0.0
            return 'walking: velocity walk %s from %s' % (command.describe(), command.source)
        if stops:
            if self.velocity is None:
                return ''
            self.velocity = None
            self._stop_requested = True
            return 'walking: zero velocity from %s: stopping after the step under way' % command.source
        self._velocity_age = 0.0
        if self.velocity is None:          # a planned walk (or one stopping) follows the velocity from now
            self.velocity = command
            self.walk.heading_goal = None
            self._stop_requested = False
            self.walk.replanned_phase = None
            return 'walking: the walk follows the velocity %s from %s from the next step' % (
                command.describe(), command.source)
        self.velocity = command
        return ''

    def _walk_to(self, goal):
        """Plan a walk to ``goal`` (a WalkGoal in odom) from the present stance; raises
        CommandRefused with the planner's reason when it cannot."""
        if self.plan is not None or self._start_requested:
            raise CommandRefused('already walking')
        if not self.odom.seen():
            raise CommandRefused('walk_to: the robot has not been seen yet (no odometry)')
        left, right = self.odom.start_feet(self.odom.last_q)
        try:
            steps = plan_to_goal(left, right, (goal.x, goal.y, goal.yaw), self.limits)
        except PlanningError as exc:
            raise CommandRefused('walk_to (%.3f, %.3f, %.1f deg): %s'
                                 % (goal.x, goal.y, math.degrees(goal.yaw), exc)) from exc
        if not steps:
            raise CommandRefused('walk_to (%.3f, %.3f, %.1f deg): the feet are already there'
                             % (goal.x, goal.y, math.degrees(goal.yaw)))
        self._pending_plan = gait_plan(left, right, steps, self.p)
        self._start_requested = True
        return 'walking: to (%.3f, %.3f, %.1f deg) in %d steps' % (goal.x, goal.y, math.degrees(goal.yaw), len(steps))

    # ----------------------------------------------------------------- odometry
    def stance(self):
        """(x, y, yaw) in odom of the point between the soles, as odometry has the feet."""
        return self.odom.stance()

    def progress(self):
        """(steps done, steps planned) of the walk under way or the last one."""
        plan = self.plan or self.finished_plan
        if plan is None:
            return 0, 0
        if self.plan is None:
            return len(plan.steps), len(plan.steps)
        phase = plan.phase_at(self.walk.t)
        if phase.step_index < 0:
            done = 0 if phase is plan.phases[0] else len(plan.steps)
        else:
            done = phase.step_index + (1 if phase.kind == 'ds' else 0)
        return done, len(plan.steps)

    def odometry(self, q, imu_quaternion=None):
        """The torso's (body_link's) 4x4 pose in odom (leg_odometry.py) from the measured joints
        q (rad, model order) and the IMU's orientation (x, y, z, w of imu_link in its own world
        frame; None: the leg chain's), through the sole on the ground (the walk's root foot,
        else the left one)."""
        side = self._root(self.plan.phase_at(self.walk.t))[0].side if self.plan is not None else 'left'
        return self.odom.torso_pose(q, imu_quaternion, side)

    # ----------------------------------------------------------------- the cycle
    def _q(self, dxls):
        return np.array([dxls[n].present_position for n in self.robot.joint_names])

    def _start(self, dxls):
        q_goal = np.array([dxls[n].goal_position for n in self.robot.joint_names])
        for name, state in self.result.items():
            state.goal_position = dxls[name].goal_position
        self.walk = WalkState(arm_home={n: dxls[n].goal_position for n in ('l_sho_pitch', 'r_sho_pitch')})
        if self._pending_plan is not None:
            self.plan, self._pending_plan = self._pending_plan, None
        elif self._pending_velocity is not None:
            left, right = self.odom.start_feet(q_goal)
            self.velocity, self._pending_velocity = self._pending_velocity, None
            self.plan = self._velocity_plan(left, right, self.velocity)
        else:
            left, right = self.odom.start_feet(q_goal)
            self.plan = straight_plan(left, right, self.p)
        self.walk_id += 1
        # the feet's odom poses the controller works from: the plan's, or with footstep_feedback
        # 'measured', each landing as the measured leg chain reports it
        self.walk.feet = {'left': self.plan.left.pose(), 'right': self.plan.right.pose()}
        self.odom.feet = {side: pose.copy() for side, pose in self.walk.feet.items()}
        self.odom.restart_slip()
        self.ik.reset(q_goal)
        com = (self.walk.feet['left'] @ np.append(self.kin.support_task(q_goal, 'left').com, 1.0))[:3]
        self.walk.lip_state = [np.array([com[0], 0.0]), np.array([com[1], 0.0])]
        self.walk.last_zmp = np.array([com[0], com[1]])
        self.walk.com_height = self.p.lip_height
        self.walk.t = 0.0
        self.walk.cycle = 0
        self.walk.unsolved = 0
        self.walk.estimator = CoMEstimator(self.lip.eta, self.control_cycle, self.p.measured_velocity_filter,
                                           self.p.bias_time_constant)
        if self.p.step_adaptation.enabled or self.p.dcm_stabilizer.enabled or self.p.swing_counterweight.enabled:
            # each follows its disturbance
            o = self.p.observer
            self.walk.observer = DisturbanceObserver(self.lip.eta, self.control_cycle, o.lag_cycles,
                                                     o.velocity_filter, o.bias_time_constant)
        if self.p.step_adaptation.enabled:
            a = self.p.step_adaptation
            self.walk.late_push = LatePushGate(a.late_rate, a.late_rate_cycles, self.control_cycle)
        if self.p.dcm_stabilizer.enabled:
            self.walk.stabilizer = DcmStabilizer(self.p.dcm_stabilizer, self.control_cycle)
        if self.p.swing_counterweight.enabled:
            self.walk.counterweight = SwingCounterweight(self.p.swing_counterweight, self.control_cycle)
        if self.p.ankle_zmp_control.enabled:
            self.walk.ankle_zmp = AnkleZmpControl(self.p.ankle_zmp_control, self.control_cycle,
                                                  self.kc_params['deflection_compensation']['stiffness'])
        self._sample_plan(0)
        self.walk.replanned_phase = 0
        self.walk.touchdown = None
        self.walk.done_at = None
        self.publish_status(STATUS_INFO, 'walking: %d steps planned, %.2f s'
                            % (len(self.plan.steps), self.plan.duration))

    def _apply_stop(self):
        """Keep the steps up to the one under way, then one closing step if the feet are not
        side by side: the walk ends with the feet together."""
        self._stop_requested = False
        phase = self.plan.phase_at(self.walk.t)
        if phase is self.plan.phases[-1]:
            return  # already closing
        keep = phase.step_index + 1 if phase.step_index >= 0 else 0
        steps = list(self.plan.steps[:keep])
        feet = self.plan.feet_after(keep)
        support = steps[-1].side if steps else self.plan.first_support
        if steps:
            swing = 'right' if support == 'left' else 'left'
            beside = foot_beside(feet[support], swing, self.limits.foot_spacing)
            if np.hypot(beside.x - feet[swing].x, beside.y - feet[swing].y) > 1e-6 or \
                    abs(wrap_angle(beside.yaw - feet[swing].yaw)) > 1e-6:
                steps.append(beside)
        self.plan = self.plan.replanned(keep, steps[keep:])
        self._sample_plan(self.walk.cycle)
        self.publish_status(STATUS_INFO, 'walking: stopping, %d steps in all' % len(steps))

    def _sample_plan(self, start):
        """The plan's ZMP references on the MPC's sample grid from cycle ``start`` on, and their
        anticipative tails."""
        self.walk.sample_base = int(start)
        samples, half = sampled_zmp_boxes_and_centres(self.plan, self.control_cycle, self.horizon + 1, self.box, start)
        self.walk.zmp_references = self.mpc.references(samples, half, discounted_tails(samples, self.mpc.decay))

    # ----------------------------------------------------------------- walking by velocity
    def _velocity_plan(self, left, right, command):
        """A walk by velocity from the feet ``left``, ``right`` (Footsteps, odom)."""
        vp = self.velocity_params
        default = 'left' if self.p.first_support == 'right' else 'right'
        swing = first_swing(command, default)
        steps = velocity_steps({'left': left, 'right': right}, swing, command, vp.period, vp.limits,
                               self._steps_ahead(vp.period))
        self.walk.plan_velocity = command
        self.walk.heading_goal = None
        self.walk.stride_gain = 1.0
        return GaitPlan(left, right, steps, 'right' if swing == 'left' else 'left', vp.t_ss, vp.t_ds,
                        vp.t_initial_ds, vp.t_final_ds)

    def _steps_ahead(self, period):
        """Steps planned beyond the one under way: the MPC's horizon and one step more."""
        return int(math.ceil((self.horizon * self.control_cycle + period) / period)) + 1

    def _follow_velocity(self):
        """Each cycle of a walk by velocity: the timeout, and at the first cycle of each phase
        the steps not yet begun re-planned (at every single support, to keep the horizon
        covered; at a double support, when the command changed)."""
        self._velocity_age += self.control_cycle
        if self.walk.heading_goal is None or self.velocity.wz != 0.0:   # turning: the heading to hold is the next one
            self.walk.heading_goal = self.odom.last_yaw
            self.walk.heading_integral = 0.0
        if self.velocity.timeout and self._velocity_age > self.velocity_params.timeout + 1e-9:
            self.publish_status(STATUS_INFO, 'walking: no velocity command from %s for %.2f s: stopping'
                                % (self.velocity.source, self.velocity_params.timeout))
            self.velocity = None
            self._apply_stop()
            return
        phase = self.plan.phase_at(self.walk.t)
        if phase.index == self.walk.replanned_phase or phase is self.plan.phases[-1]:
            return
        self.walk.replanned_phase = phase.index
        if phase.kind == 'ss' or self.velocity != self.walk.plan_velocity:
            self._replan(phase)

    def _replan(self, phase):
        """The steps whose single support has not begun, again from the velocity command."""
        plan = self.plan
        keep = phase.step_index + 1 if phase.step_index >= 0 else 0
        last = plan.steps[keep - 1].side if keep else plan.first_support
        swing = 'right' if last == 'left' else 'left'
        period = plan.t_ss + plan.t_ds
        command = self.velocity
        if phase.kind == 'ss' and keep >= 2:
            self._update_stride_gain(plan, keep - 2)
        if self.walk.stride_gain != 1.0:
            command = saturate(replace(command, vx=command.vx * self.walk.stride_gain), self.velocity_params)[0]
        if self.velocity.wz == 0.0 and None not in (self.odom.last_yaw, self.walk.heading_goal):
            # not turning: hold the heading, turning back what the soles slipped (the IMU's yaw)
            error = wrap_angle(self.walk.heading_goal - self.odom.last_yaw)
            gains = self.velocity_params.heading_hold
            self.walk.heading_integral += error * period
            turn = gains['p'] * error + gains['i'] * self.walk.heading_integral
            command = saturate(replace(command, wz=command.wz + turn), self.velocity_params)[0]
        steps = velocity_steps(plan.feet_after(keep), swing, command, period, self.velocity_params.limits,
                               self._steps_ahead(period))
        self.plan = plan.replanned(keep, steps)
        self.walk.plan_velocity = self.velocity
        self._sample_plan(self.walk.cycle)

    def _update_stride_gain(self, plan, index):
        """The steps land short of their plan (the servos' give and lag): the advance step
        ``index`` made on its support foot as odometry measured it (leg chain) against its plan
        sets the gain applied to the forward velocity of the next steps (filtered, bounded)."""
        feedback = self.velocity_params.stride_feedback
        step = plan.steps[index]
        support = plan.feet_after(index)['left' if step.side == 'right' else 'right']
        c, s = math.cos(support.yaw), math.sin(support.yaw)
        planned = c * (step.x - support.x) + s * (step.y - support.y)
        measured_step = self.odom.last_step
        if measured_step is None or measured_step[0] != step.side or abs(planned) < feedback['min_step']:
            return
        measured = measured_step[1]
        if measured * planned <= 0.0:
            return
        wanted = min(max(planned / measured, 1.0), feedback['max_gain'])   # the plan already holds the gain
        self.walk.stride_gain += feedback['filter'] * (wanted - self.walk.stride_gain)

    def _mpc(self):
        n = self.horizon
        references = self.walk.zmp_references
        k = min(self.walk.cycle - self.walk.sample_base, len(references.samples) - n - 1)
        u = self.mpc.solve_at(references, k, self.walk.lip_state, self.walk.last_zmp)
        zmp0 = u[:, 0].copy()
        for axis in range(2):
            self.walk.lip_state[axis] = self.lip.step(self.walk.lip_state[axis], zmp0[axis])
        if not self.mpc.solved:
            self.walk.unsolved += 1
            if self.walk.unsolved == 1 or self.walk.unsolved % 125 == 0:
                self.publish_status(STATUS_WARN, 'walking: the MPC is not solved (%s), %d times so far'
                                    % (self.mpc.status, self.walk.unsolved))
        self.walk.last_zmp = zmp0
        return zmp0, references.samples[k]

    def process(self, dxls, sensors):
        if self._start_requested:
            self._start_requested = False
            self._start(dxls)
        if self.plan is None:
            return
        if self._stop_requested:
            self._apply_stop()
        q = self._q(dxls)
        self.odom.last_q = q
        self._sensors = sensors
        self.walk.cycle += 1
        self.walk.t = self.walk.cycle * self.control_cycle
        if self.velocity is not None:
            self._follow_velocity()
        if self.p.mpc_state in ('measured', 'estimated'):
            self._estimate(q, sensors)
            self._measured_state()
        if self.walk.observer is not None and _imu_quaternion(sensors) is not None:
            # without an IMU (the in-memory backend) nothing measures the torso's tilt, and its
            # ideal servos do not lag: the observer's model is the physical robot's
            self._observe(q, sensors)
            if self.p.step_adaptation.enabled:
                self._adapt_step()
        zmp, zmp_ref = self._mpc()
        com_ref = np.array([self.walk.lip_state[0][0], self.walk.lip_state[1][0], self.walk.com_height])
        com_vel = np.array([self.walk.lip_state[0][1], self.walk.lip_state[1][1], 0.0])
        phase = self.plan.phase_at(self.walk.t)
        root, other_pose, other_vel = self._feet_targets(phase, q)
        # the LIP's CoM acceleration eta^2 (c - z), world axes (for the deflection feed-forward),
        # of the LIP's own CoM: before the stabilizer's offset
        com_acc = np.append(self.lip.eta ** 2 * (com_ref[:2] - zmp), 0.0)
        if self.walk.stabilizer is not None and self.walk.disturbance is not None:
            offset, rate = self.walk.stabilizer.update(self.walk.disturbance.dcm, yaw_of(self.walk.feet[root.side]))
            com_ref[:2] += offset
            com_vel[:2] += rate
        self.odom.follow_support(q, _imu_quaternion(sensors), _specific_force(sensors), root.side)
        weight = 1.0
        if phase.kind == 'ds':  # the share of the weight on the root foot, from where the ZMP is
            span = other_pose[:2, 3] - root.position
            along = np.dot(zmp_ref - root.position, span) / max(np.dot(span, span), 1e-9)
            weight = float(np.clip(1.0 - along, 0.0, 1.0))
        # the torso faces between the feet (turning steps turn it half a step at a time)
        torso_yaw = blend_angle(yaw_of(self.walk.feet[root.side]), yaw_of(other_pose), 0.5)
        legs = self.ik.step(q, self.control_cycle, TaskTargets(root.side, self.walk.feet[root.side], com_ref, com_vel,
                                                               other_pose, other_vel, torso_yaw=torso_yaw,
                                                               torso_rotation=self._levelled_torso(q, root.side,
                                                                                                   torso_yaw),
                                                               support_weight=weight, com_acceleration=com_acc,
                                                               zmp=zmp))
        for name, value in zip(self.robot.leg_joints, legs):
            self.result[name].goal_position = float(value)
        if self.gyro_damping is not None and sensors and 'gyro_x' in sensors:
            self._damp(q, sensors)
        if self.walk.ankle_zmp is not None and _imu_quaternion(sensors) is not None and \
                (phase.kind == 'ss' or self.p.ankle_zmp_control.double_support):
            self._control_ankle_zmp(q, sensors, phase, root, zmp, weight)
        if self.walk.counterweight is not None and self.walk.disturbance is not None:
            self._counterweight(q, phase, root.side)
        self._swing_arms()
        self.log.append(WalkingSample(self.walk.t, zmp_ref.copy(), zmp.copy(), com_ref.copy(), phase.kind,
                                      phase.step_index))
        if len(self.log) > 20000:
            del self.log[:10000]
        self._finish_if_done()

    def _levelled_torso(self, q, support, torso_yaw):
        """The torso's world target turned back against the ``support`` sole's tilt (torso_levelling.py:
        the sole's normal from the IMU and the measured chain q), or None (upright: the controller's own)."""
        imu = _imu_quaternion(self._sensors)
        if self.torso_levelling is None or imu is None:
            return None
        normal = self._world_from_body(q, imu) @ self.kin.frames(q)[self.kin.sole_index[support], :3, 2]
        return self.torso_levelling.correction(normal) @ yaw_matrix(torso_yaw)

    def _damp(self, q, sensors):
        """Gyro damping on the leg goals (gyro_damping.py): the IMU's rates in body_link axes."""
        omega = self._imu_in_body(q) @ np.array([sensors['gyro_x'], sensors['gyro_y'], sensors['gyro_z']])
        for name, offset in self.gyro_damping.offsets(q, omega).items():
            self.result[name].goal_position += offset

    def _control_ankle_zmp(self, q, sensors, phase, root, zmp, root_share):
        """Ankle ZMP control (ankle_zmp_control.py): the stance ankles' goals offset so that the
        centre of pressure moves by the shift the estimated ZMP's error against the MPC's ``zmp``
        (odom x, y) asks; in double support each sole by its share of the weight (the root's
        ``root_share``)."""
        imu = _imu_quaternion(sensors)
        odom_from_imu = self.odom.imu_in_odom(imu)
        estimate = estimated_zmp(self._measured_com(q, imu, root.side), _specific_force(sensors), odom_from_imu,
                                 self.p.lip_height, self.p.gravity)
        if phase.kind == 'ss':
            shares = {root.side: 1.0}
        else:
            other = 'right' if root.side == 'left' else 'left'
            shares = {root.side: root_share, other: 1.0 - root_share}
        shift = self.walk.ankle_zmp.update(estimate, zmp, yaw_of(self.walk.feet[root.side]))
        odom_from_body = odom_from_imu @ self._imu_in_body(q).T
        frames = self.kin.frames(q)
        for side, share in shares.items():
            axes = {name: frames[link, :3, :3] @ self.kin.axis[link] for name, link in self._ankle_links[side]}
            for name, offset in self.walk.ankle_zmp.joint_offsets(shift, odom_from_body, axes,
                                                                  share * self._weight).items():
                self.result[name].goal_position += offset

    def _counterweight(self, q, phase, root_side):
        """The swing leg abducted against a push toward the support foot (swing_counterweight.py):
        its hip roll goal turned so that the sole moves away from the other sole."""
        single = phase.kind == 'ss'
        support = phase.support.side if single else root_side
        leg, angle = self.walk.counterweight.update(self.walk.disturbance.dcm, support,
                                                    yaw_of(self.walk.feet[support]), single)
        if leg is None:
            return
        name, link = self._hip_roll_links[leg]
        self.result[name].goal_position += abduction_offset(self.kin, q, leg, link, angle)

    def _measured_com(self, q, imu, side):
        """This cycle's measured CoM (odom, m; state_estimation.measured_com from the ``side``
        sole), computed once a cycle."""
        walk = self.walk
        if walk.measured_com is None or walk.measured_com[0] != (walk.cycle, side):
            com = measured_com(self.kin.support_com(q, side), walk.feet[side], imu)
            walk.measured_com = ((walk.cycle, side), com)
        return walk.measured_com[1]

    def _world_from_body(self, q, imu):
        """body_link's orientation in the world (3x3) from the IMU's (x, y, z, w) orientation."""
        return matrix_from_quaternion(imu) @ self._imu_in_body(q).T

    def _imu_in_body(self, q):
        """The IMU's axes in body_link's (3x3): the IMU is fixed to the torso, so any q gives it."""
        if self._imu_rotation is None:
            self._imu_rotation = self.kin.link_pose(q, self.robot.config['imu_link'])[:3, :3]
        return self._imu_rotation

    def _estimate(self, q, sensors):
        """This cycle's measured CoM into the estimator (state_estimation.py: the leg chain from
        the root sole and the IMU, placed by the root foot's pose), its bias taken against the
        MPC's prediction for this cycle when the estimate is used bias-corrected."""
        root, _ = self._root(self.plan.phase_at(self.walk.t))
        com = self._measured_com(q, _imu_quaternion(sensors), root.side)
        corrected = self.p.mpc_state == 'estimated'
        predicted = np.array([self.walk.lip_state[0][0], self.walk.lip_state[1][0]])
        self.walk.estimated = self.walk.estimator.update(com[:2], predicted if corrected else None)

    def _observe(self, q, sensors):
        """The disturbance (disturbance_observer.py): the measured CoM (the leg chain from the
        root sole and the IMU, placed by that sole's odom pose) against the MPC's CoM of the
        observer's lag, kept continuous when the root sole changes."""
        root, _ = self._root(self.plan.phase_at(self.walk.t))
        imu = _imu_quaternion(sensors)
        com = self._measured_com(q, imu, root.side)
        walk = self.walk
        if walk.observed_root is not None and walk.observed_root != root.side:
            before = measured_com(self.kin.support_com(q, walk.observed_root), walk.feet[walk.observed_root], imu)
            walk.observer.rebase(com[:2] - before[:2])
        walk.observed_root = root.side
        position = np.array([walk.lip_state[0][0], walk.lip_state[1][0]])
        velocity = np.array([walk.lip_state[0][1], walk.lip_state[1][1]])
        if walk.stabilizer is not None:   # the command sent last cycle held the stabilizer's offset
            position = position + walk.stabilizer.offset
            velocity = velocity + walk.stabilizer.velocity
        walk.disturbance = walk.observer.update(com[:2], position, velocity)

    def _adapt_step(self):
        """Step adaptation (step_adaptation.py): in the first part of a single support the
        landing under way follows the disturbance's DCM (after ``late_from`` only a landing not
        moved yet, once a push is seen still arriving); the plan is re-made from that step on
        (the steps after it as they were) and the MPC re-plans over the moved foot."""
        phase = self.plan.phase_at(self.walk.t)
        params = self.p.step_adaptation
        self.walk.late_push.observe(self.walk.disturbance.dcm, phase.support.yaw)
        if phase.kind != 'ss' or phase.step_index < 0:
            return
        k = phase.step_index
        elapsed = self.walk.t - phase.start   # s of the single support
        if elapsed > params.until * phase.duration:
            self._report_adaptation(k)
            return
        if elapsed > params.late_from * phase.duration and k not in self.walk.late_steps:
            if k in self.walk.adapted or not self.walk.late_push.arriving():
                return      # late in the swing: only a push arriving late moves the landing
            self.walk.late_steps.add(k)
        if k in self.walk.early_touchdown:
            return
        if abs(wrap_angle(phase.swing_to.yaw - phase.swing_from.yaw)) > params.max_turn:
            return          # a turning step: its disturbance is the soles' slip in yaw, not a push
        if any(k - rest in self.walk.adapted for rest in range(1, params.rest_steps + 1)):
            return          # the steps after a moved one: the robot swings back from its recovery
        dcm = self.walk.disturbance.dcm
        moved = self.walk.adapted.get(k) or MovedStep(self.plan.steps[k], np.zeros(2), dcm.copy())
        offset = landing_offset(dcm, phase.support, moved.planned, moved.offset, params, self.limits.min_spacing)
        if np.max(np.abs(offset - moved.offset)) < 1e-3:
            return
        self.walk.adapted[k] = replace(moved, offset=offset)
        self.odom.allow_slip()
        planned = moved.planned
        self._move_step(k, replace(planned, x=planned.x + float(offset[0]), y=planned.y + float(offset[1])))

    def _move_step(self, k, step):
        """Step ``k`` of the walk under way lands at ``step`` (a Footstep) instead: the plan is
        re-made from it (the later steps as they were) and the MPC's references sampled again."""
        self.plan = self.plan.replanned(k, [step] + list(self.plan.steps[k + 1:]))
        self._sample_plan(self.walk.cycle)

    def _report_adaptation(self, k):
        """Once the landing of step ``k`` is settled: how far a push moved it, on /robotis/status."""
        if k not in self.walk.adapted or k in self.walk.reported:
            return
        self.walk.reported.add(k)
        dcm, offset = self.walk.adapted[k].dcm, self.walk.adapted[k].offset
        self.publish_status(STATUS_INFO, 'walking: a push (DCM %.1f, %.1f cm off the plan): step %d moved %.1f, %.1f cm'
                            % (100 * dcm[0], 100 * dcm[1], k, 100 * offset[0], 100 * offset[1]))

    def _measured_state(self):
        """The MPC's state from the estimate (raw with ``mpc_state: measured``, less its slow
        bias with ``estimated``). ``measured_gain`` in [0, 1] blends it into the MPC's own
        prediction (1: the estimate replaces it)."""
        position, velocity = self.walk.estimated
        gain = self.p.measured_gain
        for axis in range(2):
            measured = np.array([position[axis], velocity[axis]])
            self.walk.lip_state[axis] = self.walk.lip_state[axis] + gain * (measured - self.walk.lip_state[axis])

    def _root(self, phase):
        """(the root foot of the kinematic controller, the single support just ended or None).
        In single support the support foot; in double support the foot that carried the last
        single support (before the first step, the first support foot), the other having landed."""
        if phase.kind == 'ss':
            return phase.support, None
        index = phase.index
        previous = self.plan.phases[index - 1] if index > 0 and self.plan.phases[index - 1].kind == 'ss' else None
        if previous is not None:
            return previous.support, previous
        return (phase.support if phase.support.side in ('left', 'right') else phase.next_support), None

    def _feet_targets(self, phase, q):
        """The root foot (a Footstep) and the other sole's world pose and velocity."""
        if phase.kind == 'ss':
            self.walk.touchdown = None
            held = self.walk.early_touchdown.get(phase.step_index)
            if held is not None:
                return phase.support, held, np.zeros(4)
            pos, vel = swing_pose(phase.swing_from, phase.swing_to, self.p.swing_height,
                                  self.walk.t - phase.start, phase.duration, self.p.swing_lead)
            target = pose_matrix(pos[:3], pos[3])
            params = self.p.step_adaptation
            moved = self.walk.adapted.get(phase.step_index)
            # only in a step a push has moved
            pushed = moved is not None and float(np.max(np.abs(moved.offset))) >= params.early_touchdown_moved
            down = pushed and self._sensors and 'imu_qw' in self._sensors and \
                self.walk.t - phase.start >= params.early_touchdown_from * phase.duration and \
                self._swing_on_ground(q, phase, pos[2])
            self.walk.down_cycles = self.walk.down_cycles + 1 if down else 0
            if self.walk.down_cycles >= params.early_touchdown_cycles:
                self.walk.down_cycles = 0
                self._hold_early_touchdown(phase, q)
                return phase.support, self.walk.early_touchdown[phase.step_index], np.zeros(4)
            return phase.support, target, vel
        root, previous = self._root(phase)
        first_cycle = self.walk.touchdown is None or self.walk.touchdown[0] is not phase
        since = self.walk.t - phase.start - self.p.landing_measure_at * phase.duration
        if previous is not None and (first_cycle or -1e-9 <= since < self.control_cycle - 1e-9):
            # odometry measures the landed sole at touch-down and again once both soles are
            # down and loaded (at touch-down the sole still moves; late in the double support the
            # root's heel lifts): the second value is kept
            self.odom.measure_landing(q, root.side, previous.swing_to.side, _imu_quaternion(self._sensors))
        if first_cycle:
            if previous is not None:
                landed = previous.swing_to
                if self.p.footstep_feedback == 'measured':
                    self.walk.feet = {side: pose.copy() for side, pose in self.odom.feet.items()}
                else:
                    self.walk.feet[landed.side] = landed.pose()
            task = self.kin.support_task(self._commanded_q(q), root.side)
            self.walk.touchdown = (phase, self.walk.feet[root.side] @ task.swing_pose)
        return root, self.walk.touchdown[1], np.zeros(4)

    def _swing_on_ground(self, q, phase, planned_height):
        """Whether the swing sole, measured (the leg chain and the IMU's vertical), is down to
        the support sole's height (within ``early_touchdown_height``) and below its plan's
        ``planned_height`` (m) by ``early_touchdown_below_plan`` (a swing that lags its plan is
        above it on the way down)."""
        frames = self.kin.frames(q)
        up = self._world_from_body(q, _imu_quaternion(self._sensors))[2, :]   # the vertical in torso axes
        swing = 'right' if phase.support.side == 'left' else 'left'
        rise = up @ (frames[self.kin.sole_index[swing], :3, 3] - frames[self.kin.sole_index[phase.support.side], :3, 3])
        params = self.p.step_adaptation
        return rise < params.early_touchdown_height and planned_height - rise > params.early_touchdown_below_plan

    def _hold_early_touchdown(self, phase, q):
        """The swing sole touched the ground before its plan (a push tipped the robot toward it):
        it stays where the controller has it (no more sliding along the ground), and the step is
        re-planned to land there, so that the ZMP's next box is under it."""
        k = phase.step_index
        task = self.kin.support_task(self._commanded_q(q), phase.support.side)
        held = self.walk.feet[phase.support.side] @ task.swing_pose
        self.walk.early_touchdown[k] = held
        self.odom.allow_slip()
        self._move_step(k, replace(self.plan.steps[k], x=float(held[0, 3]), y=float(held[1, 3]),
                                   yaw=float(yaw_of(held))))
        self.publish_status(STATUS_INFO, 'walking: step %d touched down early (at %.0f %% of its swing): held there'
                            % (k, 100.0 * (self.walk.t - phase.start) / phase.duration))

    def _commanded_q(self, q):
        out = q.copy()
        out[self.ik.leg_index] = self.ik.q_cmd
        return out

    def _swing_arms(self):
        """The shoulders' pitch goals (arm_swing.py)."""
        offset, swing = arm_swing(self.plan, self.walk.t, self.p.arm_swing)
        # shoulder pitch: + is forward for the right arm, backward for the left (mirrored axes)
        self.result['r_sho_pitch'].goal_position = self.walk.arm_home['r_sho_pitch'] + offset + swing
        self.result['l_sho_pitch'].goal_position = self.walk.arm_home['l_sho_pitch'] - offset + swing

    def _finish_if_done(self):
        if self.walk.t < self.plan.duration:
            return
        if self.walk.done_at is None:
            self.walk.done_at = self.walk.t
        if self.walk.t - self.walk.done_at >= self.p.settle_time:
            self.publish_status(STATUS_INFO, 'walking: done, %d steps' % len(self.plan.steps))
            self.finished_plan = self.plan
            self.plan = None


def _specific_force(sensors):
    """The accelerometer's (x, y, z) specific force (m/s^2, imu_link axes), or None."""
    if not sensors or 'acc_x' not in sensors:
        return None
    return [sensors['acc_x'], sensors['acc_y'], sensors['acc_z']]


def _imu_quaternion(sensors):
    """The IMU's (x, y, z, w) from the sensor items, or None."""
    if not sensors or 'imu_qw' not in sensors:
        return None
    return [sensors['imu_qx'], sensors['imu_qy'], sensors['imu_qz'], sensors['imu_qw']]
