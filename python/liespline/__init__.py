"""liespline: uniform cumulative B-splines on Lie groups, from Python.

Spline classes, one per group (the order is a constructor argument, 2..8):

* ``SO3Spline``   rotations, control points (N, 4) quaternions [qx, qy, qz, qw]
* ``SE3Spline``   joint SE(3) poses, control points (N, 7) [qx, qy, qz, qw, tx, ty, tz]
* ``SplitSpline`` the split R^3 x SO(3) pose model, control points (N, 7) as for SE3Spline
* ``RnSpline``    points in R^n, n = 1..6, control points (N, n)

Times are int64 nanoseconds (``t0_ns``, ``dt_ns``, ``evaluate(t_ns)``); float seconds are accepted
through ``t0_s``/``dt_s`` and ``evaluate_seconds`` and rounded to the nearest nanosecond.
``evaluate`` runs in C++ over a whole numpy array of times and returns a dict of arrays, with
analytic Jacobians on request. ``load``/``save`` read and write the liespline-spline/1 JSON
format shared with the C++ library and the ``liespline`` command-line tool. ``fit_trajectory``
fits a spline to pose and IMU measurements (dicts of arrays, as the ``read_*`` functions return
them for TUM and EuRoC files) and returns it with a ``FitReport``; its choices are strings, the
names in ``FIT_CHOICES`` (the same as the ``liespline`` tool's).

Conventions are the library's: quaternions x, y, z, w; right perturbations X * Exp(delta); angular
quantities in the body frame; SE(3) tangents ordered (translation, rotation); derivatives per second.
"""

from ._core import (
    ROUNDED_QUATERNION_TOLERANCE,
    Error,
    FileError,
    FormatError,
    InvalidArgumentError,
    InvalidControlPointError,
    OutOfRangeError,
    RnSpline,
    SE3Spline,
    SO3Spline,
    Spline,
    SplitSpline,
    __version__,
    from_json,
    load,
    read_csv_imu,
    read_csv_poses,
    read_euroc_ground_truth,
    read_euroc_imu,
    read_euroc_poses,
    read_imu_noise,
    read_tum_trajectory,
    time_grid_ns,
)

try:  # built when the C++ Ceres layer (liespline::fit) is
    from ._core import (FIT_CHOICES, FitReport, FitWarning, KnotSpacingTrial, MeasurementGap, SensorResidualRms,
                        SmoothnessPrior, SolveTimes,
                        fit_trajectory)
except ImportError:  # pragma: no cover - depends on the build
    pass

__all__ = [
    "ROUNDED_QUATERNION_TOLERANCE",
    "Error",
    "FileError",
    "FormatError",
    "InvalidArgumentError",
    "InvalidControlPointError",
    "OutOfRangeError",
    "RnSpline",
    "SE3Spline",
    "SO3Spline",
    "Spline",
    "SplitSpline",
    "__version__",
    "from_json",
    "load",
    "read_csv_imu",
    "read_csv_poses",
    "read_euroc_ground_truth",
    "read_euroc_imu",
    "read_euroc_poses",
    "read_imu_noise",
    "read_tum_trajectory",
    "time_grid_ns",
]
if "fit_trajectory" in globals():
    __all__ += ["FIT_CHOICES", "FitReport", "FitWarning", "KnotSpacingTrial", "MeasurementGap", "SensorResidualRms",
                "SmoothnessPrior", "SolveTimes",
                "fit_trajectory"]
