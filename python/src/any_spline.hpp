#pragma once
// The type-erased spline behind every Python spline object. Python knows the order (and the Rn
// dim) only at run time; the C++ spline types know them at compile time. The runtime →
// compile-time dispatch happens once, when a spline is built (make_spline); afterwards each call
// is one virtual call into a SplineModel<Spline> (spline_model.hpp) whose loop over the M
// timestamps is fully typed. Spline objects are immutable, so evaluations may run without the GIL
// and on several threads.

#include <cstddef>
#include <memory>
#include <span>

#include <Eigen/Core>

#include "liespline/core/time.hpp"
#include "liespline/io/spline_description.hpp"
#include "quantities.hpp"

namespace liespline::python {

/// What one vectorised evaluation computes and where it writes.
struct EvaluationPlan {
  int derivative_level = 0;  ///< highest time derivative any requested value needs, 0 … 3
  int jacobian_level = -1;   ///< highest derivative order of a requested Jacobian; −1: none
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();  ///< world g, for the specific force
  OutputBuffers out;
};

class AnySpline {
 public:
  virtual ~AnySpline() = default;
  virtual io::GroupKind group() const = 0;
  virtual int dim() const = 0;  ///< n for Rn, 0 otherwise
  virtual int order() const = 0;
  virtual TimeNs t0_ns() const = 0;
  virtual TimeNs dt_ns() const = 0;
  virtual TimeNs t_min_ns() const = 0;
  virtual TimeNs t_max_ns() const = 0;
  virtual std::size_t num_control_points() const = 0;
  /// Group, order, knots and control-point parameters, as a spline file holds them.
  virtual io::SplineDescription describe() const = 0;
  /// Evaluates at every time (each inside [t_min, t_max]; the caller checks) into plan.out,
  /// splitting the times over `threads` threads.
  virtual void evaluate(std::span<const TimeNs> times, const EvaluationPlan& plan, int threads) const = 0;
};

using SplinePtr = std::shared_ptr<const AnySpline>;

/// How a description's errors are reported: as the C++ constructors report them (InvalidArgument,
/// InvalidControlPoint naming the index) for arrays from Python, as the file layer does
/// (io::FormatError naming the source) for files.
enum class Origin { kArrays, kFile };

/// Builds the spline a description holds. Throws InvalidArgument for an order outside
/// [kMinLoadableOrder, kMaxLoadableOrder] or an Rn dim outside [kMinLoadableRnDim, kMaxLoadableRnDim].
SplinePtr make_spline(const io::SplineDescription& description, Origin origin);

// The factories of the spline types, each explicitly instantiated in its own translation unit
// (so3_spline.cpp, se3_spline.cpp, split_spline.cpp, rn_spline_*.cpp: the builds parallelise).
/// UniformSpline<Group, order> for Group = SO3d, SE3d, and Rnd<3>, Rnd<6>: R^n for the dims
/// n ≤ 3 and 4 … 6, evaluated with zero-padded control points (bit for bit the R^n results;
/// spline_model.hpp).
template <class Group>
SplinePtr make_uniform_spline(const io::SplineDescription& description, Origin origin);
SplinePtr make_split_spline(const io::SplineDescription& description, Origin origin);

}  // namespace liespline::python
