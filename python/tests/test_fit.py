"""fit_trajectory from Python on simulated measurements of a known spline (poses and IMU with
seeded noise), its options, callback and errors; and the example script on real EuRoC data."""

import os
import pathlib
import re
import subprocess
import sys

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import liespline
import lie_reference as ref

if not hasattr(liespline, "fit_trajectory"):
    pytest.skip("this build has no Ceres layer (liespline::fit)", allow_module_level=True)

DT_NS = 100_000_000
T0_NS = 1_403_715_274_302_142_976
GRAVITY = np.array([0.0, 0.0, -9.81])
IMU_RATE_HZ = 200.0


@pytest.fixture(scope="module")
def truth():
    rng = np.random.default_rng(42)
    P = ref.random_control_points(rng, "R3xSO3", 25)
    P[:, :4] = ref.random_quaternions(rng, 25, step=0.15)
    return liespline.SplitSpline(P, order=4, t0_ns=T0_NS, dt_ns=DT_NS)


def simulated_poses(truth, rng, sigma_p=1e-3, sigma_r=1e-3):
    t = np.arange(truth.t_min_ns, truth.t_max_ns + 1, 10_000_000)
    s = truth.evaluate(t)
    noise = Rotation.from_rotvec(rng.normal(scale=sigma_r, size=(len(t), 3)))
    return {"t_ns": t, "quaternion": (Rotation.from_quat(s["quaternion"]) * noise).as_quat(),
            "position": s["translation"] + rng.normal(scale=sigma_p, size=(len(t), 3))}


NOISE = {"gyroscope_noise_density": 1e-4, "gyroscope_random_walk": 1e-5, "accelerometer_noise_density": 1e-3,
         "accelerometer_random_walk": 1e-4, "rate_hz": IMU_RATE_HZ}


def simulated_imu(truth, rng, gyro_bias, accel_bias):
    t = np.arange(truth.t_min_ns, truth.t_max_ns + 1, int(1e9 / IMU_RATE_HZ))
    s = truth.evaluate(t, quantities=["angular_velocity", "specific_force"], gravity=GRAVITY)
    sg = NOISE["gyroscope_noise_density"] * np.sqrt(IMU_RATE_HZ)
    sa = NOISE["accelerometer_noise_density"] * np.sqrt(IMU_RATE_HZ)
    return {"t_ns": t, "gyro": s["angular_velocity"] + gyro_bias + rng.normal(scale=sg, size=(len(t), 3)),
            "accel": s["specific_force"] + accel_bias + rng.normal(scale=sa, size=(len(t), 3))}


def cubic_basis_matrix(spline, t_ns):
    """Rows: the uniform cubic B-spline weights of the control points at t_ns (the R^3 part of a
    split spline is the standard B-spline sum of its control points)."""
    x = (np.asarray(t_ns) - spline.t_min_ns) / spline.dt_ns
    i = np.minimum(x.astype(np.int64), spline.num_control_points - 4)
    u = x - i
    w = np.stack([(1 - u) ** 3, 3 * u**3 - 6 * u**2 + 4, -3 * u**3 + 3 * u**2 + 3 * u + 1, u**3], axis=1) / 6
    B = np.zeros((len(x), spline.num_control_points))
    for k in range(4):
        B[np.arange(len(x)), i + k] = w[:, k]
    return B


def pose_only_sigma(spline, t_poses, t_eval):
    """Posterior standard deviation per unit measurement σ of a pose-only cubic fit at t_eval: the
    position fit is linear least squares, so σ(t) = sqrt(b(t)ᵀ (BᵀB)⁻¹ b(t)); to first order the
    rotation's is the same."""
    B, Be = cubic_basis_matrix(spline, t_poses), cubic_basis_matrix(spline, t_eval)
    return np.sqrt(np.einsum("ij,jk,ik->i", Be, np.linalg.inv(B.T @ B), Be))


def assert_within_pose_only_posterior(truth, spline, poses, sigma_meas=1e-3):
    """The fit's error against the truth, pointwise: for a pose-only fit it is Gaussian with
    σ(t) = σ_meas·pose_only_sigma (largest at the ends, where the end control points have the
    fewest poses: 0.8 mm here against 0.33 mm on average). Per axis 5σ(t) (p = 5.7e-7 per value,
    < 1e-3 over the 1500 values), for the 3-dof rotation angle 6σ(t) (P(χ₃ > 6) < 1e-7). More
    measurements only shrink the posterior (IMU residuals add positive semi-definite information
    to the control points, also after marginalising the biases they bring), so the bound holds for
    a pose + IMU fit too."""
    t = np.linspace(truth.t_min_ns, truth.t_max_ns, 500).astype(np.int64)
    a, b = truth.evaluate(t), spline.evaluate(t)
    sigma = sigma_meas * pose_only_sigma(truth, poses["t_ns"], t)
    position = np.abs(a["translation"] - b["translation"])
    rotation = (Rotation.from_quat(a["quaternion"]).inv() * Rotation.from_quat(b["quaternion"])).magnitude()
    assert (position < 5 * sigma[:, None]).all(), (position / sigma[:, None]).max()
    assert (rotation < 6 * sigma).all(), (rotation / sigma).max()


def test_pose_fit_recovers_the_trajectory(truth):
    poses = simulated_poses(truth, np.random.default_rng(1))
    calls = []
    spline, report = liespline.fit_trajectory(poses, order=4, knot_spacing_ns=DT_NS, position_sigma_m=1e-3,
                                              rotation_sigma_rad=1e-3, progress=calls.append)
    assert type(spline) is liespline.SplitSpline
    assert (spline.order, spline.dt_ns, spline.interval) == (4, DT_NS, truth.interval)
    assert_within_pose_only_posterior(truth, spline, poses)
    assert type(report) is liespline.FitReport
    assert report.converged and report.final_cost < report.initial_cost
    assert report.num_control_points == spline.num_control_points == truth.num_control_points
    assert (report.order, report.dt_ns, (report.t_min_ns, report.t_max_ns)) == (4, DT_NS, truth.interval)
    rms = {entry.sensor: entry for entry in report.residual_rms}
    assert set(rms) == {"position", "rotation"}
    assert type(rms["position"]) is liespline.SensorResidualRms
    assert rms["position"].count == len(poses["t_ns"]) and rms["position"].unit == "m"
    assert rms["position"].rms.shape == (3,) and rms["position"].rms.dtype == np.float64
    np.testing.assert_allclose(rms["position"].rms, 1e-3, rtol=0.3)  # the simulated noise
    # Without the IMU nothing IMU-related was estimated: None, not zeros.
    assert report.gyroscope_bias is None and report.gravity is None and report.imu_to_body is None
    assert report.imu_time_offset_s is None
    assert report.gyroscope_bias_spline is None and report.accelerometer_bias_spline is None
    times = report.solve_times
    assert type(times) is liespline.SolveTimes and times.jacobian_evaluation_s > 0
    parts = [times.residual_evaluation_s, times.jacobian_evaluation_s, times.linear_solver_s, times.other_s]
    assert min(parts) >= 0 and sum(parts) <= report.solve_time_s * (1 + 1e-9) + 1e-9
    assert repr(report).startswith("FitReport(converged=True, iterations=")
    assert "residual_rms=['position', 'rotation']" in repr(report)
    assert repr(rms["position"]).startswith("SensorResidualRms(sensor='position', unit='m', count=")
    assert len(calls) >= 1 and set(calls[0]) == {"iteration", "cost", "cost_change", "gradient_max_norm",
                                                 "elapsed_s", "step_accepted"}
    assert calls[-1]["cost"] == pytest.approx(report.final_cost)


@pytest.mark.parametrize("model, cls", [("se3", liespline.SE3Spline), ("so3", liespline.SO3Spline)])
def test_other_models(truth, model, cls):
    poses = simulated_poses(truth, np.random.default_rng(2))
    if model == "so3":
        del poses["position"]  # orientation only: positions may be left out
    spline, report = liespline.fit_trajectory(poses, model=model, order=5, knot_spacing_ns=DT_NS // 2)
    assert type(spline) is cls and spline.order == 5 and report.converged
    t = poses["t_ns"][::10]
    angle = (Rotation.from_quat(truth.evaluate(t)["quaternion"]).inv() *
             Rotation.from_quat(spline.evaluate(t)["quaternion"])).magnitude()
    assert angle.max() < 3e-3


def test_imu_fit_estimates_the_biases(truth):
    rng = np.random.default_rng(3)
    gyro_bias, accel_bias = np.array([0.01, -0.02, 0.005]), np.array([0.1, -0.05, 0.2])
    poses = simulated_poses(truth, rng)
    imu = simulated_imu(truth, rng, gyro_bias, accel_bias)
    spline, report = liespline.fit_trajectory(
        poses, imu, knot_spacing_ns=DT_NS, position_sigma_m=1e-3, rotation_sigma_rad=1e-3,
        imu_options={"noise": NOISE, "gravity": GRAVITY, "estimate_gravity": False})
    assert report.converged
    np.testing.assert_allclose(report.gyroscope_bias, gyro_bias, atol=2e-3)
    np.testing.assert_allclose(report.accelerometer_bias, accel_bias, atol=0.05)
    np.testing.assert_allclose(report.gravity, GRAVITY, rtol=1e-12)  # estimate_gravity=False: held
    np.testing.assert_array_equal(report.imu_to_body, [0, 0, 0, 1])  # the identity, [qx, qy, qz, qw]
    assert report.imu_time_offset_s == 0.0
    assert {entry.sensor for entry in report.residual_rms} == {"position", "rotation", "gyroscope", "accelerometer"}
    # to_dict is the JSON report (C++ report_to_json, the CLI's --report-json "fit"): plain data.
    d = report.to_dict()
    assert d["gyroscope_bias"] == report.gyroscope_bias.tolist() and d["imu_to_body"] == [0, 0, 0, 1]
    assert d["solve_times"]["linear_solver_s"] == report.solve_times.linear_solver_s
    assert d["residual_rms"][0]["rms"] == report.residual_rms[0].rms.tolist()
    assert "gyroscope_bias_spline" not in d
    assert_within_pose_only_posterior(truth, spline, poses)


def test_bias_splines_are_returned_as_rn_splines(truth):
    rng = np.random.default_rng(4)
    poses = simulated_poses(truth, rng)
    imu = simulated_imu(truth, rng, np.zeros(3), np.zeros(3))
    del imu["accel"]  # gyroscope only
    _, report = liespline.fit_trajectory(
        poses, imu, knot_spacing_ns=DT_NS,
        imu_options={"noise": NOISE, "use_accelerometer": False, "bias_model": "random-walk-spline",
                     "bias_knot_spacing_ns": 500_000_000})
    bias = report.gyroscope_bias_spline
    # A linear bias spline (trajectory_fitter.hpp: kBiasSplineOrder = 2).
    assert type(bias) is liespline.RnSpline and (bias.dim, bias.order, bias.dt_ns) == (3, 2, 500_000_000)
    assert report.accelerometer_bias_spline is None and report.accelerometer_bias is None
    assert np.abs(bias.evaluate(bias.t_min_ns)["value"]).max() < 5e-3


def test_fit_errors(truth):
    poses = simulated_poses(truth, np.random.default_rng(5))
    with pytest.raises(liespline.InvalidArgumentError, match=r"^model = 'spline' is invalid; valid: split, se3, so3$"):
        liespline.fit_trajectory(poses, model="spline")
    with pytest.raises(liespline.InvalidArgumentError,
                       match=r"^duplicates = 'keep_first' is invalid; valid: error, keep-first$"):
        liespline.fit_trajectory(poses, duplicates="keep_first")
    with pytest.raises(TypeError, match=r"^loss must be a str, one of: none, huber, cauchy$"):
        liespline.fit_trajectory(poses, loss=None)
    with pytest.raises(liespline.InvalidArgumentError, match=r"^poses\['t_ns'\] is missing$"):
        liespline.fit_trajectory({"quaternion": poses["quaternion"]})
    with pytest.raises(liespline.InvalidArgumentError, match=r"poses\['position'\] has 3 rows but t_ns has"):
        liespline.fit_trajectory(dict(poses, position=poses["position"][:3]))
    with pytest.raises(liespline.InvalidArgumentError, match=r"unknown key 'gravityy' in imu_options; valid: noise, "):
        liespline.fit_trajectory(poses, {"t_ns": poses["t_ns"], "gyro": poses["position"]},
                                 imu_options={"gravityy": (0, 0, -9.81)})
    with pytest.raises(liespline.InvalidArgumentError, match=r"imu_options\['noise'\]"):
        liespline.fit_trajectory(poses, imu_options={"noise": {"rate": 200}})
    # The library's option checks name the keywords and dict keys the caller wrote.
    with pytest.raises(liespline.InvalidArgumentError,
                       match=r"^position_sigma_m = 0 is invalid; it must be finite and > 0$"):
        liespline.fit_trajectory(poses, position_sigma_m=0.0)
    with pytest.raises(liespline.InvalidArgumentError,
                       match=r"^smoothness\['rate_hz'\] = -1 is invalid; it must be >= 0"):
        liespline.fit_trajectory(poses, smoothness={"derivative": 2, "rate_hz": -1.0})
    imu = {"t_ns": poses["t_ns"], "gyro": poses["position"], "accel": poses["position"]}
    noise = {"gyroscope_noise_density": 1e-3, "gyroscope_random_walk": 0.0, "accelerometer_noise_density": 1e-2,
             "accelerometer_random_walk": 0.0, "rate_hz": 0.0}
    with pytest.raises(liespline.InvalidArgumentError,
                       match=r"^imu_options\['noise'\]\['rate_hz'\] = 0 is invalid; it must be finite and > 0$"):
        liespline.fit_trajectory(poses, imu, imu_options={"noise": noise})
    with pytest.raises(liespline.InvalidArgumentError,
                       match=r"^imu_options\['initial_time_offset_s'\] = 0.5 s is invalid; it must be finite and within "
                             r"\[-0.1, 0.1\] s \(imu_options\['max_time_offset_s'\]\)$"):
        liespline.fit_trajectory(poses, imu, imu_options={"noise": dict(noise, rate_hz=100.0), "estimate_time_offset": True,
                                                          "initial_time_offset_s": 0.5, "max_time_offset_s": 0.1})
    with pytest.raises(liespline.InvalidArgumentError,
                       match=r"^the IMU list has \d+ samples but no IMU options \(imu_options\) are set"):
        liespline.fit_trajectory(poses, imu)
    bad = dict(poses, quaternion=poses["quaternion"] * 1.1)
    with pytest.raises(liespline.InvalidArgumentError, match=r"^poses\['quaternion'\]\[0\]: quaternion"):
        liespline.fit_trajectory(bad)
    with pytest.raises(liespline.OutOfRangeError) as e:
        liespline.fit_trajectory(poses, interval_end_ns=int(poses["t_ns"][-3]))
    assert (e.value.list, e.value.index, e.value.t_ns) == ("poses", len(poses["t_ns"]) - 2, poses["t_ns"][-2])
    assert str(e.value).startswith(f"poses[{len(poses['t_ns']) - 2}]: time ")
    _, report = liespline.fit_trajectory(poses, interval_end_ns=int(poses["t_ns"][-3]), out_of_range="drop")
    assert report.dropped_poses == 2
    unsorted = dict(poses, t_ns=poses["t_ns"][::-1].copy())
    with pytest.raises(liespline.InvalidArgumentError):
        liespline.fit_trajectory(unsorted)

    def stop(progress):
        raise KeyError("stop here")

    with pytest.raises(KeyError, match="stop here"):
        liespline.fit_trajectory(poses, progress=stop)


def test_every_choice_takes_exactly_the_names_of_fit_choices(truth, tmp_path):
    """FIT_CHOICES is the C++ name table (fit_choice_names.hpp): fit_trajectory takes each of its names
    and nothing else, its docstring lists them, and the CLI's fit --help offers the same sets."""
    choices = liespline.FIT_CHOICES
    assert set(choices) == {"model", "jacobians", "residual_blocks", "loss", "out_of_range", "duplicates",
                            "bias_model"}
    rng = np.random.default_rng(6)
    poses = simulated_poses(truth, rng)
    imu = simulated_imu(truth, rng, np.zeros(3), np.zeros(3))
    for option, names in choices.items():
        assert type(names) is tuple and len(names) >= 2 and len(set(names)) == len(names)
        for name in names:
            assert f"'{name}'" in liespline.fit_trajectory.__doc__, name
            if option == "bias_model":
                kwargs = {"imu": imu, "imu_options": {"noise": NOISE, "bias_model": name}}
            else:
                kwargs = {option: name}
            _, report = liespline.fit_trajectory(poses, knot_spacing_ns=DT_NS, max_iterations=3, **kwargs)
            assert report.iterations >= 1, (option, name)
        where = "imu_options['bias_model']" if option == "bias_model" else option
        bad = {"imu": imu, "imu_options": {"noise": NOISE, "bias_model": "bogus"}} if option == "bias_model" \
            else {option: "bogus"}
        message = f"^{re.escape(where)} = 'bogus' is invalid; valid: {re.escape(', '.join(names))}$"
        with pytest.raises(liespline.InvalidArgumentError, match=message):
            liespline.fit_trajectory(poses, **bad)
    # The readers' duplicates are the same choice.
    path = tmp_path / "twice.txt"
    path.write_text("1.0 0 0 0 0 0 0 1\n1.0 1 0 0 0 0 0 1\n2.0 0 0 0 0 0 0 1\n")
    assert len(liespline.read_tum_trajectory(path, duplicates="keep-first")["t_ns"]) == 2
    with pytest.raises(liespline.FormatError):
        liespline.read_tum_trajectory(path, duplicates="error")
    with pytest.raises(liespline.InvalidArgumentError, match="valid: error, keep-first$"):
        liespline.read_tum_trajectory(path, duplicates="keep_first")
    cli = os.environ.get("LIESPLINE_CLI")
    if cli:
        help_text = subprocess.run([cli, "fit", "--help"], capture_output=True, text=True, check=True).stdout
        for option, names in choices.items():
            if option != "out_of_range":  # the tool drops IMU samples outside the poses' span itself
                flag = "--" + option.replace("_", "-")
                line = next(line for line in help_text.splitlines() if line.strip().startswith(flag + " "))
                assert "{" + ",".join(names) + "}" in line, line


EXAMPLE = pathlib.Path(__file__).resolve().parents[1] / "examples" / "fit_and_plot.py"
SHARED = os.environ.get("LIESPLINE_SHARED_DIR")


@pytest.mark.skipif(not SHARED or not (pathlib.Path(SHARED) / "data" / "euroc-v1_01_easy").is_dir(),
                    reason="LIESPLINE_SHARED_DIR/data/euroc-v1_01_easy (the shared EuRoC data) is not available")
def test_the_example_fits_real_data_and_writes_a_plot(tmp_path):
    out = tmp_path / "fit.png"
    env = dict(os.environ, MPLBACKEND="Agg")
    result = subprocess.run([sys.executable, str(EXAMPLE), "--seconds", "3", "--imu", "--out", str(out)],
                            env=env, capture_output=True, text=True, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert "converged=True" in result.stdout and "accelerometer rms" in result.stdout
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20_000
