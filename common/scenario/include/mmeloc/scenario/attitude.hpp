#pragma once
// Attitude of a multirotor that follows a trajectory: differential flatness (Mellinger & Kumar
// 2011) with a ZYX yaw.
//
// Model. A multirotor's only force besides gravity is thrust along its body z axis, so
// m a = T z_D + m g, g_W = (0, 0, -g0): the body z axis is z_D = f / |f| with the specific force
// f = a - g_W. Yaw psi fixes the rest: with y_C = (-sin psi, cos psi, 0) (the heading's left
// direction, horizontal), x_D = (y_C x z_D) / |y_C x z_D| and y_D = z_D x x_D. Then x_D lies in
// the vertical plane through the heading, so psi is exactly the ZYX yaw of R_WD = [x_D y_D z_D]
// (atan2(R10, R00) = psi) and roll/pitch are those that tilt thrust along f.
//
// Body rate, exactly, from the analytic jerk j = df/dt and yaw rate:
//   dz = (j - z (z . j)) / |f|
//   u = y_C x z,  du = dy_C x z + y_C x dz,  dy_C = -psi' (cos psi, sin psi, 0)
//   dx = (du - x (x . du)) / |u|,  dy = dz x x + z x dx
//   R^T dR = [omega]_x  =>  omega_D = (z . dy, x . dz, y . dx).
// Singular only when thrust is horizontal along y_C (90 deg roll), never for a flying drone.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mmeloc::scenario {

inline constexpr double kStandardGravity = 9.80665;  // [m/s^2]

/// g_W = (0, 0, -9.80665) [m/s^2].
inline Eigen::Vector3d gravity_W() { return {0.0, 0.0, -kStandardGravity}; }

struct Attitude {
  Eigen::Matrix3d R_WD = Eigen::Matrix3d::Identity();  ///< p_W = R_WD p_D (rotation only)
  Eigen::Vector3d omega_D = Eigen::Vector3d::Zero();   ///< [rad/s] body rate, body frame
  double specific_force_mps2 = kStandardGravity;       ///< [m/s^2] |a - g|, thrust per mass
};

/// Attitude and body rate for acceleration `a_W` [m/s^2], jerk `j_W` [m/s^3], yaw [rad] and yaw
/// rate [rad/s].
Attitude multirotor_attitude(const Eigen::Vector3d& a_W, const Eigen::Vector3d& j_W, double yaw_rad,
                             double yaw_rate_rad_per_s);

}  // namespace mmeloc::scenario
