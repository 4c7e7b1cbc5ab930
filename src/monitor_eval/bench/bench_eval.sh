#!/usr/bin/env bash
# Benchmark of monitor_eval (figures printed, nothing asserted): wall time of each command on the
# TUM fr1/xyz trajectories (with the reference values of shared/data/README.md beside ours) and on
# a generated run folder (1000 tags, 100000 reads, 600 s, 100 Hz ground truth, 30 Hz estimate).
# Usage: bench_eval.sh   (env MONITOR_DATA: data folder, default <repo>/../shared/data)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../../.." && pwd)
tool=$here/../scripts/monitor_eval
export PYENV_VERSION=system MPLBACKEND=Agg
py=/usr/bin/python3
data=${MONITOR_DATA:-$(dirname "$repo")/shared/data}
work=$(mktemp -d /tmp/bench_eval.XXXXXX)
trap 'rm -rf "$work"' EXIT

timed() {  # timed LABEL CMD...: runs CMD, prints its summary line and wall time
  local label=$1; shift
  local t0 t1 out
  t0=$(date +%s.%N)
  out=$("$@")
  t1=$(date +%s.%N)
  printf '%-28s %7.2f s  %s\n' "$label" "$(echo "$t1 - $t0" | bc)" "$out"
}

echo "monitor_eval benchmark; python: $($py --version 2>&1), numpy $($py -c 'import numpy; print(numpy.__version__)'), matplotlib $($py -c 'import matplotlib; print(matplotlib.__version__)')"
tum=$data/tum_trajectories
if [ -f "$tum/freiburg1_xyz-groundtruth.txt" ]; then
  echo "TUM fr1/xyz reference (TUM tools): ATE RMSE 0.013473 m, 786 pairs, mean 0.012029, median 0.011176, max 0.034727; RPE 1 s 0.021217 m / 0.934480 deg, 753 pairs"
  timed "ate fr1/xyz" "$py" "$tool" ate --gt "$tum/freiburg1_xyz-groundtruth.txt" --est "$tum/freiburg1_xyz-rgbdslam.txt"
  timed "ate fr1/xyz + plot" "$py" "$tool" ate --gt "$tum/freiburg1_xyz-groundtruth.txt" --est "$tum/freiburg1_xyz-rgbdslam.txt" --plot "$work/ate.png"
  timed "rpe fr1/xyz" "$py" "$tool" rpe --gt "$tum/freiburg1_xyz-groundtruth.txt" --est "$tum/freiburg1_xyz-rgbdslam.txt"
else
  echo "TUM trajectories not found in $tum (set MONITOR_DATA): skipped"
fi
"$py" "$here/make_bench_run.py" "$work/run"
run=$work/run
timed "ate 600 s (18000 poses)" "$py" "$tool" ate --gt "$run/groundtruth.txt" --est "$run/estimated.txt"
timed "rpe 600 s (18000 poses)" "$py" "$tool" rpe --gt "$run/groundtruth.txt" --est "$run/estimated.txt"
timed "tags 1000" "$py" "$tool" tags --gt "$run/tags_ground_truth.csv" --est "$run/tags.csv" --out "$work/tags"
timed "inventory 100000 reads" "$py" "$tool" inventory --gt "$run/tags_ground_truth.csv" --reads "$run/reads.csv" --est "$run/tags.csv"
timed "report (all of the above)" "$py" "$tool" report --run "$run" --out "$work/report"
