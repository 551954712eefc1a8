#!/usr/bin/python3
"""Figures of `liespline calibrate --plot DIR`, drawn with matplotlib (Debian's python3-matplotlib).

    /usr/bin/python3 liespline_calibration_plots.py DIR

reads the files the calibration wrote into DIR and writes, next to them:

    reprojection_time.png   per camera: the corners' reprojection errors (projected - measured, u and v)
                            over time, with +-pixel sigma, and the per-frame RMS                  [px]
    reprojection_image.png  per camera: the same errors over the image (each corner at its measured
                            pixel, coloured by the error's length), the image's outline          [px]
    imu.png                 the IMU residuals against the noise model per axis (normalised RMS and
                            robust scale, when the calibration reports them), the normalised gyroscope
                            and accelerometer RMS, and the estimated biases

Input files:
    calibration_corners.csv  camera, t_s (the image time stamp, camera clock, minus the spline's start
                             t_min_ns, IMU clock: seconds, off the IMU time by timeshift_cam_imu), corner_id,
                             u, v (measured pixel), error_u, error_v (projected - measured, px)
    calibration_report.json  the --report-json report; each camera also has resolution [w, h] and
                             pixel_sigma_px
The script is run with MPLBACKEND=Agg (no display needed).
"""

import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# The fit's plot script lies beside this one (in the source tree and where both are installed).
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from liespline_plots import save  # noqa: E402

AXES = ("x", "y", "z")


def read_corners(path):
    data = np.genfromtxt(path, delimiter=",", names=True)
    return np.atleast_1d(data) if data.size else None


def per_camera(corners, count):
    if corners is None:
        return [None] * count
    return [corners[corners["camera"] == c] for c in range(count)]


def time_figure(cameras, tables):
    figure, axes = plt.subplots(len(cameras), 1, figsize=(11, 3.6 * len(cameras)), squeeze=False)
    for c, (axis, camera, table) in enumerate(zip(axes[:, 0], cameras, tables)):
        sigma = camera["pixel_sigma_px"]
        axis.set_title(f"cam{c}: reprojection error (projected − measured), rms "
                       f"{camera['reprojection_rms_px']:.3f} px, {camera['outliers']} outliers")
        if table is not None and table.size:
            axis.plot(table["t_s"], table["error_u"], ".", markersize=1.0, alpha=0.4, label="u")
            axis.plot(table["t_s"], table["error_v"], ".", markersize=1.0, alpha=0.4, label="v")
            times, inverse = np.unique(table["t_s"], return_inverse=True)
            squares = np.bincount(inverse, table["error_u"] ** 2 + table["error_v"] ** 2)
            counts = np.bincount(inverse) * 2
            axis.plot(times, np.sqrt(squares / counts), color="k", linewidth=0.8, label="frame rms")
        axis.axhline(sigma, color="k", linestyle=":", linewidth=1.0, label="±pixel σ")
        axis.axhline(-sigma, color="k", linestyle=":", linewidth=1.0)
        axis.set_ylabel("error [px]")
        axis.set_xlabel("time since the spline's start [s] (camera clock)")
        axis.grid(True, alpha=0.3)
        axis.legend(loc="upper right", ncol=4, fontsize="small", markerscale=8)
    return figure


def image_figure(cameras, tables):
    figure, axes = plt.subplots(1, len(cameras), figsize=(6 * len(cameras), 5.4), squeeze=False)
    for c, (axis, camera, table) in enumerate(zip(axes[0], cameras, tables)):
        width, height = camera["resolution"]
        axis.plot([-0.5, width - 0.5, width - 0.5, -0.5, -0.5], [-0.5, -0.5, height - 0.5, height - 0.5, -0.5],
                  color="0.5", linewidth=0.8)
        if table is not None and table.size:
            error = np.hypot(table["error_u"], table["error_v"])
            points = axis.scatter(table["u"], table["v"], c=error, s=1.0, cmap="viridis",
                                  vmax=max(3.0 * camera["pixel_sigma_px"], 1e-9))
            figure.colorbar(points, ax=axis, label="|error| [px]")
        axis.set_xlim(-0.5, width - 0.5)
        axis.set_ylim(height - 0.5, -0.5)  # image rows grow downwards
        axis.set_aspect("equal")
        axis.set_xlabel("u [px]")
        axis.set_ylabel("v [px]")
        axis.set_title(f"cam{c}: reprojection error over the image")
    return figure


def imu_figure(result):
    figure, axes = plt.subplots(1, 3, figsize=(14, 4.5))
    positions = np.arange(3)
    residuals = result["imu_residual_rms"]
    width = 0.8 / max(2 * len(residuals), 1)
    for k, sensor in enumerate(residuals):
        axes[0].bar(positions + (2 * k) * width, sensor["normalised_rms"], width, label=f"{sensor['sensor']} rms/σ")
        axes[0].bar(positions + (2 * k + 1) * width, sensor["normalised_robust_scale"], width,
                    label=f"{sensor['sensor']} robust scale")
    axes[0].axhline(1.0, color="k", linestyle=":", linewidth=1.0)
    axes[0].set_xticks(positions + 0.4 - width / 2 if residuals else positions)
    axes[0].set_xticklabels(AXES)
    axes[0].set_title("IMU residuals per axis / noise σ" if residuals else "IMU residuals per axis: not reported")
    if residuals:
        axes[0].legend(fontsize="small")
    axes[0].grid(True, axis="y", alpha=0.3)
    axes[1].bar([0, 1], [result["gyroscope_normalised_rms"], result["accelerometer_normalised_rms"]],
                color=["tab:blue", "tab:orange"])
    axes[1].axhline(1.0, color="k", linestyle=":", linewidth=1.0)
    axes[1].set_xticks([0, 1])
    axes[1].set_xticklabels(["gyroscope", "accelerometer"])
    axes[1].set_title("normalised IMU residual rms")
    axes[1].grid(True, axis="y", alpha=0.3)
    bias_panel(axes[2], result)
    return figure


def bias_panel(axis, result):
    """Constant biases as bars; random-walk bias splines (--bias-model) as their control points over time."""
    splines = [(result.get("gyroscope_bias_spline"), "gyroscope [mrad/s]", "-"),
               (result.get("accelerometer_bias_spline"), "accelerometer [mm/s²]", "--")]
    if not all(spline for spline, _, _ in splines):
        positions = np.arange(3)
        axis.bar(positions - 0.2, 1e3 * np.array(result["gyroscope_bias"]), 0.4, label="gyroscope [mrad/s]")
        axis.bar(positions + 0.2, 1e3 * np.array(result["accelerometer_bias"]), 0.4, label="accelerometer [mm/s²]")
        axis.set_xticks(positions)
        axis.set_xticklabels(AXES)
        axis.set_title("estimated biases (IMU frame)")
    else:
        # A linear spline's control point m is its value at the knot t0 + m·dt.
        for spline, name, style in splines:
            points = 1e3 * np.array(spline["control_points"])
            times = 1e-9 * (spline["t0_ns"] + spline["dt_ns"] * np.arange(len(points)) - result["t_min_ns"])
            for a in range(3):
                axis.plot(times, points[:, a], style, color=f"C{a}", label=f"{name} {AXES[a]}")
        axis.set_xlabel("time [s]")
        axis.set_title("estimated bias splines (IMU frame)")
    axis.axhline(0.0, color="k", linewidth=0.6)
    axis.legend(fontsize="small")
    axis.grid(True, axis="y", alpha=0.3)


def main(argv):
    if len(argv) != 2:
        raise SystemExit("usage: liespline_calibration_plots.py DIR  (the directory `liespline calibrate --plot DIR` "
                         "writes)")
    directory = argv[1]
    with open(os.path.join(directory, "calibration_report.json"), encoding="utf-8") as f:
        result = json.load(f)["result"]
    cameras = result["cameras"]
    tables = per_camera(read_corners(os.path.join(directory, "calibration_corners.csv")), len(cameras))
    written = [
        save(time_figure(cameras, tables), directory, "reprojection_time.png"),
        save(image_figure(cameras, tables), directory, "reprojection_image.png"),
        save(imu_figure(result), directory, "imu.png"),
    ]
    for path in written:
        print(path)


if __name__ == "__main__":
    main(sys.argv)
