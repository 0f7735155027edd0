"""Damped least squares: the kinematic controller's velocity law, as pure functions.

qdot = J^T (J J^T + sigma I)^-1 (v_ref + K e), with joints that would leave their range
within one step frozen at the limit and the task re-solved with the remaining joints.
Units: rad, rad/s, s; J maps joint rates to task rates in whatever frame the caller uses.
"""
import numpy as np
from scipy.linalg.lapack import dgesv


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
    """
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
