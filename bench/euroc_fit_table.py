#!/usr/bin/env python3
"""Markdown table from the Google Benchmark JSON output of bench_euroc_fit.

usage: euroc_fit_table.py RESULT.json [RESULT.json ...]   (one per build, e.g. -O2 and native)

One row per build: Ceres' solve time of the EuRoC V1_01 full fit (median over the repetitions) with
analytic Jacobians and with autodiff, their ratio (same run), iterations, final cost and the wall
time of the whole fit_trajectory call. ("iterations" is the benchmark's counter of Levenberg–Marquardt
iterations, which replaces Google Benchmark's own count of 1 in the JSON.) A benchmark that failed its check shows its message.
"""
import json
import sys


def medians(path):
    with open(path) as f:
        data = json.load(f)
    runs, errors = {}, {}
    for b in data["benchmarks"]:
        mode = b["run_name"].split("/")[1]  # BM_EurocV101Fit/analytic/iterations:1/manual_time
        if b.get("error_occurred"):
            errors[mode] = b.get("error_message", "?")
        elif b.get("aggregate_name", "median") == "median":
            runs[mode] = b
    return data["context"], runs, errors


def main(paths):
    header = ["build", "analytic solve [s]", "autodiff solve [s]", "autodiff/analytic", "iterations",
              "final cost analytic", "final cost autodiff", "wall analytic [s]", "wall autodiff [s]"]
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    notes = []
    for path in paths:
        context, runs, errors = medians(path)
        a, d = runs.get("analytic"), runs.get("autodiff")
        cell = lambda b, key, fmt: "failed" if b is None else format(b[key], fmt)
        ratio = "–" if a is None or d is None else f"{d['real_time'] / a['real_time']:.1f}×"
        iterations = sorted({int(b["iterations"]) for b in (a, d) if b is not None})
        print("| " + " | ".join([path, cell(a, "real_time", ".2f"), cell(d, "real_time", ".2f"), ratio,
                                  "/".join(map(str, iterations)), cell(a, "final_cost", ".6e"),
                                  cell(d, "final_cost", ".6e"), cell(a, "wall_s", ".2f"),
                                  cell(d, "wall_s", ".2f")]) + " |")
        notes.append(f"{path}: {context.get('date')}, load average {context.get('load_avg', ['?'])[0]:.2f} at start")
        notes += [f"**{path} {mode} failed:** {message}" for mode, message in errors.items()]
    print()
    print("\n".join(notes))


if __name__ == "__main__":
    main(sys.argv[1:])
