// GIVEN the EKF fusion baseline and measurements of a drone on a straight line, made from the
// shipped calibration's camera and radar geometry
// WHEN noise-free THEN it converges onto the line; WHEN noisy THEN it beats the raw radar points
// it fuses (fusion helps); an outlier scan is gated out.
#include <gtest/gtest.h>

#include <random>

#include "mmeloc/evaluate/ekf_fusion.hpp"

using namespace mmeloc;
using evaluate::EkfFusion;

namespace {
constexpr std::int64_t kMs = 1'000'000;
const Eigen::Vector3d kP0{-0.3, 0.2, 3.5}, kVel{0.4, -0.2, -0.1};

Eigen::Vector3d truth(std::int64_t t_ns) { return kP0 + kVel * (static_cast<double>(t_ns) * 1e-9); }

// Events every 1 ms, a radar scan every 5 ms, optional Gaussian noise of the configured sigmas.
optimizer::Measurement measure(const geometry::Calibration& cal, std::int64_t t_ns, double noise,
                               std::mt19937& rng, const optimizer::FactorParams& f) {
  std::normal_distribution<double> n(0.0, 1.0);
  const geometry::PinholeCamera camera(cal.camera);
  optimizer::Measurement m;
  m.stamp_ns = t_ns;
  m.has_event = true;
  m.x_px = *camera.project(truth(t_ns)) + noise * f.sigma_event_px * Eigen::Vector2d(n(rng), n(rng));
  const std::int64_t scan_ns = (t_ns / (5 * kMs)) * 5 * kMs;
  const Eigen::Vector3d P_R = cal.T_ER.inverse() * truth(scan_ns);
  m.has_radar = true;
  m.radar_stamp_ns = scan_ns;
  std::mt19937 scan_rng(static_cast<unsigned>(scan_ns / kMs) + (noise > 0 ? 17u : 0u));
  m.D_m = P_R.norm() + noise * f.sigma_range_m * n(scan_rng);
  const Eigen::Vector3d v = P_R.normalized();
  // Direction noise in the tangent plane.
  const Eigen::Vector3d a = v.unitOrthogonal(), b = v.cross(a);
  m.v_R = (v + noise * f.sigma_direction_rad * (n(scan_rng) * a + n(scan_rng) * b)).normalized();
  return m;
}
}  // namespace

TEST(EkfFusion, GivenNoiseFreeLineThenConvergesOntoIt) {
  const auto cal = geometry::load_calibration("config/calibration/pad_default.yaml");
  optimizer::FactorParams f;
  EkfFusion ekf(f, cal);
  std::mt19937 rng(1);
  optimizer::Location out;
  for (int k = 0; k < 2000; ++k) out = ekf.feed(measure(cal, k * kMs, 0.0, rng, f));
  EXPECT_LT((out.t_ED - truth(1999 * kMs)).norm(), 2e-3);
  EXPECT_LT((out.velocity_E - kVel).norm(), 0.02);
  EXPECT_EQ(out.status, optimizer::Status::Tracking);
  EXPECT_EQ(ekf.stats().radar_updates, 400u);  // each scan once, not once per measurement
}

TEST(EkfFusion, GivenNoisyMeasurementsThenErrorBelowTheRawRadarPoints) {
  const auto cal = geometry::load_calibration("config/calibration/pad_default.yaml");
  optimizer::FactorParams f;
  EkfFusion ekf(f, cal);
  std::mt19937 rng(7);
  double ekf_sq = 0, radar_sq = 0;
  int n = 0;
  for (int k = 0; k < 3000; ++k) {
    const auto m = measure(cal, k * kMs, 1.0, rng, f);
    const auto out = ekf.feed(m);
    if (k < 1000) continue;  // settle
    Eigen::Vector3d P_E;
    Eigen::Matrix3d cov;
    evaluate::radar_point_and_covariance(cal, m.D_m, m.v_R, f.sigma_range_m, f.sigma_direction_rad,
                                         P_E, cov);
    ekf_sq += (out.t_ED - truth(m.stamp_ns)).squaredNorm();
    radar_sq += (P_E - truth(m.radar_stamp_ns)).squaredNorm();
    ++n;
  }
  const double ekf_rms = std::sqrt(ekf_sq / n), radar_rms = std::sqrt(radar_sq / n);
  RecordProperty("ekf_rms_mm", static_cast<int>(ekf_rms * 1000));
  EXPECT_LT(ekf_rms, 0.5 * radar_rms) << "EKF " << ekf_rms << " m, radar points " << radar_rms;
}

TEST(EkfFusion, GivenOutlierScanThenGatedOut) {
  const auto cal = geometry::load_calibration("config/calibration/pad_default.yaml");
  optimizer::FactorParams f;
  EkfFusion ekf(f, cal);
  std::mt19937 rng(1);
  for (int k = 0; k < 1000; ++k) ekf.feed(measure(cal, k * kMs, 0.0, rng, f));
  auto m = measure(cal, 1000 * kMs, 0.0, rng, f);
  m.D_m += 2.0;  // a multipath ghost 2 m behind the drone
  m.has_event = false;
  const auto out = ekf.feed(m);
  EXPECT_EQ(ekf.stats().radar_gated, 1u);
  EXPECT_LT((out.t_ED - truth(1000 * kMs)).norm(), 0.01);
}

TEST(EkfFusion, GivenEventsBeforeAnyRangeThenInitialising) {
  const auto cal = geometry::load_calibration("config/calibration/pad_default.yaml");
  EkfFusion ekf(optimizer::FactorParams{}, cal);
  optimizer::Measurement m;
  m.has_event = true;
  m.x_px = {640, 360};
  EXPECT_EQ(ekf.feed(m).status, optimizer::Status::Initialising);
}
