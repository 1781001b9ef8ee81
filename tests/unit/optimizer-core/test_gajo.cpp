// GIVEN simulated drone trajectories 3-4 m above the pad and the measurements and IMU samples a
// perfect tracker and flight controller would report WHEN GAJO processes them THEN noise-free
// estimates equal the truth, noisy estimates are consistent with their covariance (NEES), the
// motion-aware trigger follows the IMU, and missing modalities degrade and recover as specified.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "mmeloc/geometry/calibration.hpp"
#include "mmeloc/geometry/direction.hpp"
#include "mmeloc/optimizer/gajo.hpp"
#include "sim.hpp"

using namespace mmeloc::optimizer;
using mmeloc::geometry::Calibration;

namespace {

Calibration calibration() {
  Calibration c = mmeloc::geometry::load_calibration("config/calibration/pad_default.yaml");
  c.T_ER.linear() = mmeloc::geometry::rotation_from_rpy(0.05, -0.08, 0.3);
  c.T_WE.linear() = mmeloc::geometry::rotation_from_rpy(0.02, 0.0, 0.7);
  return c;
}

Params shipped() { return load_params("config/optimizer/optimizer.yaml"); }

void feed_imu_until(Gajo& g, const Calibration& c,
                    const std::function<Eigen::Vector3d(double)>& a_E, double& next_s,
                    double until_s, const Eigen::Vector3d& bias = Eigen::Vector3d::Zero()) {
  for (; next_s <= until_s + 1e-12; next_s += 1e-3)
    g.feed_imu(sim::imu_sample(c, next_s, a_E(next_s), bias));
}

// Position of the drone in W computed here from the calibration.
Eigen::Vector3d to_world(const Calibration& c, const Eigen::Vector3d& t_ED) {
  return c.T_WE.linear() * t_ED + c.T_WE.translation();
}

}  // namespace

// ----------------------------------------------------------------------------------------------
class OptimizerNoiseFree : public ::testing::TestWithParam<bool> {};

TEST_P(OptimizerNoiseFree,
       GivenConstantVelocityWithUnevenStepsAndRadarGapsThenEstimatesEqualTruth) {
  const bool adaptive = GetParam();
  const Calibration calib = calibration();
  Params p = shipped();
  p.window.adaptive = adaptive;
  Gajo gajo(p, calib);
  const sim::Line line;
  sim::Sensors sensors(calib, {}, 1);
  double imu_s = -0.2;
  const double steps[] = {0.004, 0.007, 0.005, 0.0035, 0.006};
  double s = 0.0;
  for (int i = 0; i < 300; ++i) {
    feed_imu_until(
        gajo, calib, [&](double t) { return line.at(t).a; }, imu_s, s);
    const bool radar = (i % 3 == 0) || i < 2;  // event-only measurements in between
    const Location out = gajo.feed_measurement(sensors.measure(s, line.at(s).p, true, radar));
    ASSERT_LT((out.t_ED - line.at(s).p).norm(), 1e-9) << "step " << i;
    ASSERT_LT((out.p_W - to_world(calib, line.at(s).p)).norm(), 1e-9) << "step " << i;
    if (i > 20) {
      ASSERT_LT((out.velocity - calib.T_WE.linear() * line.v).norm(), 1e-6) << "step " << i;
      ASSERT_EQ(out.status, Status::Tracking);
    }
    for (const auto& v : gajo.window().snapshot().variables) {
      ASSERT_LT((v.x - line.at(1e-9 * static_cast<double>(v.stamp_ns)).p).norm(), 1e-9)
          << "step " << i;
    }
    s += steps[i % 5];
  }
  if (adaptive) {
    EXPECT_EQ(gajo.stats().motion_triggers, 0u);  // the IMU agrees: nothing to optimise
  } else {
    EXPECT_EQ(gajo.stats().window_optimisations, 300u - 1u);
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, OptimizerNoiseFree, ::testing::Values(false, true),
                         [](const auto& param_info) {
                           return param_info.param ? "Adaptive" : "FixedWindow";
                         });

TEST(OptimizerNoiseFreeCurve,
     GivenCurvedTrajectoryAndNegligibleMotionPriorThenEstimatesEqualTruth) {
  const Calibration calib = calibration();
  Params p = shipped();
  p.window.adaptive = false;
  p.factors.accel_psd = 1e14;  // the curve is not constant-velocity; let the measurements speak
  Gajo gajo(p, calib);
  const sim::Curve curve;
  sim::Sensors sensors(calib, {}, 1);
  for (int i = 0; i < 400; ++i) {
    const double s = 0.005 * i;
    const Location out = gajo.feed_measurement(sensors.measure(s, curve.at(s).p, true, true));
    ASSERT_LT((out.t_ED - curve.at(s).p).norm(), 1e-9) << "step " << i;
  }
}

// ----------------------------------------------------------------------------------------------
// NEES. For the estimator's covariance to be the error's, the truth must follow the model the
// factors assume, so each run draws its trajectory from the constant-velocity prior itself:
// t_k = (1 + rho) t_{k-1} - rho t_{k-2} + w_k, w_k ~ N(0, q dt2^2 (dt1 + dt2) / 3 I), starting on
// the analytic curve; measurements carry the factors' Gaussian noise.
struct NeesCase {
  const char* name;
  bool adaptive;  // with an IMU and a Delta no miss reaches: every output is short-term
};

class OptimizerNees : public ::testing::TestWithParam<NeesCase> {};

TEST_P(OptimizerNees, GivenGaussianNoiseWhenManyRunsThenAverageNeesIsWithinChiSquareBounds) {
  const Calibration calib = calibration();
  Params p = shipped();
  p.window.adaptive = GetParam().adaptive;
  p.window.motion_threshold_m = 10.0;
  p.factors.accel_psd = 0.5;
  const int runs = 150, steps = 200;
  const double dt = 0.005;
  double nees_newest = 0.0, nees_oldest = 0.0;
  std::mt19937_64 truth_rng(2024);
  std::normal_distribution<double> n01(0.0, 1.0);
  const sim::Curve curve;
  for (int r = 0; r < runs; ++r) {
    Gajo gajo(p, calib);
    sim::Sensors sensors(calib,
                         {p.factors.sigma_event_px, p.factors.sigma_range_m,
                          p.factors.sigma_direction_rad, p.factors.sigma_translation_m},
                         1000 + static_cast<std::uint64_t>(r));
    std::vector<Eigen::Vector3d> truth = {curve.at(0.0).p, curve.at(dt).p};
    const double sigma_w = std::sqrt(p.factors.accel_psd * dt * dt * (2 * dt) / 3.0);
    Location out;
    int short_term_outputs = 0;
    if (p.window.adaptive) {
      for (int k = -100; k <= 1000 * static_cast<int>(steps * dt) + 10; ++k) {
        gajo.feed_imu(sim::imu_sample(calib, 1e-3 * k, Eigen::Vector3d::Zero()));
      }
    }
    for (int i = 0; i < steps; ++i) {
      if (i >= 2) {
        truth.push_back(2.0 * truth[static_cast<std::size_t>(i - 1)] -
                        truth[static_cast<std::size_t>(i - 2)] +
                        sigma_w * Eigen::Vector3d(n01(truth_rng), n01(truth_rng), n01(truth_rng)));
      }
      out = gajo.feed_measurement(sensors.measure(dt * i, truth.back(), true, true));
      // From the third measurement on (the first two have no velocity to predict with).
      short_term_outputs += (i >= 2 && !out.window_optimised) ? 1 : 0;
    }
    if (p.window.adaptive) {
      ASSERT_EQ(short_term_outputs, steps - 2);
    }
    const Eigen::Vector3d e = out.t_ED - truth.back();
    nees_newest += e.dot(out.covariance_E.inverse() * e);
    // The oldest (most smoothed) window variable with its marginal covariance from R.
    const auto& w = gajo.window();
    const auto marg = w.trailing_marginal(0);
    const auto idx = static_cast<std::size_t>(steps - w.size());
    const Eigen::Vector3d e0 = (p.window.adaptive ? marg.mean[0] : w.variable(0).x) - truth[idx];
    nees_oldest += e0.dot(marg.covariance.topLeftCorner<3, 3>().inverse() * e0);
  }
  nees_newest /= runs;
  nees_oldest /= runs;
  const double lo = sim::chi2_quantile(3.0 * runs, -1.959964) / runs;
  const double hi = sim::chi2_quantile(3.0 * runs, 1.959964) / runs;
  std::printf("%s: average NEES newest %.3f, oldest in window %.3f, 95%% bounds [%.3f, %.3f]\n",
              GetParam().name, nees_newest, nees_oldest, lo, hi);
  EXPECT_GT(nees_newest, lo);
  EXPECT_LT(nees_newest, hi);
  EXPECT_GT(nees_oldest, lo);
  EXPECT_LT(nees_oldest, hi);
}

INSTANTIATE_TEST_SUITE_P(Modes, OptimizerNees,
                         ::testing::Values(NeesCase{"FixedWindow", false},
                                           NeesCase{"ShortTerm", true}),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

// ----------------------------------------------------------------------------------------------
// Motion-aware trigger. Noise-free curve at 200 Hz, IMU at 1 kHz. With a constant accelerometer
// bias b the prediction from anchor i-j (lag h, velocity from the IMU-corrected secant over
// baseline T) misses by 0.5 |b| (T h + h^2), derived here; the optimised span is the largest j
// whose miss exceeds Delta, and there is none when every miss is below Delta.
struct TriggerCase {
  const char* name;
  double bias;  // [m/s^2]
};

class OptimizerMotionTrigger : public ::testing::TestWithParam<TriggerCase> {};

TEST_P(OptimizerMotionTrigger,
       GivenImuBiasThenTriggerFiresExactlyWhenPredictionMissesByMoreThanDelta) {
  const Calibration calib = calibration();
  const Params p = shipped();
  Gajo gajo(p, calib);
  const sim::Curve curve;
  sim::Sensors sensors(calib, {}, 1);
  const Eigen::Vector3d bias = GetParam().bias * Eigen::Vector3d(0.6, 0.0, 0.8);
  double imu_s = -0.2;
  const double dt = 0.005, T = p.imu.velocity_baseline_s, delta = p.window.motion_threshold_m;
  int triggered = 0, checked = 0;
  double max_error = 0.0;
  for (int i = 0; i < 240; ++i) {
    const double s = dt * i;
    feed_imu_until(
        gajo, calib, [&](double t) { return curve.at(t).a; }, imu_s, s, bias);
    const Location out = gajo.feed_measurement(sensors.measure(s, curve.at(s).p, true, true));
    // Noise-free, so only the constant-velocity prior's model error on the curve remains.
    max_error = std::max(max_error, (out.t_ED - curve.at(s).p).norm());
    const MotionCheck& mc = gajo.last_motion_check();
    if (i < 80) continue;  // window and velocity baseline full
    ASSERT_TRUE(mc.evaluated);
    ASSERT_TRUE(mc.imu_available);
    ASSERT_EQ(mc.deviations_m.size(), static_cast<std::size_t>(p.window.size - 1));
    int expected_span = 0;
    for (std::size_t j = 1; j <= mc.deviations_m.size(); ++j) {
      const double h = dt * static_cast<double>(j);
      const double miss = 0.5 * GetParam().bias * (T * h + h * h);
      EXPECT_NEAR(mc.deviations_m[j - 1], miss, 1e-3) << "j " << j;
      if (miss > delta) expected_span = static_cast<int>(j);
    }
    EXPECT_EQ(mc.trigger_span, expected_span);
    EXPECT_EQ(out.window_optimised, expected_span > 0);
    if (expected_span > 0) {
      EXPECT_EQ(out.window_size, expected_span + 1);
    }
    EXPECT_EQ(mc.trigger_span > 0, mc.max_deviation_m > delta);
    triggered += out.window_optimised ? 1 : 0;
    ++checked;
  }
  std::printf("%s: largest estimate error %.3g m\n", GetParam().name, max_error);
  EXPECT_LT(max_error, 1e-3);
  if (GetParam().bias > 2.5) {
    EXPECT_EQ(triggered, checked);  // 0.5 b (T h + h^2) > Delta at the oldest anchor
  } else {
    EXPECT_EQ(triggered, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(Bias, OptimizerMotionTrigger,
                         ::testing::Values(TriggerCase{"Consistent", 0.0},
                                           TriggerCase{"BelowDelta", 1.0},
                                           TriggerCase{"AboveDelta", 3.0}),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(OptimizerMotionTrigger, GivenNoImuThenWholeWindowIsOptimised) {
  const Calibration calib = calibration();
  Gajo gajo(shipped(), calib);
  const sim::Curve curve;
  sim::Sensors sensors(calib, {}, 1);
  for (int i = 0; i < 60; ++i) {
    const Location out =
        gajo.feed_measurement(sensors.measure(0.005 * i, curve.at(0.005 * i).p, true, true));
    if (i == 0) continue;
    EXPECT_TRUE(out.window_optimised);
    EXPECT_EQ(out.window_size, gajo.window().size());
    EXPECT_FALSE(gajo.last_motion_check().imu_available);
  }
  EXPECT_EQ(gajo.stats().imu_unavailable, 59u);
}

// ----------------------------------------------------------------------------------------------
// Missing modalities, on the curve with noise, IMU throughout, default configuration.
namespace {
struct Phase {
  double until_s;
  bool event;
  bool radar;
};
}  // namespace

TEST(OptimizerDropouts,
     GivenRadarThenEventsThenBothSilentThenStatusCovarianceAndRecoveryAsSpecified) {
  const Calibration calib = calibration();
  const Params p = shipped();
  Gajo gajo(p, calib);
  const sim::Curve curve;
  sim::Sensors sensors(calib, {1.5, 0.05, 0.05, 0.05}, 77);
  double imu_s = -0.2;
  const double dt = 0.005;
  const auto trace_at = [](const Location& l) { return l.covariance.trace(); };

  std::vector<std::pair<double, Location>> log;
  const auto run = [&](double from, double until, bool event, bool radar) {
    for (double s = from; s < until - 1e-9; s += dt) {
      feed_imu_until(
          gajo, calib, [&](double t) { return curve.at(t).a; }, imu_s, s);
      Location out;
      if (event || radar) {
        if (!radar) sensors.forget_radar();
        out = gajo.feed_measurement(sensors.measure(s, curve.at(s).p, event, radar));
      } else {
        out = gajo.predict(sim::ns(s));
      }
      log.emplace_back(s, out);
    }
  };
  const auto at = [&](double s) -> const Location& {
    for (const auto& e : log) {
      if (std::abs(e.first - s) < dt / 2) return e.second;
    }
    ADD_FAILURE() << "no output at " << s;
    return log.back().second;
  };

  run(0.0, 1.0, true, true);    // tracking
  run(1.0, 1.5, true, false);   // radar silent
  run(1.5, 2.5, true, true);    // back
  run(2.5, 3.0, false, true);   // events silent
  run(3.0, 3.5, true, true);    // back
  run(3.5, 5.0, false, false);  // both silent: predictions, then lost
  run(5.0, 5.5, true, true);    // back

  // Tracking before the dropout.
  EXPECT_EQ(at(0.95).status, Status::Tracking);
  const double tracking_trace = trace_at(at(0.95));
  // Radar silent: degraded after radar_timeout, covariance grows while it lasts.
  EXPECT_EQ(at(1.05).status, Status::Tracking);
  EXPECT_EQ(at(1.15).status, Status::DegradedNoRadar);
  EXPECT_EQ(at(1.45).status, Status::DegradedNoRadar);
  EXPECT_GT(trace_at(at(1.2)), tracking_trace);
  EXPECT_GT(trace_at(at(1.3)), trace_at(at(1.2)));
  EXPECT_GT(trace_at(at(1.45)), trace_at(at(1.3)));
  EXPECT_LT((at(1.45).t_ED - curve.at(1.45).p).norm(), 0.3);
  // Recovery.
  EXPECT_EQ(at(1.5).status, Status::Tracking);
  EXPECT_LT(trace_at(at(1.7)), trace_at(at(1.45)));
  EXPECT_LT(trace_at(at(2.4)), 2.0 * tracking_trace);
  EXPECT_LT((at(2.4).t_ED - curve.at(2.4).p).norm(), 0.05);
  // Events silent.
  EXPECT_EQ(at(2.6).status, Status::DegradedNoEvents);
  EXPECT_EQ(at(2.95).status, Status::DegradedNoEvents);
  EXPECT_GT(trace_at(at(2.6)), tracking_trace);
  EXPECT_GT(trace_at(at(2.95)), trace_at(at(2.6)));
  EXPECT_LT((at(2.95).t_ED - curve.at(2.95).p).norm(), 0.3);
  EXPECT_EQ(at(3.0).status, Status::Tracking);
  EXPECT_LT(trace_at(at(3.45)), 2.0 * tracking_trace);
  // Both silent: constant-velocity predictions with growing covariance, then Lost.
  EXPECT_EQ(at(3.6).status, Status::Degraded);
  EXPECT_EQ(at(4.4).status, Status::Degraded);
  EXPECT_GT(trace_at(at(3.8)), trace_at(at(3.6)));
  EXPECT_GT(trace_at(at(4.4)), trace_at(at(3.8)));
  EXPECT_LT((at(3.6).t_ED - curve.at(3.6).p).norm(), 0.1);
  EXPECT_EQ(at(4.6).status, Status::Lost);
  EXPECT_EQ(at(4.95).status, Status::Lost);
  // Data return: a new track, tracking straight away.
  EXPECT_EQ(at(5.0).status, Status::Tracking);
  EXPECT_EQ(at(5.45).status, Status::Tracking);
  EXPECT_LT((at(5.45).t_ED - curve.at(5.45).p).norm(), 0.05);
  EXPECT_EQ(gajo.stats().resets, 1u);
}

TEST(OptimizerDropouts, GivenEventsOnlyAtStartThenInitialisingUntilRadarArrives) {
  const Calibration calib = calibration();
  Gajo gajo(shipped(), calib);
  const sim::Curve curve;
  sim::Sensors sensors(calib, {}, 1);
  for (int i = 0; i < 5; ++i) {
    const Location out =
        gajo.feed_measurement(sensors.measure(0.005 * i, curve.at(0.005 * i).p, true, false));
    EXPECT_EQ(out.status, Status::Initialising);
    EXPECT_GE(out.covariance.diagonal().minCoeff(), 0.999 * kUnknownVariance);
  }
  const Location out = gajo.feed_measurement(sensors.measure(0.025, curve.at(0.025).p, true, true));
  EXPECT_EQ(out.status, Status::Tracking);
  EXPECT_LT((out.t_ED - curve.at(0.025).p).norm(), 1e-9);
}

TEST(OptimizerMeasurements, GivenOutOfOrderOrRepeatedRadarScanThenIgnored) {
  const Calibration calib = calibration();
  Gajo gajo(shipped(), calib);
  const sim::Curve curve;
  sim::Sensors sensors(calib, {}, 1);
  for (int i = 0; i < 10; ++i)
    gajo.feed_measurement(sensors.measure(0.005 * i, curve.at(0.005 * i).p, true, true));
  const int before = gajo.window().size();
  gajo.feed_measurement(
      sensors.measure(0.02, curve.at(0.02).p, true, true));  // older than the newest
  EXPECT_EQ(gajo.stats().rejected, 1u);
  EXPECT_EQ(gajo.window().size(), before);
  // The same radar scan attached to the next event slice is not used twice.
  auto m = sensors.measure(0.05, curve.at(0.05).p, true, true);
  gajo.feed_measurement(m);
  const auto scans = gajo.stats().radar_scans_used;
  m.stamp_ns += sim::ns(0.001);
  m.x_px = sim::project(calib.camera, curve.at(0.051).p);
  gajo.feed_measurement(m);
  EXPECT_EQ(gajo.stats().radar_scans_used, scans);
}
