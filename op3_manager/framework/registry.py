"""Modules are registered from YAML only: ``module: python.path:Class`` plus its parameters.

Loading happens once at start-up from the configuration file; nothing arriving on a topic or
a service is ever imported.
"""
import importlib

from op3_manager.errors import ConfigError
from op3_manager.framework.module import MotionModule, SensorModule


class ModuleConfigError(ConfigError):
    """A module entry of the configuration that cannot be loaded."""


def load_class(path):
    """The class named by ``package.module:Class``."""
    if not isinstance(path, str) or ':' not in path:
        raise ModuleConfigError('module path %r is not of the form package.module:Class' % (path,))
    module_name, class_name = path.split(':', 1)
    try:
        cls = getattr(importlib.import_module(module_name), class_name)
    except (ImportError, AttributeError) as exc:
        raise ModuleConfigError('cannot load %s: %s' % (path, exc)) from exc
    return cls


def build_modules(entries, base):
    """Instances of every entry (a list of dicts: name, module, params) derived from base."""
    out, names = [], set()
    for entry in entries or []:
        name = entry.get('name')
        if not name or name in names or name == 'none':
            raise ModuleConfigError('every module needs a unique name other than "none": %r' % (entry,))
        cls = load_class(entry.get('module'))
        if not issubclass(cls, base):
            raise ModuleConfigError('%s is not a %s' % (entry.get('module'), base.__name__))
        out.append(cls(name, **(entry.get('params') or {})))
        names.add(name)
    return out


def build_motion_modules(entries):
    return build_modules(entries, MotionModule)


def build_sensor_modules(entries):
    return build_modules(entries, SensorModule)
