#!/usr/bin/env bash
# Runs the benchmarks (speed and accuracy figures; not tests). Each component ships
# scripts/bench_<component>.sh, which prints its figures. Usage: scripts/benchmarks.sh [component...]
set -euo pipefail
source "$(dirname "$0")/env.sh"
cd "$MONITOR_ROOT"
if [ $# -eq 0 ]; then
  mapfile -t benches < <(ls scripts/bench_*.sh 2>/dev/null)
else
  benches=(); for c in "$@"; do benches+=("scripts/bench_$c.sh"); done
fi
echo "# machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(free -g | awk '/Mem:/{print $2}') GiB; date: $(date -u +%F)"
for b in "${benches[@]}"; do
  echo "## $b"
  bash "$b"
done
