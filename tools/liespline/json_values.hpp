#pragma once
// The tool's JSON spellings of small values, one place for every report (calibrate, the
// calibration demo, simulate's truth.json): a 3-vector as [x, y, z], a 4 × 4 matrix as four rows,
// an optional number as the number or null. Templated on the JSON type: the reports use
// nlohmann::ordered_json (fields in the order written), truth.json nlohmann::json.

#include <optional>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace liespline::cli {

template <class Json = nlohmann::ordered_json>
Json vector_json(const Eigen::Vector3d& v) {
  return Json::array({v.x(), v.y(), v.z()});
}

template <class Json = nlohmann::ordered_json>
Json matrix_json(const Eigen::Matrix4d& m) {
  Json rows = Json::array();
  for (int r = 0; r < 4; ++r) rows.push_back(Json::array({m(r, 0), m(r, 1), m(r, 2), m(r, 3)}));
  return rows;
}

template <class Json = nlohmann::ordered_json>
Json optional_json(const std::optional<double>& v) {
  return v ? Json(*v) : Json(nullptr);
}

}  // namespace liespline::cli
