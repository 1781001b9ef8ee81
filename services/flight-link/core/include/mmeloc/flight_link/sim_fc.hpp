#pragma once
// A simulated flight controller for the scenario world model: what a PX4 autopilot on the
// scenario's drone would stream over MAVLink (HEARTBEAT, HIGHRES_IMU, ATTITUDE,
// LOCAL_POSITION_NED), on a clock that is scenario time (so its time since boot is the simulated
// pad's clock), and a check of the LANDING_TARGETs it receives against the true pad position.
//
// The FC's local NED frame N has its origin at `origin_W` (where its estimator initialised, e.g.
// the take-off point) and its north at `heading_W_x_deg` from W's x axis (frames.hpp):
//   p_N = R_NW (p_W - origin_W),  v_N = R_NW v_W,  R_NB = R_NW R_WD R_DB,
//   accel_B = R_BD accel_D,  gyro_B = R_BD gyro_D,
// so the pad (W's origin) is at -R_NW origin_W in N: the value LANDING_TARGET must carry.

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "mmeloc/flight_link/mavlink.hpp"
#include "mmeloc/flight_link/messages.hpp"
#include "mmeloc/scenario/imu.hpp"
#include "mmeloc/scenario/world.hpp"

namespace mmeloc::flight_link {

struct SimFcParams {
  double heading_W_x_deg = 90.0;                       ///< [deg] as in flight-link's frames
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();  ///< [m] local frame origin in W
  double attitude_rate_hz = 100.0;                     ///< [Hz]
  double local_position_rate_hz = 50.0;                ///< [Hz]
  double heartbeat_rate_hz = 1.0;                      ///< [Hz]
  std::uint8_t system_id = 1;
  std::uint8_t component_id = 1;  ///< MAV_COMP_ID_AUTOPILOT1
};

/// What the simulated FC saw of the companion.
struct SimFcReport {
  std::uint64_t heartbeats_in = 0;
  std::uint64_t landing_targets_in = 0;
  std::uint64_t landing_targets_bad_form = 0;  ///< position_valid != 1 or frame != LOCAL_NED
  std::uint64_t vision_positions_in = 0;
  double max_pad_error_m = 0.0;  ///< [m] largest |LANDING_TARGET (x, y, z) - true pad in N|
  double sum_pad_error_m = 0.0;  ///< [m] for the mean
  std::uint64_t frames_in = 0;
  std::uint64_t skipped_in = 0;  ///< parser skips (corrupt, truncated, unknown)
};

class SimFc {
 public:
  SimFc(const scenario::World& world, const SimFcParams& params);

  /// [ns] scenario time of the next message the FC sends.
  std::int64_t next_stamp_ns() const;
  /// Appends the next message's frame to `out` and advances.
  void emit_next(std::vector<std::uint8_t>& out);

  /// Bytes from the companion (one datagram).
  void receive(std::span<const std::uint8_t> bytes);
  const SimFcReport& report() const { return report_; }
  /// [m] the pad centre in the FC's local NED frame.
  const Eigen::Vector3d& pad_in_N() const { return pad_N_; }

 private:
  const scenario::World& world_;
  SimFcParams params_;
  Eigen::Matrix3d R_NW_;
  Eigen::Vector3d pad_N_;
  scenario::ImuSimulator imu_;
  scenario::ImuSample next_imu_;
  std::int64_t next_attitude_ns_ = 0, next_local_ns_ = 0, next_heartbeat_ns_ = 0;
  std::int64_t attitude_period_ns_, local_period_ns_, heartbeat_period_ns_;
  Encoder encoder_;
  Parser parser_;
  SimFcReport report_;
};

}  // namespace mmeloc::flight_link
