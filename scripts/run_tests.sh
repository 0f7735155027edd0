#!/usr/bin/env bash
# The test command: set-up, every pytest unit test, every rostest suite, one closing line.
# Exits non-zero if anything failed or if no test ran.
set -o pipefail
# shellcheck disable=SC1091
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"

results="$root/build/test_results"
rm -rf "$results"; mkdir -p "$results"
status=0
broken=()

echo "== pytest unit tests"
python -m pytest -q -p no:cacheprovider test/unit --junitxml="$results/pytest.xml" ${PYTEST_ARGS:-} || status=1

for suite in test/ros/*.test; do
  [ -e "$suite" ] || continue
  name="$(basename "$suite" .test)"
  [ -n "${ROSTEST_ONLY:-}" ] && [[ "$name" != ${ROSTEST_ONLY} ]] && continue
  echo "== rostest $name"
  if ! rostest --results-base-dir="$results" --results-filename="$name.xml" \
      op3_manager "$name.test"; then
    status=1
    # a suite that died before writing its results still counts as one failure
    compgen -G "$results/**/$name.xml" >/dev/null || compgen -G "$results/*/rostest-$name.xml" >/dev/null \
      || broken+=("$name")
  fi
done

python scripts/count_results.py "$results" "${broken[@]}" || status=1
exit $status
