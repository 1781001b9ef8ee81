#include "mmeloc/optimizer/short_term.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace mmeloc::optimizer {

namespace {

using Mat6 = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
using Vec6 = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;

// Information form (Omega, eta) of the linear terms with robust weights evaluated at `at`:
// E_lin(t) = t^T Omega t - 2 eta^T t + const.
bool linear_information(const ShortTermProblem& p, const RobustLoss& loss,
                        const Eigen::Vector3d& at, Eigen::Matrix3d& Omega, Eigen::Vector3d& eta) {
  const int terms = static_cast<int>(p.linear.size());
  Omega.setZero();
  eta.setZero();
  if (terms == 0) return false;
  Mat6 C = Mat6::Zero(3 * terms, 3 * terms);
  Vec6 z(3 * terms);
  for (int a = 0; a < terms; ++a) {
    const auto& ta = p.linear[static_cast<std::size_t>(a)];
    Eigen::Vector3d za = ta.offset;
    for (int k = 0; k < ta.count; ++k) {
      za += ta.coeff[static_cast<std::size_t>(k)] *
            p.window_mean[static_cast<std::size_t>(ta.index[static_cast<std::size_t>(k)])];
    }
    z.segment<3>(3 * a) = za;
    // C_ab = sum_kl c_ak c_bl S(idx_ak, idx_bl)  (+ the term's own noise on the diagonal).
    for (int b = 0; b < terms; ++b) {
      const auto& tb = p.linear[static_cast<std::size_t>(b)];
      Eigen::Matrix3d blk = Eigen::Matrix3d::Zero();
      for (int k = 0; k < ta.count; ++k) {
        for (int l = 0; l < tb.count; ++l) {
          blk += ta.coeff[static_cast<std::size_t>(k)] * tb.coeff[static_cast<std::size_t>(l)] *
                 p.window_covariance.block<3, 3>(3 * ta.index[static_cast<std::size_t>(k)],
                                                 3 * tb.index[static_cast<std::size_t>(l)]);
        }
      }
      C.block<3, 3>(3 * a, 3 * b) = blk;
    }
    double var = ta.sigma_m * ta.sigma_m;
    if (ta.robust) {
      const double s = (at - za).squaredNorm() / var;
      var /= loss.weight(s);
    }
    C.block<3, 3>(3 * a, 3 * a).diagonal().array() += var;
  }
  const Eigen::LLT<Mat6> llt(C);
  if (llt.info() != Eigen::Success) return false;
  Mat6 M(3 * terms, 3);
  for (int a = 0; a < terms; ++a) M.block<3, 3>(3 * a, 0).setIdentity();
  const Mat6 CiM = llt.solve(M);
  Omega = M.transpose() * CiM;
  eta = CiM.transpose() * z;
  return true;
}

// Gauss-Newton normal equations at t: H = Omega + sum w J^T J, g = Omega t - eta + sum w J^T r.
bool normal_equations(const ShortTermProblem& p, const RobustLoss& loss, const Eigen::Vector3d& t,
                      Eigen::Matrix3d& H, Eigen::Vector3d& g) {
  Eigen::Matrix3d Omega;
  Eigen::Vector3d eta;
  const bool has_linear = linear_information(p, loss, t, Omega, eta);
  H = Omega;
  g = Omega * t - eta;
  bool any = has_linear;
  const Eigen::Vector3d* x[1] = {&t};
  Linearisation lin;
  const auto add = [&](const auto& factor) {
    if (!factor.evaluate(x, lin)) return;
    const auto r = lin.r.head(lin.rows);
    const auto J = lin.J.block(0, 0, lin.rows, 3);
    const double w = loss.weight(r.squaredNorm());
    H += w * J.transpose() * J;
    g += w * J.transpose() * r;
    any = true;
  };
  if (p.event) add(*p.event);
  if (p.range) add(*p.range);
  if (p.direction) add(*p.direction);
  return any;
}

}  // namespace

LinearPrediction predict_linear(const ShortTermProblem& problem, const RobustLoss& loss,
                                const Eigen::Vector3d& at) {
  LinearPrediction out;
  Eigen::Vector3d eta;
  if (!linear_information(problem, loss, at, out.information, eta)) return out;
  const Eigen::LLT<Eigen::Matrix3d> llt(out.information);
  if (llt.info() != Eigen::Success) return out;
  out.mean = llt.solve(eta);
  out.valid = true;
  return out;
}

ShortTermResult solve_short_term(const ShortTermProblem& problem, const RobustLoss& loss,
                                 const ShortTermParams& params) {
  ShortTermResult out;
  Eigen::Vector3d t = problem.initial;
  Eigen::Matrix3d H;
  Eigen::Vector3d g;
  for (int it = 0; it < params.max_iterations; ++it) {
    if (!normal_equations(problem, loss, t, H, g)) return out;
    bool invertible = false;
    Eigen::Matrix3d Hinv;
    H.computeInverseWithCheck(Hinv, invertible);  // closed form (cofactors) for 3x3
    if (!invertible) return out;
    const Eigen::Vector3d step = -Hinv * g;
    t += step;
    out.iterations = it + 1;
    if (step.norm() < params.step_tolerance_m) {
      out.converged = true;
      break;
    }
  }
  // Covariance: the inverse Gauss-Newton Hessian at the solution.
  if (!normal_equations(problem, loss, t, H, g)) return out;
  bool invertible = false;
  H.computeInverseWithCheck(out.covariance, invertible);
  if (!invertible) return out;
  out.t_ED = t;
  out.valid = true;
  return out;
}

}  // namespace mmeloc::optimizer
