"""Type hints of the extension module liespline._core (re-exported by the package liespline)."""

import os
from typing import Any, Callable, ClassVar, Iterable, Mapping, Optional, Self, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

PathLike = Union[str, "os.PathLike[str]"]
Names = Union[str, Iterable[str]]
TimesNs = Union[int, np.integer, npt.ArrayLike]
TimesS = Union[float, npt.ArrayLike]
FloatArray = npt.NDArray[np.float64]
Result = dict[str, Any]
"""evaluate()'s result: quantity name -> float64 array (M, ...); with jacobians= also
'first_index' -> int64 array (M,) and 'jacobians' -> {name: float64 array (M, K, rows, dof)}."""

class Error(Exception):
    """Base class of every liespline error."""

class InvalidArgumentError(Error, ValueError):
    """A wrong shape, NaN, dt <= 0, too few control points, an unknown name (C++ InvalidArgument)."""

class InvalidControlPointError(InvalidArgumentError):
    """A control point that is not a group element (C++ InvalidControlPoint); names its index."""

class OutOfRangeError(Error, ValueError):
    """A time outside [t_min_ns, t_max_ns] (C++ OutOfRange)."""
    t_ns: int
    t_min_ns: int
    t_max_ns: int
    index: Optional[int]
    """Position of the offending time in the array passed."""
    list: Optional[str]
    """'poses' or 'imu' for a measurement of fit_trajectory."""

class FormatError(Error, ValueError):
    """Malformed file content (C++ io::FormatError)."""
    source: Optional[str]
    line: Optional[int]
    column: Optional[int]

class FileError(Error, OSError):
    """A file that cannot be read or written (C++ io::FileError)."""

class Spline:
    """Base class of the spline classes (not constructible itself); splines are immutable."""
    def __init__(
        self,
        control_points: npt.ArrayLike,
        *,
        order: int,
        t0_ns: Optional[int] = None,
        dt_ns: Optional[int] = None,
        t0_s: Optional[float] = None,
        dt_s: Optional[float] = None,
    ) -> None:
        """Give t0 and dt either as int nanoseconds or as float seconds (rounded to the nearest ns)."""
    @classmethod
    def load(cls, path: PathLike) -> Self:
        """Reads a liespline-spline/1 file of this class's group."""
    @classmethod
    def from_json(cls, text: str, source: str = "<string>") -> Self: ...
    QUANTITIES: ClassVar[Tuple[str, ...]]
    """Names evaluate() accepts in quantities=, in the order results list them."""
    JACOBIANS: ClassVar[Tuple[str, ...]]
    """Names evaluate() accepts in jacobians=."""
    @property
    def group(self) -> str:
        """'SO3', 'SE3', 'R3xSO3' or 'Rn'."""
    @property
    def order(self) -> int: ...
    @property
    def t0_ns(self) -> int: ...
    @property
    def dt_ns(self) -> int: ...
    @property
    def t_min_ns(self) -> int: ...
    @property
    def t_max_ns(self) -> int: ...
    @property
    def interval(self) -> Tuple[int, int]:
        """(t_min_ns, t_max_ns), closed."""
    @property
    def num_control_points(self) -> int: ...
    @property
    def control_points(self) -> FloatArray:
        """A new (N, P) array of the control points' parameters."""
    def evaluate(
        self,
        t_ns: TimesNs,
        *,
        derivatives: Optional[int] = None,
        quantities: Optional[Names] = None,
        jacobians: Optional[Names] = None,
        gravity: Optional[npt.ArrayLike] = None,
        threads: Optional[int] = None,
    ) -> Result:
        """Evaluates at int64 ns times; see the class's docstring for the names."""
    def evaluate_seconds(self, t_s: TimesS, *, derivatives: Optional[int] = None, quantities: Optional[Names] = None,
                         jacobians: Optional[Names] = None, gravity: Optional[npt.ArrayLike] = None,
                         threads: Optional[int] = None) -> Result:
        """evaluate() with float seconds, each rounded to the nearest ns (~0.2 us resolution at Unix-epoch times)."""
    def save(self, path: PathLike) -> None: ...
    def to_json(self) -> str: ...

class SO3Spline(Spline):
    """SO(3); control_points (N, 4) unit quaternions [qx, qy, qz, qw]."""

class SE3Spline(Spline):
    """Joint SE(3); control_points (N, 7) [qx, qy, qz, qw, tx, ty, tz]."""

class SplitSpline(Spline):
    """R^3 x SO(3); control_points (N, 7) [qx, qy, qz, qw, tx, ty, tz]."""

class RnSpline(Spline):
    """R^n, n = 1..6; control_points (N, n)."""
    @property
    def dim(self) -> int: ...

def load(path: PathLike) -> Spline:
    """Reads a liespline-spline/1 file of any group; returns the matching class."""

def from_json(text: str, source: str = "<string>") -> Spline: ...

ROUNDED_QUATERNION_TOLERANCE: float
"""1e-3, the one quaternion unit-norm tolerance of every file reader (and the CLI): dataset files
print 4-6 decimals (|norm - 1| up to ~1.5e-4), a wrong column order is off by far more."""

def read_tum_trajectory(
    path: PathLike, *, duplicates: str = "error", quaternion_norm_tolerance: float = 1e-3,
    non_finite: str = "error"
) -> dict[str, Any]:
    """{'t_ns': (M,) int64, 'quaternion': (M, 4), 'position': (M, 3), 'report': dict}.
    non_finite='skip' leaves rows with nan/inf out (report['skipped_non_finite_lines'])."""

def read_euroc_ground_truth(
    path: PathLike, *, duplicates: str = "error", quaternion_norm_tolerance: float = 1e-3,
    non_finite: str = "error"
) -> dict[str, Any]:
    """{'t_ns', 'quaternion', 'position', 'velocity', 'gyroscope_bias', 'accelerometer_bias', 'report'}."""

def read_euroc_poses(
    path: PathLike, *, duplicates: str = "error", quaternion_norm_tolerance: float = 1e-3,
    non_finite: str = "error"
) -> dict[str, Any]:
    """The poses of an EuRoC/TUM-VI mocap0/data.csv (8 columns) or ground truth (17):
    {'t_ns', 'quaternion', 'position', 'report'}."""

def read_csv_poses(
    path: PathLike, *, time_column: str = "t_ns", time_unit: str = "ns",
    columns: Sequence[str] = ("tx", "ty", "tz", "qx", "qy", "qz", "qw"), duplicates: str = "error",
    quaternion_norm_tolerance: float = 1e-3, non_finite: str = "error"
) -> dict[str, Any]:
    """Poses from a CSV with named columns; header units [ns]/[s], [m]/[mm] are applied.
    The layout of read_tum_trajectory."""

def read_euroc_imu(path: PathLike, *, duplicates: str = "error", non_finite: str = "error") -> dict[str, Any]:
    """{'t_ns': (M,) int64, 'gyro': (M, 3), 'accel': (M, 3), 'report': dict}."""

def read_csv_imu(
    path: PathLike, *, time_column: str = "t_ns", time_unit: str = "ns",
    columns: Sequence[str] = ("gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z"),
    duplicates: str = "error", non_finite: str = "error"
) -> dict[str, Any]:
    """IMU samples from a CSV with named columns; header units [rad/s]/[deg/s], [m/s^2]/[g] are
    applied. The layout of read_euroc_imu."""

def time_grid_ns(
    begin_ns: int, end_ns: int, *, count: int | None = None, period_ns: int | None = None
) -> npt.NDArray[np.int64]:
    """Exact int64 sample times from begin_ns to end_ns (both ends included with count; begin +
    i*period_ns up to end with period_ns), where a float64 linspace over epoch ns loses the ends."""

def read_imu_noise(path: PathLike) -> dict[str, Any]:
    """The noise densities, random walks, rate_hz and T_BS ((4, 4) or None) of an EuRoC sensor.yaml
    or a Kalibr imu.yaml (update_rate; no T_BS)."""

FIT_CHOICES: dict[str, tuple[str, ...]]
"""The names each choice of fit_trajectory takes, keyed by keyword ('model', 'jacobians',
'residual_blocks', 'loss', 'out_of_range', 'duplicates', and 'bias_model' of imu_options); the
liespline tool's option --<keyword with '-'> takes the same names. Only with the Ceres layer."""

class SolveTimes:
    """Where Ceres spent the solve time [s] (sums over all solves). Read-only attributes."""
    residual_evaluation_s: float
    jacobian_evaluation_s: float
    linear_solver_s: float
    other_s: float

class SensorResidualRms:
    """The residuals of one sensor per axis against its noise model. Read-only attributes."""
    sensor: str
    unit: str
    count: int
    rms: FloatArray
    sigma: FloatArray
    normalised_rms: FloatArray
    lag1_correlation: FloatArray
    normalised_robust_scale: FloatArray
    outlier_fraction: float
    sigma_scale: float

class MeasurementGap:
    """A stretch without measurements in one list. Read-only attributes."""
    list: str
    begin_ns: int
    end_ns: int

class FitWarning:
    """A sensor far from its noise model, with the likely cause. Read-only attributes."""
    sensor: str
    message: str

class SmoothnessPrior:
    """A smoothness prior as the fit used it. Read-only attributes."""
    derivative: int
    rotation_density: float
    position_density: float
    rate_hz: float

class KnotSpacingTrial:
    """One fit of the automatic knot-spacing search (every other measurement; residuals at the
    others). Read-only attributes."""
    dt_ns: int
    held_out: list[SensorResidualRms]
    score: float
    chosen: bool

class FitReport:
    """The report of fit_trajectory: C++ FitReport's fields and the bias splines. Vectors are (3,)
    arrays, imu_to_body a (4,) [qx, qy, qz, qw] array; what was not estimated is None.
    Read-only attributes."""
    iterations: int
    solves: int
    noise_rounds: int
    solve_time_s: float
    solve_times: SolveTimes
    initial_cost: float
    final_cost: float
    termination: str
    converged: bool
    residual_rms: list[SensorResidualRms]
    warnings: list[FitWarning]
    gaps: list[MeasurementGap]
    gyroscope_bias: Optional[FloatArray]
    accelerometer_bias: Optional[FloatArray]
    gravity: Optional[FloatArray]
    knot_spacing_trials: list[KnotSpacingTrial]
    knot_spacing_choice: str
    bridging_prior: Optional[SmoothnessPrior]
    imu_time_offset_s: Optional[float]
    imu_time_offset_sigma_s: Optional[float]
    final_cost_without_time_offset: Optional[float]
    imu_to_body: Optional[FloatArray]
    dropped_poses: int
    dropped_imu: int
    duplicate_poses: int
    duplicate_imu: int
    t_min_ns: int
    t_max_ns: int
    dt_ns: int
    order: int
    num_control_points: int
    num_residual_blocks: int
    num_parameters: int
    gyroscope_bias_spline: Optional[RnSpline]
    accelerometer_bias_spline: Optional[RnSpline]
    def to_dict(self) -> dict[str, Any]:
        """report_to_json's object (the CLI's --report-json 'fit'), without the bias splines."""

def fit_trajectory(
    poses: Optional[Mapping[str, npt.ArrayLike]] = None,
    imu: Optional[Mapping[str, npt.ArrayLike]] = None,
    *,
    model: str = "split",
    order: int = 4,
    knot_spacing_ns: Optional[int] = None,
    interval_begin_ns: Optional[int] = None,
    interval_end_ns: Optional[int] = None,
    out_of_range: str = "throw",
    duplicates: str = "error",
    position_sigma_m: float = 0.01,
    rotation_sigma_rad: float = 0.01,
    use_pose_rotation: bool = True,
    use_pose_position: bool = True,
    imu_options: Optional[Mapping[str, Any]] = None,
    smoothness: Optional[Mapping[str, Any]] = None,
    jacobians: str = "analytic",
    residual_blocks: str = "per-segment",
    loss: str = "none",
    loss_scale: float = 1.0,
    threads: int = 1,
    max_iterations: int = 50,
    function_tolerance: float = 1e-8,
    gradient_tolerance: float = 1e-10,
    parameter_tolerance: float = 1e-8,
    estimate_noise: bool = True,
    bridge_gaps: bool = True,
    progress: Optional[Callable[[dict[str, Any]], None]] = None,
) -> Tuple[Spline, FitReport]:
    """Fits a spline trajectory (Ceres, C++); returns the spline and its FitReport. Choices are
    names of FIT_CHOICES. Only in builds with the C++ Ceres layer."""
