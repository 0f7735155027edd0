"""The OP3 in this process, as the evaluations and benchmarks drive it: the model, the simulated
hardware in the manager's process (hardware/local.py) and a Manager of config/manager.yaml's
modules, stepped one cycle at a time. The walking module's odometry is fed each cycle from the
joints and the IMU, as the node's /odom feeds it: the navigator walks to its goals by it."""
import numpy as np

from op3_manager import config as cfg
from op3_manager.framework.manager import Manager
from op3_manager.hardware.factory import build_hardware, load_hardware_config
from op3_manager.robot.model import RobotModel


class InProcessRobot:
    """``overrides``: {a module's name, or the config file its params read (``walking.yaml``):
    a dict merged over that module's configuration} (its params' ``overrides``)."""

    def __init__(self, overrides=None):
        self.model = RobotModel.load(cfg.load_yaml('robot.yaml')['robot'])
        self.hardware = build_hardware(self.model, load_hardware_config())
        manager_cfg = cfg.load_yaml('manager.yaml')['manager']
        for key, values in (overrides or {}).items():
            for module in manager_cfg['motion_modules']:
                params = module.get('params', {})
                if values and (module['name'] == key or (key.endswith('.yaml') and params.get('config') == key)):
                    params['overrides'] = values
        self.manager = Manager(self.model, self.hardware, manager_cfg)
        self.controller = self.manager.controller
        self.world = self.hardware.world
        self.walker = self.controller.modules.get('walking_module')

    def step(self, odometry=True):
        """One manager cycle, then (``odometry``) the walking module's odometry of its joints and IMU."""
        self.manager.step()
        if odometry and self.walker is not None and self.manager.imu is not None:
            c = self.controller
            q = np.array([c.dxls[n].present_position for n in self.model.joint_names])
            self.walker.odometry(q, self.manager.imu['orientation'])

    def stand_up(self):
        """The stand module takes the joints and stands the robot up (from the next cycle)."""
        c = self.controller
        self.manager.submit(lambda: (c.send_command('stand_module', 'stand'), c.enable_module('stand_module')))

    @property
    def now(self):
        """s of manager (robot) time."""
        return self.manager.now

    def close(self):
        self.manager.close()
        self.hardware.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
