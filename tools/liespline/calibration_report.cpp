#include "calibration_report.hpp"

#include <optional>
#include <ostream>
#include <string>

#include "liespline/optimisation/fit_choice_names.hpp"
#include "json_values.hpp"
#include "output_set.hpp"
#include "plot_script.hpp"
#include "sample_csv.hpp"

namespace liespline::cli {
namespace {

using json = nlohmann::ordered_json;

// The files write_calibration_plots puts into its directory: the tables, then the script's figures.
constexpr const char* kPlotFiles[] = {"calibration_corners.csv", "calibration_report.json", "reprojection_time.png",
                                      "reprojection_image.png", "imu.png"};

/// SE3 as translation, quaternion (x, y, z, w) and the 4x4 matrix.
json se3_json(const SE3d& T) {
  const Eigen::Vector4d q = T.rotation().parameters();
  return {{"translation", vector_json(T.translation())},
          {"quaternion", json::array({q[0], q[1], q[2], q[3]})},
          {"matrix", matrix_json(T.matrix())}};
}

/// The camera's intrinsics: model names, parameter names and values (Kalibr's order), and their σ.
json intrinsics_json(const CalibratedCamera& c) {
  const CameraIntrinsics& k = c.intrinsics;
  json names = json::array();
  for (std::size_t i = 0; i < k.parameters.size(); ++i) names.push_back(parameter_names_text(k.kind, int(i), int(i) + 1));
  return {{"camera_model", std::string(camera_model_name(k.kind))},
          {"distortion_model", std::string(distortion_model_name(k.kind))},
          {"parameter_names", names},
          {"parameters", k.parameters},
          {"sigma", c.intrinsics_sigma ? json(*c.intrinsics_sigma) : json(nullptr)},
          {"pixel_sigma", c.intrinsics_pixel_uncertainty
                              ? json{{"max_px", c.intrinsics_pixel_uncertainty->max_sigma_px},
                                     {"at_pixel", json::array({c.intrinsics_pixel_uncertainty->at_pixel.x(),
                                                               c.intrinsics_pixel_uncertainty->at_pixel.y()})}}
                              : json(nullptr)}};
}

json residual_rms_json(const SensorResidualRms& s) {
  return {{"sensor", s.sensor},
          {"unit", s.unit},
          {"count", s.count},
          {"rms", vector_json(s.rms)},
          {"sigma", vector_json(s.sigma)},
          {"normalised_rms", vector_json(s.normalised_rms)},
          {"lag1_correlation", vector_json(s.lag1_correlation)},
          {"normalised_robust_scale", vector_json(s.normalised_robust_scale)},
          {"outlier_fraction", s.outlier_fraction},
          {"sigma_scale", s.sigma_scale}};
}

void write_corner_table(std::ostream& out, const CameraImuCalibrationResult& r) {
  out << "camera,t_s,corner_id,u,v,error_u,error_v\n";
  std::string line;
  for (std::size_t c = 0; c < r.cameras.size(); ++c) {
    for (const CornerError& e : r.cameras[c].corner_errors) {
      line = std::to_string(c) + ",";
      append_number(line, ns_to_seconds(e.t_ns - r.t_min_ns));
      line += "," + std::to_string(e.corner_id) + ",";
      append_number(line, e.pixel.x());
      line += ',';
      append_number(line, e.pixel.y());
      line += ',';
      append_number(line, e.error_px.x());
      line += ',';
      append_number(line, e.error_px.y());
      out << line << "\n";
    }
  }
}

}  // namespace

/// The result as JSON, keyed by the result's field names.
json calibration_result_json(const CameraImuCalibrationResult& r) {
  json cameras = json::array();
  for (const CalibratedCamera& c : r.cameras) {
    json sigma = nullptr;
    if (c.camera_from_imu_sigma) {
      const Eigen::Matrix<double, 6, 1>& s = *c.camera_from_imu_sigma;
      sigma = {{"translation", vector_json(s.head<3>())}, {"rotation", vector_json(s.tail<3>())}};
    }
    cameras.push_back({{"camera_from_imu", se3_json(c.camera_from_imu)},
                       {"initial_camera_from_imu", se3_json(c.initial_camera_from_imu)},
                       {"camera_from_imu_sigma", sigma},
                       {"time_offset_s", c.time_offset_s},
                       {"initial_time_offset_s", c.initial_time_offset_s},
                       {"time_offset_sigma_s", optional_json(c.time_offset_sigma_s)},
                       {"intrinsics", intrinsics_json(c)},
                       {"frames", c.frames},
                       {"frames_used", c.frames_used},
                       {"frames_rejected", c.frames_rejected},
                       {"frames_outside", c.frames_outside},
                       {"corners", c.corners},
                       {"reprojection_rms_px", c.reprojection_rms_px},
                       {"outliers", c.outliers}});
  }
  json residuals = json::array();
  for (const SensorResidualRms& s : r.imu_residual_rms) residuals.push_back(residual_rms_json(s));
  json warnings = json::array();
  for (const FitWarning& w : r.warnings) warnings.push_back({{"sensor", w.sensor}, {"message", w.message}});
  // A bias spline as its knots and control points (Rn, dim 3, order kBiasSplineOrder).
  const auto spline_json = [](const std::optional<io::SplineDescription>& spline) -> json {
    if (!spline) return nullptr;
    json points = json::array();
    for (const Eigen::VectorXd& p : spline->control_points) points.push_back({p[0], p[1], p[2]});
    return {{"order", spline->order}, {"t0_ns", spline->t0_ns}, {"dt_ns", spline->dt_ns}, {"control_points", points}};
  };
  return {{"cameras", cameras},
          {"gyroscope_bias", vector_json(r.gyroscope_bias)},
          {"accelerometer_bias", vector_json(r.accelerometer_bias)},
          {"gyroscope_bias_spline", spline_json(r.gyroscope_bias_spline)},
          {"accelerometer_bias_spline", spline_json(r.accelerometer_bias_spline)},
          {"gravity", vector_json(r.gravity)},
          {"gyroscope_normalised_rms", r.gyroscope_normalised_rms},
          {"accelerometer_normalised_rms", r.accelerometer_normalised_rms},
          {"imu_residual_rms", residuals},
          {"warnings", warnings},
          {"imu_samples", r.imu_samples},
          {"t_min_ns", r.t_min_ns},
          {"t_max_ns", r.t_max_ns},
          {"dt_ns", r.dt_ns},
          {"num_control_points", r.num_control_points},
          {"iterations", r.iterations},
          {"solves", r.solves},
          {"initial_cost", r.initial_cost},
          {"final_cost", r.final_cost},
          {"termination", r.termination},
          {"converged", r.converged},
          {"initialisation_time_s", r.initialisation_time_s},
          {"solve_time_s", r.solve_time_s},
          {"covariance_time_s", r.covariance_time_s},
          {"jacobian_evaluation_time_s", r.jacobian_evaluation_time_s},
          {"residual_evaluation_time_s", r.residual_evaluation_time_s},
          {"linear_solver_time_s", r.linear_solver_time_s}};
}

/// The options the calibration ran with, keyed by CameraImuCalibrationOptions' field names.
json calibration_options_json(const CameraImuCalibrationOptions& o) {
  return {{"model", std::string(to_name(o.model))},
          {"order", o.order},
          {"knot_spacing_ns", o.knot_spacing_ns},
          {"pixel_sigma_px", o.pixel_sigma_px},
          {"huber", o.huber},
          {"huber_scale", o.huber_scale},
          {"min_frames", o.min_frames},
          {"max_time_offset_s", o.max_time_offset_s},
          {"min_excitation_rad_s", o.min_excitation_rad_s},
          {"bias_model", std::string(to_name(o.bias_model))},
          {"bias_knot_spacing_ns", o.bias_knot_spacing_ns},
          {"estimate_intrinsics", o.estimate_intrinsics},
          {"jacobians", std::string(to_name(o.jacobians))},
          {"threads", o.threads},
          {"max_iterations", o.max_iterations},
          {"function_tolerance", o.function_tolerance},
          {"gradient_tolerance", o.gradient_tolerance},
          {"parameter_tolerance", o.parameter_tolerance},
          {"compute_covariance", o.compute_covariance},
          {"covariance_algorithm", o.covariance_algorithm == CovarianceAlgorithm::kCeresSparseQR
                                       ? "ceres_sparse_qr"
                                       : "marginal_information"}};
}

std::vector<OutputPath> calibration_plot_output_paths(const std::string& option, const std::filesystem::path& directory) {
  std::vector<OutputPath> outputs = {{option, directory, OutputPath::Kind::kDirectory}};
  for (const char* name : kPlotFiles) outputs.push_back({option, directory / name, OutputPath::Kind::kFileInNewDirectories});
  return outputs;
}

void write_calibration_plots(const std::filesystem::path& directory, json report,
                             const CameraImuCalibrationResult& result, double pixel_sigma_px) {
  create_output_directory(directory, "--plot: ");
  OutputSet tables;
  write_corner_table(tables.add(directory / "calibration_corners.csv"), result);
  for (std::size_t c = 0; c < result.cameras.size(); ++c) {
    const CameraIntrinsics& intrinsics = result.cameras[c].intrinsics;
    report["result"]["cameras"][c]["resolution"] = {intrinsics.width, intrinsics.height};
    report["result"]["cameras"][c]["pixel_sigma_px"] = pixel_sigma_px;
  }
  tables.add(directory / "calibration_report.json") << report.dump(2) << "\n";
  tables.commit();
  run_plot_script(directory, kCalibrationPlotScript);
}

}  // namespace liespline::cli
