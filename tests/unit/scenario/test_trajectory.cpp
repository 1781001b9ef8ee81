// GIVEN a trajectory shape WHEN it is evaluated THEN positions match hand-computed values, the
// analytic derivatives match finite differences, and the shape respects its area, band and speed.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "mmeloc/scenario/smooth_wave.hpp"
#include "mmeloc/scenario/trajectory.hpp"
#include "scenario_test_util.hpp"

namespace mmeloc::scenario {
namespace {

constexpr double kPi = std::numbers::pi;
// How far a unit-speed reversal lasting 1 s overshoots: 1/2 - 2 I(1/2), I(1/2) = 17.5 / 256.
constexpr double kOvershootPerSecond = 0.5 - 2.0 * 17.5 / 256.0;

ZigzagConfig zigzag_config() {
  ZigzagConfig c;
  c.center_m = {0.2, -0.1};
  c.area_m = {3.0, 2.0};
  c.altitude_min_m = 3.0;
  c.altitude_max_m = 4.0;
  c.altitude_period_s = 12.0;
  c.legs_per_sweep = 6;
  c.turn_overshoot_m = 0.4;
  c.mean_speed_mps = 0.75;
  return c;
}

SquareSpiralConfig spiral_config() {
  SquareSpiralConfig c;
  c.center_m = {0.3, 0.1};
  c.start_half_side_m = 1.5;
  c.end_half_side_m = 0.5;
  c.start_altitude_m = 4.0;
  c.end_altitude_m = 3.0;
  c.corner_fraction = 0.5;
  c.mean_speed_mps = 0.75;
  return c;
}

DescentConfig descent_config() {
  DescentConfig c;
  c.start_m = {0.8, -0.5, 4.0};
  c.touchdown_m = {0.0, 0.0};
  c.touchdown_height_m = 0.3;
  c.start_time_s = 2.0;
  c.mean_speed_mps = 0.3;
  return c;
}

HoverConfig hover_config() {
  HoverConfig c;
  c.position_m = {0.5, -0.4, 3.2};
  c.sway_amplitude_m = {0.05, 0.08, 0.02};
  c.sway_period_s = {4.0, 6.0, 3.0};
  return c;
}

// Mean of |v_xy| over [0, T] by the trapezoid rule at 1 ms (independent of the library's
// Simpson-based summary).
double mean_horizontal_speed_trapezoid(const Trajectory& t, double T) {
  const int n = static_cast<int>(std::round(T / 1e-3));
  const double h = T / n;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double w = (i == 0 || i == n) ? 0.5 : 1.0;
    sum += w * t.path(i * h).v_W.head<2>().norm();
  }
  return sum * h / T;
}

// v = dp/dt, a = dv/dt, j = da/dt by central differences (h = 1e-5 s) at many times.
void expect_derivatives_match_finite_differences(const Trajectory& traj, double T) {
  constexpr double h = 1e-5;
  for (double t = 0.0137; t < T; t += T / 397.0) {
    const PathSample p = traj.path(t), lo = traj.path(t - h), hi = traj.path(t + h);
    const Eigen::Vector3d v_fd = (hi.p_W - lo.p_W) / (2.0 * h);
    const Eigen::Vector3d a_fd = (hi.v_W - lo.v_W) / (2.0 * h);
    const Eigen::Vector3d j_fd = (hi.a_W - lo.a_W) / (2.0 * h);
    EXPECT_LT((p.v_W - v_fd).norm(), 1e-6) << traj.kind() << " velocity at t = " << t;
    EXPECT_LT((p.a_W - a_fd).norm(), 1e-6) << traj.kind() << " acceleration at t = " << t;
    EXPECT_LT((p.j_W - j_fd).norm(), 1e-5) << traj.kind() << " jerk at t = " << t;
  }
}

TEST(ScenarioSmoothWave, GivenSepticWhenEvaluatedThenEndpointsAndIntegralAreExact) {
  EXPECT_DOUBLE_EQ(Septic::s(0.0), 0.0);
  EXPECT_DOUBLE_EQ(Septic::s(1.0), 1.0);
  EXPECT_DOUBLE_EQ(Septic::s(0.5), 0.5);
  EXPECT_DOUBLE_EQ(Septic::integral(1.0), 0.5);
  EXPECT_DOUBLE_EQ(Septic::ds(0.5), 140.0 / 64.0);
  for (double u : {0.0, 1.0}) {
    EXPECT_DOUBLE_EQ(Septic::ds(u), 0.0);
    EXPECT_DOUBLE_EQ(Septic::dds(u), 0.0);
    EXPECT_NEAR(Septic::ddds(u), 0.0, 1e-12);
  }
}

TEST(ScenarioSmoothWave, GivenTriangleWaveWhenEvaluatedThenLegsAreStraightAndApexIsTheAmplitude) {
  // Amplitude 1.5 m, legs at 0.8 m/s, reversals of 1.2 s: overshoot e = 0.8 * 1.2 * c.
  const double e = 0.8 * 1.2 * kOvershootPerSecond;
  const SmoothWave w = SmoothWave::triangle(1.5, 0.8, 1.2);
  const double leg_s = 2.0 * (1.5 - e) / 0.8;
  EXPECT_NEAR(w.period_s(), 2.0 * (leg_s + 1.2), 1e-12);
  const WaveSample start = w.at(0.0);
  EXPECT_NEAR(start.x, -(1.5 - e), 1e-12);
  EXPECT_DOUBLE_EQ(start.v, 0.8);
  const WaveSample mid = w.at(0.5 * leg_s);
  EXPECT_NEAR(mid.x, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(mid.a, 0.0);
  const WaveSample apex = w.at(leg_s + 0.6);
  EXPECT_NEAR(apex.x, 1.5, 1e-12);
  EXPECT_NEAR(apex.v, 0.0, 1e-12);
  // Peak reversal deceleration: (35/16) |dv| / w = (35/16) 1.6 / 1.2.
  EXPECT_NEAR(apex.a, -35.0 / 16.0 * 1.6 / 1.2, 1e-12);
  // Periodic.
  EXPECT_NEAR(w.at(0.3 + 3.0 * w.period_s()).x, w.at(0.3).x, 1e-9);
}

TEST(ScenarioSmoothWave, GivenSegmentsThatDoNotCloseWhenBuiltThenItThrows) {
  EXPECT_THROW(SmoothWave({{1.0, 1.0, 1.0}, {1.0, 1.0, 0.0}}, 0.0), std::invalid_argument);
  EXPECT_THROW(SmoothWave({{1.0, 1.0, 1.0}, {1.0, 0.5, 0.5}}, 0.0), std::invalid_argument);
}

TEST(ScenarioTrajectory, GivenZigzagWhenEvaluatedAtChosenTimesThenPositionsMatchHandValues) {
  const ZigzagConfig c = zigzag_config();
  const ZigzagTrajectory z(c, {}, 25.0);
  const double l = z.lambda_per_s();
  ASSERT_GT(l, 0.0);
  // y leg speed ratio from the half-period identity D_y / r_y = legs D_x,
  // D = 2 (A - e) + e / c (distance-equivalent of a half period).
  const double dx = 2.0 * (1.5 - 0.4) + 0.4 / kOvershootPerSecond;
  const double dy = 2.0 * (1.0 - 0.4) + 0.4 / kOvershootPerSecond;
  EXPECT_NEAR(z.y_leg_speed_ratio(), dy / (6.0 * dx), 1e-12);
  const double r_y = dy / (6.0 * dx);
  const double wx = 0.4 / kOvershootPerSecond;          // x reversal, unit-rate seconds
  const double wy = 0.4 / (kOvershootPerSecond * r_y);  // y reversal

  // t = 0: centre of the x legs moving +x, lower edge of the area in y, mid band rising.
  PathSample p = z.path(0.0);
  EXPECT_NEAR(p.p_W.x(), 0.2, 1e-12);
  EXPECT_NEAR(p.p_W.y(), -0.1 - 1.0, 1e-12);
  EXPECT_NEAR(p.p_W.z(), 3.5, 1e-12);
  EXPECT_NEAR(p.v_W.x(), l, 1e-12);
  EXPECT_NEAR(p.v_W.y(), 0.0, 1e-12);
  EXPECT_NEAR(p.v_W.z(), 0.5 * 2.0 * kPi / 12.0, 1e-12);

  // End of the first half-leg: x = c_x + A - e, still at leg speed.
  p = z.path((1.5 - 0.4) / l);
  EXPECT_NEAR(p.p_W.x(), 0.2 + 1.1, 1e-9);
  EXPECT_NEAR(p.v_W.x(), l, 1e-9);
  EXPECT_NEAR(p.a_W.x(), 0.0, 1e-9);

  // Middle of the first reversal: x at the area's edge, at rest in x.
  p = z.path((1.1 + 0.5 * wx) / l);
  EXPECT_NEAR(p.p_W.x(), 0.2 + 1.5, 1e-9);
  EXPECT_NEAR(p.v_W.x(), 0.0, 1e-9);

  // End of the y reversal: y = c_y - (A_y - e_y), moving +y at r_y lambda.
  p = z.path(0.5 * wy / l);
  EXPECT_NEAR(p.p_W.y(), -0.1 - 0.6, 1e-9);
  EXPECT_NEAR(p.v_W.y(), r_y * l, 1e-9);

  // Quarter altitude period: top of the band, vertical rest.
  p = z.path(3.0);
  EXPECT_NEAR(p.p_W.z(), 4.0, 1e-12);
  EXPECT_NEAR(p.v_W.z(), 0.0, 1e-12);
}

TEST(ScenarioTrajectory, GivenZigzagWhenSampledEveryMillisecondThenItStaysInTheAreaAndBand) {
  const ZigzagConfig c = zigzag_config();
  const ZigzagTrajectory z(c, {}, 25.0);
  double max_acc = 0.0;
  for (int i = 0; i <= 25000; ++i) {
    const PathSample p = z.path(i * 1e-3);
    EXPECT_LE(std::abs(p.p_W.x() - 0.2), 1.5 + 1e-12);
    EXPECT_LE(std::abs(p.p_W.y() + 0.1), 1.0 + 1e-12);
    EXPECT_GE(p.p_W.z(), 3.0 - 1e-12);
    EXPECT_LE(p.p_W.z(), 4.0 + 1e-12);
    max_acc = std::max(max_acc, p.a_W.norm());
  }
  // Bounded: a reversal from +V to -V over w peaks at (35/16) 2 V / w, V = lambda.
  const double l = z.lambda_per_s();
  const double wx = 0.4 / (kOvershootPerSecond * l);
  EXPECT_LT(max_acc, 35.0 / 16.0 * 2.0 * l / wx + 0.5);
}

TEST(ScenarioTrajectory, GivenEachShapeWhenDifferentiatedNumericallyThenAnalyticDerivativesMatch) {
  const double T = 25.0;
  expect_derivatives_match_finite_differences(ZigzagTrajectory(zigzag_config(), {}, T), T);
  expect_derivatives_match_finite_differences(SquareSpiralTrajectory(spiral_config(), {}, T), T);
  expect_derivatives_match_finite_differences(DescentTrajectory(descent_config(), {}), T);
  expect_derivatives_match_finite_differences(HoverTrajectory(hover_config(), {}), T);
}

TEST(ScenarioTrajectory, GivenExplicitMeanSpeedWhenIntegratedThenMeanHorizontalSpeedMatches) {
  ZigzagConfig zc = zigzag_config();
  zc.mean_speed_mps = 0.9;
  EXPECT_NEAR(mean_horizontal_speed_trapezoid(ZigzagTrajectory(zc, {}, 25.0), 25.0), 0.9, 1e-4);
  SquareSpiralConfig sc = spiral_config();
  sc.mean_speed_mps = 0.6;
  EXPECT_NEAR(mean_horizontal_speed_trapezoid(SquareSpiralTrajectory(sc, {}, 30.0), 30.0), 0.6,
              1e-4);
}

TEST(ScenarioTrajectory, GivenSquareSpiralWhenEvaluatedAtSideMiddlesThenPositionsMatchHandValues) {
  const SquareSpiralConfig c = spiral_config();
  const double T = 30.0;
  const SquareSpiralTrajectory s(c, {}, T);
  const double V = s.side_speed_mps();
  const double k = (0.5 - 1.5) / T;  // [m/s] half-side rate
  // sigma(t) = (V / k) ln(1 + k t / h0)  =>  t(sigma) = (h0 / k) (exp(k sigma / V) - 1).
  auto t_of_sigma = [&](double sigma) { return 1.5 / k * (std::exp(k * sigma / V) - 1.0); };
  EXPECT_DOUBLE_EQ(s.loop_period_unit(), 8.0);

  PathSample p = s.path(0.0);
  EXPECT_NEAR(p.p_W.x(), 0.3 + 1.5, 1e-12);
  EXPECT_NEAR(p.p_W.y(), 0.1, 1e-12);
  EXPECT_NEAR(p.p_W.z(), 4.0, 1e-12);
  // Along the side: v = k Q + V Q' = (k, V).
  EXPECT_NEAR(p.v_W.x(), k, 1e-12);
  EXPECT_NEAR(p.v_W.y(), V, 1e-12);

  // sigma = 2: middle of the top side, Q = (0, 1).
  double t = t_of_sigma(2.0);
  p = s.path(t);
  EXPECT_NEAR(p.p_W.x(), 0.3, 1e-9);
  EXPECT_NEAR(p.p_W.y(), 0.1 + 1.5 + k * t, 1e-9);
  // sigma = 4: middle of the left side, Q = (-1, 0).
  t = t_of_sigma(4.0);
  p = s.path(t);
  EXPECT_NEAR(p.p_W.x(), 0.3 - (1.5 + k * t), 1e-9);
  EXPECT_NEAR(p.p_W.y(), 0.1, 1e-9);

  // Altitude: septic from 4 to 3, half-way at T / 2; ends at rest.
  EXPECT_NEAR(s.path(0.5 * T).p_W.z(), 3.5, 1e-12);
  EXPECT_NEAR(s.path(T).p_W.z(), 3.0, 1e-12);
  EXPECT_NEAR(s.path(T).v_W.z(), 0.0, 1e-12);
}

TEST(ScenarioTrajectory, GivenDescentWhenEvaluatedThenItEndsAtTouchdownAtRest) {
  const DescentConfig c = descent_config();
  const DescentTrajectory d(c, {});
  // |p1 - p0| = |(-0.8, 0.5, -3.7)| = sqrt(14.58) m at 0.3 m/s.
  const double td = std::sqrt(14.58) / 0.3;
  EXPECT_NEAR(d.descent_duration_s(), td, 1e-12);
  EXPECT_NEAR(d.touchdown_time_s(), 2.0 + td, 1e-12);

  // Before the start: hovering at the start point.
  PathSample p = d.path(1.0);
  EXPECT_NEAR((p.p_W - Eigen::Vector3d(0.8, -0.5, 4.0)).norm(), 0.0, 1e-15);
  EXPECT_EQ(p.v_W.norm(), 0.0);
  // Half-way in time: half-way in space (s(1/2) = 1/2), at peak speed 35/16 of the mean.
  p = d.path(2.0 + 0.5 * td);
  EXPECT_NEAR((p.p_W - Eigen::Vector3d(0.4, -0.25, 2.15)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(p.v_W.norm(), 35.0 / 16.0 * 0.3, 1e-12);
  // Touchdown and after: at (0, 0, 0.3), zero velocity and acceleration.
  for (double t : {2.0 + td, 2.0 + td + 1e-9, 19.0, 40.0}) {
    p = d.path(t);
    EXPECT_NEAR((p.p_W - Eigen::Vector3d(0.0, 0.0, 0.3)).norm(), 0.0, 1e-12) << t;
    EXPECT_NEAR(p.v_W.norm(), 0.0, 1e-12) << t;
    EXPECT_NEAR(p.a_W.norm(), 0.0, 1e-12) << t;
  }
  // Approaching touchdown the velocity vanishes smoothly (no jump).
  EXPECT_LT(d.path(2.0 + td - 0.01).v_W.norm(), 1e-6);
}

TEST(ScenarioTrajectory, GivenHoverWithSwayWhenEvaluatedThenPositionIsTheSinusoid) {
  const HoverTrajectory h(hover_config(), {});
  // A quarter period on x (4 s): x = x0 + A_x.
  EXPECT_NEAR(h.path(1.0).p_W.x(), 0.5 + 0.05, 1e-12);
  EXPECT_NEAR(h.path(1.5).p_W.y(), -0.4 + 0.08, 1e-12);
  EXPECT_NEAR(h.path(0.75).p_W.z(), 3.2 + 0.02, 1e-12);
  const PathSample p0 = h.path(0.0);
  EXPECT_NEAR(p0.v_W.x(), 0.05 * 2.0 * kPi / 4.0, 1e-12);
  HoverConfig still = hover_config();
  still.sway_amplitude_m.setZero();
  const PathSample s = HoverTrajectory(still, {}).path(7.3);
  EXPECT_EQ(s.p_W, Eigen::Vector3d(0.5, -0.4, 3.2));
  EXPECT_EQ(s.v_W.norm() + s.a_W.norm() + s.j_W.norm(), 0.0);
}

TEST(ScenarioTrajectory, GivenHeadingYawWhenEvaluatedThenYawFollowsVelocityAndRateIsItsDerivative) {
  YawConfig yaw;
  yaw.mode = YawMode::kHeading;
  const ZigzagTrajectory z(zigzag_config(), yaw, 25.0);
  constexpr double h = 1e-5;
  for (double t = 0.21; t < 25.0; t += 0.37) {
    const TrajectorySample s = z.at(t);
    EXPECT_NEAR(s.yaw_rad, std::atan2(s.v_W.y(), s.v_W.x()), 1e-12);
    const double dyaw = std::remainder(z.at(t + h).yaw_rad - z.at(t - h).yaw_rad, 2.0 * kPi);
    EXPECT_NEAR(s.yaw_rate_rad_per_s, dyaw / (2.0 * h), 1e-4) << t;
  }
  YawConfig rate;
  rate.mode = YawMode::kConstantRate;
  rate.initial_rad = 0.5;
  rate.rate_rad_per_s = 0.1;
  const ZigzagTrajectory zr(zigzag_config(), rate, 25.0);
  EXPECT_NEAR(zr.at(2.0).yaw_rad, 0.7, 1e-12);
  EXPECT_DOUBLE_EQ(zr.at(2.0).yaw_rate_rad_per_s, 0.1);
}

TEST(ScenarioTrajectory, GivenShippedVelocityCasesWhenFlownThenMeanHorizontalSpeedIsInTheBand) {
  int checked = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(MMELOC_SOURCE_DIR) + "/config/scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    const ScenarioConfig s = load_scenario(entry.path().string());
    if (!s.trajectory.speed_band) continue;
    const auto traj = make_trajectory(s.trajectory, s.duration_s);
    const auto [lo, hi] = speed_band_limits(*s.trajectory.speed_band);
    double mean = 0.0;
    if (const auto* d = dynamic_cast<const DescentTrajectory*>(traj.get())) {
      // Descent: mean speed along the path while descending (trapezoid, 1 ms).
      const double t0 = d->config().start_time_s, td = d->descent_duration_s();
      const int n = static_cast<int>(td / 1e-3);
      for (int i = 0; i <= n; ++i) {
        mean += (i == 0 || i == n ? 0.5 : 1.0) * traj->path(t0 + i * td / n).v_W.norm();
      }
      mean *= 1.0 / n;
    } else {
      mean = mean_horizontal_speed_trapezoid(*traj, s.duration_s);
    }
    EXPECT_GE(mean, lo) << s.name;
    EXPECT_LT(mean, hi) << s.name;
    EXPECT_NEAR(mean, speed_band_target(*s.trajectory.speed_band), 1e-3) << s.name;
    ++checked;
  }
  EXPECT_GE(checked, 15);
}

TEST(ScenarioTrajectory, GivenBandsWhenQueriedThenTheyAreThePapersIntervals) {
  EXPECT_EQ(speed_band_limits(SpeedBand::kSlow), std::make_pair(0.0, 0.5));
  EXPECT_EQ(speed_band_limits(SpeedBand::kMedium), std::make_pair(0.5, 1.0));
  EXPECT_EQ(speed_band_limits(SpeedBand::kRapid), std::make_pair(1.0, 1.5));
}

}  // namespace
}  // namespace mmeloc::scenario
