"""The liespline-spline/1 JSON format between C++ and Python: files written by C++ (the shipped
examples, written by examples/generate_example_splines.cpp) load in Python and evaluate exactly as
the C++ command-line tool evaluates them; files written by Python load in the tool and evaluate
exactly as Python does; Python round trips are bit for bit."""

import os
import pathlib
import subprocess

import numpy as np
import pytest

import liespline
import lie_reference as ref

EXAMPLES = pathlib.Path(os.environ.get("LIESPLINE_EXAMPLES_DIR",
                                       pathlib.Path(__file__).resolve().parents[2] / "examples" / "data"))
CLI = os.environ.get("LIESPLINE_CLI")
needs_cli = pytest.mark.skipif(not CLI, reason="LIESPLINE_CLI (the liespline tool, set by CTest) is not set")

# The CLI's CSV columns (README "Command-line tool") as evaluate() quantities, in column order.
CSV_QUANTITIES = {
    "SO3": ["quaternion", "angular_velocity", "angular_acceleration", "angular_jerk"],
    "Rn": ["value", "velocity", "acceleration", "jerk"],
    "R3xSO3": ["quaternion", "translation", "angular_velocity", "linear_velocity", "angular_acceleration",
               "linear_acceleration", "angular_jerk", "linear_jerk"],
    "SE3": ["quaternion", "translation", "body_twist", "body_twist_derivative", "body_twist_second_derivative"],
}
CLASSES = {"SO3": liespline.SO3Spline, "SE3": liespline.SE3Spline, "R3xSO3": liespline.SplitSpline,
           "Rn": liespline.RnSpline}


def read_cli_csv(text):
    lines = text.strip().splitlines()
    rows = [line.split(",") for line in lines[1:]]
    t_ns = np.array([int(r[0]) for r in rows], dtype=np.int64)
    values = np.array([[float(x) for x in r[1:]] for r in rows])
    return lines[0].split(","), t_ns, values


def python_columns(spline, t_ns):
    out = spline.evaluate(t_ns, quantities=CSV_QUANTITIES[spline.group])
    return np.hstack([out[name].reshape(len(t_ns), -1) for name in CSV_QUANTITIES[spline.group]])


def cli_eval(args):
    result = subprocess.run([CLI, "eval", *map(str, args)], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    return read_cli_csv(result.stdout)


EXAMPLE_FILES = {"so3_handheld.json": ("SO3", 4), "se3_handheld.json": ("SE3", 4),
                 "r3xso3_handheld.json": ("R3xSO3", 4), "r3_handheld.json": ("Rn", 6)}


@pytest.mark.parametrize("name", sorted(EXAMPLE_FILES))
def test_cpp_written_examples_load_in_python(name):
    spline = liespline.load(EXAMPLES / name)
    group, order = EXAMPLE_FILES[name]
    assert type(spline) is CLASSES[group] and (spline.group, spline.order) == (group, order)
    assert spline.dt_ns == 100_000_000 and spline.t_max_ns - spline.t_min_ns >= 10_000_000_000
    same = CLASSES[group].load(str(EXAMPLES / name))  # str paths work too
    np.testing.assert_array_equal(same.control_points, spline.control_points)


@needs_cli
@pytest.mark.parametrize("name", sorted(EXAMPLE_FILES))
def test_python_evaluates_cpp_files_exactly_as_the_cli(name):
    header, t_ns, cli_values = cli_eval([EXAMPLES / name, "--rate", "7"])
    spline = liespline.load(EXAMPLES / name)
    assert t_ns[0] == spline.t_min_ns and len(t_ns) > 60
    values = python_columns(spline, t_ns)
    assert values.shape == cli_values.shape and len(header) == 1 + values.shape[1]
    np.testing.assert_array_equal(values, cli_values)  # %.17g reads back exactly: bit for bit


@needs_cli
@pytest.mark.parametrize("group, order, dim", [("SO3", 2, 0), ("SO3", 8, 0), ("SE3", 5, 0), ("R3xSO3", 7, 0),
                                               ("Rn", 3, 1), ("Rn", 8, 6)])
def test_python_written_files_evaluate_in_the_cli_exactly_as_in_python(tmp_path, group, order, dim):
    rng = np.random.default_rng(order + dim)
    P = ref.random_control_points(rng, group, order + 9, dim)
    spline = CLASSES[group](P, order=order, t0_ns=-123_456_789, dt_ns=33_333_333)
    path = tmp_path / "spline.json"
    spline.save(path)
    t = np.sort(rng.choice(np.arange(spline.t_min_ns, spline.t_max_ns + 1), size=40, replace=False))
    t[0], t[-1] = spline.t_min_ns, spline.t_max_ns
    times = tmp_path / "times.txt"
    times.write_text("".join(f"{x}\n" for x in t))
    _, cli_t, cli_values = cli_eval([path, "--times", times])
    np.testing.assert_array_equal(cli_t, t)
    np.testing.assert_array_equal(python_columns(spline, t), cli_values)


@pytest.mark.parametrize("group", sorted(CLASSES))
def test_round_trips_are_bit_for_bit(tmp_path, group):
    rng = np.random.default_rng(4)
    P = ref.random_control_points(rng, group, 9, 5)
    if group != "SO3":
        P[:, -1] = rng.normal(size=9) * 1e-300  # tiny doubles survive too
    spline = CLASSES[group](P, order=4, t0_ns=-(2**62), dt_ns=2**40 + 1)
    for loaded in [liespline.from_json(spline.to_json()), CLASSES[group].from_json(spline.to_json())]:
        assert type(loaded) is CLASSES[group]
        assert (loaded.t0_ns, loaded.dt_ns, loaded.order) == (spline.t0_ns, spline.dt_ns, 4)
        np.testing.assert_array_equal(loaded.control_points, spline.control_points)
    path = tmp_path / "s.json"
    spline.save(path)
    assert liespline.load(path).to_json() == spline.to_json() == path.read_text()
    assert '"format": "liespline-spline/1"' in path.read_text()
    assert ('"dim": 5' in path.read_text()) == (group == "Rn")


# ---- measurement-file readers: the real layouts and bad input ----

MOCAP_HEADER = "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z []\n"


def test_euroc_mocap_and_non_finite_rows(tmp_path):
    path = tmp_path / "mocap.csv"
    path.write_text(MOCAP_HEADER + "1403715273262142976,0.5,-1.25,2,0.6,0,0.8,0\n"
                    "1403715273272142976,nan,nan,nan,nan,nan,nan,nan\n1403715273282142976,1,0,0,1,0,0,0\n")
    with pytest.raises(liespline.FormatError, match="non_finite='skip'") as e:
        liespline.read_euroc_poses(path)
    assert (e.value.line, e.value.column) == (3, 21) and "NonFinitePolicy" not in str(e.value)
    poses = liespline.read_euroc_poses(path, non_finite="skip")
    assert poses["t_ns"].dtype == np.int64 and poses["t_ns"].tolist() == [1403715273262142976, 1403715273282142976]
    np.testing.assert_array_equal(poses["quaternion"][0], [0, 0.8, 0, 0.6])  # file w first, memory w last
    assert poses["report"]["skipped_non_finite_lines"] == [3]
    with pytest.raises(liespline.InvalidArgumentError, match="non_finite = 'keep' is invalid"):
        liespline.read_euroc_poses(path, non_finite="keep")


def test_csv_poses_and_imu_with_units(tmp_path):
    poses = tmp_path / "poses.csv"
    poses.write_text("time [s],qw,qx,qy,qz,x [mm],y [mm],z [mm]\n1.5,1,0,0,0,1000,-20,3\n2.000000001,1,0,0,0,0,0,0\n")
    read = liespline.read_csv_poses(poses, time_column="time", columns=["x", "y", "z", "qx", "qy", "qz", "qw"])
    assert read["t_ns"].tolist() == [1_500_000_000, 2_000_000_001]
    np.testing.assert_array_equal(read["position"][0], [1000 * 1e-3, -20 * 1e-3, 3 * 1e-3])
    imu = tmp_path / "imu.csv"
    imu.write_text("t_ns,gyro_x [deg/s],gyro_y,gyro_z,accel_x [g],accel_y,accel_z\n10,180,0,0,1,0,0\n20,0,0,0,0,0,0\n")
    samples = liespline.read_csv_imu(imu)
    np.testing.assert_array_equal(samples["gyro"][0], [180 * (np.pi / 180), 0, 0])
    np.testing.assert_array_equal(samples["accel"][0], [9.80665, 0, 0])
    imu.write_text("t_ns,gyro_x [rpm],gyro_y,gyro_z,accel_x,accel_y,accel_z\n10,1,0,0,1,0,0\n")
    with pytest.raises(liespline.FormatError, match=r"\[rpm\]; accepted: \[rad/s\]") as e:
        liespline.read_csv_imu(imu)
    assert (e.value.line, e.value.column) == (1, 6)


def test_quaternion_tolerance_is_one_constant(tmp_path):
    assert liespline.ROUNDED_QUATERNION_TOLERANCE == 1e-3
    assert "1e-6" not in liespline.read_tum_trajectory.__doc__ and "0.001" in liespline.read_tum_trajectory.__doc__
    path = tmp_path / "rounded.txt"
    path.write_text("1 0 0 0 0.7071 0 0 0.7071\n")  # 4 decimals: |norm - 1| ~ 1e-5, accepted by default
    assert liespline.read_tum_trajectory(path)["report"]["max_quaternion_norm_error"] > 1e-6


def test_kalibr_imu_yaml(tmp_path):
    path = tmp_path / "imu.yaml"
    path.write_text("accelerometer_noise_density: 1.86e-03\naccelerometer_random_walk: 4.33e-04\n"
                    "gyroscope_noise_density: 1.87e-04\ngyroscope_random_walk: 2.66e-05\nrostopic: /imu0\n"
                    "update_rate: 200.0\nupdate_rate: 100.0\n")
    with pytest.raises(liespline.FormatError, match="duplicate key 'update_rate'") as e:
        liespline.read_imu_noise(path)
    assert e.value.line == 7
    path.write_text(path.read_text().replace("update_rate: 100.0\n", ""))
    noise = liespline.read_imu_noise(path)
    assert noise["rate_hz"] == 200.0 and noise["gyroscope_random_walk"] == 2.66e-05 and noise["T_BS"] is None


@pytest.mark.parametrize("reader", ["read_tum_trajectory", "read_euroc_ground_truth", "read_euroc_poses",
                                    "read_csv_poses", "read_euroc_imu", "read_csv_imu", "read_imu_noise", "load"])
def test_binary_input_raises_format_error_not_unicode_error(tmp_path, reader):
    path = tmp_path / "garbage.bin"
    path.write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\xff\xfe\xc3\x28 tail")
    with pytest.raises(liespline.FormatError) as e:
        getattr(liespline, reader)(path)
    assert str(e.value).isascii() and "\x00" not in str(e.value)


def test_directory_as_input_says_so(tmp_path):
    with pytest.raises(liespline.FileError, match="is a directory"):
        liespline.read_tum_trajectory(tmp_path)


def test_time_grid_is_exact_at_epoch_nanoseconds():
    begin, end = 1_403_715_273_262_142_976, 1_403_715_283_262_142_977
    assert int(np.linspace(begin, end, 101)[-1]) != end  # what the helper is for
    grid = liespline.time_grid_ns(begin, end, count=101)
    assert grid.dtype == np.int64 and len(grid) == 101
    assert grid[0] == begin and grid[-1] == end and (np.diff(grid) > 0).all()
    assert set(np.diff(grid).tolist()) <= {(end - begin) // 100, (end - begin) // 100 + 1}
    stepped = liespline.time_grid_ns(begin, end, period_ns=3_000_000_000)
    assert stepped.tolist() == [begin + k * 3_000_000_000 for k in range(4)]
    # The whole int64 range works (128-bit arithmetic inside).
    full = liespline.time_grid_ns(-2**63, 2**63 - 1, count=3)
    assert full.tolist() == [-2**63, -1, 2**63 - 1]
    with pytest.raises(liespline.InvalidArgumentError, match="exactly one of count and period_ns"):
        liespline.time_grid_ns(0, 10)
    with pytest.raises(liespline.InvalidArgumentError, match="so that the times are distinct"):
        liespline.time_grid_ns(0, 10, count=12)
