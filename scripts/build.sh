#!/usr/bin/env bash
# Builds the catkin workspace (Release, C++17, ccache, both cores). Incremental: quick when nothing
# changed. Usage: scripts/build.sh [extra catkin_make arguments, e.g. a target]
set -euo pipefail
source "$(dirname "$0")/env.sh"
cd "$MONITOR_ROOT/catkin_ws"
LAUNCHER=()
command -v ccache >/dev/null && LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
catkin_make -DCMAKE_BUILD_TYPE=Release \
  -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 \
  -DCATKIN_ENABLE_TESTING=ON "${LAUNCHER[@]}" -j"${MONITOR_JOBS:-$(nproc)}" "$@"
