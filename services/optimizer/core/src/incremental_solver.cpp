#include "mmeloc/optimizer/incremental_solver.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <set>

namespace mmeloc::optimizer {

namespace {
// Pivot floor of the re-factorisation [1/m^2]: only reached by an unobservable variable, which
// the factor set never produces (the first variable needs a range, later ones a motion prior).
constexpr double kMinPivot = 1e-12;
}  // namespace

bool WindowFactor::evaluate(const Eigen::Vector3d* const* x, Linearisation& out) const {
  return std::visit([&](const auto& m) { return m.evaluate(x, out); }, model);
}

IncrementalSolver::IncrementalSolver(const Options& options) : options_(options) {
  ensure_capacity(3 * (options_.max_variables + 1));
}

void IncrementalSolver::ensure_capacity(int n) {
  if (R_.rows() >= n) return;
  R_.setZero(n, n);
  d_.setZero(n);
  row_.setZero(n);
  delta_.setZero(n);
  row_end_.assign(static_cast<std::size_t>(n), 0);
  for (int i = 0; i < n; ++i) row_end_[static_cast<std::size_t>(i)] = i;
}

void IncrementalSolver::reset() {
  vars_.clear();
  factors_.clear();
  prior_.reset();
  R_.setZero();
  d_.setZero();
  row_.setZero();
  for (std::size_t i = 0; i < row_end_.size(); ++i) row_end_[i] = static_cast<int>(i);
}

int IncrementalSolver::index_of(std::int64_t id) const {
  if (vars_.empty()) return -1;
  const std::int64_t idx = id - vars_.front().id;
  return (idx >= 0 && idx < static_cast<std::int64_t>(vars_.size())) ? static_cast<int>(idx) : -1;
}

std::int64_t IncrementalSolver::add_variable(std::int64_t stamp_ns,
                                             const Eigen::Vector3d& initial) {
  if (size() == options_.max_variables + 1) {
    // The caller marginalises after adding; one variable of headroom is all R has.
    marginalise_oldest();
  }
  WindowVariable v;
  v.id = next_id_++;
  v.stamp_ns = stamp_ns;
  v.theta = initial;
  v.x = initial;
  vars_.push_back(v);
  const int n = 3 * size();
  for (int i = n - 3; i < n; ++i) {
    R_.row(i).setZero();
    d_[i] = 0.0;
    row_end_[static_cast<std::size_t>(i)] = i;  // empty until a factor row lands here
  }
  return v.id;
}

void IncrementalSolver::refresh_indices(StoredFactor& f) const {
  for (int k = 0; k < f.factor.num_vars; ++k) {
    f.index[static_cast<std::size_t>(k)] = index_of(f.factor.vars[static_cast<std::size_t>(k)]);
  }
}

void IncrementalSolver::linearise(StoredFactor& f) {
  std::array<const Eigen::Vector3d*, 3> x{nullptr, nullptr, nullptr};
  for (int k = 0; k < f.factor.num_vars; ++k) {
    x[static_cast<std::size_t>(k)] = &vars_[static_cast<std::size_t>(f.index[k])].theta;
  }
  if (!f.factor.evaluate(x.data(), f.lin)) {
    f.lin.valid = false;
    return;
  }
  // Motion-prior and translation factors have Jacobian blocks c I: their information blocks are
  // c_a c_b I, assembled without the 3x3 products.
  f.isotropic = std::holds_alternative<ConstantVelocityFactor>(f.factor.model) ||
                std::holds_alternative<BetweenFactor>(f.factor.model);
  f.s = f.lin.r.head(f.lin.rows).squaredNorm();
  f.w = 1.0;
  if (f.factor.robust) {
    // Iteratively reweighted least squares: both rows and residual scaled by sqrt(rho'(s)).
    f.w = options_.loss.weight(f.s);
    const double sw = std::sqrt(f.w);
    f.lin.r *= sw;
    f.lin.J *= sw;
  }
}

bool IncrementalSolver::add_factor(const WindowFactor& factor) {
  StoredFactor sf;
  sf.factor = factor;
  for (int k = 0; k < factor.num_vars; ++k) {
    if (index_of(factor.vars[static_cast<std::size_t>(k)]) < 0) return false;
  }
  refresh_indices(sf);
  linearise(sf);
  if (!sf.lin.valid) return false;

  const int n = 3 * size();
  int lo = n, hi = 0;
  for (int k = 0; k < factor.num_vars; ++k) {
    lo = std::min(lo, 3 * sf.index[static_cast<std::size_t>(k)]);
    hi = std::max(hi, 3 * sf.index[static_cast<std::size_t>(k)] + 3);
  }
  for (int row = 0; row < sf.lin.rows; ++row) {
    row_.segment(lo, n - lo).setZero();
    for (int k = 0; k < factor.num_vars; ++k) {
      row_.segment<3>(3 * sf.index[static_cast<std::size_t>(k)]) +=
          sf.lin.J.block<1, 3>(row, 3 * k).transpose();
    }
    givens_row(lo, hi, -sf.lin.r(row));
    ++stats_.givens_rows;
  }
  factors_.push_back(std::move(sf));
  return true;
}

// Rotates the row held in row_ (non-zero only in [first_col, end_col)) with right-hand side rhs
// into [R | d]. Each rotation zeroes the row's leading entry against R's row of that column:
//   [R_c; a] <- [cs sn; -sn cs] [R_c; a],  cs = R_cc / h, sn = a_c / h, h = hypot(R_cc, a_c).
// A column whose R row is still empty (a new variable's) takes the row as it is.
// h = hypot(R_cc, a_c) is taken as sqrt(R_cc^2 + a_c^2): whitened entries are far from overflow.
void IncrementalSolver::givens_row(int first_col, int end_col, double rhs) {
  const int n = 3 * size();
  int e = end_col;
  for (int c = first_col; c < e && c < n; ++c) {
    const double a = row_[c];
    if (a == 0.0) continue;
    int& end_c = row_end_[static_cast<std::size_t>(c)];
    if (end_c <= c) {
      for (int j = c; j < e; ++j) {
        R_(c, j) = row_[j];
        row_[j] = 0.0;
      }
      d_[c] = rhs;
      end_c = e;
      return;
    }
    const double rcc = R_(c, c);
    const double h = std::sqrt(rcc * rcc + a * a);
    const double cs = rcc / h;
    const double sn = a / h;
    const int end = std::max(e, end_c);
    double* Rc = &R_(c, 0);
    for (int j = c; j < end; ++j) {
      const double rj = Rc[j];
      const double aj = row_[j];
      Rc[j] = cs * rj + sn * aj;
      row_[j] = cs * aj - sn * rj;
    }
    row_[c] = 0.0;
    const double dc = d_[c];
    d_[c] = cs * dc + sn * rhs;
    rhs = cs * rhs - sn * dc;
    end_c = end;
    e = end;
  }
  row_.segment(first_col, std::max(0, std::min(e, n) - first_col)).setZero();
}

void IncrementalSolver::marginalise_oldest() {
  if (vars_.size() < 2) {
    reset();
    return;
  }
  const std::int64_t id0 = vars_.front().id;

  // The factors touching the oldest variable, and its neighbours. The previous prior is always
  // folded in, so there is one prior at any time.
  std::vector<std::size_t> touching;
  std::set<std::int64_t> neighbour_set;
  for (std::size_t f = 0; f < factors_.size(); ++f) {
    const auto& wf = factors_[f].factor;
    bool touches = false;
    for (int k = 0; k < wf.num_vars; ++k) touches |= wf.vars[static_cast<std::size_t>(k)] == id0;
    if (!touches) continue;
    touching.push_back(f);
    for (int k = 0; k < wf.num_vars; ++k) {
      if (wf.vars[static_cast<std::size_t>(k)] != id0) {
        neighbour_set.insert(wf.vars[static_cast<std::size_t>(k)]);
      }
    }
  }
  if (prior_) {
    for (auto id : prior_->vars) {
      if (id != id0) neighbour_set.insert(id);
    }
  }
  const std::vector<std::int64_t> neighbours(neighbour_set.begin(), neighbour_set.end());
  const int m = static_cast<int>(neighbours.size());
  const auto col_of = [&](std::int64_t id) {
    if (id == id0) return 0;
    const auto it = std::lower_bound(neighbours.begin(), neighbours.end(), id);
    return 3 * (1 + static_cast<int>(it - neighbours.begin()));
  };

  // Stack the touching rows [A_0 A_N | b] (oldest variable's columns first) and QR them: the
  // triangular factor's rows past the first block row are the prior on the neighbours.
  int rows = 0;
  for (auto f : touching) rows += factors_[f].lin.valid ? factors_[f].lin.rows : 0;
  if (prior_) rows += static_cast<int>(prior_->A.rows());
  const int cols = 3 * (1 + m) + 1;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(rows, cols);
  int row = 0;
  for (auto f : touching) {
    const auto& sf = factors_[f];
    if (!sf.lin.valid) continue;
    for (int k = 0; k < sf.factor.num_vars; ++k) {
      M.block(row, col_of(sf.factor.vars[static_cast<std::size_t>(k)]), sf.lin.rows, 3) +=
          sf.lin.J.block(0, 3 * k, sf.lin.rows, 3);
    }
    M.block(row, cols - 1, sf.lin.rows, 1) = -sf.lin.r.head(sf.lin.rows);
    row += sf.lin.rows;
  }
  if (prior_) {
    const auto& p = *prior_;
    Eigen::VectorXd theta(p.anchor.size());
    for (std::size_t k = 0; k < p.vars.size(); ++k) {
      theta.segment<3>(3 * static_cast<Eigen::Index>(k)) =
          vars_[static_cast<std::size_t>(index_of(p.vars[k]))].theta;
    }
    const Eigen::VectorXd b_now = p.b - p.A * (theta - p.anchor);
    for (std::size_t k = 0; k < p.vars.size(); ++k) {
      M.block(row, col_of(p.vars[k]), p.A.rows(), 3) +=
          p.A.block(0, 3 * static_cast<Eigen::Index>(k), p.A.rows(), 3);
    }
    M.block(row, cols - 1, p.A.rows(), 1) = b_now;
  }

  std::optional<LinearPrior> next;
  if (m > 0 && rows > 3) {
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(M);
    const Eigen::MatrixXd T = qr.matrixQR().triangularView<Eigen::Upper>();
    const int k = std::min(rows, 3 * (1 + m));  // triangular rows over the variable columns
    if (k > 3) {
      LinearPrior p;
      p.vars = neighbours;
      p.A = T.block(3, 3, k - 3, 3 * m);
      p.b = T.block(3, cols - 1, k - 3, 1);
      p.anchor.resize(3 * m);
      for (int j = 0; j < m; ++j) {
        p.anchor.segment<3>(3 * j) =
            vars_[static_cast<std::size_t>(index_of(neighbours[static_cast<std::size_t>(j)]))]
                .theta;
      }
      next = std::move(p);
    }
  }
  prior_ = std::move(next);

  // Remove the touching factors, keeping the others in order. Factors are stored in the order
  // they were added, so the touching ones all sit near the front: shift the survivors among them
  // back and pop the front.
  if (!touching.empty()) {
    std::size_t write = touching.back();
    std::size_t t = touching.size();
    for (std::size_t r = touching.back() + 1; r-- > 0;) {
      if (t > 0 && touching[t - 1] == r) {
        --t;
        continue;
      }
      if (write != r) factors_[write] = std::move(factors_[r]);
      --write;
    }
    for (std::size_t k = 0; k < touching.size(); ++k) factors_.pop_front();
  }
  for (auto& sf : factors_) {  // window indices move down by one with the oldest gone
    for (int k = 0; k < sf.factor.num_vars; ++k) --sf.index[static_cast<std::size_t>(k)];
  }

  // Drop the leading block row and column of [R | d]: what remains is the square-root
  // information of the Schur complement (the oldest variable marginalised).
  const int n = 3 * size();
  for (int i = 0; i < n - 3; ++i) {
    const int src = i + 3;
    const int new_end = std::max(row_end_[static_cast<std::size_t>(src)] - 3, i);
    const int old_end = row_end_[static_cast<std::size_t>(i)];
    for (int j = i; j < new_end; ++j) R_(i, j) = R_(src, j + 3);
    for (int j = std::max(new_end, i); j < old_end; ++j) R_(i, j) = 0.0;
    row_end_[static_cast<std::size_t>(i)] = new_end;
    d_[i] = d_[src];
  }
  for (int i = n - 3; i < n; ++i) {
    R_.row(i).setZero();
    d_[i] = 0.0;
    row_end_[static_cast<std::size_t>(i)] = i;
  }
  vars_.pop_front();
  ++stats_.marginalisations;
}

// Re-factorisation of the trailing rows [c, n), c = 3 first_block, after the factors touching
// variables >= first_block changed. With the oldest-first ordering, rows above c of the upper
// Cholesky factor depend only on the information of rows above c, which those factors do not
// touch, so they stay; the trailing rows are the Cholesky factor of the Schur complement
//     S = L_cc - R_{<c,c}^T R_{<c,c},   with right-hand side  g_c - R_{<c,c}^T d_{<c},
// where L_cc and g_c gather every factor's blocks in the trailing columns (also of factors that
// straddle c). first_block = 0 is the full re-factorisation R^T R = A^T A, R^T d = A^T b.
void IncrementalSolver::cholesky_refactor(int first_block) {
  const int n = 3 * size();
  const int nb = size();
  const int fb = std::clamp(first_block, 0, nb);
  const int c = 3 * fb;

  // Envelope of each trailing block row: the furthest column any factor couples it with, kept
  // non-decreasing (from the unchanged row above) so the factorisation stays inside it.
  auto& block_end = block_end_;
  block_end.assign(static_cast<std::size_t>(nb), 0);
  for (int b = fb; b < nb; ++b) block_end[static_cast<std::size_t>(b)] = 3 * b + 3;
  const auto cover = [&](int lo, int hi) {
    for (int b = std::max(lo, fb); b <= hi; ++b) {
      auto& e = block_end[static_cast<std::size_t>(b)];
      e = std::max(e, 3 * hi + 3);
    }
  };
  for (const auto& sf : factors_) {
    if (!sf.lin.valid) continue;
    int lo = nb, hi = 0;
    for (int k = 0; k < sf.factor.num_vars; ++k) {
      lo = std::min(lo, sf.index[static_cast<std::size_t>(k)]);
      hi = std::max(hi, sf.index[static_cast<std::size_t>(k)]);
    }
    if (hi >= fb) cover(lo, hi);
  }
  auto& prior_index = prior_index_;
  const int prior_vars = prior_ ? static_cast<int>(prior_->vars.size()) : 0;
  prior_index.resize(static_cast<std::size_t>(prior_vars));
  for (int k = 0; k < prior_vars; ++k) {
    prior_index[static_cast<std::size_t>(k)] = index_of(prior_->vars[static_cast<std::size_t>(k)]);
  }
  if (prior_vars > 0 && prior_index[static_cast<std::size_t>(prior_vars - 1)] >= fb) {
    cover(prior_index[0], prior_index[static_cast<std::size_t>(prior_vars - 1)]);
  }
  if (fb > 0 && fb < nb) {  // the unchanged rows' fill lands in the first trailing rows
    auto& e = block_end[static_cast<std::size_t>(fb)];
    for (int i = 0; i < c; ++i) e = std::max(e, row_end_[static_cast<std::size_t>(i)]);
  }
  for (int b = fb + 1; b < nb; ++b) {
    block_end[static_cast<std::size_t>(b)] = std::max(block_end[static_cast<std::size_t>(b)],
                                                      block_end[static_cast<std::size_t>(b - 1)]);
  }
  // Clear each trailing row over its old and new extent (nothing outside is ever non-zero).
  for (int i = c; i < n; ++i) {
    auto& end = row_end_[static_cast<std::size_t>(i)];
    const int e = block_end[static_cast<std::size_t>(i / 3)];
    double* Ri = &R_(i, 0);
    for (int j = i - (i % 3); j < std::max(e, end); ++j) Ri[j] = 0.0;
    end = e;
    d_[i] = 0.0;
  }

  // Information (upper blocks) and g = A^T b of the trailing columns into R_ and d_.
  const auto add_block = [&](int ia, int ib, const Eigen::Matrix3d& blk) {
    if (ia <= ib) {
      R_.block<3, 3>(3 * ia, 3 * ib) += blk;
    } else {
      R_.block<3, 3>(3 * ib, 3 * ia) += blk.transpose();
    }
  };
  for (const auto& sf : factors_) {
    if (!sf.lin.valid) continue;
    if (sf.isotropic) {
      for (int a = 0; a < sf.factor.num_vars; ++a) {
        const int ia = sf.index[static_cast<std::size_t>(a)];
        if (ia < fb) continue;
        const double ca = sf.lin.J(0, 3 * a);
        d_.segment<3>(3 * ia) -= ca * sf.lin.r;
        for (int b = 0; b < sf.factor.num_vars; ++b) {
          const int ib = sf.index[static_cast<std::size_t>(b)];
          if (ib < ia || (ib == ia && b < a)) continue;
          const double cab = ca * sf.lin.J(0, 3 * b) * (ib == ia && b != a ? 2.0 : 1.0);
          double* Rr = &R_(3 * ia, 3 * ib);
          const auto stride = R_.outerStride();
          Rr[0] += cab;
          Rr[stride + 1] += cab;
          Rr[2 * stride + 2] += cab;
        }
      }
      continue;
    }
    // Rows past lin.rows are zero, so the fixed 3-row blocks are exact (and fast).
    for (int a = 0; a < sf.factor.num_vars; ++a) {
      const int ia = sf.index[static_cast<std::size_t>(a)];
      if (ia < fb) continue;
      const auto Ja = sf.lin.J.block<3, 3>(0, 3 * a);
      d_.segment<3>(3 * ia) -= Ja.transpose() * sf.lin.r;
      for (int b = 0; b < sf.factor.num_vars; ++b) {
        const int ib = sf.index[static_cast<std::size_t>(b)];
        if (ib < ia || (ib == ia && b < a)) continue;  // each unordered pair once, upper part
        const auto Jb = sf.lin.J.block<3, 3>(0, 3 * b);
        const Eigen::Matrix3d blk = Ja.transpose() * Jb;
        if (a == b) {
          R_.block<3, 3>(3 * ia, 3 * ia) += blk;
        } else if (ia == ib) {
          R_.block<3, 3>(3 * ia, 3 * ia) += blk + blk.transpose();
        } else {
          add_block(ia, ib, blk);
        }
      }
    }
  }
  if (prior_vars > 0 && prior_index[static_cast<std::size_t>(prior_vars - 1)] >= fb) {
    const auto& p = *prior_;
    Eigen::VectorXd theta(p.anchor.size());
    for (int k = 0; k < prior_vars; ++k) {
      theta.segment<3>(3 * k) =
          vars_[static_cast<std::size_t>(prior_index[static_cast<std::size_t>(k)])].theta;
    }
    const Eigen::VectorXd b_now = p.b - p.A * (theta - p.anchor);
    for (int a = 0; a < prior_vars; ++a) {
      const int ia = prior_index[static_cast<std::size_t>(a)];
      if (ia < fb) continue;
      const auto Aa = p.A.middleCols(3 * a, 3);
      d_.segment<3>(3 * ia) += Aa.transpose() * b_now;
      for (int b = a; b < prior_vars; ++b) {
        const auto Ab = p.A.middleCols(3 * b, 3);
        add_block(ia, prior_index[static_cast<std::size_t>(b)], Aa.transpose() * Ab);
      }
    }
  }

  // Schur complement of the unchanged rows above c.
  for (int i = 0; i < c; ++i) {
    const int e = row_end_[static_cast<std::size_t>(i)];
    if (e <= c) continue;
    const double* Ri = &R_(i, 0);
    for (int j = c; j < e; ++j) {
      const double rij = Ri[j];
      if (rij == 0.0) continue;
      double* Rj = &R_(j, 0);
      for (int k = j; k < e; ++k) Rj[k] -= rij * Ri[k];
      d_[j] -= rij * d_[i];
    }
  }

  // Right-looking upper Cholesky inside the envelope, with the forward substitution
  // R^T d = g fused in.
  for (int i = c; i < n; ++i) {
    const int e = row_end_[static_cast<std::size_t>(i)];
    double* Ri = &R_(i, 0);
    for (int j = i - (i % 3); j < i; ++j) Ri[j] = 0.0;  // strictly lower part of the diagonal block
    double pivot = Ri[i];
    if (!(pivot > kMinPivot)) pivot = kMinPivot;
    const double rii = std::sqrt(pivot);
    const double inv = 1.0 / rii;
    Ri[i] = rii;
    for (int j = i + 1; j < e; ++j) Ri[j] *= inv;
    d_[i] *= inv;
    for (int j = i + 1; j < e; ++j) {
      const double rij = Ri[j];
      if (rij == 0.0) continue;
      double* Rj = &R_(j, 0);
      for (int k = j; k < e; ++k) Rj[k] -= rij * Ri[k];
      d_[j] -= rij * d_[i];
    }
  }
  ++stats_.refactorisations;
  stats_.refactored_rows += static_cast<std::uint64_t>(n - c);
  stats_.window_rows += static_cast<std::uint64_t>(n);
}

void IncrementalSolver::refactor() {
  for (auto& sf : factors_) linearise(sf);
  cholesky_refactor(0);
}

void IncrementalSolver::back_substitute(int first_row) {
  const int n = 3 * size();
  for (int i = n - 1; i >= first_row; --i) {
    const double* Ri = &R_(i, 0);
    double s = d_[i];
    const int e = row_end_[static_cast<std::size_t>(i)];
    for (int j = i + 1; j < e; ++j) s -= Ri[j] * delta_[j];
    delta_[i] = s / Ri[i];
  }
}

IncrementalSolver::SolveReport IncrementalSolver::solve(int first) {
  SolveReport report;
  if (vars_.empty()) return report;
  first = std::clamp(first, 0, size() - 1);
  auto& moved = moved_;
  const double c2 = options_.loss.scale * options_.loss.scale;
  for (int round = 0;; ++round) {
    back_substitute(3 * first);
    for (int k = first; k < size(); ++k) {
      auto& v = vars_[static_cast<std::size_t>(k)];
      v.x = v.theta + delta_.segment<3>(3 * k);
    }
    if (round >= options_.max_relinearisations) break;
    moved.assign(static_cast<std::size_t>(size()), 0);
    for (int k = first; k < size(); ++k) {
      const auto& v = vars_[static_cast<std::size_t>(k)];
      moved[static_cast<std::size_t>(k)] =
          (v.x - v.theta).norm() > options_.relinearise_threshold_m;
    }
    // A robust factor's weight is part of its linearisation: where the loss is not quadratic,
    // a frozen weight biases the solution to first order, so its variables are re-linearised
    // when the weight at the new estimate has changed. Huber is quadratic (weight 1) inside
    // 0.8 c; Cauchy everywhere needs the check.
    Linearisation at_x;
    for (auto& sf : factors_) {
      if (!sf.factor.robust || !sf.lin.valid) continue;
      if (options_.loss.kind == LossKind::Huber && sf.s < 0.64 * c2) continue;
      std::array<const Eigen::Vector3d*, 3> xp{nullptr, nullptr, nullptr};
      bool in_range = false;
      for (int k = 0; k < sf.factor.num_vars; ++k) {
        xp[static_cast<std::size_t>(k)] = &vars_[static_cast<std::size_t>(sf.index[k])].x;
        in_range |= sf.index[static_cast<std::size_t>(k)] >= first;
      }
      if (!in_range || !sf.factor.evaluate(xp.data(), at_x)) continue;
      const double w = options_.loss.weight(at_x.r.head(at_x.rows).squaredNorm());
      if (std::abs(w - sf.w) <= options_.relinearise_weight_tolerance * sf.w) continue;
      for (int k = 0; k < sf.factor.num_vars; ++k) {
        if (sf.index[static_cast<std::size_t>(k)] >= first) {
          moved[static_cast<std::size_t>(sf.index[static_cast<std::size_t>(k)])] = 1;
        }
      }
    }
    int count = 0;
    for (int k = first; k < size(); ++k) {
      if (!moved[static_cast<std::size_t>(k)]) continue;
      auto& v = vars_[static_cast<std::size_t>(k)];
      v.theta = v.x;
      ++count;
    }
    if (count == 0) break;
    // Re-linearise every factor touching a moved variable; R changes from the first variable
    // any of them (or the prior, whose right-hand side follows theta) reaches.
    int first_block = size();
    for (auto& sf : factors_) {
      bool touches = false;
      int lo = size();
      for (int k = 0; k < sf.factor.num_vars; ++k) {
        const int idx = sf.index[static_cast<std::size_t>(k)];
        touches |= moved[static_cast<std::size_t>(idx)] != 0;
        lo = std::min(lo, idx);
      }
      if (!touches) continue;
      linearise(sf);
      first_block = std::min(first_block, lo);
    }
    if (prior_) {
      for (auto id : prior_->vars) {
        if (moved[static_cast<std::size_t>(index_of(id))]) {
          first_block = std::min(first_block, index_of(prior_->vars.front()));
        }
      }
    }
    cholesky_refactor(first_block);
    ++stats_.relinearisations;
    report.relinearised_variables += count;
    ++report.refactorisations;
  }
  ++stats_.solves;
  return report;
}

Eigen::Matrix3d IncrementalSolver::newest_covariance() const {
  const int n = 3 * size();
  const Eigen::Matrix3d Rnn = R_.block<3, 3>(n - 3, n - 3).triangularView<Eigen::Upper>();
  const Eigen::Matrix3d Rinv =
      Rnn.triangularView<Eigen::Upper>().solve(Eigen::Matrix3d::Identity());
  return Rinv * Rinv.transpose();
}

TrailingMarginal IncrementalSolver::trailing_marginal(int first) const {
  TrailingMarginal out;
  out.first = first;
  const int m = size() - first;
  if (m <= 0) return out;
  const int n = 3 * size();
  const int s = 3 * first;
  const Eigen::MatrixXd RT = R_.block(s, s, n - s, n - s).triangularView<Eigen::Upper>();
  const Eigen::MatrixXd Rinv =
      RT.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(n - s, n - s));
  out.covariance = Rinv * Rinv.transpose();
  const Eigen::VectorXd delta = Rinv * d_.segment(s, n - s);
  out.mean.resize(static_cast<std::size_t>(m));
  for (int k = 0; k < m; ++k) {
    out.mean[static_cast<std::size_t>(k)] =
        vars_[static_cast<std::size_t>(first + k)].theta + delta.segment<3>(3 * k);
  }
  return out;
}

Eigen::MatrixXd IncrementalSolver::R() const {
  const int n = 3 * size();
  return R_.topLeftCorner(n, n).triangularView<Eigen::Upper>();
}

Eigen::VectorXd IncrementalSolver::d() const { return d_.head(3 * size()); }

WindowProblem IncrementalSolver::snapshot() const {
  WindowProblem p;
  p.variables.assign(vars_.begin(), vars_.end());
  p.factors.reserve(factors_.size());
  for (const auto& sf : factors_) p.factors.push_back(sf.factor);
  p.prior = prior_;
  p.loss = options_.loss;
  return p;
}

}  // namespace mmeloc::optimizer
