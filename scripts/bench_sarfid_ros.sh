#!/usr/bin/env bash
# Load benchmark of the SARFID nodelet (docs/sarfid_ros.md "Load benchmark", figures in
# docs/BENCHMARKS_sarfidros.md): a private roscore on a free port (scripts/ros_bench_common.sh),
# the nodelet standalone with params/sarfid_nodelet.yaml, and sarfid_ros_bench, which streams
# synthetic reads on rfid/reads at each rate in real (wall) time with the moving antenna frames on
# tf, and prints the nodelet's queues, drops, tags and CPU use (from /proc/<nodelet pid>).
#   scripts/bench_sarfid_ros.sh [--rates "2000 4000"] [--duration 60] [--tags 200] [--out DIR]
#                               [-- extra sarfid_ros_bench arguments]
# Uses the binaries of MONITOR_ROOT's workspace (or of an already sourced one).
set -euo pipefail
rates="2000 4000"; duration=60; tags=200; out=/tmp/bench_sarfid_ros; extra=()
root=$(cd "$(dirname "$0")/.." && pwd)
while [ $# -gt 0 ]; do
  case $1 in
    --rates) rates=$2; shift 2 ;;
    --duration) duration=$2; shift 2 ;;
    --tags) tags=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    *) echo "usage: $0 [--rates \"2000 4000\"] [--duration S] [--tags N] [--out DIR] [-- bench args]" >&2
       exit 2 ;;
  esac
done
mkdir -p "$out"
set +u
source "$root/scripts/env.sh"
rospack find monitor_sarfid_ros > /dev/null 2>&1 || monitor_source_ws
set +u
bench=$(catkin_find --first-only monitor_sarfid_ros sarfid_ros_bench 2>/dev/null || true)
[ -x "$bench" ] || { echo "bench_sarfid_ros: sarfid_ros_bench not built (scripts/build.sh sarfid_ros_bench)" >&2; exit 1; }
nodelet_bin=$(catkin_find --first-only nodelet nodelet 2>/dev/null || echo /usr/lib/nodelet/nodelet)
source "$root/scripts/ros_bench_common.sh"  # private roscore; stopped with the nodelet on exit

echo "# bench_sarfid_ros: $(nproc) cores, $(date -u '+%F %T UTC'), duration $duration s, $tags tags"
for rate in $rates; do
  port=$(ros_bench_free_port)
  ros_bench_start_roscore "$port" "$out/roscore_$rate.log"
  rosparam load "$root/params/sarfid_nodelet.yaml" /sarfid
  "$nodelet_bin" standalone monitor_sarfid_ros/SarfidNodelet __name:=sarfid \
    > "$out/nodelet_$rate.log" 2>&1 &
  nodelet_pid=$!
  ros_bench_track "$nodelet_pid"
  echo "## rate $rate reads/s (master port $port, nodelet pid $nodelet_pid)"
  "$bench" --rate "$rate" --duration "$duration" --tags "$tags" --nodelet-pid "$nodelet_pid" \
    "${extra[@]}" | tee "$out/bench_$rate.txt"
  ros_bench_stop
done
