#pragma once
/// @file
/// The window of the local location optimisation (eq. 16) and its incremental solver (§5.1).
///
/// The window holds up to W variables t_ED^k, oldest first, and the factors between them. The
/// solver keeps the square-root information matrix R (upper triangular) and right-hand side d of
/// the window's linearised least-squares problem
///     min_delta |A delta - b|^2 = |R delta - d|^2 + const,
/// where A stacks every factor's whitened Jacobian and b = -r its whitened residual, each row
/// scaled by sqrt(rho'(|r|^2)) of the robust loss, all at the linearisation points theta_k; the
/// estimate is x = theta + delta. Variables are ordered oldest first, so:
///  - a new variable appends three columns, and its factors add rows that touch only the last
///    few columns: R and d are updated by Givens rotations of the new rows only;
///  - back-substitution runs from the newest variable, so solving the trailing m variables costs
///    O(m band) and gives exactly the window's estimate of those variables (the sub-window
///    [i-j, i] of the motion-aware scheme);
///  - the trailing block of R is the square-root information of the marginal of the trailing
///    variables, so the newest variable's covariance is (R_nn^T R_nn)^-1;
///  - the oldest variable leaves by MARGINALISATION: its rows are the first block row of R, and
///    dropping that block row and column leaves the square-root information of the Schur
///    complement, i.e. of the remaining variables with the oldest marginalised. The same
///    marginal is also kept as an explicit linear prior factor |A_m (x - anchor) - b_m|^2 (the
///    QR of the factors touching the oldest variable, its leading block dropped), so a later
///    full re-factorisation and the Ceres reference see the identical prior.
/// A variable is re-linearised when its estimate has moved more than a threshold from its
/// linearisation point, or when a robust factor on it outside the loss's quadratic region would
/// now carry a different weight; every factor touching it is re-evaluated and R is re-factored.
/// Rows of R above the first variable those factors touch do not change (they depend only on the
/// information above), so the re-factorisation recomputes the trailing rows only: the Cholesky
/// factor of the Schur complement of the rows kept. With no rows kept it is the full
/// re-factorisation R^T R = A^T A (R is unique up to the signs of its rows, so it is the R a QR
/// of A gives); Cholesky of the banded information costs about a fifth of a Givens QR of all rows.
/// After reset() (a lost track) the structure starts afresh.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <variant>
#include <vector>

#include "mmeloc/optimizer/factors.hpp"

namespace mmeloc::optimizer {

using FactorModel =
    std::variant<ConstantVelocityFactor, EventFactor, RangeFactor, DirectionFactor, BetweenFactor>;

/// One factor of the window: its model (with measurement and sigma) and the ids of its variables
/// in the model's argument order.
struct WindowFactor {
  FactorModel model;
  std::array<std::int64_t, 3> vars{-1, -1, -1};
  int num_vars = 0;
  bool robust = true;  ///< the robust loss applies (measurement factors; not the motion prior)

  /// Analytic whitened residual and Jacobian at the given variable values (model only, no loss).
  bool evaluate(const Eigen::Vector3d* const* x, Linearisation& out) const;
};

/// The marginalisation prior: a fixed linear factor |A (x_vars - anchor) - b|^2 over `vars`
/// (ascending ids, x stacked in that order).
struct LinearPrior {
  std::vector<std::int64_t> vars;
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  Eigen::VectorXd anchor;  ///< [m] stacked linearisation points at marginalisation time
};

struct WindowVariable {
  std::int64_t id = 0;
  std::int64_t stamp_ns = 0;
  Eigen::Vector3d theta = Eigen::Vector3d::Zero();  ///< [m] linearisation point, frame E
  Eigen::Vector3d x = Eigen::Vector3d::Zero();      ///< [m] current estimate, frame E
};

/// A copy of the window's problem: what the Ceres reference solves and the tests inspect.
struct WindowProblem {
  std::vector<WindowVariable> variables;  ///< oldest first
  std::vector<WindowFactor> factors;
  std::optional<LinearPrior> prior;
  RobustLoss loss;
};

/// Counters of the solver's work since construction.
struct SolverStats {
  std::uint64_t givens_rows = 0;       ///< factor rows rotated into R
  std::uint64_t solves = 0;            ///< back-substitutions
  std::uint64_t relinearisations = 0;  ///< rounds that re-linearised at least one variable
  std::uint64_t refactorisations = 0;  ///< re-factorisations of R (trailing rows or all)
  std::uint64_t refactored_rows = 0;   ///< rows of R those re-factorisations recomputed
  std::uint64_t window_rows = 0;       ///< rows R had at those times (ratio = fraction redone)
  std::uint64_t marginalisations = 0;  ///< variables marginalised out of the window
};

/// Means and joint covariance of the trailing variables [first, size()) of the linearised window.
struct TrailingMarginal {
  int first = 0;
  std::vector<Eigen::Vector3d> mean;  ///< [m] theta + R_T^-1 d_T per variable
  Eigen::MatrixXd covariance;         ///< [m^2] (R_T^T R_T)^-1, 3m x 3m
};

class IncrementalSolver {
 public:
  struct Options {
    RobustLoss loss;
    int max_variables = 30;                 ///< W
    double relinearise_threshold_m = 1e-6;  ///< [m]
    /// [1] also re-linearise the variables of a robust factor whose IRLS weight rho'(s) at the
    /// new estimate differs from the frozen one by more than this fraction.
    double relinearise_weight_tolerance = 1e-5;
    int max_relinearisations = 10;  ///< re-linearise + re-factor rounds per solve at most
  };

  explicit IncrementalSolver(const Options& options);

  /// Empties the window (structure change: the next factors start a new R).
  void reset();

  /// Appends a variable at `stamp_ns` with linearisation point and estimate `initial` [m]; returns
  /// its id. Ids increase by one per variable and are never reused.
  std::int64_t add_variable(std::int64_t stamp_ns, const Eigen::Vector3d& initial);

  /// Linearises `factor` at the current linearisation points and rotates its rows into R with
  /// Givens rotations. Returns false (and adds nothing) if the model is invalid there or a
  /// variable is not in the window.
  bool add_factor(const WindowFactor& factor);

  /// Marginalises the oldest variable into the linear prior and drops its block of R.
  void marginalise_oldest();

  /// Local optimisation of the trailing variables [first, size()): back-substitution, then up to
  /// max_relinearisations rounds of re-linearising the variables that moved more than the
  /// threshold (or whose robust factors' weights changed by more than the weight tolerance),
  /// re-factoring and solving again. Updates x of those variables.
  struct SolveReport {
    int relinearised_variables = 0;
    int refactorisations = 0;
  };
  SolveReport solve(int first = 0);

  /// Re-evaluates every factor at the current linearisation points and re-factors R fully.
  void refactor();

  int size() const { return static_cast<int>(vars_.size()); }
  bool empty() const { return vars_.empty(); }
  const WindowVariable& variable(int index) const { return vars_[static_cast<std::size_t>(index)]; }
  const WindowVariable& newest() const { return vars_.back(); }
  /// Window index of variable `id`, or -1 if it is not (or no longer) in the window.
  int index_of(std::int64_t id) const;

  /// [m^2] marginal covariance of the newest variable, (R_nn^T R_nn)^-1.
  Eigen::Matrix3d newest_covariance() const;
  /// Marginal of the trailing variables [first, size()) of the linearised problem.
  TrailingMarginal trailing_marginal(int first) const;

  /// The current R (n x n, upper triangular, n = 3 size()) and d.
  Eigen::MatrixXd R() const;
  Eigen::VectorXd d() const;

  WindowProblem snapshot() const;
  const std::optional<LinearPrior>& prior() const { return prior_; }
  const SolverStats& stats() const { return stats_; }
  const Options& options() const { return options_; }

 private:
  struct StoredFactor {
    WindowFactor factor;
    Linearisation lin;           // whitened, robust-weighted, at the linearisation points
    double s = 0.0;              // |r|^2 before weighting, at the linearisation points
    double w = 1.0;              // robust weight rho'(s) frozen into lin
    bool isotropic = false;      // every Jacobian block is c I (motion prior, translation)
    std::array<int, 3> index{};  // window indices of the variables (kept current)
  };

  void linearise(StoredFactor& f);
  void refresh_indices(StoredFactor& f) const;
  void givens_row(int first_col, int end_col, double rhs);
  void cholesky_refactor(int first_block);
  void back_substitute(int first_row);
  void ensure_capacity(int n);

  Options options_;
  std::deque<WindowVariable> vars_;
  std::deque<StoredFactor> factors_;  // in the order they were added
  std::optional<LinearPrior> prior_;
  std::int64_t next_id_ = 0;

  // R and d over n = 3 size() columns; row i of R is zero outside [i, row_end_[i]).
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> R_;
  Eigen::VectorXd d_;
  std::vector<int> row_end_;
  Eigen::VectorXd row_;           // scratch: the row being rotated in
  Eigen::VectorXd delta_;         // scratch: back-substitution result
  std::vector<char> moved_;       // scratch: variables to re-linearise
  std::vector<int> block_end_;    // scratch: envelope of the re-factorisation
  std::vector<int> prior_index_;  // scratch: window indices of the prior's variables
  SolverStats stats_;
};

}  // namespace mmeloc::optimizer
