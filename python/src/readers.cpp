// Dataset readers of liespline::io as functions returning dicts of numpy arrays, in the layout
// fit_trajectory takes: poses {t_ns, quaternion, position}, IMU {t_ns, gyro, accel}.

#include "readers.hpp"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "arrays.hpp"
#include "liespline/io/csv_imu.hpp"
#include "liespline/io/csv_poses.hpp"
#include "liespline/io/euroc.hpp"
#include "liespline/io/imu_noise.hpp"
#include "liespline/io/tum.hpp"
#include "liespline/optimisation/fit_choice_names.hpp"

namespace liespline::python {

namespace {

io::ReadOptions read_options(const std::string& duplicates, double quaternion_norm_tolerance,
                             const std::string& non_finite) {
  io::ReadOptions options;
  options.duplicates = from_name<io::DuplicatePolicy>(duplicates, "duplicates");  // fit_trajectory's names
  const std::optional<io::NonFinitePolicy> policy = io::non_finite_policy_named(non_finite);
  if (!policy || *policy == io::NonFinitePolicy::kKeep) {
    throw InvalidArgument("non_finite = '" + non_finite + "' is invalid; valid values: 'error', 'skip'");
  }
  options.non_finite = *policy;
  if (!(quaternion_norm_tolerance >= 0.0 && quaternion_norm_tolerance < 1.0)) {
    throw InvalidArgument("quaternion_norm_tolerance = " + std::to_string(quaternion_norm_tolerance) +
                          " is invalid; it must be in [0, 1)");
  }
  options.quaternion_norm_tolerance = quaternion_norm_tolerance;
  return options;
}

py::dict report_dict(const io::ReadReport& r) {
  using namespace pybind11::literals;
  return py::dict("data_rows"_a = r.data_rows, "skipped_duplicate_lines"_a = r.skipped_duplicate_lines,
                  "skipped_non_finite_lines"_a = r.skipped_non_finite_lines,
                  "max_quaternion_norm_error"_a = r.max_quaternion_norm_error);
}

/// Columns of per-sample data: one (M,) int64 array of times and (M, width) float64 arrays.
template <class Sample>
struct Columns {
  explicit Columns(const std::vector<Sample>& samples) : samples_(samples) {}

  TimeArray times() const {
    TimeArray t(std::vector<py::ssize_t>{static_cast<py::ssize_t>(samples_.size())});
    for (std::size_t i = 0; i < samples_.size(); ++i) t.mutable_data()[i] = samples_[i].t_ns;
    return t;
  }
  template <class Get>
  DoubleArray column(const Get& get) const {
    using Vector = std::decay_t<decltype(get(samples_.front()))>;
    constexpr int kWidth = Vector::SizeAtCompileTime;
    DoubleArray a(std::vector<py::ssize_t>{static_cast<py::ssize_t>(samples_.size()), kWidth});
    for (std::size_t i = 0; i < samples_.size(); ++i) {
      const Vector v = get(samples_[i]);
      for (int c = 0; c < kWidth; ++c) a.mutable_data()[i * kWidth + c] = v[c];
    }
    return a;
  }

 private:
  const std::vector<Sample>& samples_;
};

// The reader keywords' documentation; the tolerance is printed from its one constant.
const std::string& options_doc() {
  static const std::string doc =
      "duplicates: 'error' (default) or 'keep-first' for rows repeating the previous time stamp (their lines "
      "are reported); non_finite: 'error' (default) or 'skip' for rows with nan/inf (their lines are reported in "
      "report['skipped_non_finite_lines']); quaternion_norm_tolerance: the largest accepted |norm(q) - 1| (then q "
      "is normalised), default liespline.ROUNDED_QUATERNION_TOLERANCE = " +
      io::format_double(io::kRoundedQuaternionTolerance) +
      " (dataset files print 4-6 decimals; a wrong column order is off by far more). Errors: FormatError with "
      ".source, .line, .column; FileError.";
  return doc;
}

/// A pose file reader: read(path, options) → dict, with the options as keywords.
template <class Read>
void def_pose_reader(py::module_& m, const char* name, const Read& read, const std::string& doc) {
  m.def(
      name,
      [read](const std::filesystem::path& path, const std::string& duplicates, double tolerance,
             const std::string& non_finite) { return read(path, read_options(duplicates, tolerance, non_finite)); },
      py::arg("path"), py::kw_only(), py::arg("duplicates") = "error",
      py::arg("quaternion_norm_tolerance") = io::kRoundedQuaternionTolerance, py::arg("non_finite") = "error",
      (doc + "\n\n" + options_doc()).c_str());
}

/// t_ns, quaternion, position and the report of any pose sample list.
template <class Sample>
py::dict pose_columns(const io::ReadResult<Sample>& read) {
  using namespace pybind11::literals;
  const Columns<Sample> c(read.samples);
  return py::dict("t_ns"_a = c.times(), "quaternion"_a = c.column([](const Sample& s) { return s.rotation.parameters(); }),
                  "position"_a = c.column([](const Sample& s) { return s.position; }),
                  "report"_a = report_dict(read.report));
}

/// A reader of plain poses (TUM, EuRoC poses) as def_pose_reader's dict.
using PoseFileReader = io::ReadResult<io::PoseSample> (*)(const std::filesystem::path&, const io::ReadOptions&);
void def_pose_file_reader(py::module_& m, const char* name, PoseFileReader read, const std::string& doc) {
  def_pose_reader(
      m, name,
      [read](const std::filesystem::path& path, const io::ReadOptions& options) {
        return pose_columns(read(path, options));
      },
      doc);
}

io::TimeUnit time_unit(const std::string& name) {
  if (name != "ns" && name != "s") throw InvalidArgument("time_unit = '" + name + "' is invalid; valid values: 'ns', 's'");
  return name == "s" ? io::TimeUnit::kSeconds : io::TimeUnit::kNanoseconds;
}

py::dict imu_columns(const io::ReadResult<ImuSample>& read) {
  using namespace pybind11::literals;
  const Columns<ImuSample> c(read.samples);
  return py::dict("t_ns"_a = c.times(), "gyro"_a = c.column([](const ImuSample& s) { return s.gyro; }),
                  "accel"_a = c.column([](const ImuSample& s) { return s.accel; }),
                  "report"_a = report_dict(read.report));
}

// count times from begin to end, both included, exactly in int64: t_i = begin + floor(i·span/(count − 1)),
// computed in 128 bits (a float64 linspace over epoch nanoseconds rounds to ~256 ns and misses the ends).
__extension__ typedef __int128 I128;  // GCC/Clang: the spans and products below need 128 bits
__extension__ typedef unsigned __int128 U128;

TimeArray time_grid(TimeNs begin_ns, TimeNs end_ns, std::optional<std::int64_t> count,
                    std::optional<std::int64_t> period_ns) {
  if (count.has_value() == period_ns.has_value()) {
    throw InvalidArgument("time_grid_ns needs exactly one of count and period_ns");
  }
  if (end_ns < begin_ns) {
    throw InvalidArgument("time_grid_ns: end_ns = " + std::to_string(end_ns) + " is before begin_ns = " +
                          std::to_string(begin_ns));
  }
  const U128 span = U128(I128(end_ns) - begin_ns);
  constexpr std::int64_t kMaxCount = std::int64_t(1) << 28;  // 2 GiB of int64: beyond it, a typo rather than a grid
  std::int64_t n = 0;
  if (count) {
    if (*count < 1 || *count > kMaxCount || (*count == 1 && span != 0) || (*count > 1 && span < U128(*count - 1))) {
      throw InvalidArgument("time_grid_ns: count = " + std::to_string(*count) +
                            " is invalid; it must be in [2, min(end_ns - begin_ns + 1, 2^28)] (1 if begin_ns == end_ns) "
                            "so that the times are distinct");
    }
    n = *count;
  } else {
    if (*period_ns < 1) throw InvalidArgument("time_grid_ns: period_ns = " + std::to_string(*period_ns) + " must be >= 1");
    const U128 steps = span / U128(*period_ns);
    if (steps >= U128(kMaxCount)) {
      throw InvalidArgument("time_grid_ns: period_ns = " + std::to_string(*period_ns) + " gives more than 2^28 times");
    }
    n = static_cast<std::int64_t>(steps) + 1;
  }
  TimeArray t(std::vector<py::ssize_t>{static_cast<py::ssize_t>(n)});
  for (std::int64_t i = 0; i < n; ++i) {
    const U128 offset = count ? (n == 1 ? 0 : span * U128(i) / U128(n - 1)) : U128(i) * U128(*period_ns);
    t.mutable_data()[i] = static_cast<TimeNs>(I128(begin_ns) + I128(offset));
  }
  return t;
}

}  // namespace

void bind_readers(py::module_& m) {
  using namespace pybind11::literals;
  m.attr("ROUNDED_QUATERNION_TOLERANCE") = io::kRoundedQuaternionTolerance;
  def_pose_file_reader(
      m, "read_tum_trajectory", &io::read_tum_trajectory,
      "Reads a TUM RGB-D trajectory (\"timestamp tx ty tz qx qy qz qw\", seconds read exactly into int64 ns). "
      "Returns {'t_ns': (M,) int64, 'quaternion': (M, 4) [qx, qy, qz, qw], 'position': (M, 3), 'report': {...}}, "
      "the poses layout of fit_trajectory.");
  def_pose_reader(
      m, "read_euroc_ground_truth",
      [](const std::filesystem::path& path, const io::ReadOptions& options) {
        using Sample = io::EurocGroundTruthSample;
        const auto read = io::read_euroc_ground_truth(path, options);
        const Columns<Sample> c(read.samples);
        py::dict d = pose_columns(read);
        d["velocity"] = c.column([](const Sample& s) { return s.velocity; });
        d["gyroscope_bias"] = c.column([](const Sample& s) { return s.gyro_bias; });
        d["accelerometer_bias"] = c.column([](const Sample& s) { return s.accel_bias; });
        return d;
      },
      "Reads EuRoC's state_groundtruth_estimate0/data.csv. Returns {'t_ns', 'quaternion' [qx, qy, qz, qw] (the "
      "file's w-first order converted), 'position', 'velocity' (world), 'gyroscope_bias', 'accelerometer_bias', "
      "'report'}.");
  def_pose_file_reader(
      m, "read_euroc_poses", &io::read_euroc_poses,
      "Reads the poses of an EuRoC/TUM-VI mocap0/data.csv (8 columns) or state_groundtruth_estimate0/data.csv (17), "
      "told apart by the header's column count. Returns {'t_ns', 'quaternion' [qx, qy, qz, qw], 'position', "
      "'report'}.");
  m.def(
      "read_csv_poses",
      [](const std::filesystem::path& path, const std::string& time_column, const std::string& unit,
         const std::vector<std::string>& columns, const std::string& duplicates, double tolerance,
         const std::string& non_finite) {
        const io::PoseCsvColumns named{time_column, time_unit(unit), columns};
        return pose_columns(io::read_csv_poses(path, named, read_options(duplicates, tolerance, non_finite)));
      },
      py::arg("path"), py::kw_only(), py::arg("time_column") = io::PoseCsvColumns{}.time, py::arg("time_unit") = "ns",
      py::arg("columns") = io::PoseCsvColumns{}.values, py::arg("duplicates") = "error",
      py::arg("quaternion_norm_tolerance") = io::kRoundedQuaternionTolerance, py::arg("non_finite") = "error",
      ("Reads poses from a CSV with a header of column names (README \"Named-column CSV\"): time_column, and "
       "columns naming tx, ty, tz, qx, qy, qz, qw in that order (any order in the file). Units in brackets in the "
       "header are applied: time [ns] or [s] (else time_unit), position [m] or [mm] (else m). Returns the layout "
       "of read_tum_trajectory.\n\n" + options_doc()).c_str());
  m.def(
      "read_euroc_imu",
      [](const std::filesystem::path& path, const std::string& duplicates, const std::string& non_finite) {
        return imu_columns(
            io::read_euroc_imu(path, read_options(duplicates, io::kRoundedQuaternionTolerance, non_finite)));
      },
      py::arg("path"), py::kw_only(), py::arg("duplicates") = "error", py::arg("non_finite") = "error",
      "Reads an EuRoC imu0/data.csv. Returns {'t_ns': (M,) int64, 'gyro': (M, 3) rad/s, 'accel': (M, 3) m/s^2, "
      "'report'}, the IMU layout of fit_trajectory (raw IMU-frame readings). duplicates and non_finite as for "
      "read_tum_trajectory.");
  m.def(
      "read_csv_imu",
      [](const std::filesystem::path& path, const std::string& time_column, const std::string& unit,
         const std::vector<std::string>& columns, const std::string& duplicates, const std::string& non_finite) {
        const io::ImuCsvColumns named{time_column, time_unit(unit), columns};
        return imu_columns(io::read_csv_imu(
            path, named, read_options(duplicates, io::kRoundedQuaternionTolerance, non_finite)));
      },
      py::arg("path"), py::kw_only(), py::arg("time_column") = io::ImuCsvColumns{}.time, py::arg("time_unit") = "ns",
      py::arg("columns") = io::ImuCsvColumns{}.values, py::arg("duplicates") = "error", py::arg("non_finite") = "error",
      "Reads IMU samples from a CSV with a header of column names: time_column, and columns naming gyro x, y, z, "
      "accel x, y, z in that order. Units in brackets in the header are applied: time [ns] or [s] (else "
      "time_unit), gyro [rad/s], [rad s^-1], [deg/s], [deg s^-1], accel [m/s^2], [m s^-2], [g] (none: SI). "
      "Returns the layout of read_euroc_imu; duplicates and non_finite as for read_tum_trajectory.");
  m.def("time_grid_ns", &time_grid, py::arg("begin_ns"), py::arg("end_ns"), py::kw_only(),
        py::arg("count") = py::none(), py::arg("period_ns") = py::none(),
        "Exact int64 sample times from begin_ns to end_ns: with count, count times with both ends included "
        "(t_i = begin + floor(i*(end - begin)/(count - 1))); with period_ns, begin + i*period_ns up to end. A "
        "float64 linspace over epoch nanoseconds (~1.7e18) rounds to multiples of 256 ns and misses the ends. "
        "InvalidArgumentError for end < begin, a count that repeats times or more than 2^28 times.");
  m.def(
      "read_imu_noise", [](const std::filesystem::path& path) { return imu_noise_dict(io::read_imu_noise(path)); },
      py::arg("path"),
      "Reads an EuRoC/Kalibr sensor.yaml. Returns {'gyroscope_noise_density', 'gyroscope_random_walk', "
      "'accelerometer_noise_density', 'accelerometer_random_walk', 'rate_hz', 'T_BS': (4, 4) array or None}, the "
      "imu_options['noise'] layout of fit_trajectory.");
}

py::dict imu_noise_dict(const io::ImuNoise& noise) {
  using namespace pybind11::literals;
  py::object T_BS = py::none();
  if (noise.T_BS) {
    DoubleArray T(std::vector<py::ssize_t>{4, 4});
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) T.mutable_data()[r * 4 + c] = (*noise.T_BS)(r, c);
    }
    T_BS = T;
  }
  return py::dict("gyroscope_noise_density"_a = noise.gyroscope_noise_density,
                  "gyroscope_random_walk"_a = noise.gyroscope_random_walk,
                  "accelerometer_noise_density"_a = noise.accelerometer_noise_density,
                  "accelerometer_random_walk"_a = noise.accelerometer_random_walk, "rate_hz"_a = noise.rate_hz,
                  "T_BS"_a = T_BS);
}

}  // namespace liespline::python
