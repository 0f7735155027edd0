"""One configuration source: the YAML files under ``config/``.

Launch files load them as ROS parameters; tests and benchmarks load them here as plain dicts.
"""
import copy
import os

import yaml

from op3_manager.errors import ConfigError

PACKAGE_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONFIG_DIR = os.path.join(PACKAGE_ROOT, 'config')


def package_path(*parts):
    """Absolute path of a file inside the package (urdf/, config/, ...)."""
    return os.path.join(PACKAGE_ROOT, *parts)


def load_yaml(path):
    """Load one YAML file as a dict (a relative path is taken inside config/)."""
    if not os.path.isabs(path):
        path = os.path.join(CONFIG_DIR, path)
    with open(path) as f:
        data = yaml.safe_load(f) or {}
    if not isinstance(data, dict):
        raise ConfigError('%s: the top level must be a mapping' % path)
    return data


def merged(base, override):
    """Deep merge of two config dicts (override wins); neither input is modified."""
    out = copy.deepcopy(base)
    for key, value in (override or {}).items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merged(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def positive_count(section, key, where):
    """``section[key]`` as a whole number of at least 1 (a count of cycles, say), or a ConfigError
    naming ``where`` and the key."""
    value = section.get(key)
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise ConfigError('%s.%s: %r is not a whole number of at least 1' % (where, key, value))
    return value
