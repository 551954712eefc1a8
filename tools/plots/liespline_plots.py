#!/usr/bin/python3
"""Figures of `liespline demo --plot DIR`, drawn with matplotlib (Debian's python3-matplotlib).

    /usr/bin/python3 liespline_plots.py DIR

reads the CSV files the demo wrote into DIR and writes, next to them:

    gyroscope.png      measured vs fitted angular rate, per IMU axis            [rad/s]
    accelerometer.png  measured vs fitted specific force, per IMU axis          [m/s^2]
    position.png       motion-capture positions, fitted and true trajectory     [m]
    residuals.png      measurement residuals (measured - fitted) with the noise sigma, and
                       the fitted trajectory's error against the simulated truth

Input files (one header line, comma-separated; t_s is seconds since the first sample):
    demo_imu.csv       t_s, gyro_{x,y,z} (measured), fit_gyro_{x,y,z} (fitted, bias included),
                       accel_{x,y,z}, fit_accel_{x,y,z}
    demo_poses.csv     t_s, meas_{x,y,z} (measured position), fit_{x,y,z}, true_{x,y,z},
                       rot_res_{x,y,z} (body-frame rotation residual Log(R_meas^-1 R_fit), rad),
                       rot_err (angle of R_true^-1 R_fit, rad)
    demo_sigmas.csv    gyro, accel, position, rotation: the simulated per-sample noise sigmas
The script is run with MPLBACKEND=Agg (no display needed).
"""

import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

AXES = ("x", "y", "z")
MEASURED = dict(color="0.55", linewidth=0.6, label="measured")
FITTED = dict(color="tab:blue", linewidth=1.2, label="fitted spline")
TRUE = dict(color="tab:orange", linewidth=1.0, linestyle="--", label="ground truth")


def read_table(path):
    data = np.genfromtxt(path, delimiter=",", names=True)
    if data.size == 0:
        raise SystemExit(f"liespline_plots.py: {path} has no rows")
    return data


def save(figure, directory, name):
    figure.tight_layout()
    path = os.path.join(directory, name)
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return path


def sensor_figure(imu, measured, fitted, title, unit):
    figure, axes = plt.subplots(3, 1, figsize=(11, 7.5), sharex=True)
    for axis, name in zip(axes, AXES):
        axis.plot(imu["t_s"], imu[f"{measured}_{name}"], **MEASURED)
        axis.plot(imu["t_s"], imu[f"{fitted}_{name}"], **FITTED)
        axis.set_ylabel(f"{name} [{unit}]")
        axis.grid(True, alpha=0.3)
    axes[0].legend(loc="upper right")
    axes[0].set_title(title)
    axes[-1].set_xlabel("time [s]")
    return figure


def position_figure(poses):
    figure = plt.figure(figsize=(12, 7.5))
    grid = figure.add_gridspec(3, 2, width_ratios=(2, 1))
    for row, name in enumerate(AXES):
        axis = figure.add_subplot(grid[row, 0])
        axis.plot(poses["t_s"], poses[f"meas_{name}"], ".", color="0.55", markersize=1.5, label="motion capture")
        axis.plot(poses["t_s"], poses[f"fit_{name}"], **FITTED)
        axis.plot(poses["t_s"], poses[f"true_{name}"], **TRUE)
        axis.set_ylabel(f"{name} [m]")
        axis.grid(True, alpha=0.3)
        if row == 0:
            axis.set_title("Position (world frame)")
            axis.legend(loc="upper right", markerscale=6)
        if row == 2:
            axis.set_xlabel("time [s]")
    top = figure.add_subplot(grid[:, 1])
    top.plot(poses["meas_x"], poses["meas_y"], ".", color="0.55", markersize=1.5, label="motion capture")
    top.plot(poses["fit_x"], poses["fit_y"], **FITTED)
    top.plot(poses["true_x"], poses["true_y"], **TRUE)
    top.set_aspect("equal", adjustable="datalim")
    top.set_xlabel("x [m]")
    top.set_ylabel("y [m]")
    top.set_title("Top view")
    top.grid(True, alpha=0.3)
    return figure


def residual_figure(imu, poses, sigmas):
    figure, axes = plt.subplots(5, 1, figsize=(11, 12), sharex=True)
    panels = [
        (imu, "gyro", "fit_gyro", 1.0, "gyroscope [rad/s]", sigmas["gyro"]),
        (imu, "accel", "fit_accel", 1.0, "accelerometer [m/s²]", sigmas["accel"]),
        (poses, "meas", "fit", 1000.0, "position [mm]", 1000.0 * sigmas["position"]),
    ]
    for axis, (table, measured, fitted, scale, label, sigma) in zip(axes, panels):
        for name in AXES:
            axis.plot(table["t_s"], scale * (table[f"{measured}_{name}"] - table[f"{fitted}_{name}"]),
                      linewidth=0.5, label=name)
        axis.axhline(sigma, color="k", linestyle=":", linewidth=1.0, label="±σ of the noise")
        axis.axhline(-sigma, color="k", linestyle=":", linewidth=1.0)
        axis.set_ylabel(label)
        axis.grid(True, alpha=0.3)
    for name in AXES:
        axes[3].plot(poses["t_s"], 1000.0 * poses[f"rot_res_{name}"], linewidth=0.5, label=name)
    axes[3].axhline(1000.0 * sigmas["rotation"], color="k", linestyle=":", linewidth=1.0, label="±σ of the noise")
    axes[3].axhline(-1000.0 * sigmas["rotation"], color="k", linestyle=":", linewidth=1.0)
    axes[3].set_ylabel("rotation [mrad]")
    axes[3].grid(True, alpha=0.3)
    error = np.sqrt(sum((poses[f"fit_{n}"] - poses[f"true_{n}"]) ** 2 for n in AXES))
    axes[4].plot(poses["t_s"], 1000.0 * error, color="tab:blue", linewidth=0.8, label="position error [mm]")
    axes[4].plot(poses["t_s"], 1000.0 * poses["rot_err"], color="tab:red", linewidth=0.8,
                 label="orientation error [mrad]")
    axes[4].set_ylabel("fit − truth")
    axes[4].grid(True, alpha=0.3)
    axes[4].set_xlabel("time [s]")
    axes[0].set_title("Residuals (measured − fitted) and the fit's error against the ground truth")
    for axis in axes:
        axis.legend(loc="upper right", ncol=5, fontsize="small")
    return figure


def main(argv):
    if len(argv) != 2:
        raise SystemExit("usage: liespline_plots.py DIR  (the directory `liespline demo --plot DIR` writes)")
    directory = argv[1]
    imu = read_table(os.path.join(directory, "demo_imu.csv"))
    poses = read_table(os.path.join(directory, "demo_poses.csv"))
    sigmas = read_table(os.path.join(directory, "demo_sigmas.csv"))
    written = [
        save(sensor_figure(imu, "gyro", "fit_gyro", "Gyroscope: measured vs fitted (bias included)", "rad/s"),
             directory, "gyroscope.png"),
        save(sensor_figure(imu, "accel", "fit_accel", "Accelerometer: measured vs fitted specific force (bias included)",
                           "m/s²"), directory, "accelerometer.png"),
        save(position_figure(poses), directory, "position.png"),
        save(residual_figure(imu, poses, sigmas), directory, "residuals.png"),
    ]
    for path in written:
        print(path)


if __name__ == "__main__":
    main(sys.argv)
