#pragma once
// Direction of arrival as direction cosines (the paper's equation (4)) and the radar-to-camera
// point transfer of section 4.1.1.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mmeloc::geometry {

/// Equation (4): v = [cos th_x, cos th_y, sqrt(1 - cos^2 th_x - cos^2 th_y)], the unit direction
/// in the radar frame R whose angles to the two orthogonal arrays' axes (x, y) are th_x, th_y.
/// Cosines whose squares sum past 1 (noise) are scaled back onto the unit circle, giving z = 0.
Eigen::Vector3d direction_from_cosines(double cos_theta_x, double cos_theta_y);

/// Inverse of direction_from_cosines for a vector in the z >= 0 half-space (normalised first).
Eigen::Vector2d cosines_from_direction(const Eigen::Vector3d& v);

/// P_E = R_ER (D v_R) + t_ER: the point at range D [m] along unit direction v_R (radar frame)
/// expressed in the camera frame E. With R_ER = I this is the paper's P_E = D v + t_ER.
Eigen::Vector3d radar_point_in_camera(double range_m, const Eigen::Vector3d& v_R,
                                      const Eigen::Isometry3d& T_ER);

/// Rigid transform from a unit quaternion (w, x, y, z) and a translation.
Eigen::Isometry3d make_transform(const Eigen::Quaterniond& q, const Eigen::Vector3d& t);

/// Rotation from roll, pitch, yaw [rad] applied as R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d rotation_from_rpy(double roll, double pitch, double yaw);

}  // namespace mmeloc::geometry
