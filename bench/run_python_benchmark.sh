#!/usr/bin/env bash
# The Python binding benchmark: SO(3) k = 5, value + velocity + acceleration at 10^6 timestamps,
# the C++ loop (bench_python_loop, Google Benchmark) against SO3Spline.evaluate from Python
# (bench_python.py), both from the same build; prints the markdown table of docs/benchmarks.md.
# Ratios come from one run of each build (the machines are shared).
#   bench/run_python_benchmark.sh [O2] [native]    builds build-bench-python-{O2,native} (default: both)
#   bench/run_python_benchmark.sh --build-dir DIR  uses an existing build with benchmarks and Python on
set -euo pipefail
cd "$(dirname "$0")/.."
out=build-bench-results
mkdir -p "$out"

# run_in DIR LABEL: builds the two targets in DIR and prints one table row.
run_in() {
  local dir="$1" label="$2"
  cmake --build "$dir" -j2 --target bench_python_loop liespline_python >/dev/null
  "$dir/bench/bench_python_loop" --benchmark_min_time=1 --benchmark_repetitions=5 \
    --benchmark_report_aggregates_only=true --benchmark_format=json >"$out/python-loop-$label.json"
  PYTHONPATH="$dir/python" /usr/bin/python3 bench/bench_python.py --repetitions 5 \
    --cpp-json "$out/python-loop-$label.json" --label "$label"
}

echo "| build | C++ loop [ms] | Python, threads=1 [ms] | Python/C++ | Python, default (2 threads) [ms] | Python/C++ |"
echo "|---|---|---|---|---|---|"
if [ "${1:-}" = --build-dir ]; then
  run_in "$2" "$(basename "$2")"
  exit 0
fi
variants=("$@")
((${#variants[@]})) || variants=(O2 native)
for variant in "${variants[@]}"; do
  dir="build-bench-python-$variant"
  if [ "$variant" = O2 ]; then flags=(-DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG" -DLIESPLINE_NATIVE=OFF)
  else flags=(-DCMAKE_CXX_FLAGS_RELEASE="-O3 -DNDEBUG" -DLIESPLINE_NATIVE=ON); fi
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DLIESPLINE_BUILD_BENCHMARKS=ON -DLIESPLINE_BUILD_PYTHON=ON \
    -DLIESPLINE_BUILD_TESTS=OFF -DLIESPLINE_BUILD_TOOLS=OFF -DLIESPLINE_BUILD_CERES=OFF "${flags[@]}" >/dev/null
  run_in "$dir" "$variant"
done
