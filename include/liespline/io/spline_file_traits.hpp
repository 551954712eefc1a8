#pragma once
// How each C++ spline type maps to a SplineDescription and back: one specialisation for
// UniformSpline<G, K> (the group supplies its file name through GroupFileKind) and one for
// SplitSpline<K>. Everything above this header (save/load, the runtime dispatch) is generic.

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "liespline/groups/rn.hpp"
#include "liespline/groups/se3.hpp"
#include "liespline/groups/so3.hpp"
#include "liespline/io/spline_description.hpp"
#include "liespline/spline/split_spline.hpp"
#include "liespline/spline/uniform_spline.hpp"

namespace liespline::io {

/// The file's "group" (and "dim") of a double-precision group.
template <class G>
struct GroupFileKind;
template <>
struct GroupFileKind<SO3d> {
  static constexpr GroupKind group = GroupKind::kSO3;
  static constexpr int dim = 0;
};
template <>
struct GroupFileKind<SE3d> {
  static constexpr GroupKind group = GroupKind::kSE3;
  static constexpr int dim = 0;
};
template <int N>
struct GroupFileKind<Rnd<N>> {
  static constexpr GroupKind group = GroupKind::kRn;
  static constexpr int dim = N;
};

template <class Spline>
struct SplineFileTraits;

namespace detail {

/// Throws FormatError unless the description is of (group, dim, order).
inline void require_kind(const SplineDescription& d, GroupKind group, int dim, int order) {
  validate(d);
  if (d.group != group || d.dim != dim || d.order != order) {
    const auto kind = [](GroupKind g, int n, int k) {
      return std::string(group_name(g)) + (g == GroupKind::kRn ? " dim " + std::to_string(n) : "") +
             " order " + std::to_string(k);
    };
    throw FormatError(d.source + ": holds a spline of " + kind(d.group, d.dim, d.order) +
                      "; the requested type is " + kind(group, dim, order));
  }
}

/// Builds control point m through the group's own check (unit quaternion, finite values) and
/// names the index if it fails.
template <class G>
G control_point(const SplineDescription& d, std::size_t m) {
  try {
    return G::from_parameters(typename G::Parameters(d.control_points[m].head<G::num_parameters>()));
  } catch (const InvalidArgument& e) {
    throw FormatError(d.source + ": control point " + std::to_string(m) + ": " + e.what());
  }
}

/// Runs a spline constructor and prefixes its InvalidArgument (e.g. an int64 overflow of the
/// interval end) with the source.
template <class Construct>
auto construct(const SplineDescription& d, Construct&& construct_spline) {
  try {
    return std::forward<Construct>(construct_spline)();
  } catch (const InvalidArgument& e) {
    throw FormatError(d.source + ": " + e.what());
  }
}

}  // namespace detail

template <LieGroup G, int K>
struct SplineFileTraits<UniformSpline<G, K>> {
  using Spline = UniformSpline<G, K>;
  static constexpr GroupKind group = GroupFileKind<G>::group;
  static constexpr int dim = GroupFileKind<G>::dim;
  static constexpr int order = K;
  static_assert(parameters_per_control_point(group, dim) == G::num_parameters);

  static SplineDescription describe(const Spline& spline) {
    SplineDescription d{group, dim, K, spline.t0_ns(), spline.dt_ns(), {}};
    d.control_points.reserve(spline.num_control_points());
    for (const G& X : spline.control_points()) d.control_points.emplace_back(X.parameters());
    return d;
  }

  static Spline build(const SplineDescription& d) {
    detail::require_kind(d, group, dim, order);
    std::vector<G> points;
    points.reserve(d.control_points.size());
    for (std::size_t m = 0; m < d.control_points.size(); ++m) points.push_back(detail::control_point<G>(d, m));
    return detail::construct(d, [&] { return Spline(d.t0_ns, d.dt_ns, std::move(points)); });
  }
};

template <int K>
struct SplineFileTraits<SplitSpline<K>> {
  using Spline = SplitSpline<K>;
  static constexpr GroupKind group = GroupKind::kR3xSO3;
  static constexpr int dim = 0;
  static constexpr int order = K;

  static SplineDescription describe(const Spline& spline) {
    SplineDescription d{group, dim, K, spline.t0_ns(), spline.dt_ns(), {}};
    d.control_points.reserve(spline.num_control_points());
    for (std::size_t m = 0; m < spline.num_control_points(); ++m) {
      d.control_points.emplace_back(spline.control_point_parameters(m));
    }
    return d;
  }

  /// Control point layout [qx,qy,qz,qw,tx,ty,tz]: the rotation first, then the position.
  static Spline build(const SplineDescription& d) {
    detail::require_kind(d, group, dim, order);
    std::vector<SO3d> rotations;
    std::vector<Eigen::Vector3d> positions;
    rotations.reserve(d.control_points.size());
    positions.reserve(d.control_points.size());
    for (std::size_t m = 0; m < d.control_points.size(); ++m) {
      rotations.push_back(detail::control_point<SO3d>(d, m));
      positions.emplace_back(d.control_points[m].tail<3>());
    }
    return detail::construct(d, [&] { return Spline(d.t0_ns, d.dt_ns, std::move(rotations), positions); });
  }
};

}  // namespace liespline::io
