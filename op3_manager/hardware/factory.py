"""Assembles the simulated hardware from config (hardware/interface.py's contract), in the
manager's process (local.py) or in a process of its own (process.py)."""
from op3_manager import config as cfg
from op3_manager.hardware.process import HardwareProcess


def build_hardware(model, hw_cfg, **options):
    """The hardware in the manager's process (local.build_hardware; imported here, not at the
    top, so that a manager whose hardware runs in a process of its own never loads the firmware)."""
    from op3_manager.hardware.local import build_hardware as build_local
    return build_local(model, hw_cfg, **options)


def load_hardware_config(override=None):
    """config/hardware.yaml's ``hardware`` section, deep-merged with an optional override."""
    return cfg.merged(cfg.load_yaml('hardware.yaml')['hardware'], override or {})


def build_hardware_process(model, hw_cfg, backend='pybullet', initial_q=None, wait=True):
    """The same hardware in a process of its own (physics overlaps the manager's work); ``wait``
    False: returns once the process is started (HardwareProcess.wait_ready)."""
    return HardwareProcess(model, hw_cfg, backend=backend, initial_q=initial_q, wait=wait)
