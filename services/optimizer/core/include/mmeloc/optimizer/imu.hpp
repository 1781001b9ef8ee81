#pragma once
/// @file
/// IMU acceleration in the camera frame E and its integrals, for the motion-aware scheme
/// (paper §4.2.4) and the velocity estimate.
///
/// Acceleration of the drone in E from one sample: a_E = R_WE^T (R_WD f_D + g_W), with f_D the
/// specific force, g_W = (0, 0, -9.80665) m/s^2 and R_WE from the pad calibration T_WE.
/// Orientation R_WD: the sample's q_WD when the flight controller sends one (the normal case: PX4
/// publishes its attitude estimate). Otherwise the last orientation is propagated with the gyro,
/// R_WD <- R_WD Exp(omega dt) (mean of the two samples' rates); with no orientation ever received
/// it starts from the accelerometer's gravity direction (hover assumed, yaw 0), which leaves the
/// horizontal axes of a_E rotated by the unknown yaw: documented as a limit.
///
/// a_E(t) is linear between samples and held after the last one. The integrator keeps running
/// integrals V(t) = int a_E and P(t) = int V from the first buffered sample, so that for any
/// interval [t0, t1] inside the buffer, with zero velocity at t0,
///     dv = V(t1) - V(t0),   dp = P(t1) - P(t0) - V(t0) (t1 - t0),
/// and a drone at p0 with velocity v0 at t0 is at p0 + v0 (t1 - t0) + dp at t1.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <vector>

#include "mmeloc/optimizer/params.hpp"
#include "mmeloc/optimizer/types.hpp"

namespace mmeloc::optimizer {

/// [m/s^2] gravity in the world frame W (z up).
inline const Eigen::Vector3d kGravityW{0.0, 0.0, -9.80665};

class ImuIntegrator {
 public:
  ImuIntegrator(const Eigen::Isometry3d& T_WE, const ImuParams& params);

  /// Adds a sample; samples not newer than the last one are ignored.
  void add(const ImuSample& sample);
  void reset();

  bool empty() const { return samples_.empty(); }
  std::int64_t latest_stamp_ns() const { return samples_.empty() ? 0 : samples_.back().stamp_ns; }
  /// True if the buffer spans [t0_ns, t1_ns] (the last sample at most timeout_s before t1).
  bool covers(std::int64_t t0_ns, std::int64_t t1_ns) const;

  struct Motion {
    Eigen::Vector3d dv = Eigen::Vector3d::Zero();  ///< [m/s] velocity change, frame E
    Eigen::Vector3d dp = Eigen::Vector3d::Zero();  ///< [m] displacement from rest at t0, frame E
  };
  /// Integrals over [t0_ns, t1_ns]; nullopt when the buffer does not cover it.
  std::optional<Motion> integrate(std::int64_t t0_ns, std::int64_t t1_ns) const;

  /// The running integrals at one time, for many intervals sharing end points.
  struct Integral {
    std::int64_t stamp_ns = 0;
    Eigen::Vector3d V = Eigen::Vector3d::Zero();  ///< [m/s]
    Eigen::Vector3d P = Eigen::Vector3d::Zero();  ///< [m]
  };
  /// V and P at t; nullopt before the first sample or more than timeout_s after the last.
  std::optional<Integral> integral_at(std::int64_t t_ns) const;
  /// Motion over [a, b] from two integrals: dv = V_b - V_a, dp = P_b - P_a - V_a (t_b - t_a).
  static Motion between(const Integral& a, const Integral& b);

  /// [m/s^2] acceleration of the last sample in E.
  Eigen::Vector3d latest_accel_E() const;
  /// Current orientation estimate q_WD.
  const Eigen::Quaterniond& orientation() const { return q_WD_; }

 private:
  struct Entry {
    std::int64_t stamp_ns;
    Eigen::Vector3d a_E;  // [m/s^2]
    Eigen::Vector3d V;    // [m/s] int a_E from the first buffered sample
    Eigen::Vector3d P;    // [m] int V
  };
  // V and P at t inside the buffer (or up to timeout after the last sample).
  void at(std::int64_t t_ns, Eigen::Vector3d& V, Eigen::Vector3d& P) const;
  void prune();

  Eigen::Matrix3d R_EW_;
  ImuParams params_;
  std::vector<Entry> samples_;  // contiguous for the binary search; pruned in batches
  Eigen::Quaterniond q_WD_ = Eigen::Quaterniond::Identity();
  bool have_orientation_ = false;
  std::int64_t last_gyro_stamp_ns_ = 0;
  Eigen::Vector3d last_gyro_ = Eigen::Vector3d::Zero();
};

}  // namespace mmeloc::optimizer
