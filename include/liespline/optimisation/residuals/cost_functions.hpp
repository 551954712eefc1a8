#pragma once
// One residual definition, two Ceres cost functions:
//
//   make_analytic_cost_function(residual)   analytic Jacobians from include/liespline/jacobians
//   make_autodiff_cost_function(residual)   ceres::AutoDiffCostFunction over the same definition
//
// A residual definition R provides
//   static constexpr int kResiduals;
//   using Layout = BlockLayout<...>;                         // its parameter blocks
//   template <class T> bool operator()(const T* const* parameters, T* residual) const;
//   bool evaluate_with_jacobians(const double* const* parameters, double* residual,
//                                TangentJacobian<R>& jacobian) const;
// operator() is the residual itself, for doubles and ceres::Jet alike; control points are read
// with G::from_parameters, so autodiff differentiates with respect to the ambient parameters
// and Ceres applies the manifold. evaluate_with_jacobians returns the Jacobian with respect to
// the blocks' tangents (right perturbation); the analytic cost function hands Ceres
//   J_ambient = J_tangent · minus_jacobian(block),
// which Ceres multiplies by PlusJacobian: minus_jacobian is a left inverse of plus_jacobian, so
// this recovers J_tangent exactly. R^n blocks (biases, gravity, τ) have identity minus
// Jacobians, so a ceres::SphereManifold on the gravity block works unchanged.
//
// Exceptions never leave Evaluate: a liespline::Error (e.g. a parameter block that is not a
// valid group element) makes it return false.

#include <cstddef>
#include <memory>
#include <tuple>
#include <type_traits>
#include <utility>

#include <ceres/autodiff_cost_function.h>
#include <ceres/sized_cost_function.h>

#include <Eigen/Core>

#include "liespline/core/errors.hpp"
#include "liespline/optimisation/residuals/block_layout.hpp"

namespace liespline {

template <class R>
using TangentJacobian = Eigen::Matrix<double, R::kResiduals, R::Layout::tangent_size>;

template <class R>
concept ResidualDefinition = requires(const R& r, const double* const* p, double* out,
                                      TangentJacobian<R>& J) {
  { R::kResiduals } -> std::convertible_to<int>;
  { r(p, out) } -> std::same_as<bool>;
  { r.evaluate_with_jacobians(p, out, J) } -> std::same_as<bool>;
};

namespace detail {

template <int Residuals, class Layout>
struct SizedCostFunctionFor;
template <int Residuals, class... Blocks>
struct SizedCostFunctionFor<Residuals, BlockLayout<Blocks...>> {
  using type = ceres::SizedCostFunction<Residuals, Blocks::num_parameters...>;
};

template <class Functor, int Residuals, class Layout>
struct AutoDiffCostFunctionFor;
template <class Functor, int Residuals, class... Blocks>
struct AutoDiffCostFunctionFor<Functor, Residuals, BlockLayout<Blocks...>> {
  using type = ceres::AutoDiffCostFunction<Functor, Residuals, Blocks::num_parameters...>;
};

// Ceres stores Jacobians row-major; a 1-column matrix must be column-major in Eigen.
template <int Rows, int Cols>
using CeresJacobian = Eigen::Matrix<double, Rows, Cols, (Cols == 1 ? Eigen::ColMajor : Eigen::RowMajor)>;

template <class F>
bool without_exceptions(F&& f) {
  try {
    return f();
  } catch (const Error&) {
    return false;
  }
}

}  // namespace detail

template <ResidualDefinition Residual>
class AnalyticCostFunction final
    : public detail::SizedCostFunctionFor<Residual::kResiduals, typename Residual::Layout>::type {
  using Layout = typename Residual::Layout;
  static constexpr int kResiduals = Residual::kResiduals;

 public:
  explicit AnalyticCostFunction(Residual residual) : residual_(std::move(residual)) {}
  const Residual& residual() const { return residual_; }

  bool Evaluate(const double* const* parameters, double* residuals, double** jacobians) const override {
    return detail::without_exceptions([&] {
      if (jacobians == nullptr) return residual_(parameters, residuals);
      TangentJacobian<Residual> J;
      if (!residual_.evaluate_with_jacobians(parameters, residuals, J)) return false;
      Layout::for_each([&]<int b, class G>() {
        if (jacobians[b] == nullptr) return;
        const G X = G::from_parameters_projected(Eigen::Map<const typename G::Parameters>(parameters[b]));
        Eigen::Map<detail::CeresJacobian<kResiduals, G::num_parameters>> ambient(jacobians[b]);
        ambient = J.template middleCols<G::DoF>(Layout::tangent_offsets[b]) * X.minus_jacobian();
      });
      return true;
    });
  }

 private:
  Residual residual_;
};

/// Adapts a residual definition to the functor signature of ceres::AutoDiffCostFunction,
/// operator()(const T* block_0, …, const T* block_n, T* residual).
template <ResidualDefinition Residual>
struct AutoDiffResidual {
  Residual residual;

  template <class... Pointers>
  bool operator()(Pointers... pointers) const {
    constexpr std::size_t kBlocks = sizeof...(Pointers) - 1;
    using T = std::remove_pointer_t<std::tuple_element_t<kBlocks, std::tuple<Pointers...>>>;
    const auto args = std::make_tuple(pointers...);
    return detail::without_exceptions([&] {
      return [&]<std::size_t... I>(std::index_sequence<I...>) {
        const T* blocks[] = {std::get<I>(args)...};
        return residual(static_cast<const T* const*>(blocks), std::get<kBlocks>(args));
      }(std::make_index_sequence<kBlocks>{});
    });
  }
};

template <ResidualDefinition Residual>
std::unique_ptr<ceres::CostFunction> make_analytic_cost_function(Residual residual) {
  return std::make_unique<AnalyticCostFunction<Residual>>(std::move(residual));
}

template <ResidualDefinition Residual>
std::unique_ptr<ceres::CostFunction> make_autodiff_cost_function(Residual residual) {
  using Functor = AutoDiffResidual<Residual>;
  using CostFunction =
      typename detail::AutoDiffCostFunctionFor<Functor, Residual::kResiduals, typename Residual::Layout>::type;
  return std::make_unique<CostFunction>(new Functor{std::move(residual)});
}

}  // namespace liespline
