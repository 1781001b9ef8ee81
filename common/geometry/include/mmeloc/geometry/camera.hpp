#pragma once
// Pinhole camera with Brown-Conrady (OpenCV "plumb bob") distortion, in the event camera frame E:
// x right, y down in the image, z along the optical axis (up at the sky at a pad).

#include <Eigen/Core>

#include <array>
#include <optional>

namespace mmeloc::geometry {

struct CameraIntrinsics {
  int width = 1280;   ///< [px]
  int height = 720;   ///< [px]
  double fx = 0.0;    ///< [px] focal length along x
  double fy = 0.0;    ///< [px] focal length along y
  double cx = 0.0;    ///< [px] principal point
  double cy = 0.0;    ///< [px]
  /// OpenCV order k1, k2, p1, p2, k3 (radial k, tangential p); all zero = ideal pinhole.
  std::array<double, 5> distortion{0, 0, 0, 0, 0};
};

class PinholeCamera {
 public:
  explicit PinholeCamera(const CameraIntrinsics& k) : k_(k) {}
  const CameraIntrinsics& intrinsics() const { return k_; }

  /// The paper's equation (6), x = pi(X_E) = [fx X/Z + cx, fy Y/Z + cy], with the lens
  /// distortion applied to the normalised coordinates first. nullopt for points at or behind
  /// the optical centre (Z <= 0).
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& X_E) const;

  /// Jacobian d pi / d X_E of the ideal pinhole (no distortion) at X_E (Z > 0), for the ET factor.
  Eigen::Matrix<double, 2, 3> project_jacobian(const Eigen::Vector3d& X_E) const;

  /// Unit ray in E through `pixel` (distortion removed): the object lies on s * ray, s > 0.
  Eigen::Vector3d back_project(const Eigen::Vector2d& pixel) const;

  /// Normalised image coordinates (x/z, y/z) of an ideal pinhole through distortion and back.
  Eigen::Vector2d distort(const Eigen::Vector2d& xn) const;
  Eigen::Vector2d undistort(const Eigen::Vector2d& xd) const;

  bool in_image(const Eigen::Vector2d& pixel) const {
    return pixel.x() >= 0 && pixel.y() >= 0 && pixel.x() < k_.width && pixel.y() < k_.height;
  }

 private:
  CameraIntrinsics k_;
};

/// Focal length [px] that gives a field of view `fov_rad` across `pixels`: f = (pixels/2)/tan(fov/2).
double focal_from_fov(double fov_rad, int pixels);

}  // namespace mmeloc::geometry
