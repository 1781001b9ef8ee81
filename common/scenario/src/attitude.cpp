#include "mmeloc/scenario/attitude.hpp"

#include <cmath>

namespace mmeloc::scenario {

// Derivation above multirotor_attitude's declaration.
Attitude multirotor_attitude(const Eigen::Vector3d& a_W, const Eigen::Vector3d& j_W, double yaw_rad,
                             double yaw_rate_rad_per_s) {
  const Eigen::Vector3d f = a_W - gravity_W();
  const double f_norm = f.norm();
  const Eigen::Vector3d z = f / f_norm;
  const Eigen::Vector3d dz = (j_W - z * z.dot(j_W)) / f_norm;

  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  const Eigen::Vector3d y_c(-s, c, 0.0);
  const Eigen::Vector3d dy_c = -yaw_rate_rad_per_s * Eigen::Vector3d(c, s, 0.0);

  const Eigen::Vector3d u = y_c.cross(z);
  const double u_norm = u.norm();
  const Eigen::Vector3d du = dy_c.cross(z) + y_c.cross(dz);
  const Eigen::Vector3d x = u / u_norm;
  const Eigen::Vector3d dx = (du - x * x.dot(du)) / u_norm;

  const Eigen::Vector3d y = z.cross(x);
  const Eigen::Vector3d dy = dz.cross(x) + z.cross(dx);

  Attitude att;
  att.R_WD.col(0) = x;
  att.R_WD.col(1) = y;
  att.R_WD.col(2) = z;
  att.omega_D = {z.dot(dy), x.dot(dz), y.dot(dx)};
  att.specific_force_mps2 = f_norm;
  return att;
}

}  // namespace mmeloc::scenario
