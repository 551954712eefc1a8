#!/usr/bin/env bash
# The Python binding benchmark: SO(3) k = 5, value + velocity + acceleration at 10^6 timestamps,
# the C++ loop (bench_python_loop, Google Benchmark) against SO3Spline.evaluate from Python
# (bench_python.py), built together at -O2 and at -O3 -march=native; prints the markdown table of
# docs/benchmarks.md. Ratios come from one run of each variant (the machines are shared).
#   bench/run_python_benchmark.sh [O2] [native]     (default: both)
set -euo pipefail
cd "$(dirname "$0")/.."
variants=("$@")
((${#variants[@]})) || variants=(O2 native)
out=build-bench-results
mkdir -p "$out"
echo "| build | C++ loop [ms] | Python, threads=1 [ms] | Python/C++ | Python, default (2 threads) [ms] | Python/C++ |"
echo "|---|---|---|---|---|---|"
for variant in "${variants[@]}"; do
  dir="build-bench-python-$variant"
  if [ "$variant" = O2 ]; then flags=(-DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG" -DLIESPLINE_NATIVE=OFF)
  else flags=(-DCMAKE_CXX_FLAGS_RELEASE="-O3 -DNDEBUG" -DLIESPLINE_NATIVE=ON); fi
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DLIESPLINE_BUILD_BENCHMARKS=ON -DLIESPLINE_BUILD_PYTHON=ON \
    -DLIESPLINE_BUILD_TESTS=OFF -DLIESPLINE_BUILD_TOOLS=OFF -DLIESPLINE_BUILD_CERES=OFF "${flags[@]}" >/dev/null
  cmake --build "$dir" -j2 --target bench_python_loop liespline_python >/dev/null
  "$dir/bench/bench_python_loop" --benchmark_min_time=1 --benchmark_repetitions=5 \
    --benchmark_report_aggregates_only=true --benchmark_format=json >"$out/python-loop-$variant.json"
  PYTHONPATH="$dir/python" /usr/bin/python3 bench/bench_python.py --repetitions 5 \
    --cpp-json "$out/python-loop-$variant.json" --label "$variant"
done
