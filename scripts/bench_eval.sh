#!/usr/bin/env bash
# monitor_eval speed/accuracy figures (see docs/evaluation.md).
exec "$(dirname "$0")/../src/monitor_eval/bench/bench_eval.sh" "$@"
