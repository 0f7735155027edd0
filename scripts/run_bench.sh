#!/usr/bin/env bash
# Every benchmark in bench/, JSON on stdout and in build/bench/.
set -eo pipefail
# shellcheck disable=SC1091
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
for b in bench/bench_*.py; do
  echo "== $b"
  (cd bench && python "$(basename "$b")")
done
