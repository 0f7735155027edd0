"""The kinematic controller shared by the stand, sit and walking modules.

Tasks, in the frame of the support (root) sole: the whole-body CoM position, the torso
orientation, and the other sole's pose. The damped-least-squares law
  qdot = J^T (J J^T + sigma I)^-1 (v_ref + K e)
on the stacked 12 x 12 Jacobian of the 12 leg joints, integrated to position goals
q_cmd = q_base + delta qdot, where q_base is the measured joint vector (as the seed does) or
the last command ('commanded'). The task error is taken from the measured joints or from the
command ('task_error_from'). On the XM430's compliant position loop (about 19 N.m/rad) with
the bus's two-cycle pipeline, the measured variants fail: a measured base drops the servo
error that holds the robot up against gravity, and a measured error closes a 60 1/s loop
around 30-50 ms of servo and bus lag, which oscillates (see docs/design-notes.md, "Kinematic
control on compliant servos").
World references are turned into the support sole's frame with the support foot's planned
world pose. On top of the integrated command the goals get two feed-forwards: the servos' give
under the ground's push (``deflection_compensation``) and a lead of the swing leg's motion by
the servo loop's lag (``velocity_lead``); see docs/design-notes.md, "Landing accuracy". Units: metres,
radians, seconds.
"""
from dataclasses import dataclass
from typing import Optional

import numpy as np

from op3_manager.errors import ConfigError
from op3_manager.modules.config_params import check_keys
from op3_manager.modules.deflection_kernel import CompiledLegTorques, numpy_leg_torques
from op3_manager.robot.dls import compiled_kernel, dls_step
from op3_manager.robot.geometry import yaw_matrix
from op3_manager.robot.kinematics import Kinematics, inverse_transform, rotation_error


def _task_error(task, com_target, torso_target, other_target):
    return np.concatenate([com_target - task.com, rotation_error(torso_target, task.torso_rotation),
                           other_target[:3, 3] - task.swing_pose[:3, 3],
                           rotation_error(other_target[:3, :3], task.swing_pose[:3, :3])])


@dataclass(frozen=True)
class TaskTargets:
    """The references of one cycle of the kinematic controller (world frame; m, s, rad)."""
    support: str                        # 'left' or 'right': the sole the chain is rooted at
    support_pose: np.ndarray            # 4x4 world pose of the support sole
    com: np.ndarray                     # (3,) the CoM reference
    com_velocity: np.ndarray            # (3,) m/s
    other_pose: np.ndarray              # 4x4 world pose of the other sole
    other_velocity: np.ndarray          # (vx, vy, vz, wz) of the other sole
    torso_yaw: float = 0.0              # the upright torso's yaw, unless torso_rotation is given
    torso_rotation: Optional[np.ndarray] = None   # 3x3 world orientation of the torso
    support_weight: float = 1.0         # the share of the weight on the support foot
    com_acceleration: Optional[np.ndarray] = None  # (3,) m/s^2, for the deflection feed-forward
    zmp: Optional[np.ndarray] = None    # (2,) the ZMP the ground pushes at, for the feed-forward


class KinematicController:
    def __init__(self, model, params, kinematics=None):
        self.model = model
        self.kin = kinematics or Kinematics(model)
        compiled_kernel()   # the DLS kernel built, checked and loaded here, not in the first cycle
        # the deflection's torques compiled where they give numpy's to the bit (deflection_kernel.py)
        leg_torques = CompiledLegTorques.build(self.kin)
        self.leg_torques = leg_torques if leg_torques is not None and leg_torques.matches(
            self.kin, lambda *args: numpy_leg_torques(self.kin, *args)) else None
        self.leg_index = np.array([model.joint_index[n] for n in model.leg_joints])
        self.lower = model.lower_limits(model.leg_joints)
        self.upper = model.upper_limits(model.leg_joints)
        where = 'config/walking.yaml kinematic_control'
        check_keys(params, ('sigma', 'gains', 'integrate_from', 'task_error_from', 'max_joint_rate',
                            'deflection_compensation', 'velocity_lead'), where)
        gains = params['gains']
        check_keys(gains, ('com', 'torso', 'swing_position', 'swing_orientation'), where + '.gains')
        self.gains = np.concatenate([np.full(3, float(gains[key]))
                                     for key in ('com', 'torso', 'swing_position', 'swing_orientation')])
        self.sigma = float(params['sigma'])
        self.base = params['integrate_from']
        if self.base not in ('measured', 'commanded'):
            raise ConfigError('%s.integrate_from must be measured or commanded, not %r' % (where, self.base))
        self.feedback = params['task_error_from']
        if self.feedback not in ('measured', 'commanded'):
            raise ConfigError('%s.task_error_from must be measured or commanded, not %r' % (where, self.feedback))
        self.max_rate = float(params['max_joint_rate'])
        comp = params['deflection_compensation']
        check_keys(comp, ('enabled', 'stiffness', 'gravity', 'joints', 'acceleration', 'centre_of_pressure',
                          'swing_leg'), where + '.deflection_compensation')
        self.compensate = bool(comp['enabled'])
        self.stiffness = float(comp['stiffness'])   # N.m/rad of the servo's P loop
        self.gravity = float(comp['gravity'])
        joints = comp['joints']
        self.compensate_swing = bool(comp['swing_leg'])
        self.use_acceleration = bool(comp['acceleration'])  # the ground's push m a besides the weight
        self.use_cop = bool(comp['centre_of_pressure'])     # single support: the push at the ZMP
        self.compensated = np.array([any(n.endswith(j) for j in joints) for n in model.leg_joints], dtype=float)
        lead = params['velocity_lead']
        check_keys(lead, ('time', 'swing_only'), where + '.velocity_lead')
        self.lead_time = float(lead['time'])   # s: a P-D servo follows a ramp this far behind
        if not self.lead_time >= 0.0:
            raise ConfigError('%s.velocity_lead.time must be >= 0 s, not %r' % (where, self.lead_time))
        self.lead_swing_only = bool(lead['swing_only'])
        self.q_cmd = None
        self.last_task = None
        self.last_error = np.zeros(12)

    def reset(self, q_measured):
        """Start integrating from a full joint vector (rad)."""
        self.q_cmd = np.asarray(q_measured, dtype=float)[self.leg_index].copy()

    def step(self, q_measured: np.ndarray, dt: float, targets: 'TaskTargets') -> np.ndarray:
        """One cycle of the kinematic controller.

        Args:
            q_measured: the measured joints (rad, model order).
            dt: the cycle (s).
            targets: the tasks' references (TaskTargets, world frame).
        Returns:
            The 12 leg goals (rad), in RobotModel.leg_joints order.
        """
        support, support_pose = targets.support, targets.support_pose
        com_ref, com_vel = targets.com, targets.com_velocity
        other_pose_ref, other_vel = targets.other_pose, targets.other_velocity
        torso_yaw, torso_rotation = targets.torso_yaw, targets.torso_rotation
        support_weight, com_acc, zmp = targets.support_weight, targets.com_acceleration, targets.zmp
        q_measured = np.asarray(q_measured, dtype=float)
        if self.q_cmd is None:
            self.reset(q_measured)
        q_task = q_measured
        if self.feedback == 'commanded':  # closed loop on the command: the servos' lag stays outside
            q_task = q_measured.copy()
            q_task[self.leg_index] = self.q_cmd
        task = self.kin.support_task(q_task, support)
        self.last_task = task
        sole_from_world = inverse_transform(support_pose)
        rot = sole_from_world[:3, :3]
        com_target = rot @ com_ref + sole_from_world[:3, 3]
        torso_world = yaw_matrix(torso_yaw) if torso_rotation is None else torso_rotation
        torso_target = rot @ torso_world
        other_target = sole_from_world @ other_pose_ref
        v_ref = np.concatenate([rot @ com_vel, np.zeros(3), rot @ other_vel[:3],
                                rot @ np.array([0.0, 0.0, other_vel[3]])])
        error = _task_error(task, com_target, torso_target, other_target)
        self.last_error = error
        q_leg = q_measured[self.leg_index] if self.base == 'measured' else self.q_cmd
        qdot = dls_step(task.jacobian, v_ref, error, self.gains, q_leg, self.lower, self.upper, dt, self.sigma,
                        max_rate=self.max_rate)
        self.q_cmd = q_leg + dt * qdot
        goals = self.q_cmd.copy()
        if self.compensate:
            acc = rot @ np.asarray(com_acc, dtype=float) if com_acc is not None and self.use_acceleration else None
            cop = None
            if zmp is not None and self.use_cop:
                cop = (sole_from_world @ np.array([zmp[0], zmp[1], 0.0, 1.0]))[:3]
            goals += self.deflection(q_measured, support, support_weight, acc, cop)
        if self.lead_time > 0.0:  # the servos' lag on a moving goal, led by as much
            goals += self.lead_time * self._lead_mask(support, support_weight) * qdot
        self.last_goals = goals
        return goals

    def _lead_mask(self, support, support_weight):
        """Which leg joints the velocity lead acts on: all, or with ``swing_only`` the swing
        leg's in single support and none in double support."""
        if not self.lead_swing_only:
            return np.ones(12)
        mask = np.zeros(12)
        if support_weight >= 1.0 - 1e-6:
            mask[slice(6, 12) if support == 'left' else slice(0, 6)] = 1.0
        return mask

    def deflection(self, q_measured, support, support_weight=1.0, com_acc=None, cop=None):
        """How far (rad) each leg servo gives under load, to add to its goal so that the joint
        ends where it was commanded: the joint torque over the P loop's stiffness, on the joints
        named in ``joints``. A leg on the ground carries its share of the ground's push
        F = m g (plus m a with ``com_acc``) at its sole's centre, or in single support at ``cop``:
        tau = -J_p^T F (J_p that point's position Jacobian from the torso), which is right in
        double support too, where the CoM is not above either foot; in single support the swing
        leg carries its own links' weight (from the CoM Jacobian of the tree rooted at the
        support sole), if ``swing_leg``. support_weight: the share on ``support``; com_acc (support
        sole axes, m/s^2): the CoM's acceleration, whose m a the ground adds to the weight; cop
        (support sole frame, m): in single support, where the ground pushes (else the sole's centre)."""
        q = np.asarray(q_measured, dtype=float).copy()
        q[self.leg_index] = self.q_cmd
        frames = self.kin.frames(q)
        sole_axes = frames[self.kin.sole_index[support], :3, :3]  # support sole axes -> torso axes (the sole is flat)
        up = sole_axes[:, 2]               # the vertical, in torso axes
        weight = self.kin.total_mass * self.gravity
        force = weight * up
        if com_acc is not None:
            force = force + self.kin.total_mass * (sole_axes @ com_acc)
        if self.leg_torques is not None:
            torque = self.leg_torques.leg_torques(frames, support, support_weight, force, cop)
        else:
            torque = numpy_leg_torques(self.kin, frames, support, support_weight, force, cop)
        if support_weight >= 1.0 - 1e-6 and self.compensate_swing:
            swing_cols = slice(6, 12) if support == 'left' else slice(0, 6)
            torque[swing_cols] = weight * self.kin.support_task(q, support, frames).com_jacobian[2][swing_cols]
        return self.compensated * torque / self.stiffness

