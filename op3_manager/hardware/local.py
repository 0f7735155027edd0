"""The simulated hardware in the manager's own process: servos, bus and the backend behind them."""
from op3_manager.errors import ConfigError
from op3_manager.hardware.bus import DynamixelBus
from op3_manager.hardware.interface import HardwareInterface
from op3_manager.hardware.joint_backend import RigidJointBackend
from op3_manager.hardware.device import load_device
from op3_manager.hardware.simulated_servos import SimulatedServos


class Hardware(HardwareInterface):
    """What the manager talks to (``bus``, ``units``) and what tests look at (``world``, ``servos``)."""

    def __init__(self, bus, servos, world):
        self.bus = bus            # DynamixelBus
        self.servos = servos      # SimulatedServos: the firmware bank and its control tables
        self.world = world        # the backend: PyBulletWorld, or RigidJointBackend for unit tests
        self.units = servos.units

    def physics_time(self):
        return self.world.cycle_physics_seconds

    def close(self):
        self.world.close()


def build_hardware(model, hw_cfg, backend='pybullet', gui=None, initial_q=None, rigid_inertia=0.01):
    """The simulated OP3 hardware. backend: 'pybullet' (the world) or 'memory' (independent
    rigid joints of ``rigid_inertia`` kg.m^2, for unit tests)."""
    device = load_device(hw_cfg['servo'])
    q0 = model.init_pose() if initial_q is None else initial_q
    if backend == 'pybullet':
        from op3_manager.hardware.world import PyBulletWorld
        world = PyBulletWorld(model, hw_cfg['world'], hw_cfg['servo'], initial_q=q0, gui=gui)
    elif backend == 'memory':
        world = RigidJointBackend(model.joint_names, rigid_inertia, dt=float(hw_cfg['world']['physics_dt']),
                                  coulomb=float(hw_cfg['servo']['coulomb_friction']), initial=q0)
    else:
        raise ConfigError('unknown hardware backend %r (pybullet or memory)' % backend)
    servos = SimulatedServos(model, world, hw_cfg['servo'], device)
    return Hardware(bus=DynamixelBus(servos, hw_cfg['bus']), servos=servos, world=world)
