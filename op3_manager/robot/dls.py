"""Damped least squares: the kinematic controller's velocity law, as pure functions.

qdot = J^T (J J^T + sigma I)^-1 (v_ref + K e), with joints that would leave their range
within one step frozen at the limit and the task re-solved with the remaining joints.
Units: rad, rad/s, s; J maps joint rates to task rates in whatever frame the caller uses.
"""
import functools

import numpy as np
from scipy.linalg.lapack import dgesv

from op3_manager.robot.kinematics_kernel import SOLVED, CompiledDls


def damped_pseudo_inverse_solve(jacobian, task_rate, sigma):
    """qdot = J^T (J J^T + sigma I)^-1 task_rate. The system through LAPACK's gesv directly (what
    np.linalg.solve calls, the same result to the bit, without its 3-4 us of checks a call)."""
    jjt = jacobian @ jacobian.T
    jjt.flat[::jjt.shape[0] + 1] += sigma     # the diagonal
    _, _, solution, info = dgesv(jjt, task_rate)
    if info != 0:   # not with sigma > 0; np.linalg.solve says what is wrong
        solution = np.linalg.solve(jjt, task_rate)
    return jacobian.T @ solution


def dls_step(jacobian, v_ref, error, gains, q, lower, upper, dt, sigma, max_rate=None, max_passes=4):
    """One kinematic-control step.

    jacobian: (m, n); v_ref, error: (m,) feed-forward task rate and task error; gains: (m,) or
    scalar K (1/s); q, lower, upper: (n,) joint positions and limits (rad); dt: step (s);
    max_rate: optional (n,) or scalar joint-speed bound (rad/s), applied by uniform scaling.
    Returns qdot (n,) such that lower <= q + dt qdot <= upper.
    The usual case (no joint limit within the step) through kinematics_kernel's CompiledDls
    where it gives this function's numpy to the bit on this machine.
    """
    kernel = compiled_kernel()
    if kernel is not None:
        jacobian = np.ascontiguousarray(jacobian, dtype=float)
        m, n = jacobian.shape
        rates = None if max_rate is None else _float_vector(max_rate, n)
        qdot, status = kernel.step(jacobian, _float_vector(v_ref, m), _float_vector(error, m), _float_vector(gains, m),
                                   _float_vector(q, n), _float_vector(lower, n), _float_vector(upper, n), float(dt),
                                   float(sigma), rates)
        if status == SOLVED:
            return qdot
    return numpy_dls_step(jacobian, v_ref, error, gains, q, lower, upper, dt, sigma, max_rate, max_passes)


@functools.lru_cache(maxsize=None)
def compiled_kernel():
    """The compiled DLS step, or None where it cannot be had or does not match numpy here; built
    and checked once a process, at the first call."""
    kernel = CompiledDls.build()
    return kernel if kernel is not None and kernel.matches(numpy_dls_step) else None


def _float_vector(value, size):
    """A contiguous float64 (size,) array of value, a scalar made a full array (the same
    products as numpy's broadcast of it)."""
    value = np.asarray(value, dtype=float)
    return np.full(size, float(value)) if value.ndim == 0 else np.ascontiguousarray(value)


def numpy_dls_step(jacobian, v_ref, error, gains, q, lower, upper, dt, sigma, max_rate=None, max_passes=4):
    """dls_step in numpy: its reference, and its path when a joint limit is within the step."""
    task_rate = np.asarray(v_ref, dtype=float) + np.asarray(gains, dtype=float) * np.asarray(error, dtype=float)
    q = np.asarray(q, dtype=float)
    qdot = damped_pseudo_inverse_solve(jacobian, task_rate, sigma)
    q_next = q + dt * qdot
    if ((q_next <= upper) & (q_next >= lower)).all():  # the usual case: no limit in reach
        return _rate_bounded(qdot, max_rate)
    n = jacobian.shape[1]
    qdot = np.zeros(n)
    free = np.ones(n, dtype=bool)
    for _ in range(max_passes):
        residual = task_rate - jacobian[:, ~free] @ qdot[~free]
        qdot_free = damped_pseudo_inverse_solve(jacobian[:, free], residual, sigma)
        qdot[free] = qdot_free
        q_next = q + dt * qdot
        over = free & ((q_next > upper) | (q_next < lower))
        if not over.any():
            break
        # freeze the offenders exactly at their limit (or where they are, if already past it)
        target = np.clip(q_next[over], lower[over], upper[over])
        qdot[over] = (target - q[over]) / dt
        qdot[over & ((q > upper) | (q < lower))] = 0.0
        free &= ~over
        if not free.any():
            break
    qdot = _rate_bounded(qdot, max_rate)
    return (np.clip(q + dt * qdot, lower, upper) - q) / dt


def _rate_bounded(qdot, max_rate):
    """qdot scaled down uniformly so that no joint exceeds max_rate (rad/s), if given."""
    if max_rate is None:
        return qdot
    peak = np.max(np.abs(qdot) / np.asarray(max_rate, dtype=float))
    return qdot / peak if peak > 1.0 else qdot
