"""The ROBOTIS controller cycle, over any Bus (the simulated Dynamixel bus or a test double).

One ``process(sensors_in)``, in the ROBOTIS order:
  1. take the bulk read of last cycle -> every joint's present state (rad, SI units);
  2. (the goals computed last cycle were queued on the bus and go out at the start of this one);
  3. sensor modules; their results are merged into ``sensors``;
  4. every enabled motion module, in registration order;
  5. the one-owner-per-joint filter; joints owned by ``none`` hold their last goal;
  6. validation (NaN/inf refused, beyond-limit goals clamped), offsets, and the sync write of
     this cycle's goals, which reach the servos at the start of the next cycle.
Commands (ownership, control mode, direct goals, raw writes, offsets) are methods called
between cycles; each returns (ok, reason) and reports on the status queue. Nothing here knows
ROS or PyBullet.
"""
import math
import time
from collections import OrderedDict
from typing import Any, Dict, List, Optional, Sequence, Tuple

import yaml

from op3_manager.config import load_yaml
from op3_manager.errors import CommandRefused, ConfigError
from op3_manager.framework import raw_writes
from op3_manager.framework.bus_health import PacketLossMonitor
from op3_manager.framework.module import (CONTROL_MODES, STATUS_ERROR, STATUS_INFO, STATUS_WARN, DynamixelState,
                                          ModuleDirectory, is_finite_number)
from op3_manager.framework.ownership import NONE, Ownership

Result = Tuple[bool, str]   # (ok, the reason a request was refused, or 'ok')
DIRECT_MODE = 'DirectControlMode'
MOTION_MODE = 'MotionModuleMode'
OPERATING_MODE = {'position': 3, 'velocity': 1, 'torque': 0}
GAIN_ITEMS = ('position_p_gain', 'position_i_gain', 'position_d_gain')


class Controller:
    """The manager's controller: modules, joint ownership, direct mode, offsets."""

    def __init__(self, model, bus, units, motion_modules=(), sensor_modules=(), control_cycle=0.008,
                 ownership_timeout=3.0, clock=time.perf_counter, loss_monitor=None):
        self.model = model
        self.bus = bus
        self.units = units
        self.control_cycle = float(control_cycle)
        self.ownership_timeout = float(ownership_timeout)
        self.clock = clock
        self.joint_names = list(model.joint_names)
        self.modules = OrderedDict((m.name, m) for m in motion_modules)
        self.sensor_modules = list(sensor_modules)
        self.dxls = {n: DynamixelState() for n in self.joint_names}
        self.mode = MOTION_MODE
        self.direct_goals = {}
        self.offsets = {n: 0.0 for n in self.joint_names}
        self.offsets_enabled = False
        self.sensors = {}
        self.statuses = []        # (level, module name, text), drained by the ROS layer
        self.ownership_changed = True
        self._active_warnings = set()
        self._written_gains = {}
        self.stage_times = {}
        self.module_times = {}
        self._read_once = False
        # lost status packets, reported once a window with their rate (config/manager.yaml by default)
        self.loss_monitor = loss_monitor or PacketLossMonitor.from_config(
            load_yaml('manager.yaml')['manager']['bus_loss_report'], self.joint_names, self.control_cycle)
        directory = ModuleDirectory(self.modules, self._owner_of)
        for module in self.modules.values():
            module.attach(directory)
            module.initialize(self.control_cycle * 1000.0, model)
            if module.control_mode not in CONTROL_MODES:
                raise ConfigError('module %s has control mode %r (one of %s)'
                                 % (module.name, module.control_mode, CONTROL_MODES))
            bad = [j for j in module.result if j not in self.dxls]
            if bad:
                raise ConfigError('module %s drives unknown joints %s' % (module.name, bad))
        for sensor in self.sensor_modules:
            sensor.initialize(self.control_cycle * 1000.0, model)
        # who drives each joint (ownership.py), once the modules know their joints
        self.ownership = Ownership(self.joint_names, list(self.modules),
                                   [n for n, m in self.modules.items() if not m.result], self.control_cycle,
                                   self.ownership_timeout)

    # ----------------------------------------------------------------- status
    def report(self, level: int, module: str, text: str) -> None:
        """Queue a status (STATUS_INFO / WARN / ERROR) of ``module`` for /robotis/status."""
        self.statuses.append((level, module, text))

    def drain_statuses(self):
        out, self.statuses = self.statuses, []
        return out

    def _warn_once(self, key, level, module, text, active):
        """Report a condition when it starts, not on every cycle it lasts."""
        if active and key not in self._active_warnings:
            self._active_warnings.add(key)
            self.report(level, module, text)
        elif not active:
            self._active_warnings.discard(key)

    # ----------------------------------------------------------------- the cycle
    def process(self, sensors_in: Optional[Dict[str, float]] = None) -> None:
        """One control cycle: read the bus, run the sensor and motion modules, write the goals.

        Args:
            sensors_in: sensor items from outside the modules (the IMU's: gyro_x.., imu_qx..).
        """
        t0 = self.clock()
        self._read()
        t1 = self.clock()
        self.sensors = dict(sensors_in or {})
        for sensor in self.sensor_modules:
            try:
                sensor.process(self.dxls, self.sensors)
                self.sensors.update(sensor.result)
            except Exception as exc:  # a sensor module must not stop the loop
                self._warn_once(('sensor', sensor.name), STATUS_ERROR, sensor.name, 'sensor module raised: %r' % exc,
                                True)
        t2 = self.clock()
        self._advance_ownership()
        module_times = {}
        if self.mode == MOTION_MODE:
            for name, module in self.modules.items():
                if name not in self.enabled and not module.supervisor:
                    continue
                start = self.clock()
                try:
                    module.process(self.dxls, self.sensors)
                except Exception as exc:
                    self._module_failed(module, exc)
                module_times[name] = self.clock() - start
                for level, text in module.drain_statuses():
                    self.report(level, name, text)
            for module in list(self.modules.values()):
                for kind, target, command in module.drain_requests():
                    self._carry_out(module.name, kind, target, command)
        t3 = self.clock()
        self._write()
        t4 = self.clock()
        self.stage_times = {'read': t1 - t0, 'sensors': t2 - t1, 'modules': t3 - t2, 'write': t4 - t3}
        self.module_times = module_times

    def _read(self):
        read = self.bus.bulk_read()
        lost = set(read.lost)
        rows = dict(zip(read.items, read.rows))
        position, velocity, current = (rows.get(item) for item in ('present_position', 'present_velocity',
                                                                     'present_current'))
        gains = [(gain, rows[gain]) for gain in GAIN_ITEMS if gain in rows]
        for i, name in enumerate(read.names):
            if name in lost and self._read_once:
                continue
            dxl = self.dxls[name]
            offset = self.offsets[name] if self.offsets_enabled else 0.0
            if position is not None:
                dxl.present_position = self.units.tick_to_rad(position[i]) - offset
            if velocity is not None:
                dxl.present_velocity = float(self.units.units_to_rad_s(velocity[i]))
            if current is not None:
                dxl.present_torque = float(self.units.units_to_amps(current[i]))
            for gain, row in gains:
                setattr(dxl, gain, row[i])
            if not self._read_once:
                dxl.goal_position = dxl.present_position
        self._read_once = True
        news = self.loss_monitor.record(read.lost)
        if news is not None:
            self.report(news[0], 'bus', news[1])
        for name, error in read.errors.items():
            self._warn_once(('hw_error', name), STATUS_ERROR, 'bus',
                            '%s reports hardware error 0x%02x (torque is off)' % (name, error), True)
        for joint, item, reason in self.bus.write_errors:
            self.report(STATUS_ERROR, 'bus', 'write of %s to %s refused: %s' % (item, joint, reason))
        self.bus.write_errors.clear()

    def _carry_out(self, origin, kind, target, command):
        """A module's request to enable another module or to pass it a command."""
        if kind == 'enable':
            self.enable_module(target)
            return
        if kind == 'takeover':
            self.take_over(target)
            return
        requester = self.modules.get(origin)
        if target not in self.modules:
            text = 'command %r for unknown module %r' % (command, target)
            self.report(STATUS_ERROR, origin, text)
            requester.command_result(target, command, False, text)
            return
        try:
            text = self.modules[target].handle_command(command)
        except CommandRefused as exc:
            self.report(STATUS_ERROR, target, 'command %r refused: %s' % (command, exc))
            requester.command_result(target, command, False, str(exc))
            return
        except Exception as exc:  # a fault of the module, not a refusal: said so, the loop goes on
            reason = _fault(target, command, exc)
            self.report(STATUS_ERROR, target, reason)
            requester.command_result(target, command, False, reason)
            return
        if text:
            self.report(STATUS_INFO, target, text)
        requester.command_result(target, command, True, text or 'ok')

    def _owner_of(self, joint):
        return self.owner.get(joint, NONE)

    def send_command(self, target: str, command: Any) -> Result:
        """A command from outside (a topic) to a module.

        Returns:
            (ok, reason): a refusal (CommandRefused) or a module's fault is reported and refused.
        """
        if target not in self.modules:
            return self.refuse('unknown module %r' % target)
        try:
            text = self.modules[target].handle_command(command)
        except CommandRefused as exc:
            return self.refuse('%s: %s' % (target, exc))
        except Exception as exc:  # a fault of the module, not a refusal: said so, the loop goes on
            return self.refuse(_fault(target, command, exc))
        if text:
            self.report(STATUS_INFO, target, text)
        return True, 'ok'

    def _module_failed(self, module, exc):
        """A module that raises is disabled; its joints hold their position under 'none'."""
        self.report(STATUS_ERROR, module.name, 'process() raised %s: %s; module disabled, its joints hold position'
                    % (type(exc).__name__, exc))
        for joint in self.ownership.drop(module.name):
            self.dxls[joint].goal_position = self.dxls[joint].present_position
        self.ownership_changed = True
        try:
            module.on_module_disable()
        except Exception as exc:  # its clean-up failing too: said, and the joints still hold
            self.report(STATUS_ERROR, module.name, 'on_module_disable() raised %s: %s' % (type(exc).__name__, exc))

    def _goal_for(self, joint):
        """(goal rad, owner name) of a joint this cycle, from its owner or held."""
        if self.mode == DIRECT_MODE:
            return self.direct_goals.get(joint, self.dxls[joint].goal_position), NONE
        owner = self.owner[joint]
        if owner == NONE:
            return self.direct_goals.get(joint, self.dxls[joint].goal_position), NONE
        state = self.modules[owner].result.get(joint)
        return (state.goal_position if state is not None else self.dxls[joint].goal_position), owner

    def _write(self):
        ticks = {}
        gains = {g: {} for g in GAIN_ITEMS}
        active = self._active_warnings   # the texts are made only when a warning starts
        for joint in self.joint_names:
            goal, owner = self._goal_for(joint)
            dxl = self.dxls[joint]
            if not is_finite_number(goal):
                self._warn_once(('nan', joint), STATUS_ERROR, owner,
                                'goal of %s is %r: refused, holding %.4f rad' % (joint, goal, dxl.goal_position), True)
                goal = dxl.goal_position
            elif active:
                active.discard(('nan', joint))
            info = self.model.by_name[joint]
            clamped = info.clamp(goal)
            if clamped != goal:
                self._warn_once(('limit', joint), STATUS_WARN, owner,
                                'goal of %s %.4f rad is beyond its limits [%.4f, %.4f]: clamped'
                                % (joint, goal, info.lower, info.upper), True)
            elif active:
                active.discard(('limit', joint))
            dxl.goal_position = clamped
            offset = self.offsets[joint] if self.offsets_enabled else 0.0
            ticks[joint] = self.units.rad_to_tick(clamped + offset)
            if owner != NONE:
                state = self.modules[owner].result[joint]
                for gain in GAIN_ITEMS:
                    value = int(getattr(state, gain))
                    if self._written_gains.get((joint, gain), getattr(dxl, gain)) != value:
                        gains[gain][joint] = value
        self.bus.sync_write('goal_position', ticks)
        for gain, per_joint in gains.items():
            if per_joint:
                self.bus.sync_write(gain, per_joint)
                for joint, value in per_joint.items():
                    self._written_gains[(joint, gain)] = value

    # ----------------------------------------------------------------- ownership
    def present_modules(self) -> Tuple[List[str], List[str]]:
        """(joint names, owning module names) as published on present_joint_ctrl_modules."""
        return list(self.joint_names), [self.owner[j] for j in self.joint_names]

    def set_joint_modules(self, joint_names: Sequence[str], module_names: Sequence[str]) -> Result:
        """Give each joint to a module (or 'none'), with the ROBOTIS stop/wait handshake.

        Returns:
            (ok, reason): refused for a length mismatch, an unknown joint or module, or a joint
            the module cannot drive.
        """
        joint_names, module_names = list(joint_names), list(module_names)
        if len(joint_names) != len(module_names):
            return self.refuse('set_joint_ctrl_modules: %d joint names but %d module names'
                                % (len(joint_names), len(module_names)))
        if not joint_names:
            return self.refuse('set_joint_ctrl_modules: no joints given')
        new_owner = self.ownership.planned()
        for joint, module in zip(joint_names, module_names):
            if joint not in self.dxls:
                return self.refuse('unknown joint %r' % joint)
            if module != NONE and module not in self.modules:
                return self.refuse('unknown module %r' % module)
            if module != NONE and joint not in self.modules[module].result:
                return self.refuse('module %s cannot drive %s' % (module, joint))
            new_owner[joint] = module
        self.ownership.request(new_owner, self._stop)
        return True, 'ok'

    def enable_module(self, module_name: str) -> Result:
        """Give a module every joint it can drive (``none`` frees all joints).

        Returns:
            (ok, reason): refused for an unknown module.
        """
        if module_name == NONE:
            self.ownership.release_all(self._stop)
            return True, 'ok'
        if module_name not in self.modules:
            return self.refuse('unknown module %r' % module_name)
        new_owner = self.ownership.planned()
        for joint in self.modules[module_name].result:
            new_owner[joint] = module_name
        self.ownership.request(new_owner, self._stop, explicitly=module_name)
        return True, 'ok'

    def take_over(self, module_name: str) -> Result:
        """Give a module every joint it can drive at once: the modules that lose joints are told
        to stop and switched out in this cycle, without waiting for them (a safety stop)."""
        handover, losing = self.ownership.take_over(module_name, self.modules[module_name].result, self._stop)
        self._hand_over(handover)
        self.report(STATUS_WARN, 'controller', '%s took every joint at once from %s' % (module_name, losing))
        return True, 'ok'

    def _stop(self, name):
        self.modules[name].stop()

    def _advance_ownership(self):
        """One cycle of the ownership handshake (ownership.py)."""
        handover = self.ownership.advance(lambda name: self.modules[name].is_running())
        if handover is not None:
            self._hand_over(handover)

    def _hand_over(self, handover):
        """Carry out a change of hands: the servos' modes, the modules' enable and disable."""
        if handover.overdue:
            self.report(STATUS_WARN, 'controller', 'modules %s still running after %.1f s: taking their joints'
                        % (handover.overdue, self.ownership_timeout))
        self._switch_operating_modes(handover.old_owner, handover.owner)
        for name in handover.disabled:
            self.modules[name].enabled = False
            self.modules[name].on_module_disable()
        for name in handover.enabled:
            self.modules[name].enabled = True
            self.modules[name].on_module_enable()
        self.ownership_changed = True
        self.report(STATUS_INFO, 'controller', 'joint modules: %s' % _ownership_text(self.owner))

    # the ownership's state, as the node, the modules and the tests read it
    @property
    def owner(self):
        return self.ownership.owner

    @property
    def enabled(self):
        return self.ownership.enabled

    @property
    def explicitly_enabled(self):
        return self.ownership.explicitly_enabled

    def _switch_operating_modes(self, old_owner, new_owner):
        """A joint given to a module of another control mode: torque off, mode, torque on."""
        for joint, module in new_owner.items():
            mode = self.modules[module].control_mode if module != NONE else 'position'
            old = old_owner[joint]
            old_mode = self.modules[old].control_mode if old != NONE else 'position'
            if mode != old_mode:
                self.bus.write(joint, 'torque_enable', 0)
                self.bus.write(joint, 'operating_mode', OPERATING_MODE[mode])
                self.bus.write(joint, 'torque_enable', 1)

    # ----------------------------------------------------------------- other commands
    def set_control_mode(self, mode: str) -> Result:
        """DirectControlMode (goals from set_direct_goals) or MotionModuleMode.

        Returns:
            (ok, reason): refused for another mode.
        """
        if mode not in (DIRECT_MODE, MOTION_MODE):
            return self.refuse('unknown control mode %r (%s or %s)' % (mode, DIRECT_MODE, MOTION_MODE))
        if mode == self.mode:
            return True, 'ok'
        if mode == DIRECT_MODE:
            self.enable_module(NONE)
            self.direct_goals = {}
        self.mode = mode
        self.report(STATUS_INFO, 'controller', 'control mode: %s' % mode)
        return True, 'ok'

    def set_direct_goals(self, names: Sequence[str], positions: Sequence[float]) -> Result:
        """Goals (rad) for joints in direct mode, or for joints owned by 'none'.

        Returns:
            (ok, reason): refused for a length mismatch, an unknown joint, a value not finite,
            a joint a module owns; a goal beyond its limits is clamped (STATUS_WARN).
        """
        names, positions = list(names), list(positions)
        if len(names) != len(positions):
            return self.refuse('set_joint_states: %d names but %d positions' % (len(names), len(positions)))
        accepted = {}
        for name, value in zip(names, positions):
            if name not in self.dxls:
                return self.refuse('set_joint_states: unknown joint %r' % name)
            if not is_finite_number(value):
                return self.refuse('set_joint_states: position of %s is %r' % (name, value))
            if self.mode != DIRECT_MODE and self.owner[name] != NONE:
                return self.refuse('set_joint_states: %s is owned by %s (not in direct mode)'
                                   % (name, self.owner[name]))
            info = self.model.by_name[name]
            if info.clamp(value) != value:
                self.report(STATUS_WARN, 'controller', 'set_joint_states: %s %.4f rad beyond [%.4f, %.4f]: clamped'
                            % (name, value, info.lower, info.upper))
            accepted[name] = info.clamp(float(value))
        self.direct_goals.update(accepted)
        return True, 'ok'

    def sync_write_item(self, item: str, joint_names: Sequence[str], values: Sequence[int]) -> Result:
        """A raw sync write of one control-table item (SyncWriteItem; raw_writes.py).

        Returns:
            (ok, reason): refused for an unknown item or joint, a read-only item, a value out of range.
        """
        if len(joint_names) != len(values):
            return self.refuse('sync_write_item: %d joints but %d values' % (len(joint_names), len(values)))
        refused = raw_writes.sync_write_item(self.bus, self.dxls, item, dict(zip(joint_names, values)))
        return self.refuse(refused) if refused else (True, 'ok')

    def write_control_table(self, joint: str, start_item: str, data_length: int, data: bytes) -> Result:
        """Raw bytes for one joint (WriteControlTable; raw_writes.py).

        Returns:
            (ok, reason): refused unless the bytes land on whole, writable items.
        """
        refused = raw_writes.write_control_table(self.bus, self.dxls, joint, start_item, data_length, data)
        return self.refuse(refused) if refused else (True, 'ok')

    def load_offsets(self, path: str) -> Result:
        """Offsets (rad) from a YAML file: ``offset: {joint: rad}``, as ROBOTIS' offset file.

        Returns:
            (ok, reason): refused for a file that cannot be read, an unknown joint, a bad value.
        """
        try:
            with open(path) as f:
                data = yaml.safe_load(f) or {}
            offsets = data.get('offset', data)
            if not isinstance(offsets, dict):
                raise CommandRefused('no "offset" mapping')
            parsed = {}
            for joint, value in offsets.items():
                if joint not in self.dxls:
                    raise CommandRefused('unknown joint %r' % joint)
                if not is_finite_number(value) or abs(float(value)) > math.pi:
                    raise CommandRefused('offset of %s is %r' % (joint, value))
                parsed[joint] = float(value)
        except (OSError, CommandRefused, yaml.YAMLError) as exc:
            return self.refuse('load_offset %s: %s' % (path, exc))
        self.offsets = {n: parsed.get(n, 0.0) for n in self.joint_names}
        self.report(STATUS_INFO, 'controller', 'offsets loaded from %s (%d joints)' % (path, len(parsed)))
        return True, 'ok'

    def enable_offsets(self, enable: bool) -> Result:
        """Apply the loaded offsets to the goals (or stop applying them)."""
        self.offsets_enabled = bool(enable)
        self.report(STATUS_INFO, 'controller', 'offsets %s' % ('enabled' if enable else 'disabled'))
        return True, 'ok'

    def refuse(self, reason: str) -> Result:
        """Report a refused request as STATUS_ERROR; (False, reason)."""
        self.report(STATUS_ERROR, 'controller', reason)
        return False, reason


def _fault(target, command, exc):
    """The words for a command handler that raised something other than a refusal."""
    return 'command %r failed in %s: %s: %s (a fault of the module, not a refusal)' % (
        command, target, type(exc).__name__, exc)


def _ownership_text(owner):
    by_module = {}
    for joint, module in owner.items():
        by_module.setdefault(module, []).append(joint)
    return '; '.join('%s: %d joints' % (m, len(j)) for m, j in sorted(by_module.items()))

