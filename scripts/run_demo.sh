#!/usr/bin/env bash
# The demo command: set-up, then the main job headless in lockstep, results in results/.
set -o pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash scripts/setup.sh || exit 1
# shellcheck disable=SC1091
source .venv/bin/activate
# shellcheck disable=SC1091
source build/devel/setup.bash
out="${RESULTS_DIR:-$root/results}"
mkdir -p "$out"
export ROS_HOME="$root/build/ros_home"
echo "demo: running the manager with the simulated OP3 (results in $out)"
roslaunch op3_manager demo.launch results_dir:="$out" || { echo "demo: FAILED (see $ROS_HOME/log)"; exit 1; }
python -m op3_manager.tools.demo_report "$out" || exit 1
python -m op3_manager.tools.report "$out/demo.bag" "$out/report" || exit 1
