"""The simulated servos behind the bus: control tables, the firmware bank and a joint backend.

``run_cycle(duration)`` runs the firmware and the physics substep by substep (1 kHz by
default: the firmware period must equal the backend's dt) and then lets the firmware write its
present_* items, which the bus samples.
"""
import numpy as np

from op3_manager.errors import ConfigError, ControlTableError
from op3_manager.hardware.device import load_device
from op3_manager.hardware.control_table import ControlTableLayout, TableBank
from op3_manager.hardware.servo import ServoBank
from op3_manager.hardware.units import Units


def make_control_tables(model, device, servo_cfg):
    """One control table per joint in the model's joint order, in one TableBank, initialised
    as the OP3's dxl_init file does."""
    layout = ControlTableLayout(device['control_table'])
    overrides = {}
    for joint in model.joints:
        items = dict(servo_cfg.get('init_items', {}))
        items.update(servo_cfg.get('init_overrides', {}).get(joint.name, {}))
        items['ID'] = joint.dxl_id
        items['model_number'] = device['model_number']
        overrides[joint.name] = items
    return TableBank(layout, model.joint_names, overrides)


class SimulatedServos:
    """Servos of the model's joints driving ``backend`` (same joint order as the model)."""

    def __init__(self, model, backend, servo_cfg, device=None):
        self.model = model
        self.device = device or load_device(servo_cfg)
        self.units = Units(self.device)
        self.table_bank = make_control_tables(model, self.device, servo_cfg)
        self.tables = self.table_bank.tables
        self.backend = backend
        if tuple(backend.joint_names) != tuple(model.joint_names):
            raise ConfigError('the backend must drive the model joints in the model order')
        self.bank = ServoBank(self.table_bank, self.device, servo_cfg)
        self._indices = {}   # joint names of a sync write -> their servos' indices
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
        self.peak_speed, self.peak_torque = self.bank.peaks   # rad/s, N.m per servo: the largest met
        self.bank.precompile()      # the kernels the first cycle calls: compiled now, not in the loop
        backend.precompile(self.bank)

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

    def sync_write(self, item_name, values):
        """One item of a sync-write packet for several joints ({joint: raw value}), taken as each
        servo's ``ControlTable.write`` takes it, with one refresh of the firmware's cache for all.
        Returns (joint, reason) for each write refused, in the packet's order."""
        try:
            item = self.table_bank.layout.item(item_name)
        except ControlTableError as exc:
            return [(joint, str(exc)) for joint in values]
        raw = [int(v) for v in values.values()]
        if not (item.writable and item.memory != 'EEPROM' and raw
                and item.minimum <= min(raw) and max(raw) <= item.maximum):
            refused, accepted, accepted_raw = [], [], []
            for joint, value in zip(values, raw):
                reason = self.tables[joint].refusal(item, value)
                if reason:
                    refused.append((joint, reason))
                else:
                    accepted.append(joint)
                    accepted_raw.append(value)
        else:
            refused, accepted, accepted_raw = [], list(values), raw
        if accepted:
            indices = self._indices_of(accepted)
            if item_name == 'goal_position' and isinstance(indices, slice):   # every servo: the controller's write
                self.bank.write_goals(np.array(accepted_raw, dtype=np.int64))
            else:
                self.table_bank.column(item_name)[indices] = accepted_raw
                self.bank.refresh_item(item_name, indices)
        return refused

    def _indices_of(self, joints):
        """The servos' indices of ``joints``: every servo in the bank's order (the controller's
        goal write each cycle) as a slice, which numpy copies faster than it gathers; else an
        integer array, kept by the joints' names (the controller writes the same joints each cycle)."""
        key = tuple(joints)
        indices = self._indices.get(key)
        if indices is None:
            index = self.table_bank.index
            indices = np.array([index[joint] for joint in joints])
            if np.array_equal(indices, np.arange(len(self.table_bank.names))):
                indices = slice(None)
            if len(self._indices) < 64:
                self._indices[key] = indices
        return indices

    def raw_write(self, start_item, values):
        """WriteControlTable packets ({joint: bytes} from ``start_item``), as each table takes them.
        Returns (joint, reason) for each write refused."""
        return _each(values, lambda joint, data: self.tables[joint].write_bytes(start_item, data))

    def run_cycle(self, duration):
        """Firmware + physics for ``duration`` seconds (a whole number of substeps)."""
        steps = int(round(duration / self.backend.dt))
        backend, bank = self.backend, self.bank
        backend.run_firmware(bank, steps)
        self.time += steps * backend.dt
        q, v = backend.joint_states()
        bank.sample_present(q, v)
        backend.end_cycle(duration)


def _each(values, write):
    """write(joint, value) for each of ``values`` ({joint: value}); (joint, reason) of each refused."""
    refused = []
    for joint, value in values.items():
        try:
            write(joint, value)
        except ControlTableError as exc:
            refused.append((joint, str(exc)))
    return refused
