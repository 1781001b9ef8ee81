#pragma once
/// @file
/// Radar-only baseline in the manner of mDrone: each scan's points (camera frame) are clustered by
/// distance (single linkage within `cluster_radius_m`), and one constant-velocity Kalman filter
/// follows the drone's cluster centroid. Without events to say which cluster is the drone, a track
/// starts on a cluster seen in `confirm_scans` consecutive scans within the gate of its previous
/// position (noise and multipath rarely persist), preferring the cluster with the most points;
/// it is dropped after `lost_scans` scans without a cluster in its gate.

#include <cstdint>
#include <optional>
#include <vector>

#include "mmeloc/evaluate/kalman.hpp"

namespace mmeloc::evaluate {

struct RadarClusterParams {
  double cluster_radius_m = 0.3;   ///< [m] points closer than this join one cluster
  int min_cluster_points = 2;      ///< [1] smaller clusters are noise
  double gate_m = 0.5;             ///< [m] a cluster further than this from the prediction is not the track's
  int confirm_scans = 3;           ///< [1] consecutive scans a candidate must persist
  int lost_scans = 20;             ///< [1] scans without a cluster in the gate before the track ends
  double accel_psd = 4.0;          ///< [m^2/s^3] CV filter's white acceleration
  double centroid_sigma_m = 0.08;  ///< [m] per axis: centroid noise (scatter-centre drift)
};

struct Cluster {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< [m] frame E
  int points = 0;
};

/// Single-linkage clusters of `points` with at least `min_points` members, largest first.
std::vector<Cluster> cluster_points(const std::vector<Eigen::Vector3d>& points, double radius_m,
                                    int min_points);

class RadarClusterTracker {
 public:
  explicit RadarClusterTracker(const RadarClusterParams& params);

  /// One radar scan (points in frame E). Returns the track's filtered position after the scan,
  /// or nullopt while no track is confirmed.
  std::optional<Eigen::Vector3d> feed(std::int64_t stamp_ns,
                                      const std::vector<Eigen::Vector3d>& points_E);

  bool tracking() const { return kf_.initialised() && tracking_; }
  const ConstantVelocityKalman& filter() const { return kf_; }

 private:
  RadarClusterParams params_;
  ConstantVelocityKalman kf_;
  bool tracking_ = false;
  int missed_ = 0;
  // Candidate before confirmation: its last centroid and how many consecutive scans it has lasted.
  std::optional<Eigen::Vector3d> candidate_;
  int candidate_scans_ = 0;
};

}  // namespace mmeloc::evaluate
