"""The XM430-W350's firmware and motor, for a bank of servos at once (numpy arrays).

Every ``firmware_period`` (1 ms) each servo: quantizes its encoder to ticks, runs its position
PID on the tick error in Dynamixel gain units (KPP = P/128, KPI = I/65536, KPD = D/16) to a
PWM duty saturated by pwm_limit / goal_pwm, and drives a DC motor whose torque follows the
torque-speed line tau = tau_stall (duty - w / w_no_load) (so |w| cannot exceed w_no_load
under its own drive), limited by current_limit and the stall torque. The gearbox adds viscous
and (smoothed) Coulomb friction. It counts time spent at the torque limit and
trips the overload error, dropping torque when the shutdown mask says so.
Inputs are the joint's true position (rad) and speed (rad/s); the output is the joint torque
(N.m). Control-table values are cached as arrays, refreshed by the tables' listeners (a write to one
servo) and by ``refresh_item`` (the bus's sync write to several), so a bus write changes the
firmware's behaviour from the next firmware period, as on the servo.
"""
import numpy as np

from op3_manager.hardware import firmware_kernel as kernel
from op3_manager.native_calls import precompile

PRESENT_ITEMS = ('present_position', 'present_velocity', 'present_current', 'present_pwm')


class ServoBank:
    """N servos' firmware state; index i is the servo of ``names[i]``."""

    def __init__(self, table_bank, device, servo_cfg):
        self.table_bank = table_bank
        self.names = list(table_bank.names)
        self.tables = [table_bank.tables[n] for n in self.names]
        motor, fw = device['motor'], device['firmware']
        self.tau_stall = float(motor['stall_torque'])
        self.i_stall = float(motor['stall_current'])
        self.w_no_load = float(motor['no_load_speed'])
        self.pwm_full = float(motor['pwm_full_scale'])
        self.p_div, self.i_div, self.d_div = (float(fw['%s_gain_divisor' % k]) for k in 'pid')
        self.period = float(fw['period'])
        u = device['units']
        self.rad_per_tick = float(u['rad_per_tick'])
        self.zero_tick = int(u['zero_tick'])
        self.current_unit = float(u['current_unit_a'])
        self.rad_s_per_vel_unit = float(u['velocity_unit_rpm']) * 2.0 * np.pi / 60.0
        self.viscous = float(servo_cfg['viscous_friction'])
        self.coulomb = float(servo_cfg['coulomb_friction'])
        self.coulomb_speed = float(servo_cfg['coulomb_smoothing_speed'])
        self.backlash_ticks = float(servo_cfg.get('backlash', 0.0)) / self.rad_per_tick
        self.overload_time = float(servo_cfg['overload_time'])
        self.overload_margin = float(servo_cfg['overload_margin'])
        self.overload_bit = 1 << int(device['error_bits']['overload'])
        n = len(self.names)
        # what the compiled firmware reads and writes (firmware_kernel.py's rows), and views of them
        self.params = np.zeros((kernel.PARAMETER_ROWS, n))
        self.state = np.zeros((kernel.STATE_ROWS, n))
        self.peaks = np.zeros((2, n))   # the largest |speed| (rad/s) and |torque| (N.m) met, per servo
        self.constants = np.zeros(kernel.CONSTANTS)
        for index, value in ((kernel.TICKS_PER_RAD, 1.0 / self.rad_per_tick),
                             (kernel.HALF_BACKLASH_TICKS, 0.5 * self.backlash_ticks),
                             (kernel.TAU_STALL, self.tau_stall), (kernel.PWM_FULL, self.pwm_full),
                             (kernel.W_NO_LOAD, self.w_no_load), (kernel.VISCOUS, self.viscous),
                             (kernel.COULOMB, self.coulomb), (kernel.RAD_S_PER_VELOCITY_UNIT, self.rad_s_per_vel_unit),
                             (kernel.ZERO_TICK, self.zero_tick), (kernel.I_STALL, self.i_stall),
                             (kernel.CURRENT_UNIT, self.current_unit)):
            self.constants[index] = value
        self.integral = self.state[kernel.INTEGRAL]
        self.vel_integral = self.state[kernel.VELOCITY_INTEGRAL]
        self.prev_error = self.state[kernel.PREVIOUS_ERROR]
        self.pwm = self.state[kernel.PWM]
        self.torque = self.state[kernel.TORQUE]
        self._goal_less_zero = self.params[kernel.GOAL_LESS_ZERO]
        self._joint_torque = np.zeros(n)
        self._present = tuple(table_bank.column(name) for name in PRESENT_ITEMS)   # the tables' columns of them
        self._present_bounds = np.ascontiguousarray(np.hstack(table_bank.bounds(PRESENT_ITEMS)).T)
        self._coulomb_speed = np.full(n, self.coulomb_speed)   # an array: array / array costs less than / a float
        self.at_limit_time = np.zeros(n)
        self._timing_overload = False   # some timer is above zero (else the watch has nothing to add)
        self._arrays = {}
        self._refresh_all()
        for i, table in enumerate(self.tables):
            table.listeners.append(lambda item, i=i: self._refresh(i, item.name))

    # ----------------------------------------------------------------- control table cache
    _CACHED = ('goal_position', 'position_p_gain', 'position_i_gain', 'position_d_gain', 'pwm_limit',
               'goal_pwm', 'current_limit', 'goal_current', 'goal_velocity', 'velocity_p_gain',
               'velocity_i_gain', 'torque_enable', 'operating_mode', 'shutdown', 'hardware_error_status',
               'min_position_limit', 'max_position_limit')

    def _refresh_all(self):
        for name in self._CACHED:
            self._arrays[name] = self.table_bank.column(name).astype(float)
        self._derive()

    def _derive(self):
        """Per-servo constants the firmware loop needs (the kernel's parameter rows), recomputed
        after each write."""
        a, p, c = self._arrays, self.params, self.constants
        p[kernel.KPP] = a['position_p_gain'] / self.p_div
        p[kernel.KPI] = a['position_i_gain'] / self.i_div
        p[kernel.KPD] = a['position_d_gain'] / self.d_div
        p[kernel.PWM_CAP] = np.minimum(a['pwm_limit'], a['goal_pwm'])
        p[kernel.PWM_FLOOR] = -p[kernel.PWM_CAP]
        p[kernel.OVERLOAD_PWM] = self.overload_margin * p[kernel.PWM_CAP]
        self._goal = np.minimum(np.maximum(a['goal_position'], a['min_position_limit']), a['max_position_limit'])
        p[kernel.GOAL_LESS_ZERO] = self._goal - self.zero_tick
        p[kernel.TAU_LIMIT] = np.minimum(a['current_limit'] * self.current_unit / self.i_stall * self.tau_stall,
                                         self.tau_stall)
        p[kernel.TAU_FLOOR] = -p[kernel.TAU_LIMIT]
        p[kernel.DRIVING] = (a['torque_enable'] > 0) & (a['hardware_error_status'] == 0)
        p[kernel.MODE] = a['operating_mode']
        p[kernel.GOAL_VELOCITY] = a['goal_velocity']
        p[kernel.VELOCITY_P] = a['velocity_p_gain'] / 128.0
        p[kernel.VELOCITY_I] = a['velocity_i_gain'] / 65536.0
        p[kernel.CURRENT_TORQUE] = a['goal_current'] * self.current_unit / self.i_stall * self.tau_stall
        # the common case's shortcuts (x * 1 and x + 0 * I are x): every servo driving, no I gain
        c[kernel.ALL_DRIVING] = bool(np.all(p[kernel.DRIVING] == 1.0))
        c[kernel.ANY_I_GAIN] = bool(np.any(p[kernel.KPI] != 0.0))
        c[kernel.ALL_POSITION_MODE] = bool(np.all(a['operating_mode'] == kernel.POSITION_MODE))

    def _refresh(self, i, item_name):
        self.refresh_item(item_name, i)

    def refresh_item(self, item_name, indices):
        """After a write of ``item_name`` to the servos ``indices`` (an index, an integer array or a slice):
        the firmware's cache of it (and what is derived from it) from the tables. Torque enabled on
        a servo with a hardware error stays off until a reboot, and a torque write clears the
        integrators, as the firmware does."""
        if item_name == 'torque_enable':
            if isinstance(indices, slice):
                indices = np.arange(len(self.names))[indices]
            torque, errors = self.table_bank.column('torque_enable'), self.table_bank.column('hardware_error_status')
            refused = np.atleast_1d(indices)[(np.atleast_1d(torque[indices]) != 0)
                                             & (np.atleast_1d(errors[indices]) != 0)]
            torque[refused] = 0
            self.integral[indices] = 0.0
            self.vel_integral[indices] = 0.0
        a = self._arrays
        if item_name not in a:
            return
        cached = a[item_name]
        cached[indices] = self.table_bank.column(item_name)[indices]
        if item_name == 'goal_position':  # the hot path: the goals, clamped to the position limits
            self._goal[indices] = np.minimum(np.maximum(cached[indices], a['min_position_limit'][indices]),
                                             a['max_position_limit'][indices])
            self._goal_less_zero[indices] = self._goal[indices] - self.zero_tick
        else:
            self._derive()

    def write_goals(self, raw):
        """A goal_position write of every servo (raw ticks, int64 (servos,), within the item's
        range): the tables' column and the firmware's cache, as ``refresh_item`` refreshes them
        after a sync write of every servo (compiled: one call instead of five numpy operations)."""
        kernel.write_goals(*self._write_goals_arguments(raw))

    def _write_goals_arguments(self, raw):
        """The kernel's arguments for ``raw`` (``write_goals`` and ``precompile`` pass the same)."""
        a = self._arrays
        return (raw, self.table_bank.column('goal_position'), a['goal_position'], a['min_position_limit'],
                a['max_position_limit'], self._goal, self._goal_less_zero, self.zero_tick)

    def precompile(self):
        """``write_goals``'s kernel compiled (or loaded from the disk cache) ahead of the loop."""
        precompile(kernel.write_goals, *self._write_goals_arguments(np.zeros(len(self.tables), dtype=np.int64)))

    def value(self, item_name):
        """The cached array of a control-table item (raw units)."""
        return self._arrays[item_name]

    def reboot(self, i):
        """The Dynamixel reboot instruction: clears the error status, torque off."""
        self.tables[i].set('hardware_error_status', 0)
        self.tables[i].set('torque_enable', 0)
        self._refresh(i, 'hardware_error_status')
        self._refresh(i, 'torque_enable')
        self.at_limit_time[i] = 0.0

    def set_error(self, i, bits):
        """Raise hardware error bits on servo i (and drop torque if its shutdown mask says so)."""
        table = self.tables[i]
        table.set('hardware_error_status', table.get('hardware_error_status') | bits)
        self._refresh(i, 'hardware_error_status')
        if table.get('shutdown') & bits:
            table.set('torque_enable', 0)
            self._refresh(i, 'torque_enable')

    # ----------------------------------------------------------------- the 1 kHz firmware
    def firmware_step(self, position, velocity):
        """One firmware period: joint positions (rad) and speeds (rad/s) -> joint torques (N.m;
        the same array each period, overwritten by the next). Updates ``peaks``."""
        # numpy's tanh, not the C library's: the two differ in the last bit (firmware_kernel.py)
        at_limit = kernel.firmware_period(self.params, self.state, self.constants, position, velocity,
                                          self.smoothed_speed(velocity), self.peaks, self._joint_torque)
        self.after_period(at_limit)
        return self._joint_torque

    def smoothed_speed(self, velocity):
        """tanh(speed / the Coulomb smoothing speed), numpy's (the kernel's ``tanh_velocity``)."""
        return np.tanh(velocity / self._coulomb_speed)

    def kernel_arrays(self):
        """The arrays of a firmware period: those ``firmware_kernel.firmware_period`` reads and
        writes, in its order after the joints' state (params, state, constants, peaks, joint
        torque), and the Coulomb smoothing speed per servo (rad/s)."""
        return self.params, self.state, self.constants, self.peaks, self._joint_torque, self._coulomb_speed

    @property
    def overload_timing(self):
        """Some servo's overload timer runs: every period's ``after_period`` counts."""
        return self._timing_overload

    def after_period(self, at_limit):
        """After a firmware period that left ``at_limit`` servos at the overload margin: the
        overload timers (an error raised acts from the next period)."""
        if at_limit or self._timing_overload:
            self._overload_watch()

    def _overload_watch(self):
        """The overload timers of the servos at their limit (the others at zero); a timer past
        ``overload_time`` raises the overload error."""
        self.at_limit_time = (self.at_limit_time + self.period) * self.state[kernel.AT_LIMIT]
        self._timing_overload = bool(np.count_nonzero(self.at_limit_time))
        if self.at_limit_time.max() <= self.overload_time:
            return
        for i in np.nonzero(self.at_limit_time > self.overload_time)[0]:
            self.set_error(int(i), self.overload_bit)
            self.at_limit_time[i] = 0.0
        self._timing_overload = bool(np.count_nonzero(self.at_limit_time))

    def sample_present(self, position, velocity):
        """Write the present_* items as the firmware would (ticks, velocity and current units)."""
        kernel.present_items(position, velocity, self.state, self.constants, self._present_bounds, *self._present)
