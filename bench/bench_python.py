"""The Python side of the binding benchmark (bench/run_python_benchmark.sh runs both sides):
SO3Spline.evaluate(t_ns, derivatives=2) — value, body velocity and acceleration — of an SO(3)
k = 5 spline at 10^6 int64 timestamps, the spline and times of bench_python_loop.cpp.

Prints the median wall time of `--repetitions` calls (after one warm-up call), with one thread
(threads=1, the C++ loop's setting) and with the default (two threads for M >= 10^4). With
--cpp-json (Google Benchmark JSON of bench_python_loop) it prints the markdown table of
docs/benchmarks.md instead.
"""

import argparse
import json
import statistics
import time

import numpy as np
from scipy.spatial.transform import Rotation

import liespline

SAMPLES = 1_000_000


def make_spline():
    a = 0.05 * np.arange(1004)
    r = 0.8 * np.stack([np.sin(a), np.sin(a + 1.0), np.sin(a + 2.0)], axis=1)
    return liespline.SO3Spline(Rotation.from_rotvec(r).as_quat(), order=5, t0_ns=0, dt_ns=10_000_000)


def make_times(spline):
    i = np.arange(SAMPLES, dtype=np.int64)
    return spline.t_min_ns + i * (spline.t_max_ns - spline.t_min_ns) // (SAMPLES - 1)


def median_ms(call, repetitions):
    call()  # warm-up: first-touch page faults of the result arrays
    times = []
    for _ in range(repetitions):
        start = time.perf_counter()
        call()
        times.append(time.perf_counter() - start)
    return 1e3 * statistics.median(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repetitions", type=int, default=5)
    parser.add_argument("--cpp-json", help="Google Benchmark JSON of bench_python_loop")
    parser.add_argument("--label", default="", help="build variant, for the table")
    args = parser.parse_args()

    spline = make_spline()
    t = make_times(spline)
    out = spline.evaluate(t, derivatives=2)
    assert sorted(out) == ["angular_acceleration", "angular_velocity", "quaternion"]
    python_1 = median_ms(lambda: spline.evaluate(t, derivatives=2, threads=1), args.repetitions)
    python_auto = median_ms(lambda: spline.evaluate(t, derivatives=2), args.repetitions)
    if not args.cpp_json:
        print(f"python, 1 thread: {python_1:.1f} ms; python, default threads: {python_auto:.1f} ms")
        return
    with open(args.cpp_json) as f:
        report = json.load(f)
    cpp = next(b for b in report["benchmarks"]
               if b.get("aggregate_name") == "median" or b.get("run_type") == "iteration")
    cpp_ms = cpp["real_time"]
    assert cpp["time_unit"] == "ms"
    print(f"| {args.label} | {cpp_ms:.1f} | {python_1:.1f} | {python_1 / cpp_ms:.2f}× | "
          f"{python_auto:.1f} | {python_auto / cpp_ms:.2f}× |")


if __name__ == "__main__":
    main()
