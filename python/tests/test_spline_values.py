"""Values and time derivatives of every spline class against independent references: scipy's
BSpline for R^n (and the split model's position), the cumulative formula in Python for SO(3) and
SE(3) (lie_reference.py), central finite differences of those references for the derivatives;
shapes, dtypes, the scalar form, seconds, threads."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import liespline
import lie_reference as ref

ORDERS = range(2, 9)
T0_NS = 1_700_000_000_123_456_789  # a Unix-epoch time: int64 ns must be kept exactly
DT_NS = 100_000_000


def make(group, order, n=None, seed=0, dim=3):
    rng = np.random.default_rng(seed + 100 * order)
    n = n or order + 5
    P = ref.random_control_points(rng, group, n, dim)
    cls = {"SO3": liespline.SO3Spline, "SE3": liespline.SE3Spline, "R3xSO3": liespline.SplitSpline,
           "Rn": liespline.RnSpline}[group]
    return cls(P, order=order, t0_ns=T0_NS, dt_ns=DT_NS), P


def sample_times(spline, count=40, seed=1):
    """Random times plus both interval ends and a knot."""
    rng = np.random.default_rng(seed)
    t = rng.integers(spline.t_min_ns, spline.t_max_ns, size=count, endpoint=True)
    return np.concatenate([[spline.t_min_ns, spline.t_max_ns, spline.t0_ns + 2 * spline.dt_ns], t]).astype(np.int64)


def rotation_error(q_a, q_b):
    """Angle between rotations given as quaternions (sign-independent)."""
    return (Rotation.from_quat(q_a).inv() * Rotation.from_quat(q_b)).magnitude()


def central_difference(f, t_ns, h_ns):
    """(f(t + h) - f(t - h)) / 2h per second, times kept inside the interval by the caller."""
    return (f(t_ns + h_ns) - f(t_ns - h_ns)) / (2 * h_ns * 1e-9)


# ----- properties -----

def test_properties_reflect_the_constructor():
    s, P = make("SE3", 5, n=12)
    assert (s.group, s.order, s.t0_ns, s.dt_ns, s.num_control_points) == ("SE3", 5, T0_NS, DT_NS, 12)
    assert s.interval == (T0_NS, T0_NS + (12 - 5 + 1) * DT_NS)
    assert (s.t_min_ns, s.t_max_ns) == s.interval
    assert s.control_points.dtype == np.float64 and s.control_points.shape == (12, 7)
    np.testing.assert_array_equal(s.control_points, P)  # unit quaternions are kept bit for bit
    assert isinstance(s, liespline.Spline)
    r, _ = make("Rn", 3, dim=5)
    assert (r.group, r.dim, r.control_points.shape[1]) == ("Rn", 5, 5)
    assert "SE3Spline(order=5" in repr(s) and "dim=5" in repr(r)


def test_times_in_seconds_are_rounded_to_the_nearest_nanosecond():
    P = ref.random_control_points(np.random.default_rng(3), "SO3", 6)
    s = liespline.SO3Spline(P, order=4, t0_s=12.3456789014, dt_s=0.05)
    assert (s.t0_ns, s.dt_ns) == (12_345_678_901, 50_000_000)
    t_s = np.array([12.4, 12.41, 12.4500000004])
    np.testing.assert_array_equal(s.evaluate_seconds(t_s)["quaternion"],
                                  s.evaluate(np.array([12_400_000_000, 12_410_000_000, 12_450_000_000]))["quaternion"])


# ----- R^n against scipy.interpolate.BSpline -----

@pytest.mark.parametrize("order", ORDERS)
@pytest.mark.parametrize("dim", [1, 3, 6])
def test_rn_matches_scipy_bspline(order, dim):
    s, P = make("Rn", order, dim=dim)
    t = sample_times(s)
    out = s.evaluate(t, derivatives=3)
    bs = ref.rn_spline(P, T0_NS, DT_NS, order)
    # At t_max scipy's base interval is closed on the right as well.
    x = (t - T0_NS) * 1e-9
    for n, name in enumerate(["value", "velocity", "acceleration", "jerk"]):
        expected = ref.bspline_derivative(bs, n, x)
        scale = (1e9 / DT_NS) ** n
        np.testing.assert_allclose(out[name], expected, rtol=0, atol=1e-10 * scale, err_msg=name)


# ----- SO(3): quaternion convention and the cumulative formula -----

@pytest.mark.parametrize("order", ORDERS)
def test_so3_value_matches_the_cumulative_formula(order):
    s, P = make("SO3", order)
    t = sample_times(s)
    out = s.evaluate(t, quantities=["quaternion", "rotation_matrix"])
    expected = ref.so3_spline_value(P, T0_NS, DT_NS, order, t)
    assert np.max(rotation_error(out["quaternion"], expected.as_quat())) < 1e-12
    # Quaternions are [qx, qy, qz, qw] (scipy's scalar-last order) and match the matrices.
    np.testing.assert_allclose(Rotation.from_quat(out["quaternion"]).as_matrix(), out["rotation_matrix"], atol=1e-14)
    np.testing.assert_allclose(out["rotation_matrix"], expected.as_matrix(), atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(out["quaternion"], axis=1), 1.0, atol=1e-15)


def test_so3_spline_through_identical_control_points_is_constant():
    q = Rotation.from_rotvec([0.3, -0.2, 0.1]).as_quat()
    s = liespline.SO3Spline(np.tile(q, (6, 1)), order=4, t0_ns=0, dt_ns=10)
    out = s.evaluate(np.arange(0, 31), derivatives=3)
    assert np.max(rotation_error(out["quaternion"], np.tile(q, (31, 1)))) < 1e-15
    for name in ["angular_velocity", "angular_acceleration", "angular_jerk"]:
        np.testing.assert_array_equal(out[name], 0.0)


@pytest.mark.parametrize("order", [2, 4, 5, 8])
def test_so3_derivatives_match_finite_differences(order):
    s, P = make("SO3", order)
    h = 20_000  # 20 µs
    t = sample_times(s, count=15)
    t = np.clip(t, s.t_min_ns + 2 * h, s.t_max_ns - 2 * h)
    t = t[(t - s.t0_ns) % s.dt_ns > 2 * h]  # one segment on each side: the derivatives are smooth there
    t = t[(t - s.t0_ns) % s.dt_ns < s.dt_ns - 2 * h]
    out = s.evaluate(t, derivatives=3, quantities=["world_angular_velocity", "rotation_matrix"])

    def body_increment(sign):
        R = ref.so3_spline_value(P, T0_NS, DT_NS, order, t)
        R_h = ref.so3_spline_value(P, T0_NS, DT_NS, order, t + sign * h)
        return (R.inv() * R_h).as_rotvec()

    w_fd = (body_increment(+1) - body_increment(-1)) / (2 * h * 1e-9)  # X^-1 X(t+h) = Exp(w h + O(h^2))
    np.testing.assert_allclose(out["angular_velocity"], w_fd, rtol=0, atol=1e-6 * max(1, np.abs(w_fd).max()))
    np.testing.assert_allclose(out["world_angular_velocity"],
                               np.einsum("mij,mj->mi", out["rotation_matrix"], out["angular_velocity"]), atol=1e-13)
    if order >= 3:
        dw = central_difference(lambda x: s.evaluate(x, derivatives=1)["angular_velocity"], t, h)
        np.testing.assert_allclose(out["angular_acceleration"], dw, rtol=0, atol=1e-6 * max(1, np.abs(dw).max()))
    if order >= 4:
        ddw = central_difference(lambda x: s.evaluate(x, derivatives=2)["angular_acceleration"], t, h)
        np.testing.assert_allclose(out["angular_jerk"], ddw, rtol=0, atol=1e-6 * max(1, np.abs(ddw).max()))


# ----- SE(3) -----

@pytest.mark.parametrize("order", ORDERS)
def test_se3_value_matches_the_cumulative_formula(order):
    s, P = make("SE3", order)
    t = sample_times(s)
    out = s.evaluate(t, quantities=["quaternion", "translation", "rotation_matrix"])
    T = ref.se3_spline_value(P, T0_NS, DT_NS, order, t)
    np.testing.assert_allclose(out["rotation_matrix"], T[:, :3, :3], atol=1e-12)
    np.testing.assert_allclose(out["translation"], T[:, :3, 3], atol=1e-11)
    assert np.max(rotation_error(out["quaternion"], Rotation.from_matrix(T[:, :3, :3]).as_quat())) < 1e-12


@pytest.mark.parametrize("order", [2, 4, 6])
def test_se3_twist_and_pose_kinematics_match_finite_differences(order):
    s, P = make("SE3", order)
    h = 20_000
    t = sample_times(s, count=10)
    t = t[((t - s.t0_ns) % s.dt_ns > 2 * h) & ((t - s.t0_ns) % s.dt_ns < s.dt_ns - 2 * h)]
    g = np.array([0.0, 0.0, -9.81])
    out = s.evaluate(t, derivatives=3, gravity=g,
                     quantities=["body_twist", "body_twist_derivative", "world_angular_velocity",
                                 "body_linear_velocity", "specific_force", "rotation_matrix"])
    T = ref.se3_spline_value(P, T0_NS, DT_NS, order, t)
    T_plus = ref.se3_spline_value(P, T0_NS, DT_NS, order, t + h)
    T_minus = ref.se3_spline_value(P, T0_NS, DT_NS, order, t - h)
    twist_fd = np.array([(ref.se3_log(ref.se3_inverse(a) @ b) - ref.se3_log(ref.se3_inverse(a) @ c)) / (2 * h * 1e-9)
                         for a, b, c in zip(T, T_plus, T_minus)])
    np.testing.assert_allclose(out["body_twist"], twist_fd, atol=1e-6 * max(1, np.abs(twist_fd).max()))
    np.testing.assert_allclose(out["angular_velocity"], out["body_twist"][:, 3:], atol=0)
    p_dot = (T_plus[:, :3, 3] - T_minus[:, :3, 3]) / (2 * h * 1e-9)
    np.testing.assert_allclose(out["linear_velocity"], p_dot, atol=1e-6 * max(1, np.abs(p_dot).max()))
    R = out["rotation_matrix"]
    np.testing.assert_allclose(out["body_linear_velocity"], np.einsum("mji,mj->mi", R, out["linear_velocity"]),
                               atol=1e-12)
    if order >= 3:
        p_ddot = central_difference(lambda x: s.evaluate(x, derivatives=1)["linear_velocity"], t, h)
        np.testing.assert_allclose(out["linear_acceleration"], p_ddot, atol=1e-6 * max(1, np.abs(p_ddot).max()))
        np.testing.assert_allclose(out["specific_force"],
                                   np.einsum("mji,mj->mi", R, out["linear_acceleration"] - g), atol=1e-11)
        xi_dot = central_difference(lambda x: s.evaluate(x, quantities="body_twist")["body_twist"], t, h)
        np.testing.assert_allclose(out["body_twist_derivative"], xi_dot, atol=1e-6 * max(1, np.abs(xi_dot).max()))
    if order >= 4:
        jerk = central_difference(lambda x: s.evaluate(x, derivatives=2)["linear_acceleration"], t, h)
        np.testing.assert_allclose(out["linear_jerk"], jerk, atol=1e-6 * max(1, np.abs(jerk).max()))


# ----- split R^3 x SO(3) -----

@pytest.mark.parametrize("order", ORDERS)
def test_split_is_an_so3_spline_and_an_r3_bspline(order):
    s, P = make("R3xSO3", order)
    t = sample_times(s)
    g = np.array([0.1, -0.2, -9.8])
    out = s.evaluate(t, derivatives=3, gravity=g, quantities=["rotation_matrix", "specific_force",
                                                            "body_linear_velocity", "world_angular_velocity"])
    so3 = liespline.SO3Spline(P[:, :4], order=order, t0_ns=T0_NS, dt_ns=DT_NS).evaluate(t, derivatives=3)
    for name in ["quaternion", "angular_velocity", "angular_acceleration", "angular_jerk"]:
        np.testing.assert_array_equal(out[name], so3[name], err_msg=name)
    bs = ref.rn_spline(P[:, 4:], T0_NS, DT_NS, order)
    x = (t - T0_NS) * 1e-9
    for n, name in enumerate(["translation", "linear_velocity", "linear_acceleration", "linear_jerk"]):
        expected = ref.bspline_derivative(bs, n, x)
        np.testing.assert_allclose(out[name], expected, atol=1e-10 * (1e9 / DT_NS) ** n, err_msg=name)
    R = out["rotation_matrix"]
    np.testing.assert_allclose(out["specific_force"], np.einsum("mji,mj->mi", R, out["linear_acceleration"] - g),
                               atol=1e-11)
    np.testing.assert_allclose(out["body_linear_velocity"], np.einsum("mji,mj->mi", R, out["linear_velocity"]),
                               atol=1e-12)
    np.testing.assert_allclose(out["world_angular_velocity"], np.einsum("mij,mj->mi", R, out["angular_velocity"]),
                               atol=1e-13)


# ----- the request: defaults, shapes, dtypes, the scalar form -----

EXPECTED_DEFAULTS = {
    "SO3": [["quaternion"], ["angular_velocity"], ["angular_acceleration"], ["angular_jerk"]],
    "SE3": [["quaternion", "translation"], ["angular_velocity", "linear_velocity"],
            ["angular_acceleration", "linear_acceleration"], ["angular_jerk", "linear_jerk"]],
    "R3xSO3": [["quaternion", "translation"], ["angular_velocity", "linear_velocity"],
               ["angular_acceleration", "linear_acceleration"], ["angular_jerk", "linear_jerk"]],
    "Rn": [["value"], ["velocity"], ["acceleration"], ["jerk"]],
}


@pytest.mark.parametrize("group", ["SO3", "SE3", "R3xSO3", "Rn"])
def test_derivatives_select_the_natural_series(group):
    s, _ = make(group, 4, dim=2)
    t = sample_times(s, count=5)
    assert list(s.evaluate(t)) == EXPECTED_DEFAULTS[group][0]
    for n in range(4):
        expected = sum(EXPECTED_DEFAULTS[group][: n + 1], [])
        assert sorted(s.evaluate(t, derivatives=n)) == sorted(expected)


SHAPES = {"quaternion": (4,), "rotation_matrix": (3, 3), "body_twist": (6,), "body_twist_derivative": (6,),
          "body_twist_second_derivative": (6,)}


@pytest.mark.parametrize("group", ["SO3", "SE3", "R3xSO3", "Rn"])
def test_every_quantity_has_its_shape_and_dtype(group):
    s, _ = make(group, 5, dim=4)
    t = sample_times(s, count=7)
    names = type(s).QUANTITIES
    out = s.evaluate(t, quantities=names, gravity=(0, 0, -9.81))
    assert list(out) == list(names)  # the order of the class's table
    for name in names:
        shape = SHAPES.get(name, (4,) if group == "Rn" else (3,))
        assert out[name].shape == (len(t),) + shape, name
        assert out[name].dtype == np.float64 and out[name].flags.c_contiguous, name
        assert np.all(np.isfinite(out[name])), name


@pytest.mark.parametrize("group", ["SO3", "SE3", "R3xSO3", "Rn"])
def test_a_single_time_gives_arrays_without_the_sample_axis(group):
    s, _ = make(group, 4, dim=2)
    t = s.t0_ns + 123_456_789
    one = s.evaluate(t, derivatives=2)
    many = s.evaluate(np.array([t, t]), derivatives=2)
    for name, value in one.items():
        np.testing.assert_array_equal(value, many[name][0])
        assert value.shape == many[name].shape[1:]
    assert s.evaluate([t, t + 1])[list(one)[0]].shape[0] == 2  # lists and numpy scalars work too
    assert list(s.evaluate(np.int32(0) + np.int64(t)))


def test_integer_dtypes_are_accepted_and_an_empty_array_gives_empty_results():
    s, _ = make("SO3", 4)
    t = np.array([s.t0_ns, s.t0_ns + 5])
    for dtype in [np.int64, np.uint64]:
        np.testing.assert_array_equal(s.evaluate(t.astype(dtype))["quaternion"], s.evaluate(t)["quaternion"])
    r = liespline.RnSpline(np.arange(12.0).reshape(6, 2), order=3, t0_ns=-5, dt_ns=7)
    np.testing.assert_array_equal(r.evaluate(np.array([-5, 0, 2], dtype=np.int8))["value"],
                                  r.evaluate(np.array([-5, 0, 2]))["value"])
    empty = s.evaluate(np.array([], dtype=np.int64), derivatives=1, jacobians=["rotation"])
    assert empty["quaternion"].shape == (0, 4) and empty["jacobians"]["rotation"].shape == (0, 4, 3, 3)


def test_threads_give_identical_results():
    s, _ = make("SE3", 5, n=400)
    t = np.random.default_rng(5).integers(s.t_min_ns, s.t_max_ns, size=25_000)
    kwargs = dict(derivatives=2, jacobians=["value", "linear_velocity"], gravity=(0, 0, -9.81))
    one = s.evaluate(t, threads=1, **kwargs)
    for threads in [None, 2, 3]:
        out = s.evaluate(t, threads=threads, **kwargs)
        for name in ["quaternion", "translation", "angular_acceleration", "first_index"]:
            np.testing.assert_array_equal(out[name], one[name])
        for name in ["value", "linear_velocity"]:
            np.testing.assert_array_equal(out["jacobians"][name], one["jacobians"][name])


def test_unsorted_and_repeated_times_are_evaluated_independently():
    s, _ = make("Rn", 4, dim=2)
    t = np.array([s.t_max_ns, s.t_min_ns, s.t_max_ns, s.t0_ns + 3 * s.dt_ns // 2])
    out = s.evaluate(t, derivatives=1)
    for m in range(len(t)):
        np.testing.assert_array_equal(out["velocity"][m], s.evaluate(t[m], derivatives=1)["velocity"])


def test_splines_are_immutable_and_pickle_exactly():
    import copy
    import pickle

    s, P = make("R3xSO3", 6)
    with pytest.raises(AttributeError):
        s.order = 5
    cp = s.control_points
    cp[0, 0] = 99.0  # a copy: the spline is unchanged
    np.testing.assert_array_equal(s.control_points, P)
    for clone in [pickle.loads(pickle.dumps(s)), copy.deepcopy(s)]:
        assert type(clone) is liespline.SplitSpline and clone.interval == s.interval
        np.testing.assert_array_equal(clone.control_points, s.control_points)
