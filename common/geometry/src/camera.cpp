#include "mmeloc/geometry/camera.hpp"

#include <cmath>

namespace mmeloc::geometry {

Eigen::Vector2d PinholeCamera::distort(const Eigen::Vector2d& xn) const {
  const auto& d = k_.distortion;
  const double x = xn.x(), y = xn.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
  return {x * radial + 2.0 * d[2] * x * y + d[3] * (r2 + 2.0 * x * x),
          y * radial + d[2] * (r2 + 2.0 * y * y) + 2.0 * d[3] * x * y};
}

Eigen::Vector2d PinholeCamera::undistort(const Eigen::Vector2d& xd) const {
  const auto& d = k_.distortion;
  if (d[0] == 0 && d[1] == 0 && d[2] == 0 && d[3] == 0 && d[4] == 0) return xd;
  // Fixed-point iteration x <- (xd - tangential(x)) / radial(x), as OpenCV's undistortPoints;
  // converges for the mild distortion of machine-vision lenses.
  Eigen::Vector2d x = xd;
  for (int i = 0; i < 20; ++i) {
    const double r2 = x.squaredNorm();
    const double radial = 1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
    const double dx = 2.0 * d[2] * x.x() * x.y() + d[3] * (r2 + 2.0 * x.x() * x.x());
    const double dy = d[2] * (r2 + 2.0 * x.y() * x.y()) + 2.0 * d[3] * x.x() * x.y();
    const Eigen::Vector2d next((xd.x() - dx) / radial, (xd.y() - dy) / radial);
    if ((next - x).squaredNorm() < 1e-24) return next;
    x = next;
  }
  return x;
}

std::optional<Eigen::Vector2d> PinholeCamera::project(const Eigen::Vector3d& X_E) const {
  if (!(X_E.z() > 0.0)) return std::nullopt;
  const Eigen::Vector2d xd = distort({X_E.x() / X_E.z(), X_E.y() / X_E.z()});
  return Eigen::Vector2d(k_.fx * xd.x() + k_.cx, k_.fy * xd.y() + k_.cy);
}

Eigen::Matrix<double, 2, 3> PinholeCamera::project_jacobian(const Eigen::Vector3d& X_E) const {
  const double iz = 1.0 / X_E.z();
  Eigen::Matrix<double, 2, 3> J;
  J << k_.fx * iz, 0.0, -k_.fx * X_E.x() * iz * iz,  //
      0.0, k_.fy * iz, -k_.fy * X_E.y() * iz * iz;
  return J;
}

Eigen::Vector3d PinholeCamera::back_project(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d xd((pixel.x() - k_.cx) / k_.fx, (pixel.y() - k_.cy) / k_.fy);
  const Eigen::Vector2d xn = undistort(xd);
  return Eigen::Vector3d(xn.x(), xn.y(), 1.0).normalized();
}

double focal_from_fov(double fov_rad, int pixels) {
  return 0.5 * static_cast<double>(pixels) / std::tan(0.5 * fov_rad);
}

}  // namespace mmeloc::geometry
