#include "mmeloc/evaluate/monocular_depth.hpp"

namespace mmeloc::evaluate {

std::optional<Eigen::Vector3d> monocular_position(const geometry::PinholeCamera& camera,
                                                  const MonocularDepthParams& params,
                                                  const BoxObservation& box) {
  if (!(box.width_px >= 1.0) || !(box.height_px >= 1.0)) return std::nullopt;
  const auto& k = camera.intrinsics();
  // The mean of the two sides' depths: equal for a box that fits the drone, and half as noisy.
  const double Z = 0.5 * (k.fx * params.drone_extent_x_m / box.width_px +
                          k.fy * params.drone_extent_y_m / box.height_px);
  const Eigen::Vector3d ray = camera.back_project(box.centre_px);
  return ray * (Z / ray.z());
}

}  // namespace mmeloc::evaluate
