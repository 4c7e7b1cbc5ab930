#!/usr/bin/env bash
# Graph SLAM back-end and loop-closure figures (issue 8); recorded in docs/BENCHMARKS_slam.md.
#  1. Pose graphs of shared/data (Intel, g2o and TORO): this package's Ceres optimizer against
#     MRPT's sparse Levenberg-Marquardt in the same process (same chi2 definition, same start),
#     clean and with 50 (two seeds) and 150 injected false loop closures.
#  2. Loop closure on a synthetic corridor of 2,000 keyframes (accuracy and time per keyframe).
#  3. loop_closure_offline on the real TUM fr1/rpy frames, scored against the motion capture.
# MONITOR_SLAM_BIN overrides the binaries' folder (e.g. /tmp/monitor_ws_NAME/devel/lib/monitor_slam).
set -euo pipefail
source "$(dirname "$0")/env.sh"
bin="${MONITOR_SLAM_BIN:-$MONITOR_ROOT/catkin_ws/devel/lib/monitor_slam}"
for b in bench_pose_graph bench_loop_closure loop_closure_offline; do
  if [ ! -x "$bin/$b" ]; then
    echo "bench_slam: $bin/$b not built; run 'make build' first" >&2
    exit 127
  fi
done
graphs="$MONITOR_DATA/pose_graphs"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# MRPT prints its own progress and profiler lines; keep the comparison table.
filter() { grep -v -E '^\[|CTimeLogger|^-{5}|^ +FUNCTION|^optimize_graph|^r\)|^ap\)' || true; }
if [ -d "$graphs" ]; then
  for g in input_INTEL_g2o.graph INTEL_P_toro.graph; do
    echo "### pose graph $g"
    "$bin/bench_pose_graph" "$graphs/$g" 2>&1 | filter
    for seed in 1 2; do
      "$bin/bench_pose_graph" "$graphs/$g" --false-links 50 --seed "$seed" 2>&1 | filter
    done
    "$bin/bench_pose_graph" "$graphs/$g" --false-links 150 --seed 3 2>&1 | filter
  done
else
  echo "bench_slam: no $graphs (set MONITOR_DATA): pose-graph comparison skipped"
fi
echo "### loop closure, synthetic corridor"
"$bin/bench_loop_closure" --keyframes "${BENCH_SLAM_KEYFRAMES:-2000}" --revisits 200
tum="$MONITOR_DATA/tum_fr1_rpy_first100"
if [ -d "$tum" ]; then
  echo "### loop closure, TUM fr1/rpy first 100 frames (real)"
  "$bin/loop_closure_offline" --images "$tum/rgb" --out "$tmp/loops.csv"
  for angle in 15 30; do
    /usr/bin/python3 "$MONITOR_ROOT/src/monitor_slam/scripts/eval_loops_tum.py" "$tum" \
      "$tmp/loops.csv" --max-angle "$angle"
  done
else
  echo "bench_slam: no $tum: real-image loop closure skipped"
fi
