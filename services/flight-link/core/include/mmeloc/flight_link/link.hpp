#pragma once
// The flight-link core: MAVLink in (the FC's HEARTBEAT, HIGHRES_IMU or SCALED_IMU, ATTITUDE,
// LOCAL_POSITION_NED) to IMU readings in mmE-Loc's frames, and mmE-Loc's fixes out as
// LANDING_TARGET (and optionally VISION_POSITION_ESTIMATE), with our HEARTBEAT and the link's
// state. No I/O and no clock of its own: the node passes bytes and host times in and sends the
// bytes that come out.
//
// LANDING_TARGET as PX4's precision landing accepts it (PX4 handles position_valid = 1 only with
// frame = MAV_FRAME_LOCAL_NED, and reads x, y, z as the target's absolute position in the local
// frame): position_valid = 1, frame = MAV_FRAME_LOCAL_NED, (x, y, z) = pad_in_N() of the fix and
// the vehicle's LOCAL_POSITION_NED interpolated at the fix's time, q = (1, 0, 0, 0),
// type = LANDING_TARGET_TYPE_VISION_OTHER, angle/size fields 0, distance = |p_drone_W|.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "mmeloc/flight_link/frames.hpp"
#include "mmeloc/flight_link/mavlink.hpp"
#include "mmeloc/flight_link/messages.hpp"
#include "mmeloc/flight_link/params.hpp"

namespace mmeloc::flight_link {

/// One IMU sample in mmE-Loc's frames.
struct ImuReading {
  std::int64_t stamp_ns = 0;                          ///< [ns] pad clock
  Eigen::Vector3d gyro_D = Eigen::Vector3d::Zero();   ///< [rad/s] body frame D (FLU)
  Eigen::Vector3d accel_D = Eigen::Vector3d::Zero();  ///< [m/s^2] specific force, D
  bool orientation_valid = false;
  Eigen::Quaterniond q_WD = Eigen::Quaterniond::Identity();  ///< D -> W
};

/// mmE-Loc's fix of the drone (from DroneLocation).
struct LocationFix {
  std::int64_t stamp_ns = 0;                               ///< [ns] pad clock
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();           ///< [m] drone in W
  Eigen::Matrix3d covariance_W = Eigen::Matrix3d::Zero();  ///< [m^2] of p_W
  bool usable = false;  ///< the estimate rests on measurements (not initialising, not lost)
};

enum class LinkState { Waiting, Up, Lost };

struct LinkCounters {
  std::uint64_t heartbeats_in = 0;  ///< FC HEARTBEATs
  std::uint64_t highres_imu_in = 0;
  std::uint64_t scaled_imu_in = 0;
  std::uint64_t imu_ignored = 0;  ///< IMU messages of the source not in use
  std::uint64_t imu_partial = 0;  ///< HIGHRES_IMU without fresh accel and gyro fields
  std::uint64_t attitude_in = 0;
  std::uint64_t local_position_in = 0;
  std::uint64_t other_system = 0;  ///< frames from another system/component (ignored)
  std::uint64_t imu_out = 0;       ///< IMU readings produced
  std::uint64_t landing_targets_out = 0;
  std::uint64_t vision_positions_out = 0;
  std::uint64_t heartbeats_out = 0;
  std::uint64_t fixes_unusable = 0;           ///< fixes not sent: initialising / lost
  std::uint64_t fixes_rate_limited = 0;       ///< fixes not sent: above the configured rate
  std::uint64_t fixes_no_local_position = 0;  ///< fixes not sent: vehicle position unknown
  std::uint64_t link_losses = 0;              ///< Up -> Lost transitions
};

class FlightLink {
 public:
  explicit FlightLink(const Params& params);

  /// Bytes from the FC. `datagram_end`: the bytes were one whole datagram (UDP), so an incomplete
  /// frame at their end is counted as truncated. Calls `on_imu` per IMU reading.
  void receive(std::span<const std::uint8_t> bytes, std::int64_t host_now_ns, bool datagram_end,
               const std::function<void(const ImuReading&)>& on_imu);

  /// Appends the frames for `fix` (none when it is unusable, rate-limited or the vehicle's
  /// position is unknown) to `out`; returns how many messages were appended.
  int on_fix(const LocationFix& fix, std::int64_t host_now_ns, std::vector<std::uint8_t>& out);

  /// Appends our HEARTBEAT when one is due; true if it did.
  bool heartbeat_due(std::int64_t host_now_ns, std::vector<std::uint8_t>& out);

  /// The link's state now (Up while the FC's HEARTBEAT arrives within link_timeout_s).
  LinkState link_state(std::int64_t host_now_ns);

  const ParserCounters& parser_counters() const { return parser_.counters(); }
  const LinkCounters& counters() const { return counters_; }
  /// [ns] pad clock minus FC clock in use (0 in FcBoot mode, until the first message otherwise).
  std::int64_t clock_offset_ns() const { return offset_ns_.value_or(0); }

 private:
  void on_frame(const Frame& frame, std::int64_t host_now_ns,
                const std::function<void(const ImuReading&)>& on_imu);
  std::int64_t to_pad_ns(std::int64_t fc_ns, std::int64_t host_now_ns);
  void emit_imu(std::int64_t fc_ns, const Eigen::Vector3d& gyro_B, const Eigen::Vector3d& accel_B,
                std::int64_t host_now_ns, const std::function<void(const ImuReading&)>& on_imu);

  Params params_;
  Eigen::Matrix3d R_NW_;
  Parser parser_;
  Encoder encoder_;
  LinkCounters counters_;
  LocalPositionHistory local_positions_;
  std::optional<std::int64_t> offset_ns_;
  std::int64_t last_fc_ns_ = 0;
  bool highres_seen_ = false;
  std::optional<Attitude> attitude_;
  std::int64_t attitude_pad_ns_ = 0;
  std::optional<std::int64_t> last_heartbeat_in_ns_;
  bool link_up_ = false;
  std::optional<std::int64_t> last_heartbeat_out_ns_;
  std::optional<std::int64_t> last_landing_target_ns_;
  std::optional<std::int64_t> last_vision_ns_;
};

}  // namespace mmeloc::flight_link
