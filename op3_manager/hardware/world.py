"""The PyBullet world behind the servos: the OP3 on a ground plane, its IMU and ground truth.

Frames: ``world`` is z up with the ground at z = 0. Poses are 4x4 matrices (m), twists
(linear m/s, angular rad/s) in world axes, forces in N, the IMU's gyro (rad/s) and specific
force (m/s^2) in ``imu_link`` axes. Physics runs at ``physics_dt`` (1 kHz) with the servo torques
applied through PyBullet's TORQUE_CONTROL (the servo model adds the gearbox friction).

Armature: PyBullet has no joint armature, so the reflected rotor inertia is added to each
joint's child link, about the joint axis only (see docs/architecture.md, the servo model).
"""
import operator
import time

import numpy as np
import pybullet

from op3_manager import config as cfg
from op3_manager.hardware.disturbances import BodyWrench, DisturbanceLimits, Disturbances
from op3_manager.hardware.ground_truth import (TruthModel, TruthSample, contact_zmp, cycle_zmp, frame_matrix,
                                              pack_truth_sample)
from op3_manager.hardware.interface import SimulatedWorld
from op3_manager.hardware.joint_backend import JointBackend
from op3_manager.hardware import pybullet_c_api
from op3_manager.hardware.pybullet_c_api import AT_LIMIT, DT, FOOT_FORCES, FZ, STEP_SECONDS, TIME
from op3_manager.robot.kinematics import Kinematics, inverse_transform, quaternion_from_matrix


_FIRST, _SECOND = operator.itemgetter(0), operator.itemgetter(1)   # a joint state's position, velocity


def _frame(pos, quat):
    """A PyBullet position and (x, y, z, w) quaternion as a (position, row-major rotation) frame."""
    return pos, pybullet.getMatrixFromQuaternion(quat)


def _pose(pos, quat):
    """The 4x4 pose of a PyBullet position and (x, y, z, w) quaternion."""
    return frame_matrix(_frame(pos, quat))


class PyBulletWorld(JointBackend, SimulatedWorld):
    """The OP3 in PyBullet, in the model's joint order; starts resting on the ground."""

    def __init__(self, model, world_cfg, servo_cfg, initial_q=None, gui=None):
        self.model = model
        self.cfg = world_cfg
        self.dt = float(world_cfg['physics_dt'])
        use_gui = world_cfg.get('gui', False) if gui is None else gui
        self.client = pybullet.connect(pybullet.GUI if use_gui else pybullet.DIRECT)
        c = self.client
        pybullet.setGravity(0, 0, -float(world_cfg['gravity']), physicsClientId=c)
        pybullet.setTimeStep(self.dt, physicsClientId=c)
        pybullet.setPhysicsEngineParameter(numSolverIterations=int(world_cfg['solver_iterations']),
                                           deterministicOverlappingPairs=1, physicsClientId=c)
        plane_shape = pybullet.createCollisionShape(pybullet.GEOM_PLANE, physicsClientId=c)
        self.plane = pybullet.createMultiBody(0, plane_shape, physicsClientId=c)
        friction = float(world_cfg['ground_friction'])
        spinning = float(world_cfg.get('spinning_friction', 0.0))
        pybullet.changeDynamics(self.plane, -1, lateralFriction=friction, spinningFriction=spinning, physicsClientId=c)
        flags = pybullet.URDF_USE_INERTIA_FROM_FILE
        if world_cfg.get('self_collision', True):
            flags |= pybullet.URDF_USE_SELF_COLLISION | pybullet.URDF_USE_SELF_COLLISION_EXCLUDE_ALL_PARENTS
        self.body = pybullet.loadURDF(cfg.package_path(model.config['urdf']), [0, 0, 1], flags=flags,
                                      physicsClientId=c)
        self.joint_names = tuple(model.joint_names)
        self.link_index = {model.base_link: -1}
        joint_index = {}
        for i in range(pybullet.getNumJoints(self.body, physicsClientId=c)):
            info = pybullet.getJointInfo(self.body, i, physicsClientId=c)
            joint_index[info[1].decode()] = i
            self.link_index[info[12].decode()] = i
        self.joint_ids = [joint_index[n] for n in self.joint_names]
        self.foot_links = {side: self.link_index[link] for side, link in model.foot_links.items()}
        self.sole_links = {side: self.link_index[link] for side, link in model.sole_links.items()}
        self.imu_link = self.link_index[model.config['imu_link']]
        for side in self.foot_links.values():
            pybullet.changeDynamics(self.body, side, lateralFriction=friction, spinningFriction=spinning,
                                    physicsClientId=c)
        self._add_armature(float(servo_cfg['armature']))
        # constants of the ground-truth queries: the base link frame in its inertial frame,
        # every link's mass (base first), link index -> name
        dyn = pybullet.getDynamicsInfo(self.body, -1, physicsClientId=c)
        self._base_from_inertial = inverse_transform(_pose(dyn[3], dyn[4]))
        self._link_ids = list(range(pybullet.getNumJoints(self.body, physicsClientId=c)))
        self._masses = np.array([pybullet.getDynamicsInfo(self.body, i, physicsClientId=c)[0]
                                 for i in [-1] + self._link_ids])
        self._link_names = {v: k for k, v in self.link_index.items()}
        self.truth_model = TruthModel(self._masses, self._base_from_inertial, model.foot_links)
        # PyBullet's default joint motors off: the servos' torques are all that drives the joints
        pybullet.setJointMotorControlArray(self.body, self.joint_ids, pybullet.VELOCITY_CONTROL,
                                           forces=[0.0] * len(self.joint_ids), physicsClientId=c)
        self.kinematics = Kinematics(model)
        # m/s^2 up: what an accelerometer at rest reads
        self._up_gravity = np.array([0.0, 0.0, float(world_cfg['gravity'])])
        self.disturbances = Disturbances(DisturbanceLimits.from_config(world_cfg['disturbances']))
        self.reset_listeners = []     # called with q after a reset (the servos hold the new pose)
        self.reset(model.init_pose() if initial_q is None else initial_q)
        imu = world_cfg.get('imu', {})
        self.imu_rng = np.random.default_rng(int(imu.get('seed', 0)))
        self.gyro_noise = float(imu.get('gyro_noise', 0.0))
        self.gyro_bias = np.asarray(imu.get('gyro_bias', [0.0, 0.0, 0.0]), dtype=float)
        self.acc_noise = float(imu.get('acc_noise', 0.0))
        # the ground's push over each cycle: normal force and its moments, summed substep by substep
        self._pressure = [0.0, 0.0, 0.0]        # sum fz (N), sum fz x, sum fz y (N m) since the last cycle ended
        self._cycle_pressure = None              # the last whole cycle's sums
        self._foot_of_link = {index: side for side, index in self.foot_links.items()}
        self._foot_pressure = {side: 0.0 for side in self.foot_links}   # sum fz per foot (N) since the last cycle
        self._cycle_foot_force = {side: 0.0 for side in self.foot_links}  # the last cycle's mean (N)
        self._substeps = 0
        # wall seconds in PyBullet's stepSimulation: since the last cycle ended, and over the last
        # whole cycle (the floor a cycle of this simulator cannot go under)
        self._physics_seconds = 0.0
        self.cycle_physics_seconds = None
        # the C API's path is made for the direct client (its state copy in the client's memory)
        use_compiled = world_cfg.get('compiled_substeps', True) and not use_gui
        self._compiled = self._compiled_substeps() if use_compiled else None
        self._sides = tuple(self.foot_links)   # the feet in the order of the compiled foot sums
        self._contact_names = {}   # the contacts' link indices -> their names (packed_truth_sample)

    def _compiled_substeps(self):
        """The substeps through PyBullet's C API (pybullet_c_api.py), or None where its client
        handle cannot be had (then the pybullet module's calls)."""
        handle = pybullet_c_api.client_handle(self.client, self.body)
        if handle is None:
            return None
        return pybullet_c_api.CompiledSubsteps(self.client, handle, self.body, self.plane, self.joint_ids,
                                               self.foot_links, self.sole_links)

    def precompile(self, bank):
        """The C API's kernels (pybullet_c_api.CompiledSubsteps.precompile) compiled for this
        world's and ``bank``'s arrays, ahead of the first cycle (the cycle's duration typed by the
        physics step's: a float)."""
        if self._compiled is not None:
            self._compiled.precompile(bank.kernel_arrays(), self.imu_link, self._last_imu_velocity, self._up_gravity,
                                      float(self.dt), self.gyro_bias)

    @property
    def compiled(self):
        """True when the substeps go through PyBullet's C API (pybullet_c_api.py)."""
        return self._compiled is not None

    def _add_armature(self, armature):
        c = self.client
        for j in self.joint_ids:
            info = pybullet.getJointInfo(self.body, j, physicsClientId=c)
            dyn = pybullet.getDynamicsInfo(self.body, j, physicsClientId=c)
            axis_link = np.asarray(info[13], dtype=float)
            principal = np.array(pybullet.getMatrixFromQuaternion(dyn[4])).reshape(3, 3)
            axis_principal = principal.T @ axis_link
            diagonal = np.asarray(dyn[2]) + armature * axis_principal ** 2
            pybullet.changeDynamics(self.body, j, localInertiaDiagonal=diagonal.tolist(), physicsClientId=c)

    # ----------------------------------------------------------------- set-up
    def reset(self, q):
        """Put the robot at rest in joint pose q, its left sole flat on the ground at the origin
        area (both soles resting for a symmetric pose), yaw zero."""
        c = self.client
        q = np.asarray(q, dtype=float)
        for jid, value in zip(self.joint_ids, q):
            pybullet.resetJointState(self.body, jid, value, 0.0, physicsClientId=c)
        frames = self.kinematics.frames(q)
        sole = frames[self.kinematics.sole_index['left']]
        other = frames[self.kinematics.sole_index['right']]
        # body orientation that makes the sole flat; then lift so the lowest sole clears the ground
        base_rot = sole[:3, :3].T
        base = np.eye(4)
        base[:3, :3] = base_rot
        lowest = min((base @ sole)[2, 3], (base @ other)[2, 3])
        mid = 0.5 * ((base @ sole)[:2, 3] + (base @ other)[:2, 3])
        base[:2, 3] = -mid
        base[2, 3] = -lowest + float(self.cfg['spawn_clearance'])
        # PyBullet places the base by its inertial frame, not by the link frame
        dyn = pybullet.getDynamicsInfo(self.body, -1, physicsClientId=c)
        inertial = base @ _pose(dyn[3], dyn[4])
        pybullet.resetBasePositionAndOrientation(self.body, inertial[:3, 3].tolist(),
                                                 quaternion_from_matrix(inertial[:3, :3]), physicsClientId=c)
        pybullet.resetBaseVelocity(self.body, [0, 0, 0], [0, 0, 0], physicsClientId=c)
        self.time = 0.0
        self._pressure, self._cycle_pressure = [0.0, 0.0, 0.0], None
        self._foot_pressure = {side: 0.0 for side in self.foot_links}
        self._cycle_foot_force = {side: 0.0 for side in self.foot_links}
        self._substeps = 0
        self._contacts_at = (None, ())
        self._joint_states_at = (None, None, None)
        self.disturbances.clear()
        self._last_imu_velocity = np.zeros(3)
        self._imu_state = (None, None, None)   # (time, the IMU link's state then, its rotation matrix)
        self.specific_force = np.array([0.0, 0.0, float(self.cfg['gravity'])])
        for listener in self.reset_listeners:
            listener(q)

    # ----------------------------------------------------------------- JointBackend
    def joint_states(self):
        """(positions rad, velocities rad/s) now; the same arrays until the next substep or reset
        (the cycle's last read is the next cycle's first): callers must not modify them."""
        at, positions, velocities = self._joint_states_at
        if at != self.time:
            states = pybullet.getJointStates(self.body, self.joint_ids, physicsClientId=self.client)
            count = len(self.joint_ids)
            positions = np.fromiter(map(_FIRST, states), float, count)     # 1.2 us against 1.9 through
            velocities = np.fromiter(map(_SECOND, states), float, count)   # zip and np.array
            self._joint_states_at = (self.time, positions, velocities)
        return positions, velocities

    def apply_torques(self, torques):
        pybullet.setJointMotorControlArray(self.body, self.joint_ids, pybullet.TORQUE_CONTROL,
                                           forces=torques.tolist(), physicsClientId=self.client)

    def run_firmware(self, bank, steps):
        """The servos' substeps (JointBackend.run_firmware); through the C API when it is there:
        the same commands in the same order, so the same physics to the bit. A push or a running
        overload timer takes one substep a call, as the module's path does."""
        compiled = self._compiled
        if compiled is None:
            return super().run_firmware(bank, steps)
        at, positions, velocities = self._joint_states_at
        if at == self.time:
            compiled.q[:] = positions
            compiled.v[:] = velocities
        else:
            compiled.joint_states()
        sums = compiled.sums
        sums[DT], sums[STEP_SECONDS] = self.dt, 0.0
        sums[FZ], sums[FZ + 1], sums[FZ + 2] = self._pressure
        for place, side in enumerate(self._sides):
            sums[FOOT_FORCES + place] = self._foot_pressure[side]
        arrays = bank.kernel_arrays()
        done = 0
        while done < steps:
            single = self.disturbances.pending or bank.overload_timing
            if self.disturbances.pending:
                for wrench in self.disturbances.active(self.time):
                    self._apply(wrench)
            sums[TIME] = self.time
            done += compiled.run(arrays, 1 if single else steps - done)
            self.time = float(sums[TIME])
            bank.after_period(int(sums[AT_LIMIT]))
        self._substeps += steps
        values = sums.tolist()
        self._physics_seconds += values[STEP_SECONDS]
        self._pressure = values[FZ:FZ + 3]
        self._foot_pressure = dict(zip(self._sides, values[FOOT_FORCES:]))
        self._contacts_at = (self.time, None)   # None: the compiled substeps hold them
        self._joint_states_at = (self.time, compiled.q.copy(), compiled.v.copy())

    def substep(self):
        if self.disturbances.pending:
            for wrench in self.disturbances.active(self.time):
                self._apply(wrench)
        start = time.perf_counter()
        pybullet.stepSimulation(physicsClientId=self.client)
        self._physics_seconds += time.perf_counter() - start
        self.time += self.dt
        self._add_pressure()

    def _add_pressure(self):
        """Add this substep's ground contact forces to the cycle's sums (for the cycle's ZMP)."""
        feet, foot_of_link = self._foot_pressure, self._foot_of_link
        fz, mx, my = self._pressure
        found = pybullet.getContactPoints(self.body, self.plane, physicsClientId=self.client)
        for cp in found:
            force, point = cp[9], cp[6]
            fz += force
            mx += force * point[0]
            my += force * point[1]
            side = foot_of_link.get(cp[3])
            if side is not None:
                feet[side] += force
        self._pressure = [fz, mx, my]
        self._contacts_at = (self.time, found)   # the ground truth's contacts until the next substep
        self._substeps += 1

    def wrench_in_world(self, wrench):
        """A BodyWrench now, in world terms: (point m, force N, torque N.m), each a 3-array."""
        link = self.link_pose(wrench.link)
        axes = np.eye(3) if wrench.reference_frame == 'world' else self.link_pose(wrench.reference_frame)[:3, :3]
        point = link[:3, :3] @ np.asarray(wrench.point, dtype=float) + link[:3, 3]
        return point, axes @ np.asarray(wrench.force, dtype=float), axes @ np.asarray(wrench.torque, dtype=float)

    def _apply(self, wrench):
        """One physics step of a BodyWrench: force at its point and torque, in world axes."""
        c = self.client
        point, force, torque = self.wrench_in_world(wrench)
        index = self.link_index[wrench.link]
        pybullet.applyExternalForce(self.body, index, force.tolist(), point.tolist(), pybullet.WORLD_FRAME,
                                    physicsClientId=c)
        if any(wrench.torque):
            pybullet.applyExternalTorque(self.body, index, torque.tolist(), pybullet.WORLD_FRAME, physicsClientId=c)

    def end_cycle(self, cycle_dt):
        """Close the cycle's ground-pressure sums; refresh the accelerometer from the IMU link's
        velocity change over the cycle."""
        self._cycle_pressure, self._pressure = self._pressure, [0.0, 0.0, 0.0]
        self.cycle_physics_seconds, self._physics_seconds = self._physics_seconds, 0.0
        count = max(self._substeps, 1)
        self._cycle_foot_force = {side: total / count for side, total in self._foot_pressure.items()}
        self._foot_pressure = {side: 0.0 for side in self._foot_pressure}
        self._substeps = 0
        compiled = self._compiled
        if compiled is not None:   # the same request and operations through the C API (pybullet_c_api.py)
            compiled.imu_cycle_end(self.imu_link, self._last_imu_velocity, self._up_gravity, cycle_dt, self.gyro_bias)
            self.specific_force = compiled.specific_force
            self._imu_state = (self.time, None, None)   # None: the compiled cycle end's
            return
        state = pybullet.getLinkState(self.body, self.imu_link, computeLinkVelocity=1, physicsClientId=self.client)
        velocity = np.asarray(state[6])
        accel = (velocity - self._last_imu_velocity) / cycle_dt
        self._last_imu_velocity = velocity
        rot = np.array(pybullet.getMatrixFromQuaternion(state[5])).reshape(3, 3)
        self.specific_force = rot.T @ (accel + self._up_gravity)
        self._imu_state = (self.time, state, rot)  # what imu() reads until the next substep

    def state_digest(self):
        c = self.client
        pos, orn = pybullet.getBasePositionAndOrientation(self.body, physicsClientId=c)
        lin, ang = pybullet.getBaseVelocity(self.body, physicsClientId=c)
        q, v = self.joint_states()
        return np.concatenate([pos, orn, lin, ang, q, v]).tobytes()

    # ----------------------------------------------------------------- sensors
    def imu(self):
        """OpenCR-like IMU: orientation (x, y, z, w) of imu_link in world, gyro (rad/s) and
        specific force (m/s^2) in imu_link axes, with the configured noise and bias."""
        at, state, rot = self._imu_state
        if at == self.time and state is None:   # the compiled cycle end's readings, the gyro's bias in
            orientation = self._compiled.imu_row[pybullet_c_api.LINK_FRAME_ORIENTATION].copy()
            gyro = self._compiled.gyro.copy()
        else:
            if at != self.time:
                state = pybullet.getLinkState(self.body, self.imu_link, computeLinkVelocity=1,
                                              physicsClientId=self.client)
                rot = np.array(pybullet.getMatrixFromQuaternion(state[5])).reshape(3, 3)
            orientation = np.asarray(state[5])
            gyro = rot.T @ np.asarray(state[7]) + self.gyro_bias
        acc = self.specific_force.copy()
        if self.gyro_noise > 0.0:
            gyro = gyro + self.imu_rng.normal(0.0, self.gyro_noise, 3)
        if self.acc_noise > 0.0:
            acc = acc + self.imu_rng.normal(0.0, self.acc_noise, 3)
        return {'orientation': orientation, 'gyro': gyro, 'acc': acc}

    # ----------------------------------------------------------------- ground truth
    def link_pose(self, link):
        """World pose (4x4) of a URDF link's frame."""
        index = self.link_index[link]
        c = self.client
        if index == -1:
            pos, orn = pybullet.getBasePositionAndOrientation(self.body, physicsClientId=c)
            return _pose(pos, orn) @ self._base_from_inertial
        state = pybullet.getLinkState(self.body, index, computeForwardKinematics=1, physicsClientId=c)
        return _pose(state[4], state[5])

    def torso_pose(self):
        return self.link_pose(self.model.base_link)

    def torso_twist(self):
        """(linear m/s of the torso's centre of mass, angular rad/s), world axes."""
        lin, ang = pybullet.getBaseVelocity(self.body, physicsClientId=self.client)
        return np.asarray(lin), np.asarray(ang)

    def torso_tilt(self):
        """Angle (rad) between the torso's z axis and the world's vertical."""
        z_axis = self.torso_pose()[:3, 2]
        return float(np.arccos(np.clip(z_axis[2], -1.0, 1.0)))

    def sole_pose(self, side):
        return self.link_pose(self.model.sole_links[side])

    def contacts(self):
        """Robot-ground contact points: list of (link name, world point, normal force N, force
        vector N acting on the robot)."""
        names, points, normal, forces = self._ground_contacts()
        return [(name, points[i], float(normal[i]), forces[i]) for i, name in enumerate(names)]

    def _contact_rows(self):
        """The last substep's robot-ground contacts as TruthSample.contacts."""
        at, found = self._contacts_at
        names = self._link_names
        if at == self.time and found is None:
            return tuple((names.get(link, str(link)), row) for link, row in self._compiled.last_contacts())
        if at != self.time:
            found = pybullet.getContactPoints(self.body, self.plane, physicsClientId=self.client)
        return tuple((names.get(cp[3], str(cp[3])), (cp[9],) + cp[7] + (cp[10],) + cp[11] + (cp[12],) + cp[13] + cp[6])
                     for cp in found)

    def _ground_contacts(self):
        """The contact points as arrays: link names, points (n, 3) on the robot, normal forces
        (n,) and force vectors (n, 3) on the robot, world frame."""
        return self.truth_model.contact_arrays(self._contact_rows())

    @staticmethod
    def _arrays_of(contacts):
        if not contacts:
            return [], np.zeros((0, 3)), np.zeros(0), np.zeros((0, 3))
        return ([c[0] for c in contacts], np.array([c[1] for c in contacts], dtype=float),
                np.array([c[2] for c in contacts], dtype=float), np.array([c[3] for c in contacts], dtype=float))

    def foot_wrenches(self, contacts=None):
        """Per foot: total force (N, world), and centre of pressure (world point) or None."""
        arrays = self._ground_contacts() if contacts is None else self._arrays_of(contacts)
        return self.truth_model.foot_wrenches(*arrays)

    def cycle_zmp(self):
        """The ZMP (world x, y) of the ground's push averaged over the last cycle's substeps, or
        None if the robot was in the air. This is the physical ZMP of the cycle: the contact
        solve of any single substep scatters it by centimetres (see docs)."""
        return cycle_zmp(self._cycle_pressure)

    def zmp(self, contacts=None):
        """The ZMP (world x, y) from the ground contact forces, or None in flight."""
        _, points, normal, _ = self._ground_contacts() if contacts is None else self._arrays_of(contacts)
        return contact_zmp(points, normal)

    def non_sole_ground_contacts(self, contacts=None):
        """Names of links other than the feet that touch the ground."""
        return self.truth_model.non_sole(self._ground_contacts()[0] if contacts is None else [c[0] for c in contacts])

    def truth_sample(self):
        """This cycle's TruthSample (ground_truth.py): one query of the base, one of every link
        (through the C API: one state request for both), the last substep's contacts."""
        client = self.client
        if self._compiled is not None:
            # one state request: the links' and, from the same state, the base's (pybullet's
            # getBasePositionAndOrientation and getBaseVelocity read q[0:7] and qdot[0:6] of one)
            rows = self._compiled.link_states()   # the links of _link_ids, in their order
            base_q, base_u = self._compiled.positions[:7].tolist(), self._compiled.speeds[:6].tolist()
            pos, orn, twist = tuple(base_q[:3]), tuple(base_q[3:]), (tuple(base_u[:3]), tuple(base_u[3:]))
            coms = tuple(map(tuple, rows[:, pybullet_c_api.LINK_COM_POSITION].tolist()))
            soles = {}
            for side, index in self.sole_links.items():
                soles[side] = _frame(tuple(rows[index, pybullet_c_api.LINK_FRAME_POSITION].tolist()),
                                     tuple(rows[index, pybullet_c_api.LINK_FRAME_ORIENTATION].tolist()))
        else:
            pos, orn = pybullet.getBasePositionAndOrientation(self.body, physicsClientId=client)
            states = pybullet.getLinkStates(self.body, self._link_ids, computeForwardKinematics=1,
                                            physicsClientId=client)
            coms = tuple(s[0] for s in states)
            soles = {side: _frame(states[index][4], states[index][5]) for side, index in self.sole_links.items()}
            twist = pybullet.getBaseVelocity(self.body, physicsClientId=client)
        return TruthSample(self.time, _frame(pos, orn), twist, (pos,) + coms, soles, self._contact_rows(),
                           self._cycle_pressure, dict(self._cycle_foot_force))

    def packed_truth_sample(self):
        """``ground_truth.pack_truth_sample(self.truth_sample())``, what the hardware process sends;
        through the C API in one compiled call (pybullet_c_api.truth_floats) when the substeps went
        through it and a cycle has ended since the last reset: the same bytes."""
        at, found = self._contacts_at
        if self._compiled is None or self._cycle_pressure is None or at != self.time or found is not None:
            return pack_truth_sample(self.truth_sample())
        floats = self._compiled.truth_floats(self.time, tuple(self._cycle_pressure))
        links = tuple(self._compiled.contact_links())
        names = self._contact_names.get(links)
        if names is None:
            names = tuple(self._link_names.get(link, str(link)) for link in links)
            if len(self._contact_names) < 256:
                self._contact_names[links] = names
        return floats.tobytes(), names, len(self._link_ids) + 1, True, dict(self._cycle_foot_force)

    def ground_truth(self):
        """One cycle's GroundTruth (ground_truth.py; world frame, SI units)."""
        return self.truth_model.truth(self.truth_sample())

    def apply_body_wrench(self, link, reference_frame, point, force, torque, delay, duration):
        """Queue a wrench on ``link`` (see disturbances.py) from ``delay`` s after this world's
        present time, for ``duration`` s; returns the BodyWrench, or raises WrenchRefused."""
        wrench = BodyWrench(str(link), str(reference_frame), tuple(float(v) for v in point),
                            tuple(float(v) for v in force), tuple(float(v) for v in torque),
                            self.time + max(float(delay), 0.0), float(duration))
        self.disturbances.add(wrench, self.link_index)
        return wrench

    def base_com_in_link(self):
        """The torso link's centre of mass in its own frame (m)."""
        return -self._base_from_inertial[:3, :3].T @ self._base_from_inertial[:3, 3]

    def push(self, force, duration):
        """Push the torso with a world-frame force (N) at its centre of mass for duration (s),
        from now; an impulse is a force over one physics step (impulse / dt)."""
        return self.apply_body_wrench(self.model.base_link, 'world', self.base_com_in_link(), force,
                                      (0.0, 0.0, 0.0), 0.0, duration)

    def close(self):
        if self.client is not None:
            pybullet.disconnect(self.client)
            self.client = None
