#pragma once
/// @file
/// Constant-velocity Kalman filter on x = [p; v] (6 states, frame E) with white-acceleration
/// process noise, shared by the filter-based baselines. Updates are gated by the Mahalanobis
/// distance of the innovation so that an outlier cannot drag the state (the filters' counterpart
/// of GAJO's robust loss).

#include <Eigen/Dense>
#include <cstdint>

namespace mmeloc::evaluate {

class ConstantVelocityKalman {
 public:
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  using Matrix6 = Eigen::Matrix<double, 6, 6>;

  /// `accel_psd` [m^2/s^3]: q of the white acceleration (same meaning as GAJO's prior).
  explicit ConstantVelocityKalman(double accel_psd) : q_(accel_psd) {}

  bool initialised() const { return initialised_; }
  void initialise(std::int64_t stamp_ns, const Eigen::Vector3d& p, const Eigen::Matrix3d& P_p,
                  double speed_sigma_mps);

  /// Propagates to `stamp_ns` (no-op for a stamp not after the state's).
  void predict(std::int64_t stamp_ns);

  /// Generic update z ~ h(x) + N(0, R) with Jacobian H at the current state; `innovation` is
  /// z - h(x). Returns false (state unchanged) when the squared Mahalanobis distance exceeds
  /// `gate` (chi-square quantile of the measurement's dimension).
  template <int M>
  bool update(const Eigen::Matrix<double, M, 1>& innovation, const Eigen::Matrix<double, M, 6>& H,
              const Eigen::Matrix<double, M, M>& R, double gate);

  /// Position measurement z = p + N(0, R).
  bool update_position(const Eigen::Vector3d& z, const Eigen::Matrix3d& R, double gate);

  std::int64_t stamp_ns() const { return stamp_ns_; }
  Eigen::Vector3d position() const { return x_.head<3>(); }
  Eigen::Vector3d velocity() const { return x_.tail<3>(); }
  Eigen::Matrix3d position_covariance() const { return P_.topLeftCorner<3, 3>(); }

 private:
  double q_;
  bool initialised_ = false;
  std::int64_t stamp_ns_ = 0;
  Vector6 x_ = Vector6::Zero();
  Matrix6 P_ = Matrix6::Identity();
};

template <int M>
bool ConstantVelocityKalman::update(const Eigen::Matrix<double, M, 1>& innovation,
                                    const Eigen::Matrix<double, M, 6>& H,
                                    const Eigen::Matrix<double, M, M>& R, double gate) {
  const Eigen::Matrix<double, M, M> S = H * P_ * H.transpose() + R;
  const Eigen::Matrix<double, M, M> S_inv = S.inverse();
  const double d2 = innovation.dot(S_inv * innovation);
  if (!(d2 <= gate)) return false;
  const Eigen::Matrix<double, 6, M> K = P_ * H.transpose() * S_inv;
  x_ += K * innovation;
  // Joseph form: stays symmetric positive definite with a gated, nonlinear measurement.
  const Matrix6 I_KH = Matrix6::Identity() - K * H;
  P_ = I_KH * P_ * I_KH.transpose() + K * R * K.transpose();
  return true;
}

/// Chi-square 99.9 % quantiles for the gates.
inline constexpr double kChi2Gate2 = 13.82;
inline constexpr double kChi2Gate3 = 16.27;

}  // namespace mmeloc::evaluate
