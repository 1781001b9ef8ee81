#include "mmeloc/evaluate/naive_front_end.hpp"

#include <cmath>
#include <cstdlib>

namespace mmeloc::evaluate {

namespace {
constexpr double kMinCentroidNormM = 1e-6;  // [m] below this the direction v_R is undefined
}  // namespace

NaiveFrontEnd::NaiveFrontEnd(NaiveFrontEndParams params) : params_(params) {}

void NaiveFrontEnd::feed_radar(std::int64_t stamp_ns,
                               std::span<const radar_driver::RadarPoint> points) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t moving = 0;
  for (const auto& p : points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    // Written so that a NaN doppler counts as static: it says nothing about motion.
    if (!(std::abs(static_cast<double>(p.doppler)) >= params_.static_doppler_mps)) continue;
    sum += Eigen::Vector3d(p.x, p.y, p.z);
    ++moving;
  }
  scan_stamp_ns_ = stamp_ns;
  scan_centroid_R_.reset();  // replaced even when nothing moves: no reuse of stale radar
  if (moving > 0) scan_centroid_R_ = sum / static_cast<double>(moving);
}

std::optional<optimizer::Measurement> NaiveFrontEnd::feed_events(
    std::span<const event_driver::Event> events, std::int64_t end_ns) {
  optimizer::Measurement m;
  m.stamp_ns = end_ns;
  m.track_id = 1;

  if (!events.empty() && events.size() >= params_.min_events) {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (const auto& e : events) sum += Eigen::Vector2d(e.x, e.y);
    m.x_px = sum / static_cast<double>(events.size());
    m.has_event = true;
  }

  if (scan_centroid_R_ && std::llabs(end_ns - scan_stamp_ns_) <= params_.radar_max_age_ns) {
    const double D = scan_centroid_R_->norm();
    if (D >= kMinCentroidNormM) {
      m.has_radar = true;
      m.D_m = D;
      m.v_R = *scan_centroid_R_ / D;
      m.radar_stamp_ns = scan_stamp_ns_;
    }
  }
  m.has_U = false;

  if (!m.has_event && !m.has_radar) return std::nullopt;
  return m;
}

}  // namespace mmeloc::evaluate
