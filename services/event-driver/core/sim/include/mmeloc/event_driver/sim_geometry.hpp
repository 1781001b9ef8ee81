/// @file
/// Geometry the simulated camera draws with: the exact image of a rotor disc (a conic), and
/// ray-plane coordinates of a pixel.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mmeloc::event_driver::sim {

/// An ellipse in the image [px].
struct ImageEllipse {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  ///< [px]
  double semi_major_px = 0.0;                        ///< [px]
  double semi_minor_px = 0.0;                        ///< [px]
  double angle_rad = 0.0;  ///< [rad] major axis from the image x axis, in (-pi/2, pi/2]
  bool valid = false;      ///< false if the disc is not entirely in front of the camera
};

/// Image of the disc {X : n . (X - c) = 0, |X - c| <= r} through an ideal pinhole with
/// intrinsics K (no distortion), everything in the camera frame E.
///
/// With the ray m = K^-1 x~ of pixel x and d = n . c, the plane point is X = d m / (n . m), and
/// |X - c|^2 = r^2 becomes the cone m^T Q m = 0 with
///   Q = d^2 I - d (c n^T + n c^T) + (|c|^2 - r^2) n n^T,
/// so the rim is the conic x~^T K^-T Q K^-1 x~ = 0 (exact: perspective, not weak perspective).
/// For a disc at depth Z seen head-on this is a circle of radius f r / Z; tilted by a about an
/// axis through its centre, the minor/major ratio is cos(a) up to terms of order (r / Z)^2.
ImageEllipse project_disc(const Eigen::Matrix3d& K, const Eigen::Vector3d& center_E,
                          const Eigen::Vector3d& normal_E, double radius_m);

/// atan2 to about 1e-6 rad, several times faster than std::atan2 (a rational minimax fit on
/// [0, 1] plus octant folding): blade crossing times need one per pixel and step.
float fast_atan2(float y, float x);

/// Ray parameter s (point s m, m = (x_n, y_n, 1)) where the ray of a pixel meets the plane
/// n . X = d; +inf when parallel.
inline double ray_plane_s(const Eigen::Vector3d& m, const Eigen::Vector3d& n, double d) {
  const double den = n.dot(m);
  return den != 0.0 ? d / den : 1e300;
}

}  // namespace mmeloc::event_driver::sim
