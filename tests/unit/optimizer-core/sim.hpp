#pragma once
// Test-side simulator for the optimizer core: analytic drone trajectories above the pad and the
// measurements a perfect tracker would report, computed here independently of the code under
// test (the projection of eq. 6, the range and direction from the radar origin, eq. 4's unit
// vector, eq. 5's translation), plus the IMU samples of the same motion.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <random>

#include "mmeloc/geometry/calibration.hpp"
#include "mmeloc/optimizer/types.hpp"

namespace sim {

inline std::int64_t ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

/// Position, velocity and acceleration of the drone in the camera frame E at time s.
struct State {
  Eigen::Vector3d p;  // [m]
  Eigen::Vector3d v;  // [m/s]
  Eigen::Vector3d a;  // [m/s^2]
};

/// Straight line at constant velocity, 3.5 m above the camera, descending.
struct Line {
  Eigen::Vector3d p0{0.20, -0.10, 3.50};
  Eigen::Vector3d v{0.30, 0.15, -0.40};
  State at(double s) const { return {p0 + v * s, v, Eigen::Vector3d::Zero()}; }
};

/// A smooth curve 3-4 m above the camera: lateral sway and a slow descent with a wobble.
struct Curve {
  State at(double s) const {
    State x;
    x.p = {0.4 * std::sin(0.8 * s), 0.3 * std::sin(0.5 * s + 0.3),
           3.6 - 0.15 * s + 0.1 * std::sin(1.1 * s)};
    x.v = {0.32 * std::cos(0.8 * s), 0.15 * std::cos(0.5 * s + 0.3),
           -0.15 + 0.11 * std::cos(1.1 * s)};
    x.a = {-0.256 * std::sin(0.8 * s), -0.075 * std::sin(0.5 * s + 0.3),
           -0.121 * std::sin(1.1 * s)};
    return x;
  }
};

/// Equation 6 with Brown-Conrady distortion, written out here for the tests.
inline Eigen::Vector2d project(const mmeloc::geometry::CameraIntrinsics& k,
                               const Eigen::Vector3d& X) {
  const double x = X.x() / X.z(), y = X.y() / X.z();
  const double k1 = k.distortion[0], k2 = k.distortion[1], p1 = k.distortion[2],
               p2 = k.distortion[3], k3 = k.distortion[4];
  const double r2 = x * x + y * y;
  const double radial = 1.0 + k1 * r2 + k2 * r2 * r2 + k3 * r2 * r2 * r2;
  const double xd = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
  const double yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
  return {k.fx * xd + k.cx, k.fy * yd + k.cy};
}

/// Unit vector rotated away from v by the tangent-plane angle vector (a1, a2) [rad] about an
/// arbitrary orthonormal tangent basis: the direction-noise model (isotropic, small angles).
inline Eigen::Vector3d perturb_direction(const Eigen::Vector3d& v, double a1, double a2) {
  Eigen::Vector3d e1 = v.unitOrthogonal();
  Eigen::Vector3d e2 = v.cross(e1);
  const Eigen::Vector3d w = a1 * e1 + a2 * e2;  // rotation vector, orthogonal to v
  const double angle = w.norm();
  if (angle < 1e-15) return v;
  return Eigen::AngleAxisd(angle, w / angle) * v;
}

struct Noise {
  double px = 0.0;  // [px]
  double D = 0.0;   // [m]
  double v = 0.0;   // [rad] per tangent axis
  double U = 0.0;   // [m] per axis
};

/// Builds measurements of a true position: the box centre, range and direction seen from the
/// radar origin (radar frame), and the translation since the previous radar measurement.
class Sensors {
 public:
  Sensors(const mmeloc::geometry::Calibration& calib, Noise noise, std::uint64_t seed)
      : calib_(calib), noise_(noise), rng_(seed) {}

  mmeloc::optimizer::Measurement measure(double s, const Eigen::Vector3d& t_ED, bool event,
                                         bool radar) {
    mmeloc::optimizer::Measurement m;
    m.stamp_ns = ns(s);
    if (event) {
      m.has_event = true;
      m.x_px = project(calib_.camera, t_ED) + Eigen::Vector2d(g() * noise_.px, g() * noise_.px);
    }
    if (radar) {
      const Eigen::Matrix3d R_ER = calib_.T_ER.linear();
      const Eigen::Vector3d p_R = R_ER.transpose() * (t_ED - calib_.T_ER.translation());
      m.has_radar = true;
      m.radar_stamp_ns = m.stamp_ns;
      m.D_m = p_R.norm() + g() * noise_.D;
      m.v_R = perturb_direction(p_R.normalized(), g() * noise_.v, g() * noise_.v);
      if (have_previous_radar_) {
        m.has_U = true;
        m.U_E = (t_ED - previous_radar_truth_) + noise_.U * Eigen::Vector3d(g(), g(), g());
      }
      have_previous_radar_ = true;
      previous_radar_truth_ = t_ED;
    }
    return m;
  }
  void forget_radar() { have_previous_radar_ = false; }
  std::mt19937_64& rng() { return rng_; }

 private:
  double g() { return normal_(rng_); }
  mmeloc::geometry::Calibration calib_;
  Noise noise_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  bool have_previous_radar_ = false;
  Eigen::Vector3d previous_radar_truth_ = Eigen::Vector3d::Zero();
};

/// IMU sample of the drone with acceleration a_E (camera frame) and level attitude q_WD = I:
/// f_D = R_WD^T (a_W - g_W), a_W = R_WE a_E; `bias` is added to f_D.
inline mmeloc::optimizer::ImuSample imu_sample(
    const mmeloc::geometry::Calibration& calib, double s, const Eigen::Vector3d& a_E,
    const Eigen::Vector3d& bias = Eigen::Vector3d::Zero()) {
  mmeloc::optimizer::ImuSample imu;
  imu.stamp_ns = ns(s);
  const Eigen::Vector3d g_W(0.0, 0.0, -9.80665);
  imu.accel = calib.T_WE.linear() * a_E - g_W + bias;
  imu.gyro.setZero();
  imu.q_WD = Eigen::Quaterniond::Identity();
  return imu;
}

/// Two-sided chi-square quantile (Wilson-Hilferty) for k degrees of freedom and normal quantile z.
inline double chi2_quantile(double k, double z) {
  const double c = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - c + z * std::sqrt(c), 3.0);
}

}  // namespace sim
