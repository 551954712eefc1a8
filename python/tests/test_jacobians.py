"""Analytic control-point Jacobians against central finite differences computed here: every
control point is perturbed on the right, X_m * Exp(+-eps e_c) (split: p_m +- eps e_c for the
translation columns), the spline is rebuilt and evaluated, and the output difference is taken
through the right error Log(X^-1 X') for group values. Blocks of control points outside a time's
segment must be zero, which checks first_index as well."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import liespline
import lie_reference as ref

T0_NS = 1_600_000_000_000_000_000
DT_NS = 50_000_000
EPS = 1e-6
GRAVITY = np.array([0.2, -0.1, -9.81])
CLASSES = {"SO3": liespline.SO3Spline, "SE3": liespline.SE3Spline, "R3xSO3": liespline.SplitSpline,
           "Rn": liespline.RnSpline}


def output_error(group, name, base, other):
    """The output difference the Jacobian linearises, per sample: right errors for group values."""
    if name == "rotation":
        return (Rotation.from_quat(base["quaternion"]).inv() * Rotation.from_quat(other["quaternion"])).as_rotvec()
    if name == "translation":
        return other["translation"] - base["translation"]
    if name == "value" and group == "SE3":
        return np.array([ref.se3_log(ref.se3_inverse(ref.pose_matrix(np.r_[a, b])) @ ref.pose_matrix(np.r_[c, d]))
                         for a, b, c, d in zip(base["quaternion"], base["translation"],
                                               other["quaternion"], other["translation"])])
    if name == "value" and group == "R3xSO3":
        return np.hstack([output_error(group, "translation", base, other),
                          output_error(group, "rotation", base, other)])
    return other[name] - base[name]


def quantities_for(group, name):
    if name in ("rotation", "value") and group != "Rn":
        return ["quaternion", "translation"] if group != "SO3" else ["quaternion"]
    return [name]


def finite_difference_jacobians(group, P, order, t, name):
    """(M, N, rows, dof): d output(t_m) / d delta of every control point n."""
    cls = CLASSES[group]

    def evaluate(points):
        return cls(points, order=order, t0_ns=T0_NS, dt_ns=DT_NS).evaluate(
            t, quantities=quantities_for(group, name), gravity=GRAVITY)

    base = evaluate(P)
    dof = {"SO3": 3, "SE3": 6, "R3xSO3": 6}.get(group, P.shape[1])
    columns = []
    for n in range(len(P)):
        per_axis = []
        for c in range(dof):
            delta = np.zeros(dof)
            delta[c] = EPS
            plus, minus = P.copy(), P.copy()
            plus[n] = ref.perturb(group, P[n], delta)
            minus[n] = ref.perturb(group, P[n], -delta)
            e_plus = output_error(group, name, base, evaluate(plus))
            e_minus = output_error(group, name, base, evaluate(minus))
            per_axis.append((e_plus - e_minus) / (2 * EPS))
        columns.append(np.stack(per_axis, axis=-1))  # (M, rows, dof)
    return np.stack(columns, axis=1)


def check_against_finite_differences(group, order, dim=3, seed=0):
    rng = np.random.default_rng(seed + order)
    P = ref.random_control_points(rng, group, order + 4, dim)
    s = CLASSES[group](P, order=order, t0_ns=T0_NS, dt_ns=DT_NS)
    t = np.concatenate([[s.t_min_ns, s.t_max_ns, s.t0_ns + DT_NS], rng.integers(s.t_min_ns, s.t_max_ns, size=5)])
    names = type(s).JACOBIANS
    out = s.evaluate(t, jacobians=names, gravity=GRAVITY)
    first = out["first_index"]
    np.testing.assert_array_equal(first, ref.segment_index(t, T0_NS, DT_NS, len(P), order))
    assert first.dtype == np.int64
    for name in names:
        J = out["jacobians"][name]
        fd = finite_difference_jacobians(group, P, order, t, name)
        assert J.shape == (len(t), order) + fd.shape[2:], name
        assert J.dtype == np.float64 and J.flags.c_contiguous
        scale = max(1.0, np.abs(fd).max())
        for m in range(len(t)):
            window = slice(first[m], first[m] + order)
            np.testing.assert_allclose(J[m], fd[m, window], rtol=0, atol=1e-6 * scale,
                                       err_msg=f"{group} k={order} {name} t[{m}]")
            outside = np.delete(fd[m], np.arange(first[m], first[m] + order), axis=0)
            assert np.abs(outside).max(initial=0) < 1e-7 * scale, f"{name}: control points outside the segment"
    return s, t, out


@pytest.mark.parametrize("order", range(2, 9))
def test_so3_jacobians(order):
    check_against_finite_differences("SO3", order)


@pytest.mark.parametrize("order", [2, 4, 5, 8])
def test_se3_jacobians(order):
    check_against_finite_differences("SE3", order)


@pytest.mark.parametrize("order", [2, 4, 5, 8])
def test_split_jacobians(order):
    s, t, out = check_against_finite_differences("R3xSO3", order)
    J = out["jacobians"]
    # Columns (translation, rotation): the cross terms vanish exactly.
    for name in ["rotation", "angular_velocity", "angular_acceleration", "angular_jerk"]:
        np.testing.assert_array_equal(J[name][..., :3], 0.0)
    for name in ["translation", "linear_velocity", "linear_acceleration", "linear_jerk"]:
        np.testing.assert_array_equal(J[name][..., 3:], 0.0)


@pytest.mark.parametrize("order", range(2, 9))
@pytest.mark.parametrize("dim", [1, 4])
def test_rn_jacobians_are_the_basis_functions(order, dim):
    s, t, out = check_against_finite_differences("Rn", order, dim=dim)
    N = s.num_control_points
    for n, name in enumerate(["value", "velocity", "acceleration", "jerk"]):
        B = ref.basis_values((t - T0_NS) * 1e-9, 0.0, DT_NS * 1e-9, N, order, derivative=n)
        for m, first in enumerate(out["first_index"]):
            expected = B[m, first:first + order, None, None] * np.eye(dim)
            np.testing.assert_allclose(out["jacobians"][name][m], expected, atol=1e-9 * (1e9 / DT_NS) ** n)


@pytest.mark.parametrize("group", ["SO3", "SE3", "R3xSO3", "Rn"])
def test_values_computed_with_jacobians_equal_plain_evaluation(group):
    rng = np.random.default_rng(9)
    P = ref.random_control_points(rng, group, 10, 2)
    s = CLASSES[group](P, order=5, t0_ns=T0_NS, dt_ns=DT_NS)
    t = rng.integers(s.t_min_ns, s.t_max_ns, size=50)
    names = type(s).QUANTITIES
    plain = s.evaluate(t, quantities=names, gravity=GRAVITY)
    with_jacobians = s.evaluate(t, quantities=names, gravity=GRAVITY, jacobians=type(s).JACOBIANS[0])
    assert set(with_jacobians) == set(plain) | {"first_index", "jacobians"}
    assert list(with_jacobians["jacobians"]) == [type(s).JACOBIANS[0]]
    for name in names:
        np.testing.assert_allclose(with_jacobians[name], plain[name], rtol=1e-12, atol=1e-12, err_msg=name)
