#include "mmeloc/optimizer/ceres_window.hpp"

#include <ceres/ceres.h>

#include <array>
#include <memory>
#include <type_traits>

namespace mmeloc::optimizer {

namespace {

// r = A (x - anchor) - b over the prior's variables; constant Jacobian A.
class LinearPriorCost final : public ceres::CostFunction {
 public:
  explicit LinearPriorCost(const LinearPrior& prior) : prior_(prior) {
    set_num_residuals(static_cast<int>(prior_.A.rows()));
    for (std::size_t k = 0; k < prior_.vars.size(); ++k)
      mutable_parameter_block_sizes()->push_back(3);
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const auto m = static_cast<Eigen::Index>(prior_.vars.size());
    Eigen::VectorXd x(3 * m);
    for (Eigen::Index k = 0; k < m; ++k) x.segment<3>(3 * k) = Eigen::Vector3d(parameters[k]);
    Eigen::Map<Eigen::VectorXd>(residuals, prior_.A.rows()) =
        prior_.A * (x - prior_.anchor) - prior_.b;
    if (jacobians != nullptr) {
      for (Eigen::Index k = 0; k < m; ++k) {
        if (jacobians[k] == nullptr) continue;
        Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(
            jacobians[k], prior_.A.rows(), 3) = prior_.A.middleCols(3 * k, 3);
      }
    }
    return true;
  }

 private:
  LinearPrior prior_;
};

ceres::LinearSolverType to_ceres(CeresWindowOptions::LinearSolver s) {
  switch (s) {
    case CeresWindowOptions::LinearSolver::SparseNormalCholesky:
      return ceres::SPARSE_NORMAL_CHOLESKY;
    case CeresWindowOptions::LinearSolver::DenseNormalCholesky:
      return ceres::DENSE_NORMAL_CHOLESKY;
    case CeresWindowOptions::LinearSolver::DenseQr:
      return ceres::DENSE_QR;
  }
  return ceres::DENSE_QR;
}

}  // namespace

CeresWindowResult solve_window_with_ceres(const WindowProblem& problem,
                                          const CeresWindowOptions& options) {
  CeresWindowResult out;
  const std::size_t n = problem.variables.size();
  if (n == 0) return out;
  std::vector<std::array<double, 3>> x(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto& v = options.start_from_theta ? problem.variables[k].theta : problem.variables[k].x;
    x[k] = {v.x(), v.y(), v.z()};
  }
  const std::int64_t first_id = problem.variables.front().id;
  const auto block = [&](std::int64_t id) {
    return x[static_cast<std::size_t>(id - first_id)].data();
  };

  ceres::Problem ceres_problem;
  for (auto& p : x) ceres_problem.AddParameterBlock(p.data(), 3);
  ceres::LossFunction* loss = nullptr;  // shared by every robust block, owned by the problem
  if (problem.loss.kind == LossKind::Huber) {
    loss = new ceres::HuberLoss(problem.loss.scale);
  } else {
    loss = new ceres::CauchyLoss(problem.loss.scale);
  }
  bool loss_used = false;
  for (const auto& f : problem.factors) {
    ceres::LossFunction* l = f.robust ? loss : nullptr;
    loss_used |= f.robust;
    std::visit(
        [&](const auto& model) {
          using F = std::decay_t<decltype(model)>;
          if constexpr (F::kVariables == 1) {
            ceres_problem.AddResidualBlock(
                new ceres::AutoDiffCostFunction<F, F::kResiduals, 3>(new F(model)), l,
                block(f.vars[0]));
          } else if constexpr (F::kVariables == 2) {
            ceres_problem.AddResidualBlock(
                new ceres::AutoDiffCostFunction<F, F::kResiduals, 3, 3>(new F(model)), l,
                block(f.vars[0]), block(f.vars[1]));
          } else {
            ceres_problem.AddResidualBlock(
                new ceres::AutoDiffCostFunction<F, F::kResiduals, 3, 3, 3>(new F(model)), l,
                block(f.vars[0]), block(f.vars[1]), block(f.vars[2]));
          }
        },
        f.model);
  }
  if (!loss_used) delete loss;
  if (problem.prior) {
    std::vector<double*> blocks;
    for (auto id : problem.prior->vars) blocks.push_back(block(id));
    ceres_problem.AddResidualBlock(new LinearPriorCost(*problem.prior), nullptr, blocks);
  }

  ceres::Solver::Options so;
  so.linear_solver_type = to_ceres(options.linear_solver);
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = options.function_tolerance;
  so.gradient_tolerance = options.gradient_tolerance;
  so.parameter_tolerance = options.parameter_tolerance;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &ceres_problem, &summary);

  out.x.resize(n);
  for (std::size_t k = 0; k < n; ++k) out.x[k] = Eigen::Vector3d(x[k][0], x[k][1], x[k][2]);
  out.iterations = static_cast<int>(summary.iterations.size());
  out.initial_cost = summary.initial_cost;
  out.final_cost = summary.final_cost;
  out.usable = summary.IsSolutionUsable();
  out.report = summary.BriefReport();
  return out;
}

}  // namespace mmeloc::optimizer
