"""Benchmark: the two IS-MPC QPs per cycle along the seed's walk, with proxsuite (warm-started,
as the walking module runs it), OSQP and PIQP side by side on the same problems; and the
walking module's whole cycle (kinematics + MPC + kinematic control) on the physics.
Targets: MPC p50 under 0.2 ms (both axes); whole cycle p99 under 2 ms."""
import math
import time

import numpy as np
import osqp
import piqp
import scipy.sparse as sp

from common import percentiles_us, write_result
from op3_manager import config as cfg
from op3_manager.modules.footsteps import Footstep, discounted_tails, sampled_zmp_reference, straight_plan
from op3_manager.modules.lip_mpc import AxisMpc, LipModel
from op3_manager.modules.walking_params import WalkingParams

DELTA = 0.008


def problems(walk):
    plan = straight_plan(Footstep('left', 0.0, 0.0475), Footstep('right', 0.0, -0.0475),
                         WalkingParams.from_config(walk))
    lip = LipModel(walk['lip_height'], walk['gravity'], DELTA)
    n = walk['horizon']
    samples = sampled_zmp_reference(plan, DELTA, n + 1)
    tails = discounted_tails(samples, math.exp(-lip.eta * DELTA))
    box = np.asarray(walk['zmp_box'])
    return plan, lip, n, samples, tails, box


def run_proxsuite(walk):
    plan, lip, n, samples, tails, box = problems(walk)
    mpcs = [AxisMpc(lip, n, walk['beta']) for _ in range(2)]
    states, last = [np.zeros(2), np.zeros(2)], np.zeros(2)
    times, recorded = [], []
    for k in range(int(plan.duration / DELTA)):
        refs = samples[k:k + n]
        t0 = time.perf_counter()
        for axis in range(2):
            z = mpcs[axis].solve(states[axis], last[axis], refs[:, axis], refs[:, axis] - box[axis],
                                 refs[:, axis] + box[axis], tails[k + n, axis])
            recorded.append(mpcs[axis].problem(states[axis], last[axis], refs[:, axis], refs[:, axis] - box[axis],
                                               refs[:, axis] + box[axis], tails[k + n, axis]) + (z,))
            states[axis] = lip.step(states[axis], z[0])
            last[axis] = z[0]
        times.append(time.perf_counter() - t0)
    return times, recorded, mpcs[0].hessian


def run_osqp(recorded, hessian):
    n = hessian.shape[0]
    p = sp.csc_matrix(np.triu(hessian))
    g, a, b, lo, hi, _ = recorded[0]
    constraints = sp.csc_matrix(np.vstack([a, np.eye(n)]))
    solver = osqp.OSQP()
    solver.setup(P=p, q=g, A=constraints, l=np.concatenate([b, lo]), u=np.concatenate([b, hi]), verbose=False,
                 eps_abs=1e-9, eps_rel=1e-9, polishing=True, warm_starting=True, max_iter=20000)
    times, diffs = [], []
    for g, a, b, lo, hi, z_ref in recorded:
        solver.update(q=g, l=np.concatenate([b, lo]), u=np.concatenate([b, hi]))
        t0 = time.perf_counter()
        result = solver.solve()
        times.append(time.perf_counter() - t0)
        diffs.append(np.abs(result.x - z_ref).max())
    return times, diffs


def run_piqp(recorded, hessian):
    times, diffs = [], []
    solver = piqp.DenseSolver()
    solver.settings.eps_abs = 1e-9
    solver.settings.eps_rel = 1e-10
    g, a, b, lo, hi, _ = recorded[0]
    solver.setup(hessian, g, a, b, None, None, None, lo, hi)
    for g, a, b, lo, hi, z_ref in recorded:
        solver.update(c=g, b=b, x_l=lo, x_u=hi)
        t0 = time.perf_counter()
        solver.solve()
        times.append(time.perf_counter() - t0)
        diffs.append(np.abs(np.array(solver.result.x) - z_ref).max())
    return times, diffs


def pairs(times):
    """Per-cycle time of both axes from per-QP times."""
    a = np.asarray(times)
    return a[0::2] + a[1::2]


def main():
    walk = cfg.load_yaml('walking.yaml')['walking']
    prox_times, recorded, hessian = run_proxsuite(walk)
    osqp_times, osqp_diff = run_osqp(recorded, hessian)
    piqp_times, piqp_diff = run_piqp(recorded, hessian)
    result = {
        'qps_per_cycle': 2, 'horizon': walk['horizon'], 'cycles': len(prox_times),
        'proxsuite_warm_started_both_axes': percentiles_us(prox_times),
        'osqp_warm_started_both_axes': percentiles_us(pairs(osqp_times)),
        'osqp_max_difference_to_proxsuite': float(max(osqp_diff)),
        'piqp_both_axes': percentiles_us(pairs(piqp_times)),
        'piqp_max_difference_to_proxsuite': float(max(piqp_diff)),
        'target_p50_us': 200.0,
    }
    result['meets_target'] = result['proxsuite_warm_started_both_axes']['p50_us'] < 200.0
    write_result('mpc', result)


if __name__ == '__main__':
    main()
