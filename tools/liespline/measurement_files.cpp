#include "measurement_files.hpp"

#include <array>
#include <utility>

#include "liespline/io/euroc.hpp"
#include "liespline/io/tum.hpp"
#include "number_checks.hpp"
#include "usage_error.hpp"

namespace liespline::cli {
namespace {

template <class Result>
auto take(Result&& result, io::ReadReport& report) {
  report = result.report;
  return std::move(result.samples);
}

// The five noise values: option name, member (and its name, as FitOptions paths spell it), description.
struct NoiseValue {
  const char* option;
  std::optional<double> MeasurementFileOptions::*given;
  double ImuNoise::*value;
  const char* member;
  const char* description;
};
constexpr std::array<NoiseValue, 5> kNoiseValues = {{
    {"--gyroscope-noise-density", &MeasurementFileOptions::gyroscope_noise_density, &ImuNoise::gyroscope_noise_density,
     "gyroscope_noise_density", "gyroscope white noise [rad/s/sqrt(Hz)] (Kalibr/EuRoC gyroscope_noise_density)"},
    {"--gyroscope-random-walk", &MeasurementFileOptions::gyroscope_random_walk, &ImuNoise::gyroscope_random_walk,
     "gyroscope_random_walk", "gyroscope bias random walk [rad/s^2/sqrt(Hz)] (gyroscope_random_walk)"},
    {"--accelerometer-noise-density", &MeasurementFileOptions::accelerometer_noise_density,
     &ImuNoise::accelerometer_noise_density, "accelerometer_noise_density",
     "accelerometer white noise [m/s^2/sqrt(Hz)] (accelerometer_noise_density)"},
    {"--accelerometer-random-walk", &MeasurementFileOptions::accelerometer_random_walk,
     &ImuNoise::accelerometer_random_walk, "accelerometer_random_walk",
     "accelerometer bias random walk [m/s^3/sqrt(Hz)] (accelerometer_random_walk)"},
    {"--imu-rate", &MeasurementFileOptions::imu_rate_hz, &ImuNoise::rate_hz, "rate_hz",
     "IMU sample rate [Hz] (rate_hz, Kalibr update_rate)"},
}};

}  // namespace

std::optional<std::string> imu_noise_option_name(const std::string& member) {
  for (const NoiseValue& v : kNoiseValues) {
    if (member == v.member) return std::string(v.option) + " (or its value in the --imu-noise file)";
  }
  return std::nullopt;
}

bool MeasurementFileOptions::any_noise_value() const {
  for (const NoiseValue& v : kNoiseValues) {
    if (this->*v.given) return true;
  }
  return false;
}

void add_imu_reader_options(CLI::App* fit, MeasurementFileOptions& o, const std::string& non_finite_help) {
  fit->add_option_function<std::string>(
         "--non-finite", [&o](const std::string& name) { o.non_finite = *io::non_finite_policy_named(name); },
         non_finite_help)
      ->check(CLI::IsMember({"error", "skip"}))
      ->default_str("error");
  fit->add_option_function<std::string>(
         "--imu-format", [&o](const std::string& name) { o.imu_format = name == "csv" ? ImuFormat::kCsv : ImuFormat::kEuroc; },
         "euroc: imu0/data.csv (ns, w_RS_S_x..z [rad/s], a_RS_S_x..z [m/s^2]); csv: named columns with units "
         "(--imu-csv-columns, --imu-csv-time-column)")
      ->check(CLI::IsMember({"euroc", "csv"}))
      ->default_str("euroc");
  fit->add_option("--imu-csv-time-column", o.imu_csv.time, "IMU csv: the time column")->capture_default_str();
  fit->add_option_function<std::string>(
         "--imu-csv-time-unit",
         [&o](const std::string& unit) {
           o.imu_csv.time_unit = unit == "s" ? io::TimeUnit::kSeconds : io::TimeUnit::kNanoseconds;
         },
         "IMU csv: unit of the time column when its header has no [ns] or [s]")
      ->check(CLI::IsMember({"ns", "s"}))
      ->default_str("ns");
  fit->add_option("--imu-csv-columns", o.imu_csv.values,
                  "IMU csv: the 6 columns gyro x,y,z,accel x,y,z; units from the header ([rad/s], [deg/s], "
                  "[m/s^2], [g]; none: SI)")
      ->delimiter(',')
      ->capture_default_str();
}

void add_measurement_file_options(CLI::App* fit, MeasurementFileOptions& o) {
  add_imu_reader_options(fit, o,
                         "rows with nan or inf in a pose or IMU file: error, or skip (the rows are left out and "
                         "counted in the report; e.g. motion-capture dropouts)");
  fit->add_option("--imu-noise", o.imu_noise_path,
                  "IMU noise model: EuRoC sensor.yaml or Kalibr imu.yaml (noise densities, random walks, rate_hz or "
                  "update_rate; T_BS's rotation gives the IMU-to-body rotation)");
  for (const NoiseValue& v : kNoiseValues) {
    fit->add_option(v.option, o.*v.given, std::string(v.description) + "; replaces the --imu-noise value")
        ->check(positive_number());
  }
}

void check_measurement_file_options(const MeasurementFileOptions& o, bool have_imu) {
  if (!have_imu && (o.imu_noise_path || o.any_noise_value())) {
    throw_usage_error(std::string(o.imu_noise_path ? "--imu-noise" : "the IMU noise values") + " needs --imu");
  }
  const io::ImuCsvColumns defaults;
  const bool csv_columns_given = o.imu_csv.time != defaults.time || o.imu_csv.time_unit != defaults.time_unit ||
                                 o.imu_csv.values != defaults.values;
  if (o.imu_format != ImuFormat::kCsv && csv_columns_given) {
    throw_usage_error("--imu-csv-time-column, --imu-csv-time-unit and --imu-csv-columns apply to --imu-format csv only");
  }
  if (!have_imu || o.imu_noise_path) return;
  std::string missing;
  for (const NoiseValue& v : kNoiseValues) {
    if (!(o.*v.given)) missing += std::string(missing.empty() ? "" : ", ") + v.option;
  }
  if (!missing.empty()) {
    throw_usage_error("--imu needs the IMU noise model: --imu-noise FILE (sensor.yaml or imu.yaml), or all of "
                      "--gyroscope-noise-density, --gyroscope-random-walk, --accelerometer-noise-density, "
                      "--accelerometer-random-walk and --imu-rate (missing: " + missing + ")");
  }
}

std::vector<PoseSample> read_poses(const std::string& path, PoseFormat format, const io::PoseCsvColumns& columns,
                                   const io::ReadOptions& options, io::ReadReport& report) {
  switch (format) {
    case PoseFormat::kTum:
      return take(io::read_tum_trajectory(std::filesystem::path(path), options), report);
    case PoseFormat::kEuroc:
      return take(io::read_euroc_poses(std::filesystem::path(path), options), report);
    case PoseFormat::kCsv:
      return take(io::read_csv_poses(std::filesystem::path(path), columns, options), report);
  }
  return {};
}

std::vector<ImuSample> read_imu(const std::string& path, const MeasurementFileOptions& files,
                                const io::ReadOptions& options, io::ReadReport& report) {
  if (files.imu_format == ImuFormat::kCsv) {
    return take(io::read_csv_imu(std::filesystem::path(path), files.imu_csv, options), report);
  }
  return take(io::read_euroc_imu(std::filesystem::path(path), options), report);
}

io::ImuNoise read_imu_noise(const MeasurementFileOptions& files) {
  io::ImuNoise noise = files.imu_noise_path ? io::read_imu_noise(std::filesystem::path(*files.imu_noise_path))
                                            : io::ImuNoise{};
  for (const NoiseValue& v : kNoiseValues) {
    if (files.*v.given) noise.*v.value = *(files.*v.given);
  }
  return noise;
}

std::string imu_noise_source(const MeasurementFileOptions& files) {
  std::string given;
  for (const NoiseValue& v : kNoiseValues) {
    if (files.*v.given) given += std::string(given.empty() ? "" : " ") + v.option + " " + shortest(*(files.*v.given));
  }
  if (!files.imu_noise_path) return given;
  return *files.imu_noise_path + (given.empty() ? "" : " with " + given);
}

}  // namespace liespline::cli
