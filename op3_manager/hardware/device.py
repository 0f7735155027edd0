"""The servo model's device description (config/<device>.yaml: its control table, units and
model number), read without the servo firmware, so that a process that only talks to the
simulated hardware (the manager, with the hardware in a process of its own) does not import
the compiled firmware (numba: 0.7 s of start-up)."""
from op3_manager import config as cfg


def load_device(servo_cfg):
    """The device description named by ``servo_cfg['device']`` (a config file name)."""
    return cfg.load_yaml(servo_cfg['device'])
