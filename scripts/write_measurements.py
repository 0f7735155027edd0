#!/usr/bin/env python3
"""Write the latest `make bench` figures into docs/measurements.md.

Reads build/bench/*.json (one file per benchmark, bench/common.py's write_result) and replaces
the text between the two marker lines of docs/measurements.md with one table: each benchmark's
headline figures, flattened to "key: value" (numbers to four significant digits), with the
date and the commit of the run. The rest of the file (the hand-kept history) is left alone.
"""
import datetime
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BEGIN = '<!-- latest make bench: begin (scripts/write_measurements.py) -->'
END = '<!-- latest make bench: end -->'
SKIP = {'benchmark', 'machine', 'trials'}


def _flatten(value, prefix=''):
    """(key path, scalar) pairs of a JSON value, leaving out long per-trial lists."""
    if isinstance(value, dict):
        for key, item in value.items():
            if key in SKIP:
                continue
            yield from _flatten(item, '%s.%s' % (prefix, key) if prefix else str(key))
    elif isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
        for i, item in enumerate(value):
            name = item.get('case', item.get('name', str(i))) if isinstance(item, dict) else str(i)
            yield from _flatten(item, '%s[%s]' % (prefix, name))
    else:
        yield prefix, value


def _format(value):
    if isinstance(value, float):
        return '%.4g' % value
    if isinstance(value, list):
        return '[%s]' % ', '.join(_format(v) for v in value)
    return str(value)


def machine(results_dir):
    """The machine the benchmarks ran on, from their JSON (Python, CPUs, platform)."""
    for name in sorted(os.listdir(results_dir)):
        if name.endswith('.json'):
            with open(os.path.join(results_dir, name)) as f:
                m = json.load(f).get('machine')
            if m:
                return 'Python %s, %s CPUs, %s' % (m.get('python'), m.get('cpus'), m.get('platform'))
    return 'unknown'


def table(results_dir):
    rows = ['| benchmark | figures |', '|---|---|']
    for name in sorted(os.listdir(results_dir)):
        if not name.endswith('.json'):
            continue
        with open(os.path.join(results_dir, name)) as f:
            data = json.load(f)
        figures = '; '.join('%s: %s' % (key, _format(value)) for key, value in _flatten(data)
                            if not key.endswith('case'))
        rows.append('| `%s` | %s |' % (data.get('benchmark', name[:-5]), figures.replace('|', '/')))
    return rows


def main():
    results_dir = os.path.join(ROOT, 'build', 'bench')
    path = os.path.join(ROOT, 'docs', 'measurements.md')
    commit = subprocess.run(['git', '-C', ROOT, 'rev-parse', '--short', 'HEAD'], capture_output=True,
                            text=True).stdout.strip() or 'unknown'
    dirty = subprocess.run(['git', '-C', ROOT, 'status', '--porcelain', '--untracked-files=no'], capture_output=True,
                           text=True).stdout.strip()
    stamp = '%s, commit %s%s' % (datetime.date.today().isoformat(), commit, ' with local changes' if dirty else '')
    with open(path) as f:
        text = f.read()
    if BEGIN not in text or END not in text:
        sys.exit('write_measurements: %s has no markers' % path)
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    block = [BEGIN, '', 'Latest `make bench` (%s; %s):' % (stamp, machine(results_dir)), ''] + table(results_dir) + \
        ['', END]
    with open(path, 'w') as f:
        f.write(head + '\n'.join(block) + tail)
    print('write_measurements: docs/measurements.md (%s)' % stamp)


if __name__ == '__main__':
    main()
