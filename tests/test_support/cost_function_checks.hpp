#pragma once
// Checks of a residual definition through Ceres: its analytic and autodiff cost functions agree
// (residual to 1e-12, Jacobians in the tangent space to ~1e-9 relative), and both agree with a
// central difference on the manifold of every block.
//
// The autodiff side is the dynamic twin (one Jet size for every residual, what the fitter uses),
// by default; Autodiff::kNone leaves it out (see autodiff_twin_for in residual_test_helpers.hpp): the fixed-size twin instantiates a Jet as wide as each residual's parameters, which
// doubled these tests' compile time and memory (460 s and 5.9 GB for test_imu_residuals at -O3,
// against 222 s and 3.0 GB). expect_consistent<Autodiff::kFixedSize> checks the fixed-size twin; a few residuals
// per file use it, since the adapter is the same for all of them.

#include <algorithm>
#include <array>
#include <memory>
#include <optional>
#include <random>
#include <utility>
#include <vector>

#include <ceres/crs_matrix.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <gtest/gtest.h>

#include <Eigen/Core>

#include "liespline/optimisation/fitting/dynamic_autodiff.hpp"
#include "liespline/optimisation/lie_group_manifold.hpp"
#include "liespline/optimisation/residuals/cost_functions.hpp"
#include "test_support/manifold_fd.hpp"

namespace liespline::test {

using DynamicMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Parameter blocks and their manifolds for a residual's layout: LieGroupManifold<G> for
/// every block unless overridden.
struct Blocks {
  std::vector<std::vector<double>> values;
  std::vector<std::shared_ptr<const ceres::Manifold>> manifolds;

  std::vector<const double*> pointers() const {
    std::vector<const double*> p;
    for (const auto& v : values) p.push_back(v.data());
    return p;
  }
};

/// Random blocks for a layout: group blocks as Exp of random tangents (scale 0.6), vectors
/// uniform in [−0.5, 0.5].
template <class Layout>
Blocks random_blocks(std::mt19937& rng) {
  Blocks b;
  Layout::for_each([&]<int, class G>() {
    const G X = random_element<G>(rng, 0.6);
    const auto p = X.parameters();
    b.values.emplace_back(p.data(), p.data() + p.size());
    b.manifolds.push_back(std::make_shared<LieGroupManifold<G>>());
  });
  return b;
}

struct Evaluation {
  Eigen::VectorXd residual;
  std::vector<DynamicMatrix> tangent_jacobians;  // per block, J_ambient · PlusJacobian
};

inline Evaluation evaluate(const ceres::CostFunction& cost, const Blocks& blocks) {
  const int n = cost.num_residuals();
  const auto& sizes = cost.parameter_block_sizes();
  Evaluation out;
  out.residual.resize(n);
  std::vector<DynamicMatrix> ambient;
  std::vector<double*> jacobians;
  for (int size : sizes) ambient.emplace_back(n, size);
  for (auto& a : ambient) jacobians.push_back(a.data());
  const auto p = blocks.pointers();
  EXPECT_TRUE(cost.Evaluate(p.data(), out.residual.data(), jacobians.data()));
  for (std::size_t b = 0; b < sizes.size(); ++b) {
    const auto& manifold = *blocks.manifolds[b];
    DynamicMatrix plus(manifold.AmbientSize(), manifold.TangentSize());
    EXPECT_TRUE(manifold.PlusJacobian(blocks.values[b].data(), plus.data()));
    out.tangent_jacobians.push_back(ambient[b] * plus);
  }
  return out;
}

/// Central difference of the residual along each tangent direction of each block, with step
/// steps[b] in block b (1e-6 for blocks without one).
inline std::vector<DynamicMatrix> numeric_tangent_jacobians(const ceres::CostFunction& cost, const Blocks& blocks,
                                                            const std::vector<double>& steps = {}) {
  const int n = cost.num_residuals();
  std::vector<DynamicMatrix> out;
  for (std::size_t b = 0; b < blocks.values.size(); ++b) {
    const double h = b < steps.size() ? steps[b] : 1e-6;
    const auto& manifold = *blocks.manifolds[b];
    DynamicMatrix J(n, manifold.TangentSize());
    for (int i = 0; i < manifold.TangentSize(); ++i) {
      Eigen::VectorXd r[2];
      for (int side = 0; side < 2; ++side) {
        Blocks moved = blocks;
        Eigen::VectorXd delta = Eigen::VectorXd::Zero(manifold.TangentSize());
        delta[i] = side == 0 ? -h : h;
        EXPECT_TRUE(manifold.Plus(blocks.values[b].data(), delta.data(), moved.values[b].data()));
        r[side].resize(n);
        const auto p = moved.pointers();
        EXPECT_TRUE(cost.Evaluate(p.data(), r[side].data(), nullptr));
      }
      J.col(i) = (r[1] - r[0]) / (2 * h);
    }
    out.push_back(J);
  }
  return out;
}

/// Cost ½‖r‖², gradient Jᵀr and Gauss–Newton matrix JᵀJ (tangent, dense) of a problem that `add`
/// fills with residual blocks over copies of `blocks` (with their manifolds), at their values.
struct NormalEquations {
  double cost = 0.0;
  Eigen::VectorXd gradient;
  Eigen::MatrixXd information;
};
template <class Add>
NormalEquations problem_normal_equations(const Blocks& blocks, Add&& add) {
  Blocks copies = blocks;
  ceres::Problem::Options options;
  options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(options);
  std::vector<double*> pointers;
  for (auto& v : copies.values) pointers.push_back(v.data());
  add(problem, pointers);
  for (std::size_t b = 0; b < pointers.size(); ++b) {
    problem.SetManifold(pointers[b], const_cast<ceres::Manifold*>(copies.manifolds[b].get()));
  }
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.parameter_blocks = pointers;
  NormalEquations n;
  std::vector<double> gradient;
  ceres::CRSMatrix crs;
  EXPECT_TRUE(problem.Evaluate(evaluate, &n.cost, nullptr, &gradient, &crs));
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int row = 0; row < crs.num_rows; ++row) {
    for (int k = crs.rows[row]; k < crs.rows[row + 1]; ++k) J(row, crs.cols[k]) = crs.values[k];
  }
  n.gradient = Eigen::Map<const Eigen::VectorXd>(gradient.data(), Eigen::Index(gradient.size()));
  n.information = J.transpose() * J;
  return n;
}

/// Cost and gradient alone (the losses and cost functions `add` passes: losses and manifolds are
/// not owned by the problem, DO_NOT_TAKE_OWNERSHIP; cost functions are).
template <class Add>
std::pair<double, std::vector<double>> problem_cost_and_gradient(const Blocks& blocks, Add&& add) {
  const NormalEquations n = problem_normal_equations(blocks, add);
  return {n.cost, std::vector<double>(n.gradient.data(), n.gradient.data() + n.gradient.size())};
}

/// The autodiff twin an expect_consistent call compares with; kNone checks the analytic
/// Jacobians against central differences only.
enum class Autodiff { kDynamic, kFixedSize, kNone };

/// The checks of the file comment, for one residual at one set of blocks.
/// The twin is a template argument so that only the chosen one is instantiated. `steps` are the
/// central differences' steps per block (numeric_tangent_jacobians).
template <Autodiff Twin = Autodiff::kDynamic, ResidualDefinition Residual>
void expect_consistent(const Residual& residual, const Blocks& blocks, const std::vector<double>& steps = {}) {
  const auto analytic = make_analytic_cost_function(residual);
  ASSERT_EQ(analytic->parameter_block_sizes().size(), blocks.values.size());
  const Evaluation a = evaluate(*analytic, blocks);
  const double residual_scale = std::max(1.0, a.residual.cwiseAbs().maxCoeff());
  std::optional<Evaluation> d;
  if constexpr (Twin != Autodiff::kNone) {
    const auto autodiff = [&] {
      if constexpr (Twin == Autodiff::kDynamic) return make_dynamic_autodiff_cost_function(residual);
      else return make_autodiff_cost_function(residual);
    }();
    d = evaluate(*autodiff, blocks);
    EXPECT_TRUE(matrices_near(a.residual, d->residual, 0.0, 1e-12 * residual_scale)) << "residual";
  }
  // Without Jacobians the analytic cost function takes the templated path; it must agree too.
  Eigen::VectorXd plain(a.residual.size());
  const auto p = blocks.pointers();
  ASSERT_TRUE(analytic->Evaluate(p.data(), plain.data(), nullptr));
  EXPECT_TRUE(matrices_near(plain, a.residual, 0.0, 1e-12 * residual_scale)) << "residual without Jacobians";
  const auto numeric = numeric_tangent_jacobians(*analytic, blocks, steps);
  for (std::size_t b = 0; b < blocks.values.size(); ++b) {
    const double scale = std::max(1.0, a.tangent_jacobians[b].cwiseAbs().maxCoeff());
    if (d) {
      EXPECT_TRUE(matrices_near(a.tangent_jacobians[b], d->tangent_jacobians[b], 1e-9, 1e-9 * scale))
          << "analytic vs autodiff, block " << b;
    }
    EXPECT_TRUE(matrices_near(a.tangent_jacobians[b], numeric[b], 1e-6, 1e-7 * scale))
        << "analytic vs numeric, block " << b;
    // A block whose Jacobian is zero would pass trivially; every block must matter.
    EXPECT_GT(a.tangent_jacobians[b].cwiseAbs().maxCoeff(), 1e-8) << "block " << b << " has no effect";
  }
}

}  // namespace liespline::test
