#!/usr/bin/env bash
# Runs every benchmark program in BUILD_DIR/bench with 5 repetitions and
# reports medians (this machine is noisy: medians, not means).
set -euo pipefail
build=${1:-build}
shopt -s nullglob
status=0
for exe in "$build"/bench/*_bench; do
  echo "== $(basename "$exe")"
  "$exe" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
         --benchmark_display_aggregates_only=true 2>&1 | grep -E "median|^Run|^---|Benchmark|error" || status=1
done
exit $status
