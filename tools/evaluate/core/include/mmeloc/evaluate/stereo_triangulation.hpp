#pragma once
/// @file
/// Two-event-camera baseline in the manner of EventDodge-D: the drone's box centre in each camera
/// is a ray, and the position is where the two rays come closest (the midpoint of their common
/// perpendicular). Depth comes from the disparity alone, Z = f b / d for parallel cameras, so a
/// pixel of box-centre error costs Z^2 / (f b) in depth: 5.4 cm at 4 m with f = 1472 px and a
/// 0.2 m baseline, growing with the square of the range.

#include <optional>

#include <Eigen/Geometry>

#include "mmeloc/geometry/camera.hpp"

namespace mmeloc::evaluate {

struct StereoRig {
  geometry::PinholeCamera camera_1;
  geometry::PinholeCamera camera_2;
  Eigen::Isometry3d T_E1E2 = Eigen::Isometry3d::Identity();  ///< p_E1 = T_E1E2 p_E2
};

/// [rad] Rays closer to parallel than this give no position (a target at infinity, or a
/// mismatched pair): 1e-4 rad is a 0.2 m baseline seen from 2 km.
inline constexpr double kMinStereoAngleRad = 1e-4;

/// The point in E1 nearest both rays through `px_1` (camera 1) and `px_2` (camera 2), or nullopt
/// when the rays are closer to parallel than kMinStereoAngleRad or it lies behind either camera.
std::optional<Eigen::Vector3d> triangulate_midpoint(const StereoRig& rig,
                                                    const Eigen::Vector2d& px_1,
                                                    const Eigen::Vector2d& px_2);

}  // namespace mmeloc::evaluate
