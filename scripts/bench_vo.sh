#!/usr/bin/env bash
# RGB-D odometry benchmark: ours and OpenCV contrib's cv::rgbd::RgbdOdometry side by side in one
# process, one thread, on ../shared/data/tum_fr1_rpy_first100 (ATE / RPE, ms per frame) and
# ../shared/data/open3d_rgbd (per-pair relative error). Extra arguments go to bench_vo
# (--params F.yaml, --camera cam.yaml, --tum DIR, --open3d DIR).
#   scripts/bench_vo.sh [bench_vo args...]
# The binary is taken from catkin_ws/devel (make build) or, when MONITOR_VO_BENCH is set, from there.
set -euo pipefail
source "$(dirname "$0")/env.sh"
export MONITOR_DATA="${MONITOR_DATA:-$MONITOR_ROOT/../shared/data}"
bin="${MONITOR_VO_BENCH:-$MONITOR_ROOT/catkin_ws/devel/lib/monitor_vo/bench_vo}"
if [ ! -x "$bin" ]; then
  echo "bench_vo: not built ($bin; run 'make build' first)" >&2
  exit 127
fi
if [ ! -d "$MONITOR_DATA/tum_fr1_rpy_first100" ]; then
  echo "bench_vo: skipped, no $MONITOR_DATA/tum_fr1_rpy_first100 (set MONITOR_DATA)"
  exit 0
fi
echo "bench_vo: $(date -u '+%F %T UTC'), $(nproc) cores, pinned to CPU 0, cv::setNumThreads(1)"
if command -v taskset >/dev/null; then
  exec taskset -c 0 "$bin" "$@"
fi
exec "$bin" "$@"
