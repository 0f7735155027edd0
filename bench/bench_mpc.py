"""Benchmark: the IS-MPC of both axes per cycle along the seed's walk, as the walking module runs it
(lip_mpc.LipMpc: the ZMP blocked, the primal-dual active set of box_qp.py, proxsuite when it does
not settle), and on the same problems proxsuite (dense, warm-started, both axes one QP), OSQP and
PIQP; and, for the record, the unblocked problem (100 ZMP samples per axis, proxsuite per axis) the
walking module solved before. The walking module's MPC first solves its start-up walks
(``mpc_warm_up``, other walks than this one): the seed's walk is timed after them (the figures
judged), and cold, every working set met for the first time. The MPC's references of the walk
(lip_mpc.BlockedReferences) are made once, as the walking module makes them with its plan, and
timed apart (``references_per_plan_us``). Targets: both axes p50 <= 60 us,
p99 <= 150 us, >= 4x faster than OSQP on the same problems (p50 over p50)."""
import math
import time

import numpy as np
import osqp
import piqp
import scipy.sparse as sp

from common import percentiles_us, write_result
from op3_manager import config as cfg
from op3_manager.modules.footsteps import straight_walk_references, warm_up_walks
from op3_manager.modules.lip_mpc import LipModel, LipMpc, dense_qp
from op3_manager.modules.walking_params import WalkingParams

DELTA = 0.008
FOOT_SPACING = cfg.load_yaml('walking.yaml')['planner']['foot_spacing']   # m: the seed's feet side by side
EPS = 1e-9


def walk_data(walk):
    params = WalkingParams.from_config(walk)
    lip = LipModel(walk['lip_height'], walk['gravity'], DELTA)
    n = walk['horizon']
    plan, samples, half, tails = straight_walk_references(params, FOOT_SPACING, DELTA, n, walk['zmp_box'],
                                                          math.exp(-lip.eta * DELTA))
    return plan, lip, n, samples, half, tails


def run_walking_mpc(walk, passes=2, warm_up=False):
    """The walk's cycles solved by LipMpc (the MPC's own prediction as its state), ``passes``
    times with one solver: without ``warm_up`` the first pass meets every working set for the
    first time; with it the solver has first solved the walking module's start-up walks."""
    plan, lip, n, samples, half, tails = walk_data(walk)
    mpc = LipMpc(lip, n, walk['mpc_blocks'], walk['beta'])
    mpc.warm_up_seconds = None
    if warm_up:
        t0 = time.perf_counter()
        mpc.warm_up(warm_up_walks(WalkingParams.from_config(walk), FOOT_SPACING, DELTA, n, math.exp(-lip.eta * DELTA)))
        mpc.warm_up_seconds = time.perf_counter() - t0
    times, solved = [], []
    references = mpc.references(samples, half, tails)    # as the walking module samples its plan
    for walk_pass in range(passes):
        states, last, pass_times = [np.zeros(2), np.zeros(2)], np.zeros(2), []
        for k in range(int(plan.duration / DELTA)):
            t0 = time.perf_counter()
            u = mpc.solve_at(references, k, states, last)
            pass_times.append(time.perf_counter() - t0)
            if walk_pass == 0:
                solved.append((k, states, last, u.copy()))
            states = [lip.step(states[axis], u[axis, 0]) for axis in range(2)]
            last = u[:, 0].copy()
        times.append(pass_times)
    # the same problems for the other solvers, made after the timed passes (not between their solves)
    recorded = [mpc.problem(states, last, samples[k:k + n], half[k:k + n], tails[k + n]) + (u,)
                for k, states, last, u in solved]
    return times, recorded, mpc


def references_seconds(walk, repeats=50):
    """What the walking module pays once per plan (and per re-plan) for the MPC's references of
    the seed's walk (lip_mpc.BlockedReferences), s."""
    plan, lip, n, samples, half, tails = walk_data(walk)
    mpc = LipMpc(lip, n, walk['mpc_blocks'], walk['beta'])
    t0 = time.perf_counter()
    for _ in range(repeats):
        mpc.references(samples, half, tails)
    seconds = (time.perf_counter() - t0) / repeats
    mpc.close()
    return seconds, len(samples)


def joint(mpc):
    """Both axes as one QP: H, A block diagonal."""
    return np.kron(np.eye(2), mpc.hessian), np.kron(np.eye(2), mpc.stability_row[None, :])


def run_proxsuite(recorded, mpc):
    hessian, equality = joint(mpc)
    n = hessian.shape[0]
    qp = dense_qp(n, 2, EPS)
    g, b, lo, hi, _ = recorded[0]
    qp.init(hessian, g.ravel(), equality, b.ravel(), np.eye(n), lo.ravel(), hi.ravel())
    qp.solve()
    times, diffs = [], []
    for g, b, lo, hi, u in recorded:
        t0 = time.perf_counter()
        qp.update(g=g.ravel(), b=b.ravel(), l=lo.ravel(), u=hi.ravel())
        qp.solve()
        x = np.array(qp.results.x)
        times.append(time.perf_counter() - t0)
        diffs.append(np.abs(x - u.ravel()).max())
    qp = None
    return times, diffs


def run_osqp(recorded, mpc):
    hessian, equality = joint(mpc)
    n = hessian.shape[0]
    g, b, lo, hi, _ = recorded[0]
    solver = osqp.OSQP()
    solver.setup(P=sp.csc_matrix(np.triu(hessian)), q=g.ravel(), A=sp.csc_matrix(np.vstack([equality, np.eye(n)])),
                 l=np.concatenate([b.ravel(), lo.ravel()]), u=np.concatenate([b.ravel(), hi.ravel()]), verbose=False,
                 eps_abs=EPS, eps_rel=EPS, polishing=True, warm_starting=True, max_iter=20000)
    times, diffs = [], []
    for g, b, lo, hi, u in recorded:
        solver.update(q=g.ravel(), l=np.concatenate([b.ravel(), lo.ravel()]), u=np.concatenate([b.ravel(), hi.ravel()]))
        t0 = time.perf_counter()
        result = solver.solve()
        times.append(time.perf_counter() - t0)
        diffs.append(np.abs(result.x - u.ravel()).max())
    return times, diffs


def run_piqp(recorded, mpc):
    hessian, equality = joint(mpc)
    solver = piqp.DenseSolver()
    solver.settings.eps_abs = EPS
    solver.settings.eps_rel = 1e-10
    g, b, lo, hi, _ = recorded[0]
    solver.setup(hessian, g.ravel(), equality, b.ravel(), None, None, None, lo.ravel(), hi.ravel())
    times, diffs = [], []
    for g, b, lo, hi, u in recorded:
        solver.update(c=g.ravel(), b=b.ravel(), x_l=lo.ravel(), x_u=hi.ravel())
        t0 = time.perf_counter()
        solver.solve()
        times.append(time.perf_counter() - t0)
        diffs.append(np.abs(np.array(solver.result.x) - u.ravel()).max())
    return times, diffs


def run_unblocked(walk):
    """The problem before move blocking: 100 ZMP samples per axis, one proxsuite QP each."""
    plan, lip, n, samples, half, tails = walk_data(walk)
    decay = math.exp(-lip.eta * DELTA)
    row = ((1.0 - decay) * decay ** np.arange(n))[None, :]
    diff = np.eye(n) - np.eye(n, k=-1)
    hessian = 2.0 * (np.eye(n) + walk['beta'] * diff.T @ diff)
    qps = [dense_qp(n, 1, EPS, walk['mpc_max_iter'], walk['mpc_max_iter_inner']) for _ in range(2)]
    states, last, times, ready = [np.zeros(2), np.zeros(2)], np.zeros(2), [], False
    for k in range(int(plan.duration / DELTA)):
        refs, box = samples[k:k + n], half[k:k + n]
        t0 = time.perf_counter()
        for axis in range(2):
            g = -2.0 * refs[:, axis]
            g[0] -= 2.0 * walk['beta'] * last[axis]
            b = np.array([lip.divergent(states[axis]) - decay ** n * tails[k + n, axis]])
            lo, hi = refs[:, axis] - box[:, axis], refs[:, axis] + box[:, axis]
            if ready:
                qps[axis].update(g=g, b=b, l=lo, u=hi)
            else:
                qps[axis].init(hessian, g, row, b, np.eye(n), lo, hi)
            qps[axis].solve()
            z0 = qps[axis].results.x[0]
            states[axis] = lip.step(states[axis], z0)
            last[axis] = z0
        ready = True
        times.append(time.perf_counter() - t0)
    qps = None
    return times


def main():
    walk = cfg.load_yaml('walking.yaml')['walking']
    (first, second), recorded, mpc = run_walking_mpc(walk)
    (warmed,), warmed_recorded, warmed_mpc = run_walking_mpc(walk, passes=1, warm_up=True)
    warmed_mpc.close()
    plan_seconds, plan_cycles = references_seconds(walk)
    same = all(np.array_equal(a[-1], b[-1]) for a, b in zip(recorded, warmed_recorded))
    prox_times, prox_diff = run_proxsuite(recorded, mpc)
    osqp_times, osqp_diff = run_osqp(recorded, mpc)
    piqp_times, piqp_diff = run_piqp(recorded, mpc)
    ours = percentiles_us(warmed)   # as the walking module runs it: after its start-up walks
    osqp_stats = percentiles_us(osqp_times)
    result = {
        'horizon_cycles': walk['horizon'], 'zmp_blocks_per_axis': mpc.blocks, 'cycles': len(first),
        'both_axes_first_walk_after_warm_up': ours,
        'warm_up_ms': 1e3 * warmed_mpc.warm_up_seconds,
        'references_per_plan_us': 1e6 * plan_seconds, 'references_plan_cycles': plan_cycles,
        'warmed_solutions_the_same_to_the_bit': same,
        'both_axes_first_walk_cold': percentiles_us(first),
        'both_axes_same_walk_again': percentiles_us(second),
        'fallbacks_to_proxsuite': mpc.fallbacks,
        'working_sets_met': mpc.active_set.working_sets,
        'proxsuite_both_axes': percentiles_us(prox_times),
        'proxsuite_max_difference': float(max(prox_diff)),
        'osqp_both_axes': osqp_stats,
        'osqp_max_difference': float(max(osqp_diff)),
        'piqp_both_axes': percentiles_us(piqp_times),
        'piqp_max_difference': float(max(piqp_diff)),
        'unblocked_proxsuite_both_axes': percentiles_us(run_unblocked(walk)),
        'faster_than_osqp_p50': osqp_stats['p50_us'] / ours['p50_us'],
        'target_p50_us': 60.0, 'target_p99_us': 150.0, 'target_faster_than_osqp': 4.0,
    }
    mpc.close()
    result['meets_target'] = (ours['p50_us'] <= 60.0 and ours['p99_us'] <= 150.0
                              and result['faster_than_osqp_p50'] >= 4.0)
    write_result('mpc', result)


if __name__ == '__main__':
    main()
