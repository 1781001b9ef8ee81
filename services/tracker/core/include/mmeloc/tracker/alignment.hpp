#pragma once
/// @file
/// Consistency-instructed alignment (paper §4.1.3). The object seen in an event box lies on the
/// ray from the optical centre through the box centre (inverse of eq. 6). Radar points, moved into
/// E, are aligned with a box when they are near that ray:
///  - perpendicular distance d_perp <= perp_base + perp_per_m * s, with s the distance along the
///    ray (radar angles are coarse, so the lateral tolerance grows with range), and
///  - angle between the point and the ray <= the box's angular half-extent + angle_margin
///    (the point must be seen "in" the box, not just near its axis at long range).
/// A point within the gates of several boxes goes to the box it is relatively nearest to
/// (d_perp over that box's gate). Of a box's candidates the nearest along the ray is the object:
/// multipath ghosts travel longer paths and appear behind it, so the box keeps the candidates
/// within its depth gate of the nearest one that has at least min_points such candidates. The
/// depth gate is range_gate_m (range noise and the airframe's height) plus the box's own metric
/// half-extent (along x tan of its angular half-extent): an airframe's points lie within its
/// half-span of its nearest point at any aspect, whatever the airframe's size.
/// A tracked box also carries a range prior (where its object's centroid was, predicted to the
/// scan): its candidates must lie within half the depth gate plus the prior's slack of the
/// predicted distance, so the ceiling or a wall behind a drone, which lie inside a large box's
/// cone, neither take over when the drone is missing from a scan nor join its points when the
/// drone flies within a depth gate of them.
/// A box with no aligned point is noise (shadow, indicator light: no radar echo); points aligned
/// with no box are multipath or clutter. Both are dropped by the caller.

#include <Eigen/Core>
#include <cstdint>
#include <mmeloc/geometry/camera.hpp>
#include <span>
#include <vector>

#include "mmeloc/tracker/params.hpp"
#include "mmeloc/tracker/radar_model.hpp"
#include "mmeloc/tracker/types.hpp"

namespace mmeloc::tracker {

/// The radar points aligned with one box.
struct BoxAlignment {
  std::vector<std::uint32_t> points;  ///< indices into RadarScanE::points
  double score = 0.0;  ///< [0..1] 1 - mean(d_perp / gate) of the aligned points; 0 if none
  [[nodiscard]] bool supported() const { return !points.empty(); }
};

/// Where a box's object is expected in a scan: its distance from the camera centre predicted to
/// the scan's stamp, and how far the object may have moved unseen since (max speed x time).
struct RangePrior {
  bool valid = false;
  double distance_m = 0.0;  ///< [m] predicted |P_E| of the object's points
  double slack_m = 0.0;     ///< [m] added to the box's depth gate
};

class ConsistencyAlignment {
 public:
  ConsistencyAlignment(const AlignmentParams& params, const geometry::PinholeCamera& camera);

  /// Aligns the points of `scan` with `boxes`; out[i] belongs to boxes[i]. `owner` (one per scan
  /// point, -1 = none) receives the box each point was aligned with. `priors` is empty or has
  /// one entry per box; a box with a valid prior only takes points consistent with it.
  void align(std::span<const Box> boxes, const RadarScanE& scan, std::vector<BoxAlignment>& out,
             std::vector<int>& owner, std::span<const RangePrior> priors = {}) const;
  /// [m] depth gate of a box whose nearest candidate lies `along` metres down its ray.
  [[nodiscard]] double depth_gate(double half_angle_rad, double along) const;

  /// [1] unit ray in E through the box centre.
  [[nodiscard]] Eigen::Vector3d ray_through(const Box& box) const;
  /// [rad] largest angle between the centre ray and the rays through the box corners.
  [[nodiscard]] double angular_half_extent(const Box& box, const Eigen::Vector3d& ray) const;

 private:
  AlignmentParams params_;
  geometry::PinholeCamera camera_;
  struct Candidate {
    std::uint32_t point;
    double along;  // [m]
    double ratio;  // d_perp / gate
  };
  mutable std::vector<std::vector<Candidate>> candidates_;
  mutable std::vector<Eigen::Vector3d> rays_;
  mutable std::vector<double> max_angle_;
  mutable std::vector<double> half_angle_;
};

}  // namespace mmeloc::tracker
