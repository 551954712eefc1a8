#pragma once
// The list of camera models liespline knows, the one place that names them: a type list (in the
// order of CameraModelKind), names and parameter counts taken from the types, run-time dispatch to
// templated code (visit_camera_model) and CameraIntrinsics, a model chosen at run time.
//
// Names are Kalibr's camera_model / distortion_model pairs, written "camera_model-distortion_model"
// in lists (Kalibr's command-line spelling, e.g. "pinhole-radtan").

#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "liespline/camera/camera_model.hpp"
#include "liespline/camera/double_sphere_projection.hpp"
#include "liespline/camera/equidistant_distortion.hpp"
#include "liespline/camera/extended_unified_projection.hpp"
#include "liespline/camera/no_distortion.hpp"
#include "liespline/camera/omni_projection.hpp"
#include "liespline/camera/pinhole_projection.hpp"
#include "liespline/camera/radtan_distortion.hpp"
#include "liespline/core/errors.hpp"

namespace liespline {

using PinholeCamera = CameraModel<PinholeProjection, NoDistortion>;
using PinholeRadtanCamera = CameraModel<PinholeProjection, RadialTangentialDistortion>;
using PinholeEquidistantCamera = CameraModel<PinholeProjection, EquidistantDistortion>;
using OmniCamera = CameraModel<OmniProjection, NoDistortion>;
using OmniRadtanCamera = CameraModel<OmniProjection, RadialTangentialDistortion>;
using DoubleSphereCamera = CameraModel<DoubleSphereProjection, NoDistortion>;
using ExtendedUnifiedCamera = CameraModel<ExtendedUnifiedProjection, NoDistortion>;

/// The models, one value per entry of CameraModelTypes (same order).
enum class CameraModelKind {
  kPinhole,
  kPinholeRadtan,
  kPinholeEquidistant,
  kOmni,
  kOmniRadtan,
  kDoubleSphere,
  kExtendedUnified,
};

template <class... Models>
struct CameraModelList {
  static constexpr std::size_t size = sizeof...(Models);
  template <class Model>
  static constexpr bool contains = (std::is_same_v<Model, Models> || ...);
  template <std::size_t I>
  using At = std::tuple_element_t<I, std::tuple<Models...>>;
  /// Calls visit.template operator()<Model>() for every model, in order.
  template <class Visit>
  static constexpr void for_each(Visit&& visit) {
    (visit.template operator()<Models>(), ...);
  }
};

using CameraModelTypes = CameraModelList<PinholeCamera, PinholeRadtanCamera, PinholeEquidistantCamera, OmniCamera,
                                         OmniRadtanCamera, DoubleSphereCamera, ExtendedUnifiedCamera>;
static_assert(CameraModelTypes::size == std::size_t(CameraModelKind::kExtendedUnified) + 1,
              "CameraModelKind and CameraModelTypes must list the same models in the same order");

namespace detail {

template <std::size_t I, class Visitor>
decltype(auto) visit_camera_model_at(std::size_t index, Visitor& visitor) {
  using Model = typename CameraModelTypes::template At<I>;
  if constexpr (I + 1 == CameraModelTypes::size) {
    if (index != I) {
      throw InvalidArgument("camera model kind " + std::to_string(index) + " is not one of the " +
                            std::to_string(CameraModelTypes::size) + " models");
    }
    return visitor.template operator()<Model>();
  } else {
    if (index == I) return visitor.template operator()<Model>();
    return visit_camera_model_at<I + 1>(index, visitor);
  }
}

}  // namespace detail

/// Calls visitor.template operator()<Model>() for the model of `kind` and returns what it returns
/// (the same type for every model). InvalidArgument for a value outside the enum (a cast integer).
template <class Visitor>
decltype(auto) visit_camera_model(CameraModelKind kind, Visitor&& visitor) {
  return detail::visit_camera_model_at<0>(std::size_t(kind), visitor);
}

/// Kalibr's camera_model of `kind` ("pinhole", "omni", "ds", "eucm").
inline std::string_view camera_model_name(CameraModelKind kind) {
  return visit_camera_model(kind, []<class Model>() { return Model::kCameraModel; });
}
/// Kalibr's distortion_model of `kind` ("none", "radtan", "equidistant").
inline std::string_view distortion_model_name(CameraModelKind kind) {
  return visit_camera_model(kind, []<class Model>() { return Model::kDistortionModel; });
}
/// "camera_model-distortion_model", e.g. "ds-none".
inline std::string camera_model_kind_name(CameraModelKind kind) {
  return std::string(camera_model_name(kind)) + "-" + std::string(distortion_model_name(kind));
}
inline int intrinsic_count(CameraModelKind kind) {
  return visit_camera_model(kind, []<class Model>() { return Model::kIntrinsicCount; });
}
inline int distortion_count(CameraModelKind kind) {
  return visit_camera_model(kind, []<class Model>() { return Model::kDistortionCount; });
}
inline int parameter_count(CameraModelKind kind) { return intrinsic_count(kind) + distortion_count(kind); }

/// The names of the parameters of `kind` in Kalibr's order, from `first` (inclusive) to `last`
/// (exclusive), as "fu, fv, pu, pv" for messages.
inline std::string parameter_names_text(CameraModelKind kind, int first, int last) {
  return visit_camera_model(kind, [&]<class Model>() {
    std::string text;
    for (int i = first; i < last; ++i) text += (text.empty() ? "" : ", ") + std::string(Model::parameter_name(i));
    return text;
  });
}

/// Every kind, in enum order.
inline std::vector<CameraModelKind> camera_model_kinds() {
  std::vector<CameraModelKind> kinds;
  for (std::size_t i = 0; i < CameraModelTypes::size; ++i) kinds.push_back(CameraModelKind(i));
  return kinds;
}

/// "pinhole-none, pinhole-radtan, ...": the valid pairs for a message.
inline std::string camera_model_kind_names_text() {
  std::string text;
  for (const CameraModelKind kind : camera_model_kinds()) text += (text.empty() ? "" : ", ") + camera_model_kind_name(kind);
  return text;
}

/// The kind of a (camera_model, distortion_model) pair; InvalidArgument listing the valid pairs.
inline CameraModelKind camera_model_kind(std::string_view camera_model, std::string_view distortion_model) {
  for (const CameraModelKind kind : camera_model_kinds()) {
    if (camera_model_name(kind) == camera_model && distortion_model_name(kind) == distortion_model) return kind;
  }
  throw InvalidArgument("camera_model '" + std::string(camera_model) + "' with distortion_model '" +
                        std::string(distortion_model) + "' is not supported; valid pairs (camera_model-distortion_model): " +
                        camera_model_kind_names_text());
}

/// A camera whose model is chosen at run time (read from a file, say).
struct CameraIntrinsics {
  CameraModelKind kind = CameraModelKind::kPinhole;
  /// The intrinsics then the distortion coefficients, in Kalibr's order (see camera_model.hpp).
  std::vector<double> parameters;
  int width = 0;   ///< pixels
  int height = 0;  ///< pixels

  /// InvalidArgument unless the parameters are as many as the model wants and all finite.
  void check_parameters() const {
    const int expected = parameter_count(kind);
    if (int(parameters.size()) != expected) {
      throw InvalidArgument("camera parameters of " + camera_model_kind_name(kind) + ": " +
                            std::to_string(parameters.size()) + " given; the model wants " + std::to_string(expected) +
                            " (" + parameter_names_text(kind, 0, expected) + ")");
    }
    for (std::size_t i = 0; i < parameters.size(); ++i) {
      if (!std::isfinite(parameters[i])) {
        throw InvalidArgument("camera parameter " + parameter_names_text(kind, int(i), int(i) + 1) + " of " +
                              camera_model_kind_name(kind) + " is not finite; it must be a finite number");
      }
    }
  }
  /// check_parameters, and a resolution > 0.
  void check() const {
    check_parameters();
    if (!(width > 0 && height > 0)) {
      throw InvalidArgument("camera resolution " + std::to_string(width) + " x " + std::to_string(height) +
                            " is invalid; width and height must be > 0");
    }
  }

  /// The model's project (double), after check_parameters.
  bool project(const Eigen::Vector3d& point_in_camera, Eigen::Vector2d* pixel) const {
    check_parameters();
    return visit_camera_model(kind, [&]<class Model>() {
      return Model::project(fixed_size_parameters<Model>(), point_in_camera, pixel);
    });
  }
  /// The model's unproject (double), after check_parameters.
  bool unproject(const Eigen::Vector2d& pixel, Eigen::Vector3d* bearing) const {
    check_parameters();
    return visit_camera_model(kind, [&]<class Model>() {
      return Model::unproject(fixed_size_parameters<Model>(), pixel, bearing);
    });
  }
  /// The parameters as the model's fixed-size vector; the count must be checked first.
  template <class Model>
  typename Model::template Parameters<double> fixed_size_parameters() const {
    return Eigen::Map<const typename Model::template Parameters<double>>(parameters.data());
  }
};

}  // namespace liespline
