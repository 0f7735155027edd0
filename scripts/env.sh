#!/usr/bin/env bash
# Sourced by the README's commands: the set-up, then the venv and the catkin environment.
# (No `set -u` before setup.bash: catkin's scripts read unset variables.)
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root" || exit 1
bash scripts/setup.sh || exit 1
# shellcheck disable=SC1091
source .venv/bin/activate
# shellcheck disable=SC1091
source build/devel/setup.bash
export ROS_HOME="$root/build/ros_home"
export ROS_LOG_DIR="$ROS_HOME/log"
