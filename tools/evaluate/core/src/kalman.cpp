#include "mmeloc/evaluate/kalman.hpp"

namespace mmeloc::evaluate {

void ConstantVelocityKalman::initialise(std::int64_t stamp_ns, const Eigen::Vector3d& p,
                                        const Eigen::Matrix3d& P_p, double speed_sigma_mps) {
  initialised_ = true;
  stamp_ns_ = stamp_ns;
  x_.setZero();
  x_.head<3>() = p;
  P_.setZero();
  P_.topLeftCorner<3, 3>() = P_p;
  P_.bottomRightCorner<3, 3>() = Eigen::Matrix3d::Identity() * speed_sigma_mps * speed_sigma_mps;
}

void ConstantVelocityKalman::predict(std::int64_t stamp_ns) {
  if (stamp_ns <= stamp_ns_) return;
  const double dt = static_cast<double>(stamp_ns - stamp_ns_) * 1e-9;
  Matrix6 F = Matrix6::Identity();
  F.topRightCorner<3, 3>() = Eigen::Matrix3d::Identity() * dt;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  Matrix6 Q;
  Q << I * (q_ * dt * dt * dt / 3), I * (q_ * dt * dt / 2), I * (q_ * dt * dt / 2), I * (q_ * dt);
  x_ = F * x_;
  P_ = F * P_ * F.transpose() + Q;
  stamp_ns_ = stamp_ns;
}

bool ConstantVelocityKalman::update_position(const Eigen::Vector3d& z, const Eigen::Matrix3d& R,
                                             double gate) {
  Eigen::Matrix<double, 3, 6> H = Eigen::Matrix<double, 3, 6>::Zero();
  H.leftCols<3>().setIdentity();
  const Eigen::Vector3d innovation = z - x_.head<3>();
  return update<3>(innovation, H, R, gate);
}

}  // namespace mmeloc::evaluate
