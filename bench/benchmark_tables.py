#!/usr/bin/env python3
"""Markdown tables from Google Benchmark JSON output of bench_evaluation and bench_jacobians.

usage: benchmark_tables.py evaluation|jacobians RESULT.json [RESULT.json ...]

Benchmark names are VARIANT/GROUP/kK/QUANTITY. Each row is one (group, k, quantity); columns are
the variants (median CPU time in ns over the repetitions) and the ratios that the issue targets
name, all taken from the same run. For SO(3) the target column is half the time of the paper
authors' implementation (-O2, this machine class), as given in the issues.
"""
import json
import re
import sys

QUANTITIES = ["value", "velocity", "acceleration", "jerk"]
PROGRAMS = {
    # variants in column order, ratios (numerator, denominator), authors' SO(3) times per k
    "evaluation": {
        "variants": ["ours_cached", "ours_raw", "baseline_cached", "baseline_raw"],
        "ratios": [("baseline_cached", "ours_cached"), ("baseline_raw", "ours_raw")],
        "authors": {4: [371, 363, 452, 490], 6: [600, 616, 725, 801]},
    },
    "jacobians": {
        "variants": ["analytic_raw", "analytic_cached", "jet_ours", "jet_baseline", "evaluation_raw"],
        "ratios": [("jet_ours", "analytic_raw"), ("jet_baseline", "analytic_raw"),
                   ("jet_ours", "evaluation_raw")],
        "authors": {4: [713, 786, 986], 6: [1162, 1305, 1666]},
    },
}


def load(path):
    with open(path) as f:
        data = json.load(f)
    times = {}
    for b in data["benchmarks"]:
        if b.get("aggregate_name", "median") != "median":
            continue
        m = re.match(r"(\w+)/(\w+)/k(\d+)/(\w+)", b["run_name"])
        if m:
            variant, group, k, quantity = m.groups()
            times[(group, int(k), quantity, variant)] = b["cpu_time"]
    return data["context"], times


def table(program, context, times):
    spec = PROGRAMS[program]
    header = (["group", "k", "quantity"] + spec["variants"] +
              [f"{a}/{b}" for a, b in spec["ratios"]] + ["SO(3) target (½ authors')"])
    lines = [f"{context.get('num_cpus')} CPUs at {context.get('mhz_per_cpu')} MHz, "
             f"load average {context.get('load_avg', ['?'])[0]:.2f} at start; {context.get('date')}",
             "", "| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    rows = sorted({(g, k, q) for (g, k, q, _) in times},
                  key=lambda r: (r[0], r[1], QUANTITIES.index(r[2])))
    for g, k, q in rows:
        cell = lambda v: times.get((g, k, q, v))
        fmt = lambda x: "–" if x is None else f"{x:.0f}"
        ratio = lambda a, b: "–" if cell(a) is None or cell(b) is None else f"{cell(a) / cell(b):.1f}×"
        target = "–"
        if g == "SO3" and k in spec["authors"] and QUANTITIES.index(q) < len(spec["authors"][k]):
            target = f"{spec['authors'][k][QUANTITIES.index(q)] / 2:.0f}"
        lines.append("| " + " | ".join([g, str(k), q] + [fmt(cell(v)) for v in spec["variants"]] +
                                       [ratio(a, b) for a, b in spec["ratios"]] + [target]) + " |")
    return "\n".join(lines)


def main(program, paths):
    for path in paths:
        context, times = load(path)
        print(f"#### {path}\n")
        print(table(program, context, times))
        print()


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2:])
