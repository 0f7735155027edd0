#!/usr/bin/env bash
# The demo command: set-up, then the main job headless in lockstep, results in results/.
# roslaunch's own output (its parameter listing, the nodes' logs) goes to results/demo.log; the
# terminal shows what ran and the summary, or the log's end when the run failed.
set -o pipefail
# shellcheck disable=SC1091
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
out="${RESULTS_DIR:-$root/results}"
mkdir -p "$out"
echo "demo: running the manager with the simulated OP3 (results in $out, roslaunch's output in $out/demo.log)"
if ! roslaunch op3_manager demo.launch results_dir:="$out" >"$out/demo.log" 2>&1; then
  tail -30 "$out/demo.log"
  echo "demo: FAILED (the whole output: $out/demo.log; the nodes' logs: $ROS_HOME/log)"
  exit 1
fi
python -m op3_manager.tools.demo_report "$out" || exit 1
python -m op3_manager.tools.report "$out/demo.bag" "$out/report" || exit 1
