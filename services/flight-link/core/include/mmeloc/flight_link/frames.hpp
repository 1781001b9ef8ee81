#pragma once
// Frames between the flight controller and mmE-Loc.
//
//   N  the vehicle's local NED frame (LOCAL_POSITION_NED: x north, y east, z down; origin where
//      the flight controller's estimator put it)
//   B  the flight controller's body frame FRD (x forward, y right, z down): ATTITUDE, IMU
//   W  the pad frame (origin at the pad centre, z up); its x axis points `heading_W_x_deg`
//      clockwise from north, so R_NW = [x_W, y_W, z_W] in N with
//        x_W = (cos h, sin h, 0), z_W = (0, 0, -1), y_W = z_W x x_W = (sin h, -cos h, 0)
//   D  the drone body frame of mmE-Loc (x forward, y left, z up): D = B rotated by pi about x,
//      R_BD = diag(1, -1, -1)
//
// The pad's absolute position in N, which PX4's precision landing needs, follows from the
// vehicle's own position p_vehicle_N and mmE-Loc's fix p_drone_W at the same instant:
//   p_pad_N = p_vehicle_N - R_NW (p_drone_W - p_pad_W),   p_pad_W = 0 (W's origin is the pad).

#include <Eigen/Geometry>
#include <cstdint>
#include <deque>
#include <optional>

namespace mmeloc::flight_link {

/// R_NW for W's x axis at `heading_deg` clockwise from north (90 = W is east-north-up).
Eigen::Matrix3d rotation_N_W(double heading_deg);
/// R_BD = diag(1, -1, -1): mmE-Loc's body frame D (FLU) in the FC's body frame B (FRD).
Eigen::Matrix3d rotation_B_D();

/// q_NB from the ATTITUDE message's ZYX Euler angles (yaw about z, then pitch about y, then roll
/// about x: R_NB = Rz(yaw) Ry(pitch) Rx(roll)). [rad]
Eigen::Quaterniond q_NB_from_euler(double roll, double pitch, double yaw);
/// ZYX Euler angles (roll, pitch, yaw) of R_NB. [rad]
Eigen::Vector3d euler_from_q_NB(const Eigen::Quaterniond& q_NB);

/// q_WD (D -> W) from the FC's attitude q_NB.
Eigen::Quaterniond q_WD_from_q_NB(const Eigen::Quaterniond& q_NB, const Eigen::Matrix3d& R_NW);

/// Pad centre in N from the vehicle's position in N and mmE-Loc's fix of the drone in W.
Eigen::Vector3d pad_in_N(const Eigen::Vector3d& p_vehicle_N, const Eigen::Vector3d& p_drone_W,
                         const Eigen::Matrix3d& R_NW);

/// One LOCAL_POSITION_NED sample on the pad clock.
struct LocalPositionSample {
  std::int64_t stamp_ns = 0;                      ///< [ns] pad clock
  Eigen::Vector3d p_N = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Vector3d v_N = Eigen::Vector3d::Zero();  ///< [m/s]
};

/// The vehicle's recent local positions, to evaluate its position at a fix's time: linear
/// interpolation between the samples around `t`, or extrapolation with the nearest sample's
/// velocity for at most `max_extrapolation_ns` outside them.
class LocalPositionHistory {
 public:
  explicit LocalPositionHistory(std::int64_t max_extrapolation_ns, std::size_t capacity = 512)
      : max_extrapolation_ns_(max_extrapolation_ns), capacity_(capacity) {}
  /// Adds a sample; one older than the newest clears the history (the FC's clock restarted).
  void add(const LocalPositionSample& s);
  /// Position at `t_ns`, nullopt when no sample is close enough.
  std::optional<Eigen::Vector3d> position_at(std::int64_t t_ns) const;
  bool empty() const { return samples_.empty(); }
  const LocalPositionSample& newest() const { return samples_.back(); }

 private:
  std::int64_t max_extrapolation_ns_;
  std::size_t capacity_;
  std::deque<LocalPositionSample> samples_;
};

}  // namespace mmeloc::flight_link
