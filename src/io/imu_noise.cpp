// sensor.yaml / imu.yaml: the document parsed by yaml-cpp (yaml_document.hpp), then the noise model
// and T_BS taken from it with positions (file:line:column) in every message.

#include "liespline/io/imu_noise.hpp"

#include <array>
#include <cmath>
#include <string>
#include <utility>

#include <Eigen/Dense>
#include <yaml-cpp/yaml.h>

#include "liespline/io/text_parsing.hpp"
#include "timed_rows.hpp"
#include "yaml_document.hpp"

namespace liespline::io {
namespace {

using detail::finite_value;
using detail::key_node;
using detail::rigid_transform_problem;
using detail::YamlDocument;

double positive_value(const YamlDocument& document, const YAML::Node& node, const std::string& name) {
  const double x = finite_value(document, node, name);
  if (!(x > 0.0)) document.fail(node.Mark(), name + " = " + escaped_text(node.Scalar()) + " must be > 0");
  return x;
}

Eigen::Matrix4d transform(const YamlDocument& document, const YAML::Node& key, const YAML::Node& t_bs) {
  if (!t_bs.IsMap()) {
    document.fail(key.Mark(), "T_BS must be a block with 'rows: 4', 'cols: 4' and 'data: [16 values]'");
  }
  for (const char* size : {"rows", "cols"}) {
    const YAML::Node value = t_bs[size];
    if (!value) document.fail(key.Mark(), std::string("T_BS has no '") + size + ": 4'");
    if (finite_value(document, value, std::string("T_BS ") + size) != 4.0) {
      document.fail(value.Mark(), std::string("T_BS ") + size + " = " + escaped_text(value.Scalar()) +
                                      "; expected 4 (a 4x4 transform)");
    }
  }
  const YAML::Node data = t_bs["data"];
  if (!data || !data.IsSequence()) {
    document.fail(data ? data.Mark() : key.Mark(), "T_BS needs 'data: [16 values]' (row-major 4x4)");
  }
  if (data.size() != 16) {
    document.fail(data.Mark(), "T_BS data has " + std::to_string(data.size()) + " values; expected 16 (row-major 4x4)");
  }
  Eigen::Matrix4d T;
  for (int k = 0; k < 16; ++k) {
    T(k / 4, k % 4) = finite_value(document, data[std::size_t(k)], "T_BS data[" + std::to_string(k) + "]");
  }
  if (const std::string problem = rigid_transform_problem(T, "T_BS"); !problem.empty()) {
    // Point at the bottom row or at the rotation block.
    document.fail(data[T.row(3) != Eigen::RowVector4d(0, 0, 0, 1) ? 12 : 0].Mark(), problem);
  }
  return T;
}

}  // namespace

ImuNoise read_imu_noise(std::istream& in, const std::string& source) {
  const YamlDocument document = detail::load_yaml_document(
      in, source, "an IMU sensor.yaml (EuRoC) or imu.yaml (Kalibr) with gyroscope_noise_density etc.");
  const YAML::Node& top = document.root;
  const auto required = [&](const char* key) {
    const YAML::Node value = top[key];
    if (!value) document.fail_at_end("missing key '" + std::string(key) + "' (an IMU noise file needs it)");
    return positive_value(document, value, key);
  };
  ImuNoise noise;
  noise.gyroscope_noise_density = required("gyroscope_noise_density");
  noise.gyroscope_random_walk = required("gyroscope_random_walk");
  noise.accelerometer_noise_density = required("accelerometer_noise_density");
  noise.accelerometer_random_walk = required("accelerometer_random_walk");
  const char* const rate_key = top["rate_hz"] ? "rate_hz" : "update_rate";
  if (!top[rate_key]) document.fail_at_end("missing key 'rate_hz' (EuRoC) or 'update_rate' (Kalibr)");
  noise.rate_hz = positive_value(document, top[rate_key], rate_key);
  if (const YAML::Node t_bs = top["T_BS"]) noise.T_BS = transform(document, key_node(top, "T_BS"), t_bs);
  return noise;
}

ImuNoise read_imu_noise(const std::filesystem::path& path) {
  std::ifstream in = open_text_file(path);
  return read_imu_noise(in, path.string());
}

namespace {

// The values both layouts write, with their EuRoC keys; InvalidArgument for one read_imu_noise
// would reject.
std::array<std::pair<const char*, double>, 5> checked_values(const ImuNoise& noise) {
  const std::array<std::pair<const char*, double>, 5> values = {{
      {"rate_hz", noise.rate_hz},
      {"gyroscope_noise_density", noise.gyroscope_noise_density},
      {"gyroscope_random_walk", noise.gyroscope_random_walk},
      {"accelerometer_noise_density", noise.accelerometer_noise_density},
      {"accelerometer_random_walk", noise.accelerometer_random_walk},
  }};
  for (const auto& [key, value] : values) {
    if (!(std::isfinite(value) && value > 0.0)) {
      throw InvalidArgument(std::string("IMU noise ") + key + " = " + format_double(value) +
                            " cannot be written; it must be a finite number > 0");
    }
  }
  return values;
}

}  // namespace

void write_kalibr_imu_noise(std::ostream& out, const ImuNoise& noise) {
  checked_values(noise);
  out << "#Accelerometers\n"
      << "accelerometer_noise_density: " << format_shortest(noise.accelerometer_noise_density)
      << "   #Noise density (continuous-time) [m/s^2/sqrt(Hz)]\n"
      << "accelerometer_random_walk: " << format_shortest(noise.accelerometer_random_walk)
      << "   #Bias random walk [m/s^3/sqrt(Hz)]\n"
      << "\n#Gyroscopes\n"
      << "gyroscope_noise_density: " << format_shortest(noise.gyroscope_noise_density)
      << "   #Noise density (continuous-time) [rad/s/sqrt(Hz)]\n"
      << "gyroscope_random_walk: " << format_shortest(noise.gyroscope_random_walk)
      << "   #Bias random walk [rad/s^2/sqrt(Hz)]\n"
      << "\nrostopic: /imu0\n"
      << "update_rate: " << format_shortest(noise.rate_hz) << "   #Hz\n";
}

void write_imu_noise(std::ostream& out, const ImuNoise& noise) {
  const auto values = checked_values(noise);
  std::string text = "%YAML:1.0\nsensor_type: imu\n";
  if (noise.T_BS) {
    if (!noise.T_BS->allFinite()) throw InvalidArgument("T_BS has a non-finite entry and cannot be written");
    if (const std::string problem = rigid_transform_problem(*noise.T_BS, "T_BS"); !problem.empty()) {
      throw InvalidArgument(problem + "; it cannot be written");
    }
    text += "T_BS:\n  cols: 4\n  rows: 4\n  data: [";
    for (int k = 0; k < 16; ++k) {
      text += format_double((*noise.T_BS)(k / 4, k % 4));
      text += k == 15 ? "]\n" : k % 4 == 3 ? ",\n         " : ", ";
    }
  }
  for (const auto& [key, value] : values) text += std::string(key) + ": " + format_double(value) + "\n";
  out << text;
}

void write_imu_noise(const std::filesystem::path& path, const ImuNoise& noise) {
  detail::write_text_file(path, [&](std::ostream& out) { write_imu_noise(out, noise); });
}

}  // namespace liespline::io
