"""The contract between the framework and the hardware it drives.

The manager and the ROS node use only this: ``bus`` (hardware/bus.py's DynamixelBus calls:
bulk_read, sync_write, write, write_bytes, cycle, tables, write_errors, stats), ``units`` (tick
and unit conversions), ``world`` (the simulator's side, ``SimulatedWorld``; a real robot would
have none), ``compute_time()``, ``physics_time()`` and ``close()``. Two implementations: the simulated hardware in
the manager's process (hardware/local.py) and the same in a process of its own
(hardware/process.py). Units: rad, s, N, m.
"""
import abc


class SimulatedWorld(abc.ABC):
    """What the framework, the ROS node and the tools ask of the simulator (world frame)."""

    @abc.abstractmethod
    def imu(self):
        """The IMU: {'orientation': (x, y, z, w), 'gyro': rad/s, 'acc': m/s^2} in imu_link axes."""

    @abc.abstractmethod
    def ground_truth(self):
        """The last cycle's GroundTruth (hardware/ground_truth.py)."""

    @abc.abstractmethod
    def reset(self, q):
        """The robot back at its start, at rest in joint pose q (rad, model order)."""

    @abc.abstractmethod
    def apply_body_wrench(self, link, reference_frame, point, force, torque, delay, duration):
        """Queue a wrench (hardware/disturbances.py); returns the BodyWrench or raises WrenchRefused."""

    @abc.abstractmethod
    def push(self, force, duration):
        """A force (N, world) at the torso's centre of mass for ``duration`` s."""

    @abc.abstractmethod
    def wrench_in_world(self, wrench):
        """A BodyWrench now, in world terms: (point m, force N, torque N.m)."""

    @abc.abstractmethod
    def base_com_in_link(self):
        """The torso link's centre of mass in its own frame (m)."""

    @abc.abstractmethod
    def torso_pose(self):
        """The torso's (body_link's) 4x4 world pose."""


class HardwareInterface(abc.ABC):
    """The hardware the manager drives; its attributes: ``bus``, ``units``, ``world``."""

    def compute_time(self):
        """Seconds the hardware spent outside the manager's own process on the last cycle it
        answered (None: it has no time of its own, as when it runs in the manager's process)."""
        return None

    def physics_time(self):
        """Wall seconds the simulator's own steps (PyBullet's stepSimulation) took in the last
        cycle answered: the floor of a lockstep cycle (None without a physics engine)."""
        return None

    def wait_ready(self):
        """Return once the hardware answers (a process of its own may still be loading the
        robot); raises if it cannot start. Hardware in the manager's process is ready at once."""
        return None

    @abc.abstractmethod
    def close(self):
        """Release the simulator (and its process)."""
