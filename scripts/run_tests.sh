#!/usr/bin/env bash
# The test command: set-up, every pytest unit test, every rostest suite, one closing line.
# Each suite prints one line (its counts and time); a failing suite's whole output follows it.
# Every suite's output is kept in build/test_results/<suite>.log. Exits non-zero if anything
# failed or if no test ran.
set -o pipefail
# shellcheck disable=SC1091
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"

results="$root/build/test_results"
rm -rf "$results"; mkdir -p "$results"
# the suites' nodes log to their files and /rosout, not to this console (expected refusals
# of the bad-input suites would read as faults here)
export ROS_PYTHON_LOG_CONFIG_FILE="$root/test/ros/config/python_logging.conf"
status=0
broken=()

run_suite() {  # name, command...: one line, the output when it failed
  local name="$1"; shift
  local log="$results/$name.log" t0=$SECONDS
  if "$@" >"$log" 2>&1; then
    echo "$name: ok ($(python scripts/count_results.py --suite "$results" "$name")) in $((SECONDS - t0)) s"
    return 0
  fi
  echo "$name: FAILED in $((SECONDS - t0)) s; its output ($log):"
  sed 's/^/    /' "$log"
  return 1
}

# the unit tests in two processes (the machine has two cores): the push trials on the physics
# (two files, over half of the unit tests' time) beside all the others
trial_files=(test/unit/test_dcm_stabilizer.py test/unit/test_step_adaptation.py test/unit/test_torso_levelling.py)
unit_tests() {
  # shellcheck disable=SC2086
  python -m pytest -q -p no:cacheprovider "${trial_files[@]}" --junitxml="$results/pytest-trials.xml" \
    ${PYTEST_ARGS:-} >"$results/pytest-trials.log" 2>&1 &
  local trials=$! others=0 trials_status=0
  # shellcheck disable=SC2086
  python -m pytest -q -p no:cacheprovider test/unit "${trial_files[@]/#/--ignore=}" \
    --junitxml="$results/pytest.xml" ${PYTEST_ARGS:-} || others=$?
  wait "$trials" || trials_status=$?
  sed 's/^/  (push trials) /' "$results/pytest-trials.log"
  [ "$trials_status" -eq 5 ] && trials_status=0   # PYTEST_ARGS selected none of the trials
  [ "$others" -eq 0 ] && [ "$trials_status" -eq 0 ]
}
run_suite pytest unit_tests || status=1

for suite in test/ros/*.test; do
  [ -e "$suite" ] || continue
  name="$(basename "$suite" .test)"
  [ -n "${ROSTEST_ONLY:-}" ] && [[ "$name" != ${ROSTEST_ONLY} ]] && continue
  if ! run_suite "$name" rostest --results-base-dir="$results" --results-filename="$name.xml" \
      op3_manager "$name.test"; then
    status=1
    # a suite that died before writing its results still counts as one failure
    compgen -G "$results/**/$name.xml" >/dev/null || compgen -G "$results/*/rostest-$name.xml" >/dev/null \
      || broken+=("$name")
  fi
done

python scripts/count_results.py "$results" "${broken[@]}" || status=1
exit $status
