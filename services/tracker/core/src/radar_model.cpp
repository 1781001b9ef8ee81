#include "mmeloc/tracker/radar_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mmeloc/geometry/direction.hpp"

namespace mmeloc::tracker {

RadarTrackingModel::RadarTrackingModel(const RadarParams& params, const Eigen::Isometry3d& T_ER)
    : params_(params), T_ER_(T_ER) {
  if (params.history_scans < 1)
    throw std::invalid_argument("RadarTrackingModel: history_scans < 1");
  ring_.resize(static_cast<std::size_t>(params.history_scans));
}

void RadarTrackingModel::reset() {
  next_ = 0;
  stored_ = 0;
  // seq_ keeps counting so that scan sequence numbers stay unique over a run.
}

const RadarScanE* RadarTrackingModel::newest() const {
  if (stored_ == 0) return nullptr;
  return &ring_[(next_ + ring_.size() - 1) % ring_.size()];
}

RadarScanE* RadarTrackingModel::add_scan(std::int64_t stamp_ns,
                                         std::span<const radar_driver::RadarPoint> points,
                                         Counters& counters) {
  if (const RadarScanE* last = newest(); last != nullptr && stamp_ns <= last->stamp_ns) {
    ++counters.radar_scans_time_backwards;
    return nullptr;
  }
  RadarScanE& scan = ring_[next_];
  next_ = (next_ + 1) % ring_.size();
  stored_ = std::min(stored_ + 1, ring_.size());
  scan.stamp_ns = stamp_ns;
  scan.seq = ++seq_;
  scan.points.clear();
  scan.decisions.stamp_ns = stamp_ns;
  scan.decisions.seq = scan.seq;
  scan.decisions.revision = 0;
  scan.decisions.decisions.assign(points.size(), PointDecision::kInvalid);
  scan.decisions.track_ids.assign(points.size(), 0);

  counters.radar_points_in += points.size();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const radar_driver::RadarPoint& q = points[i];
    if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z) ||
        !std::isfinite(q.range) || !std::isfinite(q.doppler)) {
      ++counters.radar_points_non_finite;
      continue;
    }
    if (q.range < params_.min_range_m || q.range > params_.max_range_m ||
        std::abs(q.doppler) > params_.max_abs_doppler_mps) {
      ++counters.radar_points_out_of_range;
      continue;
    }
    const Eigen::Vector3d xyz_R(q.x, q.y, q.z);
    const double norm = xyz_R.norm();
    if (!(norm > 0.0) || std::abs(norm - q.range) > params_.range_tolerance_m) {
      ++counters.radar_points_inconsistent;
      continue;
    }
    RadarPointE p;
    p.v_R = xyz_R / norm;
    p.range_m = q.range;
    p.doppler_mps = q.doppler;
    p.p_E = geometry::radar_point_in_camera(p.range_m, p.v_R, T_ER_);
    p.index = static_cast<std::uint32_t>(i);
    scan.points.push_back(p);
    scan.decisions.decisions[i] = PointDecision::kClutter;  // until a box supports it
  }
  return &scan;
}

RadarScanE* RadarTrackingModel::scan_for(std::int64_t t_ns) {
  const auto max_age_ns = static_cast<std::int64_t>(params_.max_age_ms * 1e6);
  RadarScanE* best = nullptr;
  std::int64_t best_dt = 0;
  for (std::size_t k = 0; k < stored_; ++k) {
    RadarScanE& s = ring_[(next_ + ring_.size() - 1 - k) % ring_.size()];
    const std::int64_t dt = s.stamp_ns > t_ns ? s.stamp_ns - t_ns : t_ns - s.stamp_ns;
    if (dt > max_age_ns) continue;
    // Nearest in time; on a tie the newer scan (visited first) wins.
    if (best == nullptr || dt < best_dt) {
      best = &s;
      best_dt = dt;
    }
  }
  return best;
}

RadarObservation RadarTrackingModel::observe(const RadarScanE& scan,
                                             std::span<const std::uint32_t> point_indices) {
  RadarObservation o;
  o.stamp_ns = scan.stamp_ns;
  o.seq = scan.seq;
  if (point_indices.empty()) return o;
  // Median range: robust to a stray point of another scatterer within the range gate.
  double ranges[64];
  const std::size_t n_ranges = std::min<std::size_t>(point_indices.size(), 64);
  Eigen::Vector3d dir_sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_sum = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < point_indices.size(); ++k) {
    const RadarPointE& p = scan.points[point_indices[k]];
    if (k < n_ranges) ranges[k] = p.range_m;
    dir_sum += p.v_R;
    p_sum += p.p_E;
  }
  std::sort(ranges, ranges + n_ranges);
  o.D_m = n_ranges % 2 == 1 ? ranges[n_ranges / 2]
                            : 0.5 * (ranges[n_ranges / 2 - 1] + ranges[n_ranges / 2]);
  o.v_R = dir_sum.normalized();
  o.centroid_E = p_sum / static_cast<double>(point_indices.size());
  o.count = static_cast<std::uint32_t>(point_indices.size());
  return o;
}

}  // namespace mmeloc::tracker
