"""The arithmetic of one firmware period for a bank of servos, compiled (numba, ahead of the first
cycle, cached on disk): servo.py's ServoBank keeps the control-table cache and the overload
error, and calls ``firmware_period`` once a period.

Twenty servos' PID, PWM saturation, motor line, current limit and gearbox friction cost 1 us
here compiled, against 7.9 us as 25 numpy operations on arrays of twenty, each a call into numpy.
The operations, their order and their operands are numpy's, element by element (no fused
multiply-add: numba contracts nothing without fastmath), so the torques are the same to the bit;
the one function numpy computes differently from the C library, tanh (numpy's own vectorised
version), stays numpy's: the caller passes tanh(w / w_smoothing) in.

Units: positions rad, speeds rad/s, torques N.m, errors in encoder ticks, PWM in the firmware's
units (885 = full scale), as in servo.py.
"""
import numba
import numpy as np

# rows of the per-servo parameters (ServoBank.params, refreshed from the control tables)
(GOAL_LESS_ZERO, KPP, KPI, KPD, PWM_FLOOR, PWM_CAP, OVERLOAD_PWM, TAU_FLOOR, TAU_LIMIT, DRIVING, MODE,
 GOAL_VELOCITY, VELOCITY_P, VELOCITY_I, CURRENT_TORQUE) = range(15)
PARAMETER_ROWS = 15
# rows of the per-servo state (ServoBank.state)
INTEGRAL, VELOCITY_INTEGRAL, PREVIOUS_ERROR, PWM, TORQUE, AT_LIMIT = range(6)
STATE_ROWS = 6
# the scalars (ServoBank.constants)
(TICKS_PER_RAD, HALF_BACKLASH_TICKS, TAU_STALL, PWM_FULL, W_NO_LOAD, VISCOUS, COULOMB, RAD_S_PER_VELOCITY_UNIT,
 ANY_I_GAIN, ALL_POSITION_MODE, ALL_DRIVING, ZERO_TICK, I_STALL, CURRENT_UNIT) = range(14)
CONSTANTS = 14
# the rows of the peaks (the largest |speed| and |torque| met)
PEAK_SPEED, PEAK_TORQUE = range(2)

# the operating modes (the control table's operating_mode) the firmware tells apart
POSITION_MODE = 3.0
CURRENT_MODE = 0.0


@numba.njit(inline='always')
def _maximum(a, b):
    """numpy.maximum of two floats (NaN propagates; of equal values, the first)."""
    return a if (a >= b or a != a) else b


@numba.njit(inline='always')
def _minimum(a, b):
    """numpy.minimum of two floats (NaN propagates; of equal values, the first)."""
    return a if (a <= b or a != a) else b


@numba.njit('int64(float64[:, ::1], float64[:, ::1], float64[::1], float64[::1], float64[::1], float64[::1], '
            'float64[:, ::1], float64[::1])', cache=True, nogil=True)
def firmware_period(params, state, constants, position, velocity, tanh_velocity, peaks, joint_torque):
    """One firmware period of every servo: the joints' true positions (rad) and speeds (rad/s),
    and tanh(speed / the Coulomb smoothing speed), give the joint torques (N.m, into
    ``joint_torque``: the motor's less the gearbox's friction). Updates the state (integrators,
    last error, PWM, motor torque, 1.0 where the PWM command is at the overload margin) and the
    peaks; returns how many servos are at that margin."""
    ticks_per_rad = constants[TICKS_PER_RAD]
    half_backlash = constants[HALF_BACKLASH_TICKS]
    tau_stall, pwm_full, w_no_load = constants[TAU_STALL], constants[PWM_FULL], constants[W_NO_LOAD]
    viscous, coulomb = constants[VISCOUS], constants[COULOMB]
    any_i_gain = constants[ANY_I_GAIN] != 0.0
    all_position_mode = constants[ALL_POSITION_MODE] != 0.0
    all_driving = constants[ALL_DRIVING] != 0.0
    at_limit_count = 0
    for i in range(position.shape[0]):
        w = velocity[i]
        # the tick error from the goal less the zero tick: the same integers as goal - (ticks + zero)
        error = params[GOAL_LESS_ZERO, i] - np.rint(position[i] * ticks_per_rad)
        if half_backlash > 0.0:  # the gear's slop: no drive until the error exceeds it
            sign = 1.0 if error > 0.0 else (-1.0 if error < 0.0 else 0.0)
            error = sign * _maximum(abs(error) - half_backlash, 0.0)
        state[INTEGRAL, i] += error
        derivative = error - state[PREVIOUS_ERROR, i]
        state[PREVIOUS_ERROR, i] = error
        if any_i_gain:
            command = params[KPP, i] * error + params[KPI, i] * state[INTEGRAL, i] + params[KPD, i] * derivative
        else:
            command = params[KPP, i] * error + params[KPD, i] * derivative
        if not all_position_mode:
            # velocity mode: PI on the speed error in velocity units (the firmware's velocity loop)
            velocity_error = params[GOAL_VELOCITY, i] - w / constants[RAD_S_PER_VELOCITY_UNIT]
            state[VELOCITY_INTEGRAL, i] += velocity_error
            if params[MODE, i] != POSITION_MODE:
                command = (params[VELOCITY_P, i] * velocity_error
                           + params[VELOCITY_I, i] * state[VELOCITY_INTEGRAL, i])
        pwm = _minimum(_maximum(command, params[PWM_FLOOR, i]), params[PWM_CAP, i])
        state[PWM, i] = pwm
        torque = tau_stall * (pwm / pwm_full - w / w_no_load)
        if not all_position_mode and params[MODE, i] == CURRENT_MODE:
            torque = params[CURRENT_TORQUE, i]   # current mode: the goal current sets the torque
        torque = _minimum(_maximum(torque, params[TAU_FLOOR, i]), params[TAU_LIMIT, i])
        if not all_driving:
            torque = torque * params[DRIVING, i]
        state[TORQUE, i] = torque
        at_limit = 1.0 if abs(command) >= params[OVERLOAD_PWM, i] else 0.0
        if not all_driving:
            at_limit = params[DRIVING, i] * at_limit
        state[AT_LIMIT, i] = at_limit
        if at_limit != 0.0:
            at_limit_count += 1
        peaks[PEAK_SPEED, i] = _maximum(peaks[PEAK_SPEED, i], abs(w))
        peaks[PEAK_TORQUE, i] = _maximum(peaks[PEAK_TORQUE, i], abs(torque))
        joint_torque[i] = torque - (viscous * w + coulomb * tanh_velocity[i])
    return at_limit_count


@numba.njit('void(float64[::1], float64[::1], float64[:, ::1], float64[::1], int64[:, ::1], int32[:], int32[:], '
            'int16[:], int16[:])', cache=True, nogil=True)
def present_items(position, velocity, state, constants, bounds, present_position, present_velocity, present_current,
                  present_pwm):
    """The present_* items the firmware writes (servo.py's PRESENT_ITEMS: position in ticks,
    velocity in 0.229 rpm, current in 2.69 mA, PWM) from the joints' positions (rad), speeds
    (rad/s) and the state's torque and PWM, into the control tables' columns of them:
    truncated toward zero as the firmware converts, then clipped to each item's (minimum,
    maximum), ``bounds``' rows 0 and 1."""
    ticks_per_rad, zero_tick = constants[TICKS_PER_RAD], constants[ZERO_TICK]
    tau_stall, i_stall, current_unit = constants[TAU_STALL], constants[I_STALL], constants[CURRENT_UNIT]
    velocity_unit = constants[RAD_S_PER_VELOCITY_UNIT]
    for i in range(position.shape[0]):
        values = (np.rint(position[i] * ticks_per_rad) + zero_tick, velocity[i] / velocity_unit,
                  state[TORQUE, i] / tau_stall * i_stall / current_unit, state[PWM, i])
        present_position[i] = min(max(np.int64(values[0]), bounds[0, 0]), bounds[1, 0])
        present_velocity[i] = min(max(np.int64(values[1]), bounds[0, 1]), bounds[1, 1])
        present_current[i] = min(max(np.int64(values[2]), bounds[0, 2]), bounds[1, 2])
        present_pwm[i] = min(max(np.int64(values[3]), bounds[0, 3]), bounds[1, 3])


@numba.njit(cache=True, nogil=True)
def write_goals(raw, column, cached, lower, upper, goal, goal_less_zero, zero_tick):
    """A goal_position sync write to every servo, as servo.py's refresh_item takes it: the raw
    ticks into the control tables' column, the firmware's cache of them (float), the goals
    clamped to the position limits (``lower``, ``upper``, ticks) and their offset from
    ``zero_tick``, with numpy's operations element by element."""
    for i in range(raw.shape[0]):
        column[i] = raw[i]
        value = np.float64(column[i])
        cached[i] = value
        goal[i] = _minimum(_maximum(value, lower[i]), upper[i])
        goal_less_zero[i] = goal[i] - zero_tick
