#!/usr/bin/env bash
# SARFID benchmarks (docs/sarfid.md, docs/BENCHMARKS_sarfid.md):
#   1. AdaRF real data: SARFID (uncalibrated, and with the phase-centre offset calibrated on the
#      other day) vs the plain per-channel hologram baseline, 2D errors side by side;
#   2. synthetic robot reads: time per tag, ratio vs an exhaustive 1 cm grid, 210-tag round;
#   3. the paper's single tag, fixed vs rotating antennas.
# Usage: scripts/bench_sarfid.sh [BIN_DIR]   (default: catkin_ws/devel/lib/monitor_sarfid)
# MONITOR_DATA: the shared data folder (default <repo>/../shared/data).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="${1:-$root/catkin_ws/devel/lib/monitor_sarfid}"
data="${MONITOR_DATA:-$(dirname "$root")/shared/data}"
[ -x "$bin/sarfid_bench" ] || { echo "bench_sarfid: $bin/sarfid_bench not built" >&2; exit 1; }
work="$(mktemp -d /tmp/bench_sarfid.XXXXXX)"
trap 'rm -rf "$work"' EXIT
date -u
if [ -f "$data/adarf_rfid_sar/ground_truth_tags.csv" ]; then
  for f in "$data"/adarf_rfid_sar/dataset/1/test/*.csv.gz; do
    e="$(basename "$f" .csv.gz)"
    python3 "$root/scripts/adarf_to_sarfid.py" "$f" "$work/$e" >/dev/null
  done
  "$bin/sarfid_bench" real --gt "$data/adarf_rfid_sar/ground_truth_tags.csv" --conv "$work"
else
  echo "bench_sarfid: no AdaRF data under $data, real-data benchmark skipped"
fi
echo "speed, default parameters (params/sarfid.yaml):"
"$bin/sarfid_bench" speed --tags 100 --exhaustive 3
echo "speed, light search (max_coarse_cells 3000, coarse_max_samples 48, pso_seeds 6):"
printf 'solver: {max_coarse_cells: 3000, coarse_max_samples: 48, pso_seeds: 6}\n' >"$work/light.yaml"
"$bin/sarfid_bench" speed --tags 100 --exhaustive 3 --params "$work/light.yaml"
"$bin/sarfid_bench" paper
