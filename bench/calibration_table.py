#!/usr/bin/env python3
"""Markdown tables from the Google Benchmark JSON output of bench_camera_imu_calibration (Table 3).

usage: calibration_table.py RESULT.json [RESULT.json ...]   (one per build, e.g. -O2 and native)

Per build, one row per configuration (MODEL/DIFFERENTIATION): the solve time (the whole
solve_calibration, one iteration of the benchmark), Ceres' Jacobian and linear-solver parts,
iterations, final cost, the calibration's largest difference from split/analytic's (in its
posterior σ) and the error against the simulated truth; then the ratios of the issue's targets,
each from the same run, and the time of the posterior σ by each covariance algorithm. A configuration that failed its check shows its message.
"""
import json
import sys

ORDER = ["split/analytic", "split/analytic_huber", "split/analytic_per_residual", "split/autodiff", "split/baseline_autodiff",
         "se3/analytic", "se3/analytic_huber", "se3/analytic_per_residual", "se3/autodiff", "se3/baseline_autodiff"]


def runs(path):
    with open(path) as f:
        data = json.load(f)
    found, errors = {}, {}
    for b in data["benchmarks"]:
        name = "/".join(b["run_name"].split("/")[:2])
        if b.get("error_occurred"):
            errors[name] = b.get("error_message", "?")
        found[name] = b
    return data["context"], found, errors


def main(paths):
    for path in paths:
        context, found, errors = runs(path)
        print(f"**{path}** ({context.get('date')}, load average {context.get('load_avg', ['?'])[0]:.2f} at start)")
        print()
        header = ["configuration", "solve [s]", "Jacobians [s]", "linear solver [s]", "iterations", "final cost",
                  "difference from split/analytic [σ]", "error vs truth: mm / deg / ms"]
        print("| " + " | ".join(header) + " |")
        print("|" + "---|" * len(header))
        for name in ORDER:
            b = found.get(name)
            if b is None:
                continue
            if name in errors:
                print(f"| {name} | failed: {errors[name]} |" + " |" * (len(header) - 2))
                continue
            truth = f"{b['truth_error_mm']:.3f} / {b['truth_error_deg']:.4f} / {b['truth_error_ms']:.4f}"
            print(f"| {name} | {b['solve_s']:.2f} | {b['jacobian_s']:.2f} | {b['linear_solver_s']:.2f} | "
                  f"{int(b['iterations'])} | {b['final_cost']:.6e} | {b['max_difference_sigma']:.1e} | {truth} |")
        print()

        def ratio(slow, fast):
            if slow in found and fast in found and slow not in errors and fast not in errors:
                return f"{found[slow]['solve_s'] / found[fast]['solve_s']:.1f}×"
            return "–"
        print(f"- split/analytic against se3/baseline_autodiff: {ratio('se3/baseline_autodiff', 'split/analytic')}"
              " (target ≥ 10×; the paper: 6.4×)")
        print(f"- split/analytic against split/autodiff: {ratio('split/autodiff', 'split/analytic')}"
              " (target ≥ 4×; the paper: 2.4×)")
        print(f"- se3/analytic against se3/autodiff: {ratio('se3/autodiff', 'se3/analytic')}")
        print(f"- split/autodiff against split/baseline_autodiff: {ratio('split/baseline_autodiff', 'split/autodiff')}")
        if "split/analytic" in found and "split/analytic" not in errors:
            print(f"- split/analytic solve: {found['split/analytic']['solve_s']:.2f} s (target < 5.8 s)")
        for name in ["covariance/marginal_information", "covariance/sparse_qr"]:
            if name in errors:
                print(f"- {name}: failed: {errors[name]}")
            elif name in found:
                print(f"- {name}: posterior σ in {found[name]['covariance_s']:.2f} s "
                      f"(σ within {found[name]['max_sigma_difference']:.1e} of the default's)")
        print()


if __name__ == "__main__":
    main(sys.argv[1:])
