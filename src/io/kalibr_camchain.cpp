// Kalibr camchain.yaml / camchain-imucam.yaml: parsed by yaml-cpp (yaml_document.hpp), each camera
// checked against the model table of camera_models.hpp, messages "source:line:column: camN: key ...".

#include "liespline/io/kalibr_camchain.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string_view>
#include <utility>

#include <Eigen/Dense>
#include <yaml-cpp/yaml.h>

#include "liespline/io/text_parsing.hpp"
#include "timed_rows.hpp"
#include "yaml_document.hpp"

namespace liespline::io {

KalibrTransform KalibrTransform::from_matrix(const Eigen::Matrix4d& matrix, const std::string& name) {
  if (!matrix.allFinite()) throw InvalidArgument(name + " has a non-finite entry; a rigid transform must be finite");
  if (const std::string problem = detail::rigid_transform_problem(matrix, name); !problem.empty()) {
    throw InvalidArgument(problem);
  }
  const Eigen::Matrix3d rotation = matrix.topLeftCorner<3, 3>();
  return {matrix, SE3d(SO3d::from_matrix(rotation), matrix.topRightCorner<3, 1>())};
}

KalibrTransform KalibrTransform::from_pose(const SE3d& pose) {
  // Through the matrix, so that `pose` is what reading the written matrix gives back.
  return from_matrix(pose.matrix(), "pose");
}

namespace {

using detail::YamlDocument;

constexpr std::string_view kRequiredKeys = "camera_model, intrinsics, distortion_model, distortion_coeffs, resolution";

// Reads one camera's block; every message starts with the camera's name.
class CameraReader {
 public:
  CameraReader(const YamlDocument& document, std::string name, const YAML::Node& key, const YAML::Node& block,
               std::size_t camera_count)
      : document_(document), name_(std::move(name)), key_(key), block_(block), camera_count_(camera_count) {}

  KalibrCamera read(std::size_t index) const {
    if (!block_.IsMap()) fail(key_, "must be a block of keys (" + std::string(kRequiredKeys) + ")");
    KalibrCamera camera;
    const YAML::Node camera_model = required("camera_model");
    const YAML::Node distortion_model = required("distortion_model");
    try {
      camera.intrinsics.kind = camera_model_kind(text(camera_model, "camera_model"), text(distortion_model, "distortion_model"));
    } catch (const InvalidArgument& e) {
      fail(camera_model, e.what());
    }
    const CameraModelKind kind = camera.intrinsics.kind;
    const int intrinsics = intrinsic_count(kind);
    const int coefficients = distortion_count(kind);
    camera.intrinsics.parameters = numbers(required("intrinsics"), "intrinsics", kind, 0, intrinsics);
    // Kalibr always writes distortion_coeffs ([] for none); a model without coefficients may omit it.
    if (const YAML::Node node = block_["distortion_coeffs"]; node || coefficients > 0) {
      const std::vector<double> values =
          numbers(required("distortion_coeffs"), "distortion_coeffs", kind, intrinsics, intrinsics + coefficients);
      camera.intrinsics.parameters.insert(camera.intrinsics.parameters.end(), values.begin(), values.end());
    }
    read_resolution(camera.intrinsics);
    if (const YAML::Node node = block_["rostopic"]) camera.rostopic = text(node, "rostopic");
    if (const YAML::Node node = block_["cam_overlaps"]) camera.cam_overlaps = overlaps(node);
    if (const YAML::Node node = block_["T_cam_imu"]) camera.T_cam_imu = transform(node, "T_cam_imu");
    if (const YAML::Node node = block_["T_cn_cnm1"]) {
      if (index == 0) fail(node, "T_cn_cnm1 (from the previous camera) is only valid for cam1 and later");
      camera.T_cn_cnm1 = transform(node, "T_cn_cnm1");
    }
    if (const YAML::Node node = block_["timeshift_cam_imu"]) {
      const double seconds = detail::finite_value(document_, node, name_ + ": timeshift_cam_imu");
      try {
        camera.timeshift_cam_imu_ns = seconds_to_ns(seconds);
      } catch (const InvalidArgument& e) {
        fail(node, std::string("timeshift_cam_imu: ") + e.what());
      }
    }
    return camera;
  }

 private:
  [[noreturn]] void fail(const YAML::Node& node, const std::string& what) const {
    document_.fail(node.Mark(), name_ + ": " + what);
  }

  YAML::Node required(const char* key) const {
    const YAML::Node value = block_[key];
    if (!value) {
      fail(key_, "missing key '" + std::string(key) + "' (a Kalibr camera needs " + std::string(kRequiredKeys) + ")");
    }
    return value;
  }

  std::string text(const YAML::Node& node, const char* key) const {
    if (!node.IsScalar()) fail(node, std::string(key) + " must be a single value, not a list or block");
    return node.Scalar();
  }

  // The parameters first..last of `kind` (names for the message) from a list.
  std::vector<double> numbers(const YAML::Node& node, const char* key, CameraModelKind kind, int first, int last) const {
    const std::size_t expected = std::size_t(last - first);
    if (!node.IsSequence() || node.size() != expected) {
      const std::string given = node.IsSequence() ? std::to_string(node.size()) + " values" : "not a list";
      fail(node, std::string(key) + " has " + given + "; " + camera_model_kind_name(kind) + " wants " +
                     std::to_string(expected) + (expected == 0 ? " (an empty list [])" : " [" + parameter_names_text(kind, first, last) + "]"));
    }
    std::vector<double> values;
    for (std::size_t i = 0; i < expected; ++i) {
      values.push_back(detail::finite_value(document_, node[i],
                                            name_ + ": " + key + "[" + std::to_string(i) + "] (" +
                                                parameter_names_text(kind, first + int(i), first + int(i) + 1) + ")"));
    }
    return values;
  }

  // A whole number in [minimum, maximum].
  int whole_number(const YAML::Node& node, const std::string& what, int minimum, int maximum) const {
    const double value = detail::finite_value(document_, node, name_ + ": " + what);
    if (!(value >= minimum && value <= maximum) || value != std::floor(value)) {
      fail(node, what + " = " + escaped_text(node.Scalar()) + " must be a whole number in [" + std::to_string(minimum) +
                     ", " + std::to_string(maximum) + "]");
    }
    return int(value);
  }

  void read_resolution(CameraIntrinsics& intrinsics) const {
    const YAML::Node node = required("resolution");
    if (!node.IsSequence() || node.size() != 2) fail(node, "resolution must be [width, height] in pixels");
    intrinsics.width = whole_number(node[0], "resolution width", 1, std::numeric_limits<int>::max());
    intrinsics.height = whole_number(node[1], "resolution height", 1, std::numeric_limits<int>::max());
  }

  std::vector<int> overlaps(const YAML::Node& node) const {
    if (!node.IsSequence()) fail(node, "cam_overlaps must be a list of camera indices, e.g. [1]");
    std::vector<int> indices;
    for (std::size_t i = 0; i < node.size(); ++i) {
      indices.push_back(whole_number(node[i], "cam_overlaps[" + std::to_string(i) + "]", 0, int(camera_count_) - 1));
    }
    return indices;
  }

  KalibrTransform transform(const YAML::Node& node, const char* key) const {
    const std::string what = std::string(key) + " must be a 4x4 matrix: 4 rows of 4 numbers";
    if (!node.IsSequence() || node.size() != 4) fail(node, what);
    Eigen::Matrix4d matrix;
    for (std::size_t row = 0; row < 4; ++row) {
      const YAML::Node values = node[row];
      if (!values.IsSequence() || values.size() != 4) fail(values, what + "; row " + std::to_string(row) + " is not 4 numbers");
      for (std::size_t col = 0; col < 4; ++col) {
        matrix(int(row), int(col)) = detail::finite_value(
            document_, values[col], name_ + ": " + key + "[" + std::to_string(row) + "][" + std::to_string(col) + "]");
      }
    }
    if (const std::string problem = detail::rigid_transform_problem(matrix, key); !problem.empty()) fail(node, problem);
    return KalibrTransform::from_matrix(matrix, name_ + " " + key);
  }

  const YamlDocument& document_;
  std::string name_;
  YAML::Node key_, block_;
  std::size_t camera_count_;
};

// The index of "cam<i>" (no sign, no leading zeros), or -1.
long camera_index(std::string_view key) {
  if (!key.starts_with("cam") || key.size() == 3 || key.size() > 9) return -1;
  const std::string_view digits = key.substr(3);
  if (digits.size() > 1 && digits.front() == '0') return -1;
  long index = 0;
  for (const char c : digits) {
    if (c < '0' || c > '9') return -1;
    index = index * 10 + (c - '0');
  }
  return index;
}

std::string row_text(const Eigen::RowVector4d& row) {
  return "[" + format_double(row(0)) + ", " + format_double(row(1)) + ", " + format_double(row(2)) + ", " +
         format_double(row(3)) + "]";
}

std::string matrix_text(const char* key, const KalibrTransform& transform, const std::string& camera) {
  KalibrTransform::from_matrix(transform.matrix, camera + " " + key);  // what the reader would reject
  std::string text = std::string("  ") + key + ":\n";
  for (int row = 0; row < 4; ++row) text += "  - " + row_text(transform.matrix.row(row)) + "\n";
  return text;
}

std::string list_text(const std::vector<double>& values) {
  std::string text = "[";
  for (std::size_t i = 0; i < values.size(); ++i) text += (i == 0 ? "" : ", ") + format_double(values[i]);
  return text + "]";
}

// A string as a YAML scalar, quoted by yaml-cpp where it needs quotes.
std::string scalar_text(const std::string& value) {
  YAML::Emitter emitter;
  emitter << value;
  return emitter.c_str();
}

}  // namespace

KalibrCamchain read_kalibr_camchain(std::istream& in, const std::string& source) {
  const YamlDocument document = detail::load_yaml_document(in, source, "a Kalibr camchain.yaml with cam0, cam1, ...");
  std::map<long, std::pair<YAML::Node, YAML::Node>> blocks;  // index → (key, block)
  for (const auto& entry : document.root) {
    const long index = entry.first.IsScalar() ? camera_index(entry.first.Scalar()) : -1;
    if (index < 0) {
      document.fail(entry.first.Mark(), "top-level key '" + escaped_text(entry.first.IsScalar() ? entry.first.Scalar() : "?") +
                                            "' is not a camera; expected cam0, cam1, ... in sequence");
    }
    blocks.emplace(index, std::make_pair(entry.first, entry.second));
  }
  KalibrCamchain chain;
  long expected = 0;
  for (const auto& [index, key_and_block] : blocks) {
    if (index != expected) {
      document.fail(key_and_block.first.Mark(), "cam" + std::to_string(index) + " without cam" + std::to_string(expected) +
                                                    "; cameras must be numbered cam0..camN-1 without gaps");
    }
    ++expected;
  }
  for (const auto& [index, key_and_block] : blocks) {
    const CameraReader reader(document, "cam" + std::to_string(index), key_and_block.first, key_and_block.second,
                              blocks.size());
    chain.cameras.push_back(reader.read(std::size_t(index)));
  }
  return chain;
}

KalibrCamchain read_kalibr_camchain(const std::filesystem::path& path) {
  std::ifstream in = open_text_file(path, "Kalibr camchain");
  return read_kalibr_camchain(in, path.string());
}

void write_kalibr_camchain(std::ostream& out, const KalibrCamchain& chain) {
  std::string text;
  // Keys in Kalibr's (alphabetical) order.
  for (std::size_t i = 0; i < chain.cameras.size(); ++i) {
    const KalibrCamera& camera = chain.cameras[i];
    const std::string name = "cam" + std::to_string(i);
    try {
      camera.intrinsics.check();
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(name + ": " + e.what() + "; it cannot be written");
    }
    text += name + ":\n";
    if (camera.T_cam_imu) text += matrix_text("T_cam_imu", *camera.T_cam_imu, name);
    if (camera.T_cn_cnm1) {
      if (i == 0) throw InvalidArgument("cam0: T_cn_cnm1 (from the previous camera) is only valid for cam1 and later");
      text += matrix_text("T_cn_cnm1", *camera.T_cn_cnm1, name);
    }
    if (camera.cam_overlaps) {
      text += "  cam_overlaps: [";
      for (std::size_t k = 0; k < camera.cam_overlaps->size(); ++k) {
        const int overlap = (*camera.cam_overlaps)[k];
        if (overlap < 0 || std::size_t(overlap) >= chain.cameras.size()) {
          throw InvalidArgument(name + ": cam_overlaps entry " + std::to_string(overlap) + " is not a camera of the chain");
        }
        text += (k == 0 ? "" : ", ") + std::to_string(overlap);
      }
      text += "]\n";
    }
    const CameraModelKind kind = camera.intrinsics.kind;
    const auto& parameters = camera.intrinsics.parameters;
    const auto split = parameters.begin() + intrinsic_count(kind);
    text += "  camera_model: " + std::string(camera_model_name(kind)) + "\n";
    text += "  distortion_coeffs: " + list_text({split, parameters.end()}) + "\n";
    text += "  distortion_model: " + std::string(distortion_model_name(kind)) + "\n";
    text += "  intrinsics: " + list_text({parameters.begin(), split}) + "\n";
    text += "  resolution: [" + std::to_string(camera.intrinsics.width) + ", " + std::to_string(camera.intrinsics.height) + "]\n";
    if (camera.rostopic) text += "  rostopic: " + scalar_text(*camera.rostopic) + "\n";
    if (camera.timeshift_cam_imu_ns) text += "  timeshift_cam_imu: " + format_double(ns_to_seconds(*camera.timeshift_cam_imu_ns)) + "\n";
  }
  out << text;
}

KalibrCamchain with_imu_calibration(const KalibrCamchain& chain, const std::vector<CameraImuCalibration>& calibrations) {
  if (calibrations.size() != chain.cameras.size()) {
    throw InvalidArgument(std::to_string(calibrations.size()) + " camera-IMU calibrations for " +
                          std::to_string(chain.cameras.size()) + " cameras; one per camera is needed");
  }
  KalibrCamchain result = chain;
  for (std::size_t i = 0; i < calibrations.size(); ++i) {
    KalibrCamera& camera = result.cameras[i];
    camera.T_cam_imu = KalibrTransform::from_pose(calibrations[i].T_cam_imu);
    camera.timeshift_cam_imu_ns = calibrations[i].timeshift_cam_imu_ns;
    // T_cn_cnm1 = T_cn_imu · T_imu_cnm1 maps the previous camera's points into this one.
    if (i > 0) camera.T_cn_cnm1 = KalibrTransform::from_pose(calibrations[i].T_cam_imu * calibrations[i - 1].T_cam_imu.inverse());
  }
  return result;
}

void write_kalibr_camchain_imucam(std::ostream& out, const KalibrCamchain& chain,
                                  const std::vector<CameraImuCalibration>& calibrations) {
  write_kalibr_camchain(out, with_imu_calibration(chain, calibrations));
}

}  // namespace liespline::io
