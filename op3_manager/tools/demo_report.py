"""Prints what the demo did, from the files it wrote in its results folder."""
import json
import os
import sys


def main(results_dir):
    path = os.path.join(results_dir, 'manager_summary.json')
    if not os.path.exists(path):
        print('demo_report: no %s' % path)
        return 1
    with open(path) as f:
        summary = json.load(f)
    t = summary['timing']
    print('demo: %d cycles of %.1f ms (%.1f s of robot time); compute per cycle p50 %.2f ms, p99 %.2f ms; '
          'bus %.2f ms per cycle; overruns %d'
          % (t['cycles'], t['period_ms']['mean'], t['cycles'] * t['period_ms']['mean'] / 1000.0,
             t['stages_ms']['cycle']['p50'], t['stages_ms']['cycle']['p99'], t['bus_time_ms']['mean'], t['overruns']))
    for name, figures in sorted(t['modules_ms'].items()):
        print('demo: module %s ran %d cycles, mean %.3f ms' % (name, figures['n'], figures['mean']))
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else 'results'))
