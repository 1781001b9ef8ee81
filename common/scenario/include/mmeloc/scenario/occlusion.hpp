#pragma once
// Partial occlusion of the target drone in the event camera's view (the paper's 25 % / 50 %
// cases). The world model does not know the camera; it describes which part of the drone is
// hidden and the camera simulator drops the drone's events (or rays) from that part.
//
// Model. A fraction f of the drone's extent along a horizontal side direction n of W is hidden:
// with the body box of size (L, W, H) rotated by R_WD, its half-extent along n is
//   h = (L |n . x_D| + W |n . y_D| + H |n . z_D|) / 2,
// and a point p of the drone is hidden when n . p > n . p_drone + h - 2 f h. For a level drone
// whose side faces n this is exactly the fraction f of the footprint's area; otherwise it is the
// fraction of the extent along n. The occluder follows the drone (it models "25 % of the drone
// hidden", whatever the cause: a screen, a beam, the edge of the field of view).

#include <Eigen/Core>
#include <string_view>

namespace mmeloc::scenario {

/// Horizontal side of the drone, in W, that the occluder hides.
enum class OcclusionSide { kPlusX, kMinusX, kPlusY, kMinusY };
std::string_view to_string(OcclusionSide side);
Eigen::Vector3d direction_W(OcclusionSide side);

struct OcclusionConfig {
  double fraction = 0.0;  ///< [0..0.9] share of the drone hidden; 0 = none
  OcclusionSide side = OcclusionSide::kPlusX;
};

/// The occluding half-space at one instant (applies to the target drone only).
struct Occluder {
  bool active = false;  ///< fraction > 0
  double fraction = 0.0;
  Eigen::Vector3d hidden_direction_W = Eigen::Vector3d::UnitX();  ///< n, unit, horizontal
  double boundary_m = 0.0;  ///< [m] points of the drone with n . p_W > boundary are hidden
  bool hides(const Eigen::Vector3d& p_W) const {
    return active && hidden_direction_W.dot(p_W) > boundary_m;
  }
};

}  // namespace mmeloc::scenario
