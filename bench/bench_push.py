"""Benchmark: pushes survived, open loop and closed loop side by side in the same run (in-process
hardware, no ROS; evaluation/push_recovery.py). For each case the largest impulse survived (a
0.1 s force at body_link's CoM, world axes), by bisection up to 4 N s at 0.05 N s: standing
(four directions); walking in place and walking 0.8 m forward at the seed's stride, pushed left
and right at 30 %, 55 % and 80 % of a single support of each foot, and forward and backward (30 %
of a left support). "Survived": no link but the soles on the ground, torso tilt under 20 deg,
the stand or the walk ends as planned (the goal within 3 cm / 3 deg). Open loop: the closed
loop's feedback off and the walk's D as before the ankle ZMP control (``OPEN_LOOP``). In the same
run, each sideways walking case pushed 1.0 N s, closed loop: the torso's largest tilt. Writes
build/bench/push.json and push.png.
Targets: every case closed loop at least 1.5x the open loop's; at 1.0 N s sideways while walking
the torso tilts under 6 deg."""
import multiprocessing
import os
import time

from common import RESULTS_DIR, write_result
from op3_manager.evaluation.push_recovery import PushCase, largest_survived, run_trial

OPEN_LOOP = {'walking': {'gyro_damping': {'enabled': False},      # every feedback of the walk off
                         'step_adaptation': {'enabled': False},
                         'torso_levelling': {'enabled': False},
                         'swing_counterweight': {'enabled': False},
                         'ankle_zmp_control': {'enabled': False},
                         'slip_observer': {'enabled': False}},      # and odometry from the leg chain alone
             # and the legs' D the walk asked before its ankle ZMP control (the walk's own 2000 goes
             # with that control; without it the open loop loses half its figure in two cases)
             'servo_gains': {'walking': {'d': 3000}},
             'posture': {'counterweight': {'enabled': False},               # and the stand's counterweights
                         'arm_counterweight': {'enabled': False}}}
CLOSED_LOOP = {}                                                # the configuration as it is
TARGET_RATIO = 1.5
TILT_IMPULSE = 1.0          # N s, sideways while walking
TARGET_TILT_DEG = 6.0


def cases():
    out = [PushCase('stand %s' % d, 'stand', d) for d in ('left', 'right', 'forward', 'backward')]
    for activity in ('walk_in_place', 'walk_forward'):
        for support in ('left', 'right'):
            for fraction in (0.3, 0.55, 0.8):
                for direction in ('left', 'right'):
                    out.append(PushCase('%s %s at %d%% of a %s support' % (activity, direction, round(100 * fraction),
                                                                            support),
                                        activity, direction, support, fraction))
        for direction in ('forward', 'backward'):
            out.append(PushCase('%s %s at 30%% of a left support' % (activity, direction), activity, direction,
                                'left', 0.3))
    return out


def _run(job):
    case, mode = job
    if mode == 'tilt':
        trial = run_trial(case, TILT_IMPULSE, walking_overrides=CLOSED_LOOP)
        return case.name, mode, trial.max_tilt_deg, [(trial.impulse, trial.survived, trial.reason)]
    best, trials = largest_survived(case, walking_overrides=OPEN_LOOP if mode == 'open_loop' else CLOSED_LOOP)
    return case.name, mode, best, [(t.impulse, t.survived, round(t.max_tilt_deg, 1), t.reason) for t in trials]


def sideways_walks():
    return [case for case in cases() if case.activity != 'stand' and case.direction in ('left', 'right')]


def _plot(rows, path):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    names = [r['case'] for r in rows]
    fig, ax = plt.subplots(figsize=(10, 0.32 * len(rows) + 1.5))
    y = list(range(len(rows)))
    ax.barh([v - 0.2 for v in y], [r['open_loop'] for r in rows], height=0.4, label='open loop')
    ax.barh([v + 0.2 for v in y], [r['closed_loop'] for r in rows], height=0.4, label='closed loop')
    ax.set_yticks(y)
    ax.set_yticklabels(names, fontsize=7)
    ax.invert_yaxis()
    ax.set_xlabel('largest impulse survived (N s)')
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main():
    os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')
    jobs = [(case, mode) for case in cases() for mode in ('open_loop', 'closed_loop')]
    jobs += [(case, 'tilt') for case in sideways_walks()]
    wall = time.perf_counter()
    with multiprocessing.get_context('spawn').Pool(max(1, min(2, os.cpu_count() or 1))) as pool:
        results = pool.map(_run, jobs, chunksize=1)
    found = {(name, mode): (best, trials) for name, mode, best, trials in results}
    rows = []
    for case in cases():
        open_best, open_trials = found[(case.name, 'open_loop')]
        closed_best, closed_trials = found[(case.name, 'closed_loop')]
        rows.append({'case': case.name, 'open_loop': open_best, 'closed_loop': closed_best,
                     'ratio': None if open_best == 0 else closed_best / open_best,
                     'trials': {'open_loop': open_trials, 'closed_loop': closed_trials}})
    tilts = []
    for case in sideways_walks():
        tilt, ((_, survived, reason),) = found[(case.name, 'tilt')]
        tilts.append({'case': case.name, 'max_tilt_deg': tilt, 'survived': survived, 'reason': reason})
    os.makedirs(RESULTS_DIR, exist_ok=True)
    _plot(rows, os.path.join(RESULTS_DIR, 'push.png'))
    write_result('push', {'cases': rows, 'target_ratio': TARGET_RATIO, 'wall_seconds': time.perf_counter() - wall,
                          'meets_target': all(r['ratio'] is not None and r['ratio'] >= TARGET_RATIO for r in rows),
                          'sideways_walking_at_1_n_s': {
                              'impulse_n_s': TILT_IMPULSE, 'cases': tilts, 'target_max_tilt_deg': TARGET_TILT_DEG,
                              'max_tilt_deg': max(t['max_tilt_deg'] for t in tilts),
                              'meets_target': all(t['survived'] and t['max_tilt_deg'] < TARGET_TILT_DEG
                                                  for t in tilts)}})


if __name__ == '__main__':
    main()
