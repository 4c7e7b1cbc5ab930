#!/usr/bin/env bash
# The robot model with the arms turning, headless under Xvfb, in rviz with the saved config; writes a
# screenshot. Usage: scripts/show_robot.sh [--out DIR] [--arms rotating|fixed] [--seconds S]
set -euo pipefail
source "$(dirname "$0")/env.sh"
out="$MONITOR_ROOT/output/robot_model"; arms=rotating; seconds=12
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out=$2; shift 2;;
    --arms) arms=$2; shift 2;;
    --seconds) seconds=$2; shift 2;;
    -h|--help) echo "usage: scripts/show_robot.sh [--out DIR] [--arms rotating|fixed] [--seconds S]"; exit 0;;
    *) echo "show_robot: unknown option '$1' (usage: show_robot.sh [--out DIR] [--arms rotating|fixed] [--seconds S])" >&2; exit 2;;
  esac
done
mkdir -p "$out" "$ROS_LOG_DIR"
monitor_source_ws
port=$(( 11400 + RANDOM % 500 ))
export ROS_MASTER_URI="http://127.0.0.1:$port"
export DISPLAY_SCREENSHOT="$out/robot_model.png"
echo "show_robot: robot model with $arms arms under Xvfb (ROS master on port $port), screenshot after ${seconds} s"
xvfb-run -a -s "-screen 0 1280x900x24 +extension GLX" bash -c '
  roslaunch -p '"$port"' "'"$MONITOR_ROOT"'/launch/demo_description.launch" arm_mode:='"$arms"' > "'"$out"'/roslaunch.log" 2>&1 &
  launch=$!
  sleep '"$seconds"'
  /usr/bin/import -window root "$DISPLAY_SCREENSHOT"
  kill -INT $launch; wait $launch || true
'
[ -s "$out/robot_model.png" ] || { echo "show_robot: no screenshot was written (see $out/roslaunch.log)" >&2; exit 1; }
echo "show_robot: done. Screenshot: $out/robot_model.png  (log: $out/roslaunch.log)"
