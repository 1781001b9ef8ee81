#include "mmeloc/flight_link/frames.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace mmeloc::flight_link {

Eigen::Matrix3d rotation_N_W(double heading_deg) {
  const double h = heading_deg * std::numbers::pi / 180.0;
  Eigen::Matrix3d R;
  R.col(0) << std::cos(h), std::sin(h), 0.0;
  R.col(1) << std::sin(h), -std::cos(h), 0.0;
  R.col(2) << 0.0, 0.0, -1.0;
  return R;
}

Eigen::Matrix3d rotation_B_D() { return Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal(); }

Eigen::Quaterniond q_NB_from_euler(double roll, double pitch, double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

Eigen::Vector3d euler_from_q_NB(const Eigen::Quaterniond& q_NB) {
  const Eigen::Matrix3d R = q_NB.toRotationMatrix();
  // R = Rz(y) Ry(p) Rx(r): R(2,0) = -sin p, R(2,1) = cos p sin r, R(2,2) = cos p cos r,
  // R(1,0) = sin y cos p, R(0,0) = cos y cos p.
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return {roll, pitch, yaw};
}

Eigen::Quaterniond q_WD_from_q_NB(const Eigen::Quaterniond& q_NB, const Eigen::Matrix3d& R_NW) {
  const Eigen::Matrix3d R_WD = R_NW.transpose() * q_NB.toRotationMatrix() * rotation_B_D();
  return Eigen::Quaterniond(R_WD).normalized();
}

Eigen::Vector3d pad_in_N(const Eigen::Vector3d& p_vehicle_N, const Eigen::Vector3d& p_drone_W,
                         const Eigen::Matrix3d& R_NW) {
  return p_vehicle_N - R_NW * p_drone_W;
}

void LocalPositionHistory::add(const LocalPositionSample& s) {
  if (!samples_.empty() && s.stamp_ns < samples_.back().stamp_ns) samples_.clear();
  if (!samples_.empty() && s.stamp_ns == samples_.back().stamp_ns) {
    samples_.back() = s;
    return;
  }
  samples_.push_back(s);
  while (samples_.size() > capacity_) samples_.pop_front();
}

std::optional<Eigen::Vector3d> LocalPositionHistory::position_at(std::int64_t t_ns) const {
  if (samples_.empty()) return std::nullopt;
  auto extrapolate = [&](const LocalPositionSample& s) -> std::optional<Eigen::Vector3d> {
    const std::int64_t dt = t_ns - s.stamp_ns;
    if (std::abs(dt) > max_extrapolation_ns_) return std::nullopt;
    return s.p_N + s.v_N * (static_cast<double>(dt) * 1e-9);
  };
  if (t_ns <= samples_.front().stamp_ns) return extrapolate(samples_.front());
  if (t_ns >= samples_.back().stamp_ns) return extrapolate(samples_.back());
  const auto after =
      std::lower_bound(samples_.begin(), samples_.end(), t_ns,
                       [](const LocalPositionSample& s, std::int64_t t) { return s.stamp_ns < t; });
  const auto before = after - 1;
  const double span = static_cast<double>(after->stamp_ns - before->stamp_ns);
  // A gap in the samples wider than twice the extrapolation limit is not bridged.
  if (after->stamp_ns - before->stamp_ns > 2 * max_extrapolation_ns_) return std::nullopt;
  const double a = static_cast<double>(t_ns - before->stamp_ns) / span;
  return (1.0 - a) * before->p_N + a * after->p_N;
}

}  // namespace mmeloc::flight_link
