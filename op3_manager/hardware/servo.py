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

PRESENT_ITEMS = ('present_position', 'present_velocity', 'present_current', 'present_pwm')
POSITION_MODE = 3
VELOCITY_MODE = 1
CURRENT_MODE = 0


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
        self.integral = np.zeros(n)
        self.vel_integral = np.zeros(n)
        self.prev_error = np.zeros(n)
        self.at_limit_time = np.zeros(n)
        self._timing_overload = False   # some timer is above zero (else the watch has nothing to add)
        self.torque = np.zeros(n)
        self.pwm = np.zeros(n)
        self._ticks_per_rad = 1.0 / self.rad_per_tick
        # the firmware's scalars as arrays of the bank's size: an array-by-array operation costs
        # less than an array-by-scalar one (0.25 against 0.39 us here), and gives the same values
        self._per_servo = {name: np.full(n, float(value)) for name, value in (
            ('ticks_per_rad', self._ticks_per_rad), ('tau_stall', self.tau_stall), ('pwm_full', self.pwm_full),
            ('w_no_load', self.w_no_load), ('viscous', self.viscous), ('coulomb', self.coulomb),
            ('coulomb_speed', self.coulomb_speed))}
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
        """Per-servo constants the firmware loop needs, recomputed after each write."""
        a = self._arrays
        self._kpp = a['position_p_gain'] / self.p_div
        self._kpi = a['position_i_gain'] / self.i_div
        self._kpd = a['position_d_gain'] / self.d_div
        self._pwm_cap = np.minimum(a['pwm_limit'], a['goal_pwm'])
        self._pwm_floor = -self._pwm_cap
        self._overload_pwm = self.overload_margin * self._pwm_cap
        self._goal = np.minimum(np.maximum(a['goal_position'], a['min_position_limit']), a['max_position_limit'])
        self._goal_less_zero = self._goal - self.zero_tick
        self._tau_limit = np.minimum(a['current_limit'] * self.current_unit / self.i_stall * self.tau_stall,
                                     self.tau_stall)
        self._tau_floor = -self._tau_limit
        self._driving = ((a['torque_enable'] > 0) & (a['hardware_error_status'] == 0)).astype(float)
        # the common case's shortcuts (x * 1 and x + 0 * I are x): every servo driving, no I gain
        self._all_driving = bool(np.all(self._driving == 1.0))
        self._any_i_gain = bool(np.any(self._kpi != 0.0))
        self._all_position_mode = bool(np.all(a['operating_mode'] == POSITION_MODE))

    def _refresh(self, i, item_name):
        self.refresh_item(item_name, i)

    def refresh_item(self, item_name, indices):
        """After a write of ``item_name`` to the servos ``indices`` (an index or an integer array):
        the firmware's cache of it (and what is derived from it) from the tables. Torque enabled on
        a servo with a hardware error stays off until a reboot, and a torque write clears the
        integrators, as the firmware does."""
        if item_name == 'torque_enable':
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
        """One firmware period: joint positions (rad) and speeds (rad/s) -> joint torques (N.m)."""
        a, k = self._arrays, self._per_servo
        # the tick error from the goal less the zero tick: the same integers as goal - (ticks + zero)
        error = self._goal_less_zero - np.rint(position * k['ticks_per_rad'])
        if self.backlash_ticks > 0.0:  # the gear's slop: no drive until the error exceeds it
            error = np.sign(error) * np.maximum(np.abs(error) - 0.5 * self.backlash_ticks, 0.0)
        self.integral += error
        derivative = error - self.prev_error
        self.prev_error = error
        if self._any_i_gain:
            pwm_cmd = self._kpp * error + self._kpi * self.integral + self._kpd * derivative
        else:
            pwm_cmd = self._kpp * error + self._kpd * derivative
        if not self._all_position_mode:
            # velocity mode: PI on the speed error in velocity units (the firmware's velocity loop)
            vel_error = a['goal_velocity'] - velocity / self.rad_s_per_vel_unit
            self.vel_integral += vel_error
            pwm_velocity = a['velocity_p_gain'] / 128.0 * vel_error + a['velocity_i_gain'] / 65536.0 * self.vel_integral
            pwm_cmd = np.where(a['operating_mode'] == POSITION_MODE, pwm_cmd, pwm_velocity)
        self.pwm = np.minimum(np.maximum(pwm_cmd, self._pwm_floor), self._pwm_cap)
        torque = k['tau_stall'] * (self.pwm / k['pwm_full'] - velocity / k['w_no_load'])
        if not self._all_position_mode:
            # current mode: the goal current (signed units) sets the torque directly
            current_torque = a['goal_current'] * self.current_unit / self.i_stall * self.tau_stall
            torque = np.where(a['operating_mode'] == CURRENT_MODE, current_torque, torque)
        torque = np.minimum(np.maximum(torque, self._tau_floor), self._tau_limit)
        if not self._all_driving:
            torque = torque * self._driving
        self.torque = torque
        self._overload_watch(pwm_cmd)
        friction = k['viscous'] * velocity + k['coulomb'] * np.tanh(velocity / k['coulomb_speed'])
        return torque - friction

    def _overload_watch(self, pwm_cmd):
        at_limit = np.abs(pwm_cmd) >= self._overload_pwm
        if not self._all_driving:
            at_limit = self._driving * at_limit
        if not (self._timing_overload or np.count_nonzero(at_limit)):
            return  # no servo at its limit, none was: every timer stays at zero
        self.at_limit_time = (self.at_limit_time + self.period) * at_limit
        self._timing_overload = bool(np.count_nonzero(self.at_limit_time))
        if self.at_limit_time.max() <= self.overload_time:
            return
        for i in np.nonzero(self.at_limit_time > self.overload_time)[0]:
            self.set_error(int(i), self.overload_bit)
            self.at_limit_time[i] = 0.0
        self._timing_overload = bool(np.count_nonzero(self.at_limit_time))

    def sample_present(self, position, velocity):
        """Write the present_* items as the firmware would (ticks, velocity and current units)."""
        ticks = np.rint(position * self._ticks_per_rad) + self.zero_tick
        current = self.torque / self.tau_stall * self.i_stall / self.current_unit
        vel_units = velocity / self.rad_s_per_vel_unit
        # astype truncates toward zero, as the firmware's conversion does
        self.table_bank.set_columns(PRESENT_ITEMS, np.array((ticks, vel_units, current, self.pwm)).astype(np.int64))
