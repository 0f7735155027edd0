"""Assembles the simulated hardware from config (hardware/interface.py's contract), in the
manager's process (local.py) or in a process of its own (process.py)."""
from op3_manager import config as cfg
from op3_manager.hardware.local import Hardware, build_hardware  # noqa: F401  (the in-process assembly)
from op3_manager.hardware.process import HardwareProcess


def load_hardware_config(override=None):
    """config/hardware.yaml's ``hardware`` section, deep-merged with an optional override."""
    return cfg.merged(cfg.load_yaml('hardware.yaml')['hardware'], override or {})


def build_hardware_process(model, hw_cfg, backend='pybullet', initial_q=None):
    """The same hardware in a process of its own (physics overlaps the manager's work)."""
    return HardwareProcess(model, hw_cfg, backend=backend, initial_q=initial_q)
