#pragma once
/// @file
/// The reference solver: Ceres solves a window snapshot in full (every factor re-linearised every
/// iteration until convergence), with the same factors (the autodiff functors of factors.hpp),
/// the same robust loss (ceres::HuberLoss / CauchyLoss with the same scale) and the same
/// marginalisation prior as a fixed linear factor. Used by the tests (agreement with the
/// incremental solver) and the benchmarks (what a non-incremental implementation costs).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mmeloc/optimizer/incremental_solver.hpp"

namespace mmeloc::optimizer {

struct CeresWindowOptions {
  enum class LinearSolver { SparseNormalCholesky, DenseNormalCholesky, DenseQr };
  LinearSolver linear_solver = LinearSolver::SparseNormalCholesky;
  int max_iterations = 100;
  double function_tolerance = 1e-16;
  double gradient_tolerance = 1e-16;
  double parameter_tolerance = 1e-14;
  /// Start from the linearisation points theta (true) or the current estimates x (false).
  bool start_from_theta = false;
};

struct CeresWindowResult {
  std::vector<Eigen::Vector3d> x;  ///< [m] per window variable, oldest first
  int iterations = 0;
  double initial_cost = 0.0;  ///< Ceres' 1/2 sum rho(|r|^2)
  double final_cost = 0.0;
  bool usable = false;
  std::string report;  ///< Ceres' one-line summary
};

CeresWindowResult solve_window_with_ceres(const WindowProblem& problem,
                                          const CeresWindowOptions& options = {});

}  // namespace mmeloc::optimizer
