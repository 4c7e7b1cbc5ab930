#!/usr/bin/env bash
# Throughput of the R700 driver core (issue 10): parsing + clock mapping from memory, the whole
# HTTP path over loopback against the emulator, and a paced 2,000 reads/s stream (latency and batch
# size show whether a queue builds up). Figures in docs/BENCHMARKS_reader.md.
#   scripts/bench_reader.sh [bench_reader args: --parse N --e2e N --paced_s S --rate R]
# BENCH_READER_BIN overrides the binary (e.g. a private dev workspace's).
set -euo pipefail
source "$(dirname "$0")/env.sh"
bin="${BENCH_READER_BIN:-$MONITOR_ROOT/catkin_ws/devel/lib/monitor_rfid_reader/bench_reader}"
if [ ! -x "$bin" ]; then
  echo "bench_reader: not built ($bin); run 'make build' first" >&2
  exit 127
fi
exec "$bin" "$@"
