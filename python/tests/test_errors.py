"""Every error path of the module: the exception class (and its built-in base), and the message,
which is the C++ library's (compared with the command-line tool's output where it reports the same
error)."""

import math
import os
import re
import subprocess

import numpy as np
import pytest

import liespline
import lie_reference as ref

QUAT = ref.random_quaternions(np.random.default_rng(0), 6)
POSES = np.hstack([QUAT, np.arange(18.0).reshape(6, 3)])


def so3(**kwargs):
    args = dict(order=4, t0_ns=0, dt_ns=100)
    args.update(kwargs)
    return liespline.SO3Spline(args.pop("points", QUAT), **args)


# ----- the hierarchy -----

def test_exception_hierarchy():
    assert issubclass(liespline.Error, Exception)
    for cls in [liespline.InvalidArgumentError, liespline.OutOfRangeError, liespline.FormatError]:
        assert issubclass(cls, liespline.Error) and issubclass(cls, ValueError)
    assert issubclass(liespline.InvalidControlPointError, liespline.InvalidArgumentError)
    assert issubclass(liespline.FileError, liespline.Error) and issubclass(liespline.FileError, OSError)
    assert liespline.OutOfRangeError.__module__ == "liespline"


# ----- construction -----

@pytest.mark.parametrize("cls, points, message", [
    (liespline.SO3Spline, np.zeros((6, 3)), r"control_points must have shape \(N, 4\) \(one \[qx, qy, qz, qw\] per row\), got \(6, 3\)"),
    (liespline.SO3Spline, np.zeros(4), r"got \(4,\)"),
    (liespline.SE3Spline, np.zeros((6, 4)), r"\(N, 7\) \(one \[qx, qy, qz, qw, tx, ty, tz\] per row\), got \(6, 4\)"),
    (liespline.SplitSpline, np.zeros((2, 6, 7)), r"got \(2, 6, 7\)"),
    (liespline.RnSpline, np.zeros(6), r"control_points must have shape \(N, n\) \(one \[x1, ..., xn\] per row\), got \(6,\)"),
])
def test_wrong_control_point_shapes(cls, points, message):
    with pytest.raises(liespline.InvalidArgumentError, match=message):
        cls(points, order=4, t0_ns=0, dt_ns=1)


def test_control_points_must_be_real_numbers():
    with pytest.raises(TypeError, match="control_points must be an array of real numbers, got dtype complex128"):
        so3(points=QUAT.astype(complex))
    with pytest.raises(TypeError, match="got dtype bool"):
        so3(points=np.ones((6, 4), dtype=bool))
    with pytest.raises(TypeError, match="dtype <U1"):
        so3(points=[["a", "b", "c", "d"]] * 6)


def test_non_unit_quaternion_names_the_control_point():
    bad = QUAT.copy()
    bad[2] *= 2
    with pytest.raises(liespline.InvalidControlPointError) as e:
        so3(points=bad)
    q = ", ".join(f"{x:.17g}" for x in bad[2])  # the C++ message prints 17 significant digits
    assert re.fullmatch(re.escape(f"control point 2: quaternion [qx,qy,qz,qw] = [{q}] has norm ") +
                        r"(2|1\.99999999999999\d*|2\.00000000000000\d*)" +
                        re.escape("; a rotation needs a finite quaternion with norm in [1 - 1e-06, 1 + 1e-06]"),
                        str(e.value)), str(e.value)
    assert isinstance(e.value, ValueError)


def test_quaternions_within_the_tolerance_are_normalised():
    near = QUAT * (1 + 5e-7)
    np.testing.assert_allclose(np.linalg.norm(so3(points=near).control_points, axis=1), 1.0, atol=1e-15)


def test_non_finite_control_points():
    bad = POSES.copy()
    bad[4, 5] = np.nan
    with pytest.raises(liespline.InvalidControlPointError,
                       match=r"^position of control point 4 is \[ *12 +nan +14\]; every coordinate must be finite$"):
        liespline.SplitSpline(bad, order=4, t0_ns=0, dt_ns=1)
    with pytest.raises(liespline.InvalidControlPointError, match=r"^control point 4: translation .*nan.* is not finite"):
        liespline.SE3Spline(bad, order=4, t0_ns=0, dt_ns=1)
    # Named as an element of R^1 although the module computes R^1 splines as zero-padded R^3 ones.
    with pytest.raises(liespline.InvalidControlPointError,
                       match=r"^control point 1: vector \[inf\] is not finite; an element of R\^1 needs finite coordinates$"):
        liespline.RnSpline([[0.0], [math.inf], [1.0]], order=2, t0_ns=0, dt_ns=1)
    nan_quat = QUAT.copy()
    nan_quat[0, 0] = np.nan
    with pytest.raises(liespline.InvalidControlPointError, match="control point 0: quaternion"):
        so3(points=nan_quat)


def test_too_few_control_points_and_bad_knot_spacing():
    with pytest.raises(liespline.InvalidArgumentError,
                       match="^a spline of order 7 needs at least 7 control points, got 6$"):
        so3(order=7)
    for dt in [0, -5]:
        with pytest.raises(liespline.InvalidArgumentError,
                           match=f"^knot spacing dt = {dt} ns is invalid; it must be > 0$"):
            so3(dt_ns=dt)


@pytest.mark.parametrize("order", [0, 1, 9, 10])
def test_unsupported_orders(order):
    with pytest.raises(liespline.InvalidArgumentError,
                       match=rf"^order {order} is not supported by the Python module; orders are \[2, 8\]$"):
        liespline.RnSpline(np.zeros((12, 2)), order=order, t0_ns=0, dt_ns=1)


@pytest.mark.parametrize("dim", [0, 7])
def test_unsupported_rn_dims(dim):
    with pytest.raises(liespline.InvalidArgumentError,
                       match=rf"^Rn dim {dim} is not supported by the Python module; dims are \[1, 6\]$"):
        liespline.RnSpline(np.zeros((6, dim)), order=4, t0_ns=0, dt_ns=1)


def test_time_arguments():
    with pytest.raises(liespline.InvalidArgumentError, match=r"give t0_ns \(int nanoseconds\) or t0_s \(float seconds\), not both"):
        so3(t0_s=0.0)
    with pytest.raises(liespline.InvalidArgumentError, match=r"^missing: give dt_ns .* or dt_s"):
        liespline.SO3Spline(QUAT, order=4, t0_ns=0)
    with pytest.raises(TypeError, match="t0_ns must be an int"):
        so3(t0_ns=1.5)
    with pytest.raises(TypeError, match="dt_ns must be an int"):
        so3(dt_ns=True)
    with pytest.raises(TypeError):
        liespline.SO3Spline(QUAT, 4, 0, 100)  # times are keyword-only
    with pytest.raises(liespline.InvalidArgumentError, match=r"^t0_ns = 9223372036854775808 ns is outside the int64 range$"):
        so3(t0_ns=2**63)
    with pytest.raises(liespline.InvalidArgumentError, match="cannot be represented as int64 nanoseconds"):
        liespline.SO3Spline(QUAT, order=4, t0_s=math.nan, dt_s=0.1)
    with pytest.raises(liespline.InvalidArgumentError, match=r"^the interval end t0 \+ 3·dt overflows int64 ns$"):
        so3(t0_ns=2**63 - 250)
    assert so3(t0_ns=np.int64(5), dt_ns=np.uint8(3)).interval == (5, 14)


# ----- evaluation -----

def test_times_outside_the_interval():
    s = so3()
    t = np.array([0, 150, 301, 400])
    with pytest.raises(liespline.OutOfRangeError) as e:
        s.evaluate(t)
    assert str(e.value) == "time 301 ns is outside the valid interval [0, 300] ns"
    assert (e.value.t_ns, e.value.t_min_ns, e.value.t_max_ns, e.value.index) == (301, 0, 300, 2)
    with pytest.raises(ValueError, match=r"^time -1 ns is outside the valid interval \[0, 300\] ns$"):
        s.evaluate(-1)
    with pytest.raises(liespline.OutOfRangeError, match=r"time 400000000 ns"):
        s.evaluate_seconds([0.0, 0.4])


def test_time_arrays_must_be_integer_nanoseconds():
    s = so3()
    with pytest.raises(TypeError, match=r"t_ns must hold integer nanoseconds \(int64\), got dtype float64; "
                                        r"for float seconds use the \*_seconds method"):
        s.evaluate(np.array([1.0, 2.0]))
    with pytest.raises(TypeError, match="got dtype bool"):
        s.evaluate(True)
    with pytest.raises(liespline.InvalidArgumentError, match=r"t_ns must be a 1-D array .*got shape \(2, 2\)"):
        s.evaluate(np.zeros((2, 2), dtype=np.int64))
    with pytest.raises(liespline.InvalidArgumentError, match=r"^t_ns\[1\] = 18446744073709551615 ns is outside the int64 range$"):
        s.evaluate(np.array([0, 2**64 - 1], dtype=np.uint64))
    with pytest.raises(liespline.InvalidArgumentError, match=r"^t_s\[1\]: time nan s cannot be represented"):
        s.evaluate_seconds([0.0, math.nan])
    with pytest.raises(TypeError, match="t_s must hold real seconds"):
        s.evaluate_seconds(np.array(["0.1"]))


def test_unknown_or_misplaced_names():
    s = so3()
    with pytest.raises(liespline.InvalidArgumentError,
                       match=r"^unknown quantity 'translation' for a SO3 spline; valid: quaternion, rotation_matrix, "
                             r"angular_velocity, world_angular_velocity, angular_acceleration, angular_jerk$"):
        s.evaluate(0, quantities=["translation"])
    with pytest.raises(liespline.InvalidArgumentError, match=r"^unknown Jacobian 'quaternion' for a SO3 spline; valid: rotation, "):
        s.evaluate(0, jacobians="quaternion")
    r = liespline.RnSpline(np.zeros((4, 2)), order=2, t0_ns=0, dt_ns=1)
    with pytest.raises(liespline.InvalidArgumentError, match="unknown quantity 'quaternion' for a Rn spline"):
        r.evaluate(0, quantities="quaternion")
    se3 = liespline.SE3Spline(POSES, order=4, t0_ns=0, dt_ns=1)
    with pytest.raises(liespline.InvalidArgumentError, match="unknown Jacobian 'linear_jerk' for a SE3 spline"):
        se3.evaluate(0, jacobians=["linear_jerk"])
    with pytest.raises(TypeError, match="quantities must be a str or an iterable of str"):
        s.evaluate(0, quantities=[1])
    with pytest.raises(TypeError):
        s.evaluate(0, quantities=5)


def test_derivatives_gravity_and_threads():
    s = so3()
    for n in [-1, 4]:
        with pytest.raises(liespline.InvalidArgumentError, match=rf"^derivatives = {n} is invalid; it must be in \[0, 3\]$"):
            s.evaluate(0, derivatives=n)
    with pytest.raises(TypeError, match="derivatives must be an int"):
        s.evaluate(0, derivatives="2")
    split = liespline.SplitSpline(POSES, order=4, t0_ns=0, dt_ns=1)
    with pytest.raises(liespline.InvalidArgumentError, match=r"specific_force needs the world gravity vector: gravity=\(gx, gy, gz\)"):
        split.evaluate(0, quantities="specific_force")
    with pytest.raises(liespline.InvalidArgumentError, match="specific_force needs the world gravity vector"):
        split.evaluate(0, jacobians="specific_force")
    with pytest.raises(liespline.InvalidArgumentError, match=r"^gravity must have shape \(3,\), got \(2,\)$"):
        split.evaluate(0, quantities="specific_force", gravity=[0, 9.81])
    with pytest.raises(liespline.InvalidArgumentError, match="gravity = .* must be finite"):
        split.evaluate(0, quantities="specific_force", gravity=[0, 0, math.nan])
    with pytest.raises(liespline.InvalidArgumentError, match=r"^threads = 0 is invalid; it must be >= 1 \(or None\)$"):
        s.evaluate(0, threads=0)


# ----- files -----

def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_file_errors(tmp_path):
    missing = tmp_path / "missing.json"
    with pytest.raises(liespline.FileError, match=r"^cannot open spline file '.*missing.json': No such file or directory$") as e:
        liespline.load(missing)
    assert isinstance(e.value, OSError)
    with pytest.raises(liespline.FileError, match="cannot create"):
        so3().save(tmp_path / "no" / "such" / "dir.json")
    assert not any(tmp_path.iterdir())


def test_format_errors(tmp_path):
    so3_file = tmp_path / "so3.json"
    so3(points=ref.random_quaternions(np.random.default_rng(1), 10)).save(so3_file)
    with pytest.raises(liespline.FormatError, match=r"so3.json: holds a SO3 spline; SE3Spline needs SE3 \(liespline.load reads any group\)$"):
        liespline.SE3Spline.load(so3_file)
    text = so3_file.read_text()
    with pytest.raises(liespline.FormatError, match="^<string>: ") as e:
        liespline.from_json(text.replace('"order": 4', '"order": 9'))
    assert str(e.value) == "<string>: order 9 is not supported by the Python module; orders are [2, 8]"
    assert e.value.line is None
    with pytest.raises(liespline.FormatError, match="^mine: "):
        liespline.SO3Spline.from_json("{", source="mine")


CLI = os.environ.get("LIESPLINE_CLI")


@pytest.mark.skipif(not CLI, reason="LIESPLINE_CLI (the liespline tool, set by CTest) is not set")
@pytest.mark.parametrize("edit", [
    lambda t: t.replace('"dt_ns": 100', '"dt_ns": -3'),
    lambda t: t.replace('"group": "SO3"', '"group": "SO4"'),
    lambda t: t.replace("[", "[2.0, ", 2).replace("[2.0, ", "[", 1),  # a 5-value quaternion
    lambda t: re.sub(r"\[([-0-9.e]+),", "[0.5,", t, count=1),  # a non-unit quaternion
    lambda t: t.replace('"format"', '"extra": 1, "format"'),
    lambda t: t[:-5],
])
def test_file_messages_equal_the_command_line_tool(tmp_path, edit):
    good = tmp_path / "good.json"
    so3().save(good)
    bad = write(tmp_path, "bad.json", edit(good.read_text()))
    with pytest.raises(liespline.FormatError) as e:
        liespline.load(bad)
    result = subprocess.run([CLI, "eval", str(bad), "--rate", "10"], capture_output=True, text=True)
    assert result.returncode == 1
    assert result.stderr == f"liespline: error: {e.value}\n"


@pytest.mark.skipif(not CLI, reason="LIESPLINE_CLI (the liespline tool, set by CTest) is not set")
def test_out_of_range_message_equals_the_command_line_tool(tmp_path):
    path = tmp_path / "s.json"
    so3().save(path)
    times = write(tmp_path, "times.txt", "0\n301\n")
    with pytest.raises(liespline.OutOfRangeError) as e:
        liespline.load(path).evaluate([0, 301])
    result = subprocess.run([CLI, "eval", str(path), "--times", str(times)], capture_output=True, text=True)
    assert result.returncode == 1
    assert str(e.value) in result.stderr
