#!/usr/bin/env bash
# Builds the benchmarks twice (Release -O2, and -O3 -march=native), runs them and prints the
# markdown tables of docs/benchmarks.md. Usage: bench/run_benchmarks.sh [filter regex]
# Ratios are taken within one run: the machines are shared and absolute ns drift.
set -euo pipefail
cd "$(dirname "$0")/.."
filter="${1:-.}"
out=build-bench-results
mkdir -p "$out"
for variant in O2 native; do
  dir="build-bench-$variant"
  if [ "$variant" = O2 ]; then flags=(-DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG" -DLIESPLINE_NATIVE=OFF)
  else flags=(-DCMAKE_CXX_FLAGS_RELEASE="-O3 -DNDEBUG" -DLIESPLINE_NATIVE=ON); fi
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DLIESPLINE_BUILD_BENCHMARKS=ON \
    -DLIESPLINE_BUILD_TESTS=OFF -DLIESPLINE_BUILD_TOOLS=OFF "${flags[@]}" >/dev/null
  cmake --build "$dir" -j2 --target bench_evaluation bench_jacobians >/dev/null
  for program in evaluation jacobians; do
    "$dir/bench/bench_$program" --benchmark_filter="$filter" --benchmark_min_time=0.2 \
      --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
      --benchmark_format=json >"$out/$program-$variant.json"
  done
done
for program in evaluation jacobians; do
  python3 bench/benchmark_tables.py "$program" "$out/$program-O2.json" "$out/$program-native.json"
done
