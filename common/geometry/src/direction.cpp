#include "mmeloc/geometry/direction.hpp"

#include <algorithm>
#include <cmath>

namespace mmeloc::geometry {

Eigen::Vector3d direction_from_cosines(double cos_theta_x, double cos_theta_y) {
  double s = cos_theta_x * cos_theta_x + cos_theta_y * cos_theta_y;
  if (s > 1.0) {
    const double k = 1.0 / std::sqrt(s);
    cos_theta_x *= k;
    cos_theta_y *= k;
    s = 1.0;
  }
  return {cos_theta_x, cos_theta_y, std::sqrt(std::max(0.0, 1.0 - s))};
}

Eigen::Vector2d cosines_from_direction(const Eigen::Vector3d& v) {
  const Eigen::Vector3d u = v.normalized();
  return {u.x(), u.y()};
}

Eigen::Vector3d radar_point_in_camera(double range_m, const Eigen::Vector3d& v_R,
                                      const Eigen::Isometry3d& T_ER) {
  return T_ER * (range_m * v_R);
}

Eigen::Isometry3d make_transform(const Eigen::Quaterniond& q, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = t;
  return T;
}

Eigen::Matrix3d rotation_from_rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace mmeloc::geometry
