"""The simulated servos behind the bus: control tables, the firmware bank and a joint backend.

``run_cycle(duration)`` runs the firmware and the physics substep by substep (1 kHz by
default: the firmware period must equal the backend's dt) and then lets the firmware write its
present_* items, which the bus samples.
"""
import numpy as np

from op3_manager import config as cfg
from op3_manager.errors import ConfigError
from op3_manager.hardware.control_table import ControlTable, ControlTableLayout
from op3_manager.hardware.servo import ServoBank
from op3_manager.hardware.units import Units


def load_device(servo_cfg):
    """The servo model's device description (config/<device>.yaml)."""
    return cfg.load_yaml(servo_cfg['device'])


def make_control_tables(model, device, servo_cfg):
    """One control table per joint, initialised as the OP3's dxl_init file does."""
    layout = ControlTableLayout(device['control_table'])
    tables = {}
    for joint in model.joints:
        overrides = dict(servo_cfg.get('init_items', {}))
        overrides.update(servo_cfg.get('init_overrides', {}).get(joint.name, {}))
        overrides['ID'] = joint.dxl_id
        overrides['model_number'] = device['model_number']
        tables[joint.name] = ControlTable(layout, overrides)
    return tables


class SimulatedServos:
    """Servos of the model's joints driving ``backend`` (same joint order as the model)."""

    def __init__(self, model, backend, servo_cfg, device=None):
        self.model = model
        self.device = device or load_device(servo_cfg)
        self.units = Units(self.device)
        self.tables = make_control_tables(model, self.device, servo_cfg)
        self.backend = backend
        if tuple(backend.joint_names) != tuple(model.joint_names):
            raise ConfigError('the backend must drive the model joints in the model order')
        self.bank = ServoBank(model.joint_names, self.tables, self.device, servo_cfg)
        if abs(self.bank.period - backend.dt) > 1e-12:
            raise ConfigError('the firmware period (%g s) must equal the physics step (%g s)'
                             % (self.bank.period, backend.dt))
        q, _ = backend.joint_states()
        self._hold(q)
        # a world put back in a pose (a simulation reset): the servos hold that pose, errors cleared
        getattr(backend, 'reset_listeners', []).append(self.restart)
        if servo_cfg.get('torque_on_at_start', True):
            for table in self.tables.values():
                table.write('torque_enable', 1)
        self.time = 0.0
        self.peak_speed = np.zeros(len(model.joint_names))
        self.peak_torque = np.zeros(len(model.joint_names))

    def _hold(self, q):
        """Present and goal positions at the joint pose q (rad)."""
        for i, table in enumerate(self.bank.tables):
            ticks = int(self.units.rad_to_ticks(q[i]))
            table.set('present_position', ticks)
            table.set('goal_position', ticks)
            self.bank._refresh(i, 'goal_position')

    def restart(self, q):
        """After the world put the joints at q (rad): hold q; hardware errors cleared (as a reboot
        would), the torque as it was, the overload timers at zero."""
        self._hold(q)
        for i, table in enumerate(self.bank.tables):
            if table.get('hardware_error_status'):
                torque = table.get('torque_enable')
                self.bank.reboot(i)
                table.set('torque_enable', torque)
                self.bank._refresh(i, 'torque_enable')
        self.bank.at_limit_time[:] = 0.0

    def run_cycle(self, duration):
        """Firmware + physics for ``duration`` seconds (a whole number of substeps)."""
        steps = int(round(duration / self.backend.dt))
        backend, bank = self.backend, self.bank
        for _ in range(steps):
            q, v = backend.joint_states()
            tau = bank.firmware_step(q, v)
            backend.apply_torques(tau)
            backend.substep()
            np.maximum(self.peak_speed, np.abs(v), out=self.peak_speed)
            np.maximum(self.peak_torque, np.abs(bank.torque), out=self.peak_torque)
        self.time += steps * backend.dt
        q, v = backend.joint_states()
        bank.sample_present(q, v)
        backend.end_cycle(duration)
