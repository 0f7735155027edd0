#!/usr/bin/env bash
# Every benchmark in bench/, JSON on stdout and in build/bench/; their figures into docs/measurements.md.
set -eo pipefail
# shellcheck disable=SC1091
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
for b in bench/bench_*.py; do
  echo "== $b"
  (cd bench && python "$(basename "$b")")
done
python scripts/write_measurements.py
