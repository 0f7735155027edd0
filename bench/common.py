"""Helpers shared by the benchmarks: percentiles and the JSON output."""
import json
import os
import platform
import sys
import time

import numpy as np

RESULTS_DIR = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), 'build', 'bench')


def percentiles_us(samples_s):
    """p50 / p99 / max / mean of durations given in seconds, in microseconds."""
    a = np.asarray(samples_s) * 1e6
    return {'p50_us': float(np.percentile(a, 50)), 'p99_us': float(np.percentile(a, 99)),
            'max_us': float(a.max()), 'mean_us': float(a.mean()), 'n': int(a.size)}


def time_calls(fn, repeats, warmup=50):
    """Wall time (s) of each of `repeats` calls of fn()."""
    for _ in range(warmup):
        fn()
    out = np.empty(repeats)
    clock = time.perf_counter
    for i in range(repeats):
        t0 = clock()
        fn()
        out[i] = clock() - t0
    return out


def write_result(name, result):
    """Print the JSON result and keep a copy in build/bench/<name>.json."""
    result = dict(result)
    result['benchmark'] = name
    result['machine'] = {'python': sys.version.split()[0], 'cpus': os.cpu_count(), 'platform': platform.platform()}
    os.makedirs(RESULTS_DIR, exist_ok=True)
    with open(os.path.join(RESULTS_DIR, name + '.json'), 'w') as f:
        json.dump(result, f, indent=2)
    print(json.dumps(result, indent=2))
    return result
