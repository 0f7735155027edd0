#!/usr/bin/env bash
# The demo command: set-up, then the main job headless in lockstep, results in results/.
set -o pipefail
# shellcheck disable=SC1091
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
out="${RESULTS_DIR:-$root/results}"
mkdir -p "$out"
echo "demo: running the manager with the simulated OP3 (results in $out)"
roslaunch op3_manager demo.launch results_dir:="$out" || { echo "demo: FAILED (see $ROS_HOME/log)"; exit 1; }
python -m op3_manager.tools.demo_report "$out" || exit 1
python -m op3_manager.tools.report "$out/demo.bag" "$out/report" || exit 1
