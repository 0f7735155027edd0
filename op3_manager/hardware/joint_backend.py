"""What the servos drive: a set of joints that take torques and report position and speed.

``JointBackend`` is the interface; ``RigidJointBackend`` is the plain in-memory backend for
unit tests: each joint an independent rotor of given inertia (kg.m^2) with optional Coulomb
friction, integrated semi-implicitly. The PyBullet world (world.py) is the other backend.
"""
import numpy as np


class JointBackend:
    """Joints in a fixed order (``joint_names``); positions rad, speeds rad/s, torques N.m."""

    joint_names = ()
    dt = 0.001
    cycle_physics_seconds = None   # wall seconds of the physics engine's steps in the last cycle (none here)

    def joint_states(self):
        """(positions, velocities) arrays."""
        raise NotImplementedError

    def apply_torques(self, torques):
        """Torques to hold during the next substep."""
        raise NotImplementedError

    def substep(self):
        """Advance the physics by ``dt``."""
        raise NotImplementedError

    def run_firmware(self, bank, steps):
        """``steps`` substeps of a ServoBank (servo.py) driving these joints: each firmware
        period's torques from the joints' state, then one physics step."""
        for _ in range(steps):
            q, v = self.joint_states()
            self.apply_torques(bank.firmware_step(q, v))
            self.substep()

    def end_cycle(self, cycle_dt):
        """Hook at the end of each control cycle (sensors, ground truth); default nothing."""

    def precompile(self, bank):
        """Compile the kernels a cycle of ``bank`` (servo.ServoBank) will call, ahead of the loop;
        default nothing."""

    def imu(self):
        """IMU readings, where the backend has a body (None here)."""
        return None

    def ground_truth(self):
        """World ground truth, where the backend has a world (None here)."""
        return None

    def close(self):
        """Release what the backend holds (a simulator's connection); default nothing."""

    def state_digest(self):
        """Bytes identifying the full physical state (for determinism checks)."""
        q, v = self.joint_states()
        return np.concatenate([q, v]).tobytes()


class RigidJointBackend(JointBackend):
    """Independent joints: I qdd = tau - coulomb sign(qd); no gravity, no coupling."""

    def __init__(self, joint_names, inertia, dt=0.001, coulomb=0.0, initial=None):
        self.joint_names = tuple(joint_names)
        n = len(self.joint_names)
        self.inertia = np.broadcast_to(np.asarray(inertia, dtype=float), (n,)).copy()
        self.dt = float(dt)
        self.coulomb = float(coulomb)
        self.q = np.zeros(n) if initial is None else np.asarray(initial, dtype=float).copy()
        self.v = np.zeros(n)
        self.tau = np.zeros(n)
        self.time = 0.0

    def joint_states(self):
        return self.q.copy(), self.v.copy()

    def apply_torques(self, torques):
        self.tau = np.asarray(torques, dtype=float).copy()

    def substep(self):
        v_free = self.v + self.dt * self.tau / self.inertia
        # Coulomb friction as an impulse bounded by what would stop the joint
        max_dv = self.dt * self.coulomb / self.inertia
        self.v = np.where(np.abs(v_free) <= max_dv, 0.0, v_free - np.sign(v_free) * max_dv)
        self.q = self.q + self.dt * self.v
        self.time += self.dt
