#!/usr/bin/env bash
# Private development workspace, so that several developers can build at once without sharing
# catkin_ws/build: /tmp/monitor_ws_NAME/src holds links to the named packages of src/ (plus the
# foundation packages), built with the project's flags.
#   scripts/dev_ws.sh NAME PKG [PKG...] [-- catkin_make targets/args]
# Example: scripts/dev_ws.sh sarfid monitor_sarfid -- monitor_sarfid_test
# Test binaries land in /tmp/monitor_ws_NAME/devel/lib/<pkg>/.
set -euo pipefail
source "$(dirname "$0")/env.sh"
name=$1; shift
pkgs=(monitor_common monitor_msgs monitor_ros_common)
while [ $# -gt 0 ] && [ "$1" != "--" ]; do pkgs+=("$1"); shift; done
[ "${1:-}" = "--" ] && shift
ws=/tmp/monitor_ws_$name
mkdir -p "$ws/src"
for p in "${pkgs[@]}"; do
  [ -d "$MONITOR_ROOT/src/$p" ] || { echo "dev_ws: no package src/$p"; exit 2; }
  ln -sfn "$MONITOR_ROOT/src/$p" "$ws/src/$p"
done
cd "$ws"
catkin_make -DCMAKE_BUILD_TYPE=Release \
  -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 \
  -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCATKIN_ENABLE_TESTING=ON \
  -j"${MONITOR_JOBS:-1}" "$@"
