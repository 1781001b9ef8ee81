#include "mmeloc/evaluate/stereo_triangulation.hpp"

#include <cmath>

namespace mmeloc::evaluate {

std::optional<Eigen::Vector3d> triangulate_midpoint(const StereoRig& rig,
                                                    const Eigen::Vector2d& px_1,
                                                    const Eigen::Vector2d& px_2) {
  // Ray 1: s d1 from E1's origin; ray 2: o2 + t d2, both in E1 (unit directions).
  const Eigen::Vector3d d1 = rig.camera_1.back_project(px_1).normalized();
  const Eigen::Vector3d d2 = (rig.T_E1E2.linear() * rig.camera_2.back_project(px_2)).normalized();
  const Eigen::Vector3d o2 = rig.T_E1E2.translation();
  const double c = d1.dot(d2);
  const double denom = 1.0 - c * c;  // sin^2 of the angle between the rays
  if (!(denom > kMinStereoAngleRad * kMinStereoAngleRad)) return std::nullopt;
  // Normal equations of min |s d1 - o2 - t d2|^2 over (s, t).
  const double a = d1.dot(o2), b = d2.dot(o2);
  const double s = (a - c * b) / denom;
  const double t = (c * a - b) / denom;
  if (!(s > 0.0) || !(t > 0.0)) return std::nullopt;
  return 0.5 * (s * d1 + o2 + t * d2);
}

}  // namespace mmeloc::evaluate
