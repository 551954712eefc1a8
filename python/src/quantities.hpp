#pragma once
// The named outputs of a vectorised evaluation and of its Jacobians: one enumeration shared by
// every group, with the name Python uses, the time-derivative order it needs and, per group, which
// names are valid. Conventions are the library's (README "Conventions"): quaternions x, y, z, w;
// angular quantities in the body frame unless named world_*; linear ones world-frame derivatives of
// the position unless named body_*; derivatives per second; SE(3) tangents (translation, rotation).

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "liespline/io/spline_description.hpp"

namespace liespline::python {

enum class Quantity : int {
  kQuaternion,               ///< (4,) x, y, z, w
  kRotationMatrix,           ///< (3, 3), body → world
  kRotation,                 ///< Jacobians only: the rotation through its right error Log(R⁻¹R')
  kTranslation,              ///< (3,) position of the body in the world
  kValue,                    ///< (n,) Rn: the point; Jacobians: the whole value (Rn, SE3, R3xSO3)
  kVelocity,                 ///< (n,) Rn
  kAcceleration,             ///< (n,) Rn
  kJerk,                     ///< (n,) Rn
  kAngularVelocity,          ///< (3,) body ω, what a gyroscope measures
  kWorldAngularVelocity,     ///< (3,) R·ω
  kAngularAcceleration,      ///< (3,) body ω̇
  kAngularJerk,              ///< (3,) body ω̈
  kLinearVelocity,           ///< (3,) world ṗ
  kBodyLinearVelocity,       ///< (3,) Rᵀṗ
  kLinearAcceleration,       ///< (3,) world p̈
  kLinearJerk,               ///< (3,) world p⃛
  kSpecificForce,            ///< (3,) Rᵀ(p̈ − g), what an accelerometer measures
  kBodyTwist,                ///< (6,) SE3 body twist ξ = (v, ω)
  kBodyTwistDerivative,      ///< (6,) ξ̇
  kBodyTwistSecondDerivative ///< (6,) ξ̈
};
inline constexpr int kQuantityCount = static_cast<int>(Quantity::kBodyTwistSecondDerivative) + 1;

/// Highest time-derivative order of the spline a quantity (or its Jacobian) needs.
int derivative_order(Quantity q);
std::string_view quantity_name(Quantity q);

/// The names valid for a group, in the order results list them.
std::span<const Quantity> value_quantities(io::GroupKind group);
std::span<const Quantity> jacobian_quantities(io::GroupKind group);
/// The quantities `derivatives=n` stands for: the value and the group's natural derivatives up to n.
std::vector<Quantity> default_quantities(io::GroupKind group, int derivatives);

/// Shape of one sample of a value (without the leading M) and rows of a Jacobian block.
std::vector<std::size_t> value_shape(Quantity q, io::GroupKind group, int dim);
int jacobian_rows(Quantity q, io::GroupKind group, int dim);
/// Columns of a Jacobian block: the tangent of one control point (SO3 3, SE3 and R3xSO3 6, Rn n).
int tangent_dof(io::GroupKind group, int dim);

/// Parses a name; throws InvalidArgument naming it and listing the valid names for the group.
Quantity parse_value_quantity(std::string_view name, io::GroupKind group);
Quantity parse_jacobian_quantity(std::string_view name, io::GroupKind group);

/// Where the kernels write: one C-contiguous float64 buffer per requested quantity (nullptr when
/// not requested), values of shape (M, value_shape), Jacobians (M, K, rows, dof).
struct OutputBuffers {
  std::array<double*, kQuantityCount> values{};
  std::array<double*, kQuantityCount> jacobians{};
  std::array<int, kQuantityCount> jacobian_rows{};  ///< rows of a block, per quantity
  int jacobian_dof = 0;                             ///< columns of a block: tangent_dof
  int rn_dim = 0;                                   ///< n of an Rn spline
  std::int64_t* first_index = nullptr;              ///< (M,) control point of Jacobian block 0
  double* value(Quantity q) const { return values[static_cast<int>(q)]; }
  double* jacobian(Quantity q) const { return jacobians[static_cast<int>(q)]; }
};

}  // namespace liespline::python
