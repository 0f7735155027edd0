"""Module parameters from a YAML file of config/ (plus overrides), so that a module entry of
the manager's config can say ``params: {config: walking.yaml}``."""
from op3_manager import config as cfg


def load_module_config(config, overrides=None):
    """The whole YAML file ``config`` (inside config/ unless absolute), deep-merged with overrides."""
    return cfg.merged(cfg.load_yaml(config), overrides or {})


def apply_servo_gains(result, gains, joints=None):
    """Set the position P/I/D gains (Dynamixel units) a module asks of its joints' servos."""
    for name in joints or result:
        state = result[name]
        state.position_p_gain = int(gains['p'])
        state.position_i_gain = int(gains['i'])
        state.position_d_gain = int(gains['d'])
