"""Prints what the demo did, from its results folder, and writes summary.txt beside summary.json."""
import json
import os
import sys


def text_summary(summary):
    t, b = summary['timing'], summary['balance']
    lines = [
        'op3_manager demo: %.1f s of robot time in %.1f s of wall time (%.2fx real time; start-up %.1f s apart)'
        % (summary['robot_seconds'], summary['wall_seconds'], summary['real_time_factor'],
           summary.get('startup_seconds', float('nan'))),
        'steps taken: %d of %d planned; distance walked %.3f m (plan %.3f m)'
        % (b.get('steps_taken', 0), len(b.get('landings', [])), b.get('distance_walked_m', float('nan')),
           b.get('planned_distance_m', float('nan'))),
        'fell: %s (max torso tilt %.1f deg, lowest torso while standing/walking %s m, other ground contacts %s)'
        % ('yes' if b['fell'] else 'no', b['max_torso_tilt_deg'],
           'n/a' if b['min_torso_height_standing_m'] is None else '%.3f' % b['min_torso_height_standing_m'],
           ', '.join(b['non_sole_ground_contacts']) or 'none'),
        'measured ZMP inside the support polygon (5 mm tolerance): %.1f %% of %d samples; worst excursion %s m; '
        '%d samples without a ZMP (no sole loaded, counted as outside)'
        % (100 * b['zmp_inside_ratio'], b['samples'],
           'n/a' if b['zmp_worst_excursion_m'] is None else '%.4f' % b['zmp_worst_excursion_m'],
           b.get('samples_without_zmp', 0)),
        'foot landings: max error %s m against the plan'
        % ('n/a' if b.get('max_landing_error_m') is None else '%.4f' % b['max_landing_error_m']),
        'cycle: period %.3f ms mean; compute p50 %.2f ms, p99 %.2f ms; bus %.2f ms; overruns %d'
        % (t['period_ms']['mean'], t['stages_ms']['cycle']['p50'], t['stages_ms']['cycle']['p99'],
           t['bus_time_ms']['mean'], t['overruns']),
    ]
    simulation = t['stages_ms'].get('simulation')
    if simulation:
        lines.append('hardware process: %.2f ms per cycle mean (p99 %.2f ms); the manager waited for it %.2f ms mean'
                     % (simulation['mean'], simulation['p99'], t['stages_ms']['simulation_wait']['mean']))
    for name, figures in sorted(t['modules_ms'].items()):
        lines.append('  module %-16s %6d cycles, mean %.3f ms, p99 %.3f ms'
                     % (name, figures['n'], figures['mean'], figures['p99']))
    verdicts = b.get('verdicts', {}).items()
    lines.append('verdicts: ' + ', '.join('%s %s' % (k, 'ok' if v else 'FAILED') for k, v in verdicts))
    return '\n'.join(lines) + '\n'


def main(results_dir):
    path = os.path.join(results_dir, 'summary.json')
    if not os.path.exists(path):
        print('demo_report: no %s' % path)
        return 1
    with open(path) as f:
        summary = json.load(f)
    text = text_summary(summary)
    with open(os.path.join(results_dir, 'summary.txt'), 'w') as f:
        f.write(text)
    print(text, end='')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else 'results'))
