// GIVEN noisy measurement streams through GAJO's window WHEN the incremental solver updates its
// square-root information matrix R (Givens rows, marginalisation, re-linearisation) THEN R
// matches the information matrix assembled here from Ceres autodiff Jacobians, marginalisation
// is the Schur complement, and the estimates agree with Ceres solving the same window in full.
#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <functional>

#include "mmeloc/geometry/calibration.hpp"
#include "mmeloc/geometry/direction.hpp"
#include "mmeloc/optimizer/ceres_window.hpp"
#include "mmeloc/optimizer/gajo.hpp"
#include "sim.hpp"

using namespace mmeloc::optimizer;
using mmeloc::geometry::Calibration;

namespace {

Calibration calibration() {
  Calibration c = mmeloc::geometry::load_calibration("config/calibration/pad_default.yaml");
  // A tilted radar and pad make frame mistakes visible.
  c.T_ER.linear() = mmeloc::geometry::rotation_from_rpy(0.05, -0.08, 0.3);
  c.T_WE.linear() = mmeloc::geometry::rotation_from_rpy(0.0, 0.0, 0.7);
  return c;
}

Params params(int window, bool adaptive) {
  Params p = load_params("config/optimizer/optimizer.yaml");
  p.window.size = window;
  p.window.adaptive = adaptive;
  return p;
}

// 200 Hz measurements of the curve with the shipped noise levels; radar on every `radar_every`-th
// measurement; every 23rd event box 25 px off (into the robust loss); IMU at 1 kHz.
void run_stream(Gajo& gajo, const Calibration& calib, int steps, int radar_every,
                const std::function<void(int, const Location&)>& after_each,
                std::uint64_t seed = 3) {
  sim::Curve curve;
  sim::Sensors sensors(calib, {1.5, 0.05, 0.05, 0.05}, seed);
  for (int k = -100; k <= 5 * steps; ++k) {
    const double s = 1e-3 * k;
    if (k <= 0) gajo.feed_imu(sim::imu_sample(calib, s, curve.at(s).a));
  }
  int imu_k = 1;
  for (int i = 0; i < steps; ++i) {
    const double s = 0.005 * i;
    for (; 1e-3 * imu_k <= s; ++imu_k)
      gajo.feed_imu(sim::imu_sample(calib, 1e-3 * imu_k, curve.at(1e-3 * imu_k).a));
    auto m = sensors.measure(s, curve.at(s).p, true, i % radar_every == 0);
    if (i % 23 == 11) m.x_px.x() += 25.0;
    const Location out = gajo.feed_measurement(m);
    after_each(i, out);
  }
}

double huber_weight(double s, double c) { return s <= c * c ? 1.0 : c / std::sqrt(s); }

// Information matrix and gradient side of the window's linearised problem at the linearisation
// points, from Ceres autodiff of the factor functors and the robust weights computed here.
void assemble(const WindowProblem& p, Eigen::MatrixXd& L, Eigen::VectorXd& g) {
  const auto n = static_cast<Eigen::Index>(p.variables.size());
  L.setZero(3 * n, 3 * n);
  g.setZero(3 * n);
  const std::int64_t first = p.variables.front().id;
  const auto col = [&](std::int64_t id) { return 3 * static_cast<Eigen::Index>(id - first); };
  for (const auto& f : p.factors) {
    std::visit(
        [&](const auto& model) {
          using F = std::decay_t<decltype(model)>;
          std::unique_ptr<ceres::CostFunction> cost;
          if constexpr (F::kVariables == 1)
            cost.reset(new ceres::AutoDiffCostFunction<F, F::kResiduals, 3>(new F(model)));
          if constexpr (F::kVariables == 2)
            cost.reset(new ceres::AutoDiffCostFunction<F, F::kResiduals, 3, 3>(new F(model)));
          if constexpr (F::kVariables == 3)
            cost.reset(new ceres::AutoDiffCostFunction<F, F::kResiduals, 3, 3, 3>(new F(model)));
          std::vector<const double*> x;
          for (int k = 0; k < F::kVariables; ++k)
            x.push_back(p.variables[static_cast<std::size_t>(f.vars[k] - first)].theta.data());
          Eigen::Matrix<double, F::kResiduals, 1> r;
          Eigen::Matrix<double, F::kResiduals, 3, Eigen::RowMajor> J[3];
          double* jac[3] = {J[0].data(), J[1].data(), J[2].data()};
          ASSERT_TRUE(cost->Evaluate(x.data(), r.data(), jac));
          const double w = f.robust ? huber_weight(r.squaredNorm(), p.loss.scale) : 1.0;
          for (int a = 0; a < F::kVariables; ++a) {
            g.segment<3>(col(f.vars[a])) -= w * J[a].transpose() * r;
            for (int b = 0; b < F::kVariables; ++b) {
              L.block<3, 3>(col(f.vars[a]), col(f.vars[b])) += w * J[a].transpose() * J[b];
            }
          }
        },
        f.model);
  }
  if (p.prior) {
    const auto& pr = *p.prior;
    Eigen::VectorXd theta(pr.anchor.size());
    for (std::size_t k = 0; k < pr.vars.size(); ++k)
      theta.segment<3>(3 * static_cast<Eigen::Index>(k)) =
          p.variables[static_cast<std::size_t>(pr.vars[k] - first)].theta;
    const Eigen::VectorXd b = pr.b - pr.A * (theta - pr.anchor);
    for (std::size_t a = 0; a < pr.vars.size(); ++a) {
      g.segment<3>(col(pr.vars[a])) +=
          pr.A.middleCols(3 * static_cast<Eigen::Index>(a), 3).transpose() * b;
      for (std::size_t c = 0; c < pr.vars.size(); ++c) {
        L.block<3, 3>(col(pr.vars[a]), col(pr.vars[c])) +=
            pr.A.middleCols(3 * static_cast<Eigen::Index>(a), 3).transpose() *
            pr.A.middleCols(3 * static_cast<Eigen::Index>(c), 3);
      }
    }
  }
}

double relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

}  // namespace

// The shipped re-linearisation (tight enough for the incremental solution to be the converged one)
// and a loose trade-off. Parameters: window W, radar on every k-th measurement, loose or shipped.
class OptimizerIncrementalVsCeres : public ::testing::TestWithParam<std::tuple<int, int, bool>> {};

TEST_P(OptimizerIncrementalVsCeres,
       GivenFixedWindowWhenCeresSolvesTheSameWindowThenEstimatesAgreeAfterEveryStep) {
  const auto [window, radar_every, loose] = GetParam();
  const Calibration calib = calibration();
  Params p = params(window, false);
  // Shipped: a variable is re-linearised once it moved 1 um (and robust weights settle), so
  // agreement is limited by convergence only: 1e-6 m. Loose: 1 mm / 1e-4 and 2 rounds; the
  // solution then trails the converged one by first-order Gauss-Newton and frozen-weight terms,
  // far below the estimates' own uncertainty (mm to cm).
  if (loose) {
    p.window.relinearise_threshold_m = 1e-3;
    p.window.relinearise_weight_tolerance = 1e-4;
    p.window.max_relinearisations = 2;
  }
  const double tolerance = loose ? 5e-4 : 1e-6;
  Gajo gajo(p, calib);
  double worst = 0.0;
  int checked = 0;
  run_stream(gajo, calib, 300, radar_every, [&](int i, const Location& out) {
    if (i > 0) {
      ASSERT_TRUE(out.window_optimised);
    }
    const WindowProblem problem = gajo.window().snapshot();
    const CeresWindowResult ref = solve_window_with_ceres(problem);
    ASSERT_TRUE(ref.usable) << ref.report;
    for (std::size_t k = 0; k < problem.variables.size(); ++k) {
      const double e = (problem.variables[k].x - ref.x[k]).norm();
      worst = std::max(worst, e);
      ASSERT_LT(e, tolerance) << "step " << i << " variable " << k << " of "
                              << problem.variables.size();
    }
    ++checked;
  });
  EXPECT_EQ(checked, 300);
  const auto& st = gajo.window().stats();
  EXPECT_GT(st.relinearisations, 0u);
  EXPECT_GT(st.marginalisations, 0u);
  std::printf(
      "W=%d radar every %d %s: worst |x_inc - x_ceres| = %.3g m; %llu solves, %llu "
      "re-linearisations, %llu marginalisations\n",
      window, radar_every, loose ? "loose" : "shipped", worst,
      static_cast<unsigned long long>(st.solves),
      static_cast<unsigned long long>(st.relinearisations),
      static_cast<unsigned long long>(st.marginalisations));
}

INSTANTIATE_TEST_SUITE_P(Windows, OptimizerIncrementalVsCeres,
                         ::testing::Combine(::testing::Values(10, 30), ::testing::Values(1, 3),
                                            ::testing::Bool()));

TEST(OptimizerIncrementalSolver,
     GivenGivensUpdatesAndMarginalisationThenRtRIsTheAssembledInformation) {
  const Calibration calib = calibration();
  Gajo gajo(params(12, false), calib);
  int checked = 0;
  run_stream(gajo, calib, 120, 2, [&](int i, const Location&) {
    if (i % 7 != 0) return;
    const auto& w = gajo.window();
    Eigen::MatrixXd L;
    Eigen::VectorXd g;
    assemble(w.snapshot(), L, g);
    const Eigen::MatrixXd R = w.R();
    EXPECT_LT(relative_difference(R.transpose() * R, L), 1e-9) << "step " << i;
    EXPECT_LT(relative_difference(R.transpose() * w.d(), g), 1e-9) << "step " << i;
    ++checked;
  });
  EXPECT_GT(checked, 10);
  EXPECT_GT(gajo.window().stats().marginalisations, 50u);
}

TEST(OptimizerIncrementalSolver, GivenWindowWhenOldestIsMarginalisedThenRIsTheSchurComplement) {
  const Calibration calib = calibration();
  Gajo gajo(params(15, false), calib);
  run_stream(gajo, calib, 60, 3, [](int, const Location&) {});
  IncrementalSolver s = gajo.window();  // a copy to marginalise
  Eigen::MatrixXd L;
  Eigen::VectorXd g;
  assemble(s.snapshot(), L, g);
  const Eigen::Index n = L.rows();
  // Schur complement of the oldest variable's block.
  const Eigen::Matrix3d L00 = L.topLeftCorner<3, 3>();
  const Eigen::MatrixXd L10 = L.bottomLeftCorner(n - 3, 3);
  const Eigen::MatrixXd S =
      L.bottomRightCorner(n - 3, n - 3) - L10 * L00.inverse() * L10.transpose();
  const Eigen::VectorXd gs = g.tail(n - 3) - L10 * L00.inverse() * g.head<3>();
  s.marginalise_oldest();
  const Eigen::MatrixXd R = s.R();
  EXPECT_LT(relative_difference(R.transpose() * R, S), 1e-9);
  EXPECT_LT(relative_difference(R.transpose() * s.d(), gs), 1e-9);
  // And the explicit prior plus the remaining factors give the same information.
  Eigen::MatrixXd L2;
  Eigen::VectorXd g2;
  assemble(s.snapshot(), L2, g2);
  EXPECT_LT(relative_difference(L2, S), 1e-9);
  EXPECT_LT(relative_difference(g2, gs), 1e-9);
}

TEST(OptimizerIncrementalSolver,
     GivenGivensUpdatedRWhenRefactoredFullyThenSameInformationAndSolution) {
  const Calibration calib = calibration();
  Gajo gajo(params(30, true), calib);  // adaptive: R grows by Givens rows between solves
  run_stream(gajo, calib, 100, 2, [](int, const Location&) {});
  IncrementalSolver a = gajo.window();
  IncrementalSolver b = gajo.window();
  b.refactor();
  EXPECT_LT(relative_difference(a.R().transpose() * a.R(), b.R().transpose() * b.R()), 1e-10);
  EXPECT_GT(b.stats().refactorisations, a.stats().refactorisations);
  const Eigen::VectorXd xa = a.R().triangularView<Eigen::Upper>().solve(a.d());
  const Eigen::VectorXd xb = b.R().triangularView<Eigen::Upper>().solve(b.d());
  EXPECT_LT((xa - xb).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(OptimizerIncrementalSolver,
     GivenShortTermOutputWhenTheWindowSolvesThenNewestEstimateIsUnchanged) {
  // The short-term step marginalises the motion prior and translation over the window's
  // estimates, so it is already the window's estimate of the newest variable.
  const Calibration calib = calibration();
  Params p = params(30, true);
  p.window.motion_threshold_m = 100.0;     // never triggered: outputs are short-term
  p.window.relinearise_threshold_m = 1.0;  // compare linear systems, no re-linearisation
  p.robust.scale = 100.0;  // Gaussian: no robust weights differing between the two linearisations
  Gajo gajo(p, calib);
  int checked = 0;
  sim::Curve curve;
  sim::Sensors sensors(calib, {1.5, 0.05, 0.05, 0.05}, 9);
  for (int k = -100; k <= 1000; ++k)
    gajo.feed_imu(sim::imu_sample(calib, 1e-3 * k, curve.at(1e-3 * k).a));
  for (int i = 0; i < 150; ++i) {
    const double s = 0.005 * i;
    const Location out = gajo.feed_measurement(sensors.measure(s, curve.at(s).p, true, i % 2 == 0));
    if (i < 20) continue;
    ASSERT_FALSE(out.window_optimised) << i;
    IncrementalSolver w = gajo.window();
    w.solve(0);
    EXPECT_LT((w.newest().x - out.t_ED).norm(), 1e-9) << "step " << i;
    EXPECT_LT((w.newest_covariance() - out.covariance_E).norm(), 1e-9 * out.covariance_E.norm())
        << i;
    ++checked;
  }
  EXPECT_EQ(checked, 130);
}
