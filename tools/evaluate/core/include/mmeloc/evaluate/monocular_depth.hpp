#pragma once
/// @file
/// Event-camera-only baseline in the manner of EventDodge-S: one camera, so depth comes from the
/// box size and the drone's known dimensions. A drone of extent (L_x, L_y) at depth Z seen
/// straight up spans w = f_x L_x / Z by h = f_y L_y / Z pixels (pinhole, eq. 6), so each side gives
/// Z, and the position is the box centre's ray scaled to that depth. Its error grows with Z^2 per
/// pixel of box error, which is why the paper finds it the weakest method at range.

#include <optional>

#include "mmeloc/geometry/camera.hpp"

namespace mmeloc::evaluate {

struct MonocularDepthParams {
  double drone_extent_x_m = 0.35;  ///< [m] the drone's known size along the image x axis
  double drone_extent_y_m = 0.35;  ///< [m] along the image y axis
};

struct BoxObservation {
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();  ///< [px]
  double width_px = 0.0, height_px = 0.0;               ///< [px]
};

/// Position in E, or nullopt for a degenerate box (a side under one pixel).
std::optional<Eigen::Vector3d> monocular_position(const geometry::PinholeCamera& camera,
                                                  const MonocularDepthParams& params,
                                                  const BoxObservation& box);

}  // namespace mmeloc::evaluate
