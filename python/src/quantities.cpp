#include "quantities.hpp"

#include "liespline/core/errors.hpp"

namespace liespline::python {

namespace {

using enum Quantity;
using io::GroupKind;

struct QuantityInfo {
  std::string_view name;
  int derivative;  // time-derivative order needed
};

// Indexed by Quantity.
constexpr std::array<QuantityInfo, kQuantityCount> kInfo = {{
    {"quaternion", 0},
    {"rotation_matrix", 0},
    {"rotation", 0},
    {"translation", 0},
    {"value", 0},
    {"velocity", 1},
    {"acceleration", 2},
    {"jerk", 3},
    {"angular_velocity", 1},
    {"world_angular_velocity", 1},
    {"angular_acceleration", 2},
    {"angular_jerk", 3},
    {"linear_velocity", 1},
    {"body_linear_velocity", 1},
    {"linear_acceleration", 2},
    {"linear_jerk", 3},
    {"specific_force", 2},
    {"body_twist", 1},
    {"body_twist_derivative", 2},
    {"body_twist_second_derivative", 3},
}};

constexpr Quantity kSO3Values[] = {kQuaternion, kRotationMatrix, kAngularVelocity, kWorldAngularVelocity,
                                   kAngularAcceleration, kAngularJerk};
constexpr Quantity kSE3Values[] = {kQuaternion, kRotationMatrix, kTranslation, kAngularVelocity,
                                   kWorldAngularVelocity, kAngularAcceleration, kAngularJerk,
                                   kLinearVelocity, kBodyLinearVelocity, kLinearAcceleration, kLinearJerk,
                                   kSpecificForce, kBodyTwist, kBodyTwistDerivative,
                                   kBodyTwistSecondDerivative};
constexpr Quantity kSplitValues[] = {kQuaternion, kRotationMatrix, kTranslation, kAngularVelocity,
                                     kWorldAngularVelocity, kAngularAcceleration, kAngularJerk,
                                     kLinearVelocity, kBodyLinearVelocity, kLinearAcceleration,
                                     kLinearJerk, kSpecificForce};
constexpr Quantity kRnValues[] = {kValue, kVelocity, kAcceleration, kJerk};

constexpr Quantity kSO3Jacobians[] = {kRotation, kAngularVelocity, kAngularAcceleration, kAngularJerk};
// The joint SE(3) model has no linear-jerk Jacobian in the C++ layer (pose_jacobians.hpp).
constexpr Quantity kSE3Jacobians[] = {kValue, kRotation, kTranslation, kAngularVelocity,
                                      kAngularAcceleration, kAngularJerk, kLinearVelocity,
                                      kLinearAcceleration, kSpecificForce, kBodyTwist,
                                      kBodyTwistDerivative, kBodyTwistSecondDerivative};
constexpr Quantity kSplitJacobians[] = {kValue, kRotation, kTranslation, kAngularVelocity,
                                        kAngularAcceleration, kAngularJerk, kLinearVelocity,
                                        kLinearAcceleration, kLinearJerk, kSpecificForce};

std::string valid_names(std::span<const Quantity> valid) {
  std::string names;
  for (const Quantity q : valid) names += (names.empty() ? "" : ", ") + std::string(quantity_name(q));
  return names;
}

Quantity parse_in(std::string_view name, std::span<const Quantity> valid, io::GroupKind group,
                  const char* what) {
  for (const Quantity q : valid) {
    if (quantity_name(q) == name) return q;
  }
  throw InvalidArgument("unknown " + std::string(what) + " '" + std::string(name) + "' for a " +
                        std::string(io::group_name(group)) + " spline; valid: " + valid_names(valid));
}

}  // namespace

int derivative_order(Quantity q) { return kInfo[static_cast<int>(q)].derivative; }
std::string_view quantity_name(Quantity q) { return kInfo[static_cast<int>(q)].name; }

std::span<const Quantity> value_quantities(GroupKind group) {
  switch (group) {
    case GroupKind::kSO3: return kSO3Values;
    case GroupKind::kSE3: return kSE3Values;
    case GroupKind::kR3xSO3: return kSplitValues;
    case GroupKind::kRn: return kRnValues;
  }
  return {};
}

std::span<const Quantity> jacobian_quantities(GroupKind group) {
  switch (group) {
    case GroupKind::kSO3: return kSO3Jacobians;
    case GroupKind::kSE3: return kSE3Jacobians;
    case GroupKind::kR3xSO3: return kSplitJacobians;
    case GroupKind::kRn: return kRnValues;
  }
  return {};
}

std::vector<Quantity> default_quantities(GroupKind group, int derivatives) {
  std::vector<Quantity> out;
  for (const Quantity q : value_quantities(group)) {
    // The value and the group's own derivative series: body ω… for rotations, world ṗ… for
    // positions, ṗ… for Rn (world angular velocity, body linear velocity, specific force and the
    // SE(3) twist only on request).
    const bool natural = q == kQuaternion || q == kTranslation || q == kValue || q == kVelocity ||
                         q == kAcceleration || q == kJerk || q == kAngularVelocity ||
                         q == kAngularAcceleration || q == kAngularJerk || q == kLinearVelocity ||
                         q == kLinearAcceleration || q == kLinearJerk;
    if (natural && derivative_order(q) <= derivatives) out.push_back(q);
  }
  return out;
}

std::vector<std::size_t> value_shape(Quantity q, GroupKind /*group*/, int dim) {
  switch (q) {
    case kQuaternion: return {4};
    case kRotationMatrix: return {3, 3};
    case kValue:
    case kVelocity:
    case kAcceleration:
    case kJerk: return {static_cast<std::size_t>(dim)};
    case kBodyTwist:
    case kBodyTwistDerivative:
    case kBodyTwistSecondDerivative: return {6};
    default: return {3};
  }
}

int jacobian_rows(Quantity q, GroupKind group, int dim) {
  switch (q) {
    case kValue: return group == GroupKind::kRn ? dim : 6;
    case kVelocity:
    case kAcceleration:
    case kJerk: return dim;
    case kBodyTwist:
    case kBodyTwistDerivative:
    case kBodyTwistSecondDerivative: return 6;
    default: return 3;
  }
}

int tangent_dof(GroupKind group, int dim) {
  switch (group) {
    case GroupKind::kSO3: return 3;
    case GroupKind::kSE3:
    case GroupKind::kR3xSO3: return 6;
    case GroupKind::kRn: return dim;
  }
  return 0;
}

Quantity parse_value_quantity(std::string_view name, GroupKind group) {
  return parse_in(name, value_quantities(group), group, "quantity");
}
Quantity parse_jacobian_quantity(std::string_view name, GroupKind group) {
  return parse_in(name, jacobian_quantities(group), group, "Jacobian");
}

}  // namespace liespline::python
