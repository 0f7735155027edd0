#!/usr/bin/env bash
# Idempotent set-up: Debian packages, the .venv on /usr/bin/python3, pinned wheels,
# and the out-of-source catkin build into build/. A second run does no apt or pip work.
set -eo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

fail() { echo "setup: FAILED: $*" >&2; exit 1; }
step() { echo "setup: $*"; }

# 1. Debian packages: only the missing ones.
mapfile -t wanted < <(grep -vE '^\s*(#|$)' scripts/apt-packages.txt)
missing=()
for pkg in "${wanted[@]}"; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
done
mkdir -p build
if [ ${#missing[@]} -gt 0 ]; then
  step "installing ${#missing[@]} Debian packages (log: build/apt.log): ${missing[*]}"
  sudo_cmd=""; [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -q >build/apt.log 2>&1 || { tail -20 build/apt.log; fail "apt-get update"; }
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -q --no-install-recommends "${missing[@]}" \
    >>build/apt.log 2>&1 || { tail -20 build/apt.log; fail "apt-get install ${missing[*]}"; }
fi

# 1b. Every dependency package.xml names resolves (before CMake would fail deep in message generation).
/usr/bin/python3 scripts/check_ros_deps.py || fail "a ROS dependency of package.xml does not resolve (above)"

# 2. The virtual environment on Debian's python (the one ROS 1 is built for).
if [ ! -x .venv/bin/python ] || ! .venv/bin/python -c 'import rospy' 2>/dev/null; then
  step "creating .venv on /usr/bin/python3"
  rm -rf .venv
  /usr/bin/python3 -m venv --system-site-packages .venv || fail "venv creation"
fi

# 3. Pinned wheels, re-installed only when requirements.txt changes.
req_sum="$(sha256sum requirements.txt | cut -d' ' -f1)"
if [ "$(cat .venv/.requirements.sha256 2>/dev/null)" != "$req_sum" ]; then
  step "installing pinned wheels from requirements.txt (log: build/pip.log)"
  .venv/bin/pip install -q --disable-pip-version-check --only-binary=:all: -r requirements.txt >build/pip.log 2>&1 \
    || { tail -20 build/pip.log; fail "pip install -r requirements.txt"; }
  /usr/bin/python3 scripts/check_ros_deps.py --pip-only .venv/bin/python \
    || fail "the venv cannot import the packages package.xml names (above)"
  echo "$req_sum" > .venv/.requirements.sha256
fi

# 4. The catkin build, out of source, with the venv active so the node shebangs use it.
# shellcheck disable=SC1091
source .venv/bin/activate
# configure every time: the node and test-node lists are globbed at configure time
[ -f build/CMakeCache.txt ] || step "configuring the catkin build in build/"
cmake -S . -B build -DPYTHON_EXECUTABLE="$root/.venv/bin/python" \
  -DCATKIN_DEVEL_PREFIX="$root/build/devel" -DCATKIN_ENABLE_TESTING=ON >build/cmake.log 2>&1 \
  || { cat build/cmake.log; fail "cmake configure"; }
make -C build --no-print-directory -s -j2 >build/make.log 2>&1 || { cat build/make.log; fail "catkin build"; }
[ -f build/devel/setup.bash ] || fail "build/devel/setup.bash missing after the build"
step "ready (source build/devel/setup.bash to use the package)"
