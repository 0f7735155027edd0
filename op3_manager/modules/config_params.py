"""Module parameters from a YAML file of config/ (plus overrides), so that a module entry of
the manager's config can say ``params: {config: walking.yaml}``."""
import dataclasses

from op3_manager import config as cfg
from op3_manager.errors import ConfigError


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


def strict_values(cls, section, where):
    """The keyword arguments of the dataclass ``cls`` from a config mapping, every field present
    and no other key; raises ConfigError naming ``where`` (file and section) and the keys."""
    names = [f.name for f in dataclasses.fields(cls)]
    check_keys(section, names, where)
    return {n: section[n] for n in names}


def typed_values(cls, section, where):
    """strict_values with each value turned into its field's type: bool, int, float, or a tuple
    of floats (other types as they are)."""
    values = strict_values(cls, section, where)
    for f in dataclasses.fields(cls):
        if f.type is tuple:
            values[f.name] = tuple(float(x) for x in values[f.name])
        elif f.type in (bool, int, float):
            values[f.name] = f.type(values[f.name])
    return values


def check_keys(section, names, where):
    """Raise ConfigError naming ``where`` unless the mapping has exactly the keys ``names``."""
    if not isinstance(section, dict):
        raise ConfigError('%s: a mapping is needed, not %r' % (where, section))
    missing = [n for n in names if n not in section]
    unknown = sorted(k for k in section if k not in names)
    if missing or unknown:
        raise ConfigError('%s:%s%s' % (where, ' missing %s' % ', '.join(missing) if missing else '',
                                       ' unknown %s' % ', '.join(unknown) if unknown else ''))
