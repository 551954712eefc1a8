#!/usr/bin/env python3
"""Turns bench_evaluation JSON output (one file per build variant) into markdown tables.

Columns: ns per call (median of the repetitions) for ours on cached increments, ours from raw
control points, the product-rule baseline on the same two inputs, and the baseline/ours ratios.
For SO(3) the target (half the paper authors' implementation, -O2) is shown beside ours.
"""
import json
import re
import sys

# Paper authors' implementation, -O2 on this machine class, each quantity by its own call (ns).
AUTHORS_SO3 = {4: [371, 363, 452, 490], 6: [600, 616, 725, 801]}
DERIVATIVES = ["value", "velocity", "acceleration", "jerk"]


def load(path):
    with open(path) as f:
        data = json.load(f)
    times = {}
    for b in data["benchmarks"]:
        if b.get("aggregate_name", "median") != "median":
            continue
        m = re.match(r"(\w+)/(\w+)/k(\d+)/(\w+)", b["run_name"])
        if m:
            variant, group, k, derivative = m.groups()
            times[(group, int(k), derivative, variant)] = b["cpu_time"]
    return data["context"], times


def table(title, context, times):
    lines = [f"### {title}", "",
             f"{context.get('host_name', '')}, {context.get('num_cpus')} CPUs, "
             f"{context.get('mhz_per_cpu')} MHz; date {context.get('date')}", "",
             "| group | k | quantity | ours cached | ours raw | baseline cached | baseline raw | "
             "baseline/ours (cached) | baseline/ours (raw) | SO(3) target (≤ ½ authors') |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    keys = sorted({(g, k, d) for (g, k, d, _) in times},
                  key=lambda x: (x[0], x[1], DERIVATIVES.index(x[2])))
    for g, k, d in keys:
        def t(v):
            return times.get((g, k, d, v))
        def fmt(x):
            return "–" if x is None else f"{x:.0f}"
        def ratio(a, b):
            return "–" if a is None or b is None else f"{a / b:.1f}×"
        target = "–"
        if g == "SO3" and k in AUTHORS_SO3:
            target = f"{AUTHORS_SO3[k][DERIVATIVES.index(d)] / 2:.0f}"
        lines.append(f"| {g} | {k} | {d} | {fmt(t('ours_cached'))} | {fmt(t('ours_raw'))} | "
                     f"{fmt(t('baseline_cached'))} | {fmt(t('baseline_raw'))} | "
                     f"{ratio(t('baseline_cached'), t('ours_cached'))} | "
                     f"{ratio(t('baseline_raw'), t('ours_raw'))} | {target} |")
    return "\n".join(lines)


def main(paths):
    titles = {0: "Release -O2", 1: "Release -O3 -march=native"}
    for i, path in enumerate(paths):
        context, times = load(path)
        print(table(titles.get(i, path), context, times))
        print()


if __name__ == "__main__":
    main(sys.argv[1:])
