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
