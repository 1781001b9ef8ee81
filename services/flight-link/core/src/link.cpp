#include "mmeloc/flight_link/link.hpp"

#include <cmath>

namespace mmeloc::flight_link {

namespace {
constexpr double kG = 9.80665;  // [m/s^2] standard gravity: SCALED_IMU reports acceleration in mG
// A rate limit passes a fix this early (share of the period), so that a source at exactly the
// limit rate with jitter is not halved.
constexpr double kRateSlack = 0.9;

std::int64_t period_ns(double hz) { return static_cast<std::int64_t>(std::llround(1e9 / hz)); }
}  // namespace

FlightLink::FlightLink(const Params& params)
    : params_(params),
      R_NW_(rotation_N_W(params.heading_W_x_deg)),
      parser_(find_message),
      encoder_(params.own_system_id, params.own_component_id),
      local_positions_(static_cast<std::int64_t>(
          std::llround(params.local_position_max_extrapolation_s * 1e9))) {}

void FlightLink::receive(std::span<const std::uint8_t> bytes, std::int64_t host_now_ns,
                         bool datagram_end, const std::function<void(const ImuReading&)>& on_imu) {
  const auto cb = [&](const Frame& f) { on_frame(f, host_now_ns, on_imu); };
  parser_.feed(bytes, cb);
  if (datagram_end) parser_.flush(cb);
}

std::int64_t FlightLink::to_pad_ns(std::int64_t fc_ns, std::int64_t host_now_ns) {
  if (params_.clock == ClockMode::FcBoot) return fc_ns;
  // A clock that steps back by more than a second: the FC rebooted, start the offset anew.
  if (offset_ns_ && fc_ns + 1'000'000'000 < last_fc_ns_) offset_ns_.reset();
  last_fc_ns_ = fc_ns;
  const std::int64_t candidate = host_now_ns - fc_ns;  // >= true offset (transport delay >= 0)
  if (!offset_ns_ || candidate < *offset_ns_) offset_ns_ = candidate;
  return fc_ns + *offset_ns_;
}

void FlightLink::emit_imu(std::int64_t fc_ns, const Eigen::Vector3d& gyro_B,
                          const Eigen::Vector3d& accel_B, std::int64_t host_now_ns,
                          const std::function<void(const ImuReading&)>& on_imu) {
  const Eigen::Matrix3d R_DB = rotation_B_D().transpose();
  ImuReading r;
  r.stamp_ns = to_pad_ns(fc_ns, host_now_ns);
  r.gyro_D = R_DB * gyro_B;
  r.accel_D = R_DB * accel_B;
  const auto max_age = static_cast<std::int64_t>(std::llround(params_.attitude_max_age_s * 1e9));
  if (attitude_ && std::llabs(r.stamp_ns - attitude_pad_ns_) <= max_age) {
    r.orientation_valid = true;
    r.q_WD =
        q_WD_from_q_NB(q_NB_from_euler(attitude_->roll, attitude_->pitch, attitude_->yaw), R_NW_);
  }
  ++counters_.imu_out;
  on_imu(r);
}

void FlightLink::on_frame(const Frame& f, std::int64_t host_now_ns,
                          const std::function<void(const ImuReading&)>& on_imu) {
  if (f.sysid != params_.fc_system_id || f.compid != params_.fc_component_id) {
    ++counters_.other_system;
    return;
  }
  switch (f.msgid) {
    case Heartbeat::kInfo.id:
      ++counters_.heartbeats_in;
      last_heartbeat_in_ns_ = host_now_ns;
      link_up_ = true;
      break;
    case HighresImu::kInfo.id: {
      HighresImu m;
      decode(f, m);
      ++counters_.highres_imu_in;
      if (params_.imu_source == ImuSource::Scaled) {
        ++counters_.imu_ignored;
        break;
      }
      highres_seen_ = true;
      if ((m.fields_updated & kHighresImuAccelGyro) != kHighresImuAccelGyro) {
        ++counters_.imu_partial;
        break;
      }
      emit_imu(static_cast<std::int64_t>(m.time_usec) * 1000, {m.xgyro, m.ygyro, m.zgyro},
               {m.xacc, m.yacc, m.zacc}, host_now_ns, on_imu);
      break;
    }
    case ScaledImu::kInfo.id: {
      ScaledImu m;
      decode(f, m);
      ++counters_.scaled_imu_in;
      if (params_.imu_source == ImuSource::Highres ||
          (params_.imu_source == ImuSource::Auto && highres_seen_)) {
        ++counters_.imu_ignored;
        break;
      }
      emit_imu(static_cast<std::int64_t>(m.time_boot_ms) * 1'000'000,
               Eigen::Vector3d(m.xgyro, m.ygyro, m.zgyro) * 1e-3,      // mrad/s -> rad/s
               Eigen::Vector3d(m.xacc, m.yacc, m.zacc) * (kG * 1e-3),  // mG -> m/s^2
               host_now_ns, on_imu);
      break;
    }
    case Attitude::kInfo.id: {
      Attitude m;
      decode(f, m);
      ++counters_.attitude_in;
      attitude_ = m;
      attitude_pad_ns_ =
          to_pad_ns(static_cast<std::int64_t>(m.time_boot_ms) * 1'000'000, host_now_ns);
      break;
    }
    case LocalPositionNed::kInfo.id: {
      LocalPositionNed m;
      decode(f, m);
      ++counters_.local_position_in;
      LocalPositionSample s;
      s.stamp_ns = to_pad_ns(static_cast<std::int64_t>(m.time_boot_ms) * 1'000'000, host_now_ns);
      s.p_N = {m.x, m.y, m.z};
      s.v_N = {m.vx, m.vy, m.vz};
      local_positions_.add(s);
      break;
    }
    default:
      break;  // known to the parser (we send them) but not expected from the FC
  }
}

int FlightLink::on_fix(const LocationFix& fix, std::int64_t host_now_ns,
                       std::vector<std::uint8_t>& out) {
  if (!fix.usable || !fix.p_W.allFinite()) {
    ++counters_.fixes_unusable;
    return 0;
  }
  const std::int64_t lt_period = period_ns(params_.landing_target_max_rate_hz);
  if (last_landing_target_ns_ && static_cast<double>(host_now_ns - *last_landing_target_ns_) <
                                     kRateSlack * static_cast<double>(lt_period)) {
    ++counters_.fixes_rate_limited;
    return 0;
  }
  const std::optional<Eigen::Vector3d> p_vehicle_N = local_positions_.position_at(fix.stamp_ns);
  if (!p_vehicle_N) {
    ++counters_.fixes_no_local_position;
    return 0;
  }
  const Eigen::Vector3d p_pad_N = pad_in_N(*p_vehicle_N, fix.p_W, R_NW_);
  // Timestamps go out on the FC's clock (PX4 maps them through its TIMESYNC offset when that has
  // converged and uses the arrival time otherwise).
  const std::int64_t fc_ns = fix.stamp_ns - clock_offset_ns();
  const auto time_usec = static_cast<std::uint64_t>(std::max<std::int64_t>(0, fc_ns / 1000));

  LandingTarget lt;
  lt.time_usec = time_usec;
  lt.target_num = params_.target_num;
  lt.frame = kMavFrameLocalNed;
  lt.distance = static_cast<float>(fix.p_W.norm());
  lt.x = static_cast<float>(p_pad_N.x());
  lt.y = static_cast<float>(p_pad_N.y());
  lt.z = static_cast<float>(p_pad_N.z());
  lt.q = {1.0f, 0.0f, 0.0f, 0.0f};
  lt.type = kLandingTargetTypeVisionOther;
  lt.position_valid = 1;
  encode(encoder_, lt, out);
  last_landing_target_ns_ = host_now_ns;
  ++counters_.landing_targets_out;
  int sent = 1;

  if (params_.send_vision_position &&
      (!last_vision_ns_ ||
       static_cast<double>(host_now_ns - *last_vision_ns_) >=
           kRateSlack * static_cast<double>(period_ns(params_.vision_position_max_rate_hz)))) {
    // The vehicle in a pad-centred NED frame (origin at the pad, axes of N): an external-vision
    // frame whose offset to the local frame the FC's estimator handles. Attitude is the FC's own
    // (mmE-Loc measures no orientation): EV yaw fusion must be off.
    const Eigen::Vector3d p_vision_N = R_NW_ * fix.p_W;
    const Eigen::Matrix3d cov_N = R_NW_ * fix.covariance_W * R_NW_.transpose();
    VisionPositionEstimate v;
    v.usec = time_usec;
    v.x = static_cast<float>(p_vision_N.x());
    v.y = static_cast<float>(p_vision_N.y());
    v.z = static_cast<float>(p_vision_N.z());
    if (attitude_) {
      v.roll = attitude_->roll;
      v.pitch = attitude_->pitch;
      v.yaw = attitude_->yaw;
    }
    // Upper-right triangle of the 6x6 (x, y, z, roll, pitch, yaw) covariance, row-major:
    // row 0 at 0..5, row 1 at 6..10, row 2 at 11..14, row 3 at 15..17, row 4 at 18..19, row 5
    // at 20.
    v.covariance.fill(0.0f);
    v.covariance[0] = static_cast<float>(cov_N(0, 0));
    v.covariance[1] = static_cast<float>(cov_N(0, 1));
    v.covariance[2] = static_cast<float>(cov_N(0, 2));
    v.covariance[6] = static_cast<float>(cov_N(1, 1));
    v.covariance[7] = static_cast<float>(cov_N(1, 2));
    v.covariance[11] = static_cast<float>(cov_N(2, 2));
    v.covariance[15] = v.covariance[18] = v.covariance[20] = 1e3f;  // [rad^2] orientation unknown
    encode(encoder_, v, out);
    last_vision_ns_ = host_now_ns;
    ++counters_.vision_positions_out;
    ++sent;
  }
  return sent;
}

bool FlightLink::heartbeat_due(std::int64_t host_now_ns, std::vector<std::uint8_t>& out) {
  if (last_heartbeat_out_ns_ &&
      host_now_ns - *last_heartbeat_out_ns_ < period_ns(params_.heartbeat_rate_hz)) {
    return false;
  }
  Heartbeat hb;
  hb.type = kMavTypeOnboardController;
  hb.autopilot = kMavAutopilotInvalid;
  hb.system_status = kMavStateActive;
  encode(encoder_, hb, out);
  last_heartbeat_out_ns_ = host_now_ns;
  ++counters_.heartbeats_out;
  return true;
}

LinkState FlightLink::link_state(std::int64_t host_now_ns) {
  if (!last_heartbeat_in_ns_) return LinkState::Waiting;
  const auto timeout = static_cast<std::int64_t>(std::llround(params_.link_timeout_s * 1e9));
  if (host_now_ns - *last_heartbeat_in_ns_ > timeout) {
    if (link_up_) {
      link_up_ = false;
      ++counters_.link_losses;
    }
    return LinkState::Lost;
  }
  return LinkState::Up;
}

}  // namespace mmeloc::flight_link
