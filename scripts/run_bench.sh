#!/usr/bin/env bash
# Every benchmark in bench/, JSON on stdout and in build/bench/.
set -eo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash scripts/setup.sh
# shellcheck disable=SC1091
source .venv/bin/activate
# shellcheck disable=SC1091
source build/devel/setup.bash
for b in bench/bench_*.py; do
  echo "== $b"
  (cd bench && python "$(basename "$b")")
done
