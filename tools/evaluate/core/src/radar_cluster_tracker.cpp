#include "mmeloc/evaluate/radar_cluster_tracker.hpp"

#include <algorithm>
#include <numeric>

namespace mmeloc::evaluate {

std::vector<Cluster> cluster_points(const std::vector<Eigen::Vector3d>& points, double radius_m,
                                    int min_points) {
  // Union-find over the pairs closer than the radius: O(n^2), n is tens of points per scan.
  std::vector<std::size_t> parent(points.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  const double r2 = radius_m * radius_m;
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t j = i + 1; j < points.size(); ++j) {
      if ((points[i] - points[j]).squaredNorm() < r2) parent[root(i)] = root(j);
    }
  }
  std::vector<Cluster> by_root(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    Cluster& c = by_root[root(i)];
    c.centroid += points[i];
    ++c.points;
  }
  std::vector<Cluster> out;
  for (auto& c : by_root) {
    if (c.points >= min_points && c.points > 0) {
      c.centroid /= c.points;
      out.push_back(c);
    }
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Cluster& a, const Cluster& b) { return a.points > b.points; });
  return out;
}

RadarClusterTracker::RadarClusterTracker(const RadarClusterParams& params)
    : params_(params), kf_(params.accel_psd) {}

std::optional<Eigen::Vector3d> RadarClusterTracker::feed(
    std::int64_t stamp_ns, const std::vector<Eigen::Vector3d>& points_E) {
  const auto clusters =
      cluster_points(points_E, params_.cluster_radius_m, params_.min_cluster_points);
  const Eigen::Matrix3d R =
      Eigen::Matrix3d::Identity() * params_.centroid_sigma_m * params_.centroid_sigma_m;

  if (tracking_) {
    kf_.predict(stamp_ns);
    const Eigen::Vector3d predicted = kf_.position();
    const Cluster* best = nullptr;
    double best_d = params_.gate_m;
    for (const auto& c : clusters) {
      const double d = (c.centroid - predicted).norm();
      if (d < best_d) {
        best_d = d;
        best = &c;
      }
    }
    if (best != nullptr) {
      kf_.update_position(best->centroid, R, 1e9);  // already gated by distance
      missed_ = 0;
    } else if (++missed_ > params_.lost_scans) {
      tracking_ = false;
      candidate_.reset();
      candidate_scans_ = 0;
      return std::nullopt;
    }
    return kf_.position();
  }

  // Not tracking: follow the largest cluster that continues the candidate, or start a new one.
  const Cluster* next = nullptr;
  if (candidate_) {
    for (const auto& c : clusters) {  // largest first
      if ((c.centroid - *candidate_).norm() < params_.gate_m) {
        next = &c;
        break;
      }
    }
  }
  if (next != nullptr) {
    ++candidate_scans_;
  } else {
    next = clusters.empty() ? nullptr : &clusters.front();
    candidate_scans_ = next != nullptr ? 1 : 0;
  }
  candidate_ = next != nullptr ? std::optional<Eigen::Vector3d>(next->centroid) : std::nullopt;
  if (candidate_ && candidate_scans_ >= params_.confirm_scans) {
    kf_.initialise(stamp_ns, *candidate_, R, 3.0);
    tracking_ = true;
    missed_ = 0;
    return kf_.position();
  }
  return std::nullopt;
}

}  // namespace mmeloc::evaluate
