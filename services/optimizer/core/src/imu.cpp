#include "mmeloc/optimizer/imu.hpp"

#include <algorithm>
#include <cmath>

namespace mmeloc::optimizer {

namespace {
constexpr double kNsToS = 1e-9;

Eigen::Quaterniond exp_so3(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  if (angle < 1e-12) return Eigen::Quaterniond(1.0, 0.5 * phi.x(), 0.5 * phi.y(), 0.5 * phi.z());
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, phi / angle));
}
}  // namespace

ImuIntegrator::ImuIntegrator(const Eigen::Isometry3d& T_WE, const ImuParams& params)
    : R_EW_(T_WE.linear().transpose()), params_(params) {}

void ImuIntegrator::reset() {
  samples_.clear();
  have_orientation_ = false;
  q_WD_.setIdentity();
}

void ImuIntegrator::add(const ImuSample& s) {
  if (!samples_.empty() && s.stamp_ns <= samples_.back().stamp_ns) return;
  if (!s.accel.allFinite() || !s.gyro.allFinite()) return;

  if (s.q_WD) {
    q_WD_ = s.q_WD->normalized();
    have_orientation_ = true;
  } else if (have_orientation_) {
    const double dt = static_cast<double>(s.stamp_ns - last_gyro_stamp_ns_) * kNsToS;
    q_WD_ = (q_WD_ * exp_so3(0.5 * (last_gyro_ + s.gyro) * dt)).normalized();
  } else {
    // Hover: R_WD f_D points up.
    q_WD_ = Eigen::Quaterniond::FromTwoVectors(s.accel, Eigen::Vector3d::UnitZ());
    have_orientation_ = true;
  }
  last_gyro_ = s.gyro;
  last_gyro_stamp_ns_ = s.stamp_ns;

  Entry e;
  e.stamp_ns = s.stamp_ns;
  e.a_E = R_EW_ * (q_WD_ * s.accel + kGravityW);
  if (samples_.empty()) {
    e.V.setZero();
    e.P.setZero();
  } else {
    // Exact integrals of the linear acceleration between the two samples.
    const Entry& p = samples_.back();
    const double h = static_cast<double>(e.stamp_ns - p.stamp_ns) * kNsToS;
    e.V = p.V + 0.5 * (p.a_E + e.a_E) * h;
    e.P = p.P + p.V * h + h * h * (p.a_E / 3.0 + e.a_E / 6.0);
  }
  samples_.push_back(e);
  prune();
}

void ImuIntegrator::prune() {
  const auto keep_ns = static_cast<std::int64_t>(params_.buffer_s * 1e9);
  const std::int64_t oldest = samples_.back().stamp_ns - keep_ns;
  // Drop in batches (a tenth of the buffer at a time) and rebase the running integrals on the
  // new first sample, so they stay small however long the process runs.
  if (samples_.size() < 2 || samples_.front().stamp_ns >= oldest - keep_ns / 10) return;
  std::size_t drop = 0;
  while (drop + 2 < samples_.size() && samples_[drop + 1].stamp_ns <= oldest) ++drop;
  samples_.erase(samples_.begin(), samples_.begin() + static_cast<std::ptrdiff_t>(drop));
  const Entry f = samples_.front();
  for (auto& e : samples_) {
    const double dt = static_cast<double>(e.stamp_ns - f.stamp_ns) * kNsToS;
    e.P = e.P - f.P - f.V * dt;
    e.V = e.V - f.V;
  }
}

bool ImuIntegrator::covers(std::int64_t t0_ns, std::int64_t t1_ns) const {
  if (samples_.empty()) return false;
  const auto timeout_ns = static_cast<std::int64_t>(params_.timeout_s * 1e9);
  return samples_.front().stamp_ns <= t0_ns && samples_.back().stamp_ns >= t1_ns - timeout_ns &&
         t0_ns <= t1_ns;
}

void ImuIntegrator::at(std::int64_t t_ns, Eigen::Vector3d& V, Eigen::Vector3d& P) const {
  // Last sample at or before t.
  auto it = std::upper_bound(samples_.begin(), samples_.end(), t_ns,
                             [](std::int64_t t, const Entry& e) { return t < e.stamp_ns; });
  const Entry& a = *std::prev(it);
  const double s = static_cast<double>(t_ns - a.stamp_ns) * kNsToS;
  if (it == samples_.end()) {  // hold the last acceleration
    V = a.V + a.a_E * s;
    P = a.P + a.V * s + 0.5 * a.a_E * s * s;
    return;
  }
  const Entry& b = *it;
  const double h = static_cast<double>(b.stamp_ns - a.stamp_ns) * kNsToS;
  const Eigen::Vector3d slope = (b.a_E - a.a_E) / h;
  V = a.V + a.a_E * s + 0.5 * slope * s * s;
  P = a.P + a.V * s + 0.5 * a.a_E * s * s + slope * s * s * s / 6.0;
}

std::optional<ImuIntegrator::Motion> ImuIntegrator::integrate(std::int64_t t0_ns,
                                                              std::int64_t t1_ns) const {
  if (!covers(t0_ns, t1_ns)) return std::nullopt;
  const auto a = integral_at(t0_ns);
  const auto b = integral_at(t1_ns);
  if (!a || !b) return std::nullopt;
  return between(*a, *b);
}

std::optional<ImuIntegrator::Integral> ImuIntegrator::integral_at(std::int64_t t_ns) const {
  if (samples_.empty() || t_ns < samples_.front().stamp_ns ||
      t_ns > samples_.back().stamp_ns + static_cast<std::int64_t>(params_.timeout_s * 1e9)) {
    return std::nullopt;
  }
  Integral out;
  out.stamp_ns = t_ns;
  at(t_ns, out.V, out.P);
  return out;
}

ImuIntegrator::Motion ImuIntegrator::between(const Integral& a, const Integral& b) {
  Motion m;
  m.dv = b.V - a.V;
  m.dp = b.P - a.P - a.V * (static_cast<double>(b.stamp_ns - a.stamp_ns) * kNsToS);
  return m;
}

Eigen::Vector3d ImuIntegrator::latest_accel_E() const {
  return samples_.empty() ? Eigen::Vector3d::Zero() : samples_.back().a_E;
}

}  // namespace mmeloc::optimizer
