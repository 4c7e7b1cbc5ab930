#!/usr/bin/env bash
# run_tool.sh PKG TOOL [args...]: runs an offline tool of the workspace without sourcing anything.
# Used by the stable wrappers scripts/<tool>; builds nothing (run `make build` first).
set -euo pipefail
source "$(dirname "$0")/env.sh"
pkg=$1 tool=$2; shift 2
for candidate in "$MONITOR_ROOT/catkin_ws/devel/lib/$pkg/$tool" "$MONITOR_ROOT/src/$pkg/scripts/$tool"; do
  if [ -x "$candidate" ]; then
    if [ -f "$MONITOR_ROOT/catkin_ws/devel/setup.bash" ]; then monitor_source_ws; fi
    exec "$candidate" "$@"
  fi
done
echo "$tool: not built (run 'make build' at the repo root first)" >&2
exit 127
