#pragma once
/// @file
/// Short-term inter-SAE tracking (paper eq. 15): the newest position t = t_ED^i alone,
///     t^ = argmin_t  E_prior(t) + E_ET(t) + E_RT(t),
/// solved by a few Gauss-Newton steps with closed-form 3x3 solves and robust (IRLS) weights.
///
/// The motion prior (eq. 11) and the radar translation (eq. 13, U_E) are linear in t and in
/// earlier window variables: t = sum_k c_k x_k + offset + noise. Those earlier variables are not
/// known exactly, so instead of fixing them the problem uses their joint marginal from the
/// window's square-root information (mean xbar, covariance S). Stacking the linear terms as
/// z = H xbar + offset with noise covariance C = H S H^T + diag(sigma_t^2 / w_t I), the linear
/// part of the cost is the Gaussian
///     E_lin(t) = (M t - z)^T C^-1 (M t - z),   M = [I; I; ...],
/// exactly the marginal of those factors over the earlier variables (correlations included). The
/// nonlinear ET, range and direction factors are linearised at t each iteration. The output
/// covariance is the inverse of the Gauss-Newton Hessian at the solution.

#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>

#include "mmeloc/optimizer/factors.hpp"
#include "mmeloc/optimizer/params.hpp"

namespace mmeloc::optimizer {

/// A linear pseudo-measurement of the new variable t from window variables:
///     t = coeff[0] x_{index[0]} + coeff[1] x_{index[1]} + offset + noise, noise ~ N(0, sigma^2 I).
/// Motion prior: (1 + rho) x_{i-1} - rho x_{i-2}; translation: x_a + U_E; start-up: x_{i-1}.
struct LinearTerm {
  std::array<int, 2> index{0, 0};  ///< into ShortTermProblem::window_mean
  std::array<double, 2> coeff{0.0, 0.0};
  int count = 0;                                     ///< used entries of index/coeff
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< [m]
  double sigma_m = 1.0;                              ///< [m] per axis
  bool robust = false;  ///< a measurement (translation): robust loss on |t - z| / sigma
};

struct ShortTermProblem {
  std::vector<Eigen::Vector3d> window_mean;  ///< [m] marginal means of the window variables used
  Eigen::MatrixXd window_covariance;         ///< [m^2] their joint covariance, 3m x 3m
  std::vector<LinearTerm> linear;            ///< at most 2 (motion prior, translation)
  std::optional<EventFactor> event;
  std::optional<RangeFactor> range;
  std::optional<DirectionFactor> direction;
  Eigen::Vector3d initial = Eigen::Vector3d::Zero();  ///< [m] starting point of Gauss-Newton
};

struct ShortTermResult {
  Eigen::Vector3d t_ED = Eigen::Vector3d::Zero();            ///< [m]
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  ///< [m^2] inverse GN Hessian
  int iterations = 0;
  bool converged = false;
  bool valid = false;  ///< false if the Hessian is singular (the problem does not fix t)
};

/// Mean and information of the linear terms alone (no measurement): the prediction of t.
struct LinearPrediction {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  bool valid = false;
};
LinearPrediction predict_linear(const ShortTermProblem& problem, const RobustLoss& loss,
                                const Eigen::Vector3d& at);

ShortTermResult solve_short_term(const ShortTermProblem& problem, const RobustLoss& loss,
                                 const ShortTermParams& params);

}  // namespace mmeloc::optimizer
