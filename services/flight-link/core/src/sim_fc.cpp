#include "mmeloc/flight_link/sim_fc.hpp"

#include <algorithm>
#include <cmath>

#include "mmeloc/flight_link/frames.hpp"

namespace mmeloc::flight_link {

namespace {
std::int64_t period_ns(double hz) { return static_cast<std::int64_t>(std::llround(1e9 / hz)); }
}  // namespace

SimFc::SimFc(const scenario::World& world, const SimFcParams& params)
    : world_(world),
      params_(params),
      R_NW_(rotation_N_W(params.heading_W_x_deg)),
      pad_N_(-(R_NW_ * params.origin_W)),
      imu_(world),
      next_imu_(imu_.next()),
      attitude_period_ns_(period_ns(params.attitude_rate_hz)),
      local_period_ns_(period_ns(params.local_position_rate_hz)),
      heartbeat_period_ns_(period_ns(params.heartbeat_rate_hz)),
      encoder_(params.system_id, params.component_id),
      parser_(find_message) {}

std::int64_t SimFc::next_stamp_ns() const {
  return std::min({next_imu_.stamp_ns, next_attitude_ns_, next_local_ns_, next_heartbeat_ns_});
}

void SimFc::emit_next(std::vector<std::uint8_t>& out) {
  const std::int64_t t = next_stamp_ns();
  const Eigen::Matrix3d R_BD = rotation_B_D();
  if (t == next_heartbeat_ns_) {
    Heartbeat hb;
    hb.type = kMavTypeHexarotor;
    hb.autopilot = kMavAutopilotPx4;
    hb.base_mode = 0x81;  // MAV_MODE_FLAG_SAFETY_ARMED | MAV_MODE_FLAG_CUSTOM_MODE_ENABLED
    hb.system_status = kMavStateActive;
    encode(encoder_, hb, out);
    next_heartbeat_ns_ += heartbeat_period_ns_;
  } else if (t == next_attitude_ns_) {
    const scenario::DroneState d = world_.drone_at_ns(t);
    const Eigen::Quaterniond q_NB(R_NW_ * d.q_WD.toRotationMatrix() * R_BD.transpose());
    const Eigen::Vector3d e = euler_from_q_NB(q_NB);
    const Eigen::Vector3d w_B = R_BD * d.omega_D;
    Attitude m;
    m.time_boot_ms = static_cast<std::uint32_t>(t / 1'000'000);
    m.roll = static_cast<float>(e.x());
    m.pitch = static_cast<float>(e.y());
    m.yaw = static_cast<float>(e.z());
    m.rollspeed = static_cast<float>(w_B.x());
    m.pitchspeed = static_cast<float>(w_B.y());
    m.yawspeed = static_cast<float>(w_B.z());
    encode(encoder_, m, out);
    next_attitude_ns_ += attitude_period_ns_;
  } else if (t == next_local_ns_) {
    // Stamped in whole ms (the message's resolution): the state at that instant.
    const std::int64_t t_ms = t / 1'000'000;
    const scenario::DroneState d = world_.drone_at_ns(t_ms * 1'000'000);
    const Eigen::Vector3d p_N = R_NW_ * (d.p_W - params_.origin_W);
    const Eigen::Vector3d v_N = R_NW_ * d.v_W;
    LocalPositionNed m;
    m.time_boot_ms = static_cast<std::uint32_t>(t_ms);
    m.x = static_cast<float>(p_N.x());
    m.y = static_cast<float>(p_N.y());
    m.z = static_cast<float>(p_N.z());
    m.vx = static_cast<float>(v_N.x());
    m.vy = static_cast<float>(v_N.y());
    m.vz = static_cast<float>(v_N.z());
    encode(encoder_, m, out);
    next_local_ns_ += local_period_ns_;
  } else {  // the IMU sample (on ties the attitude and position go first)
    const Eigen::Vector3d a_B = R_BD * next_imu_.accel_D;
    const Eigen::Vector3d w_B = R_BD * next_imu_.gyro_D;
    HighresImu m;
    m.time_usec = static_cast<std::uint64_t>(next_imu_.stamp_ns / 1000);
    m.xacc = static_cast<float>(a_B.x());
    m.yacc = static_cast<float>(a_B.y());
    m.zacc = static_cast<float>(a_B.z());
    m.xgyro = static_cast<float>(w_B.x());
    m.ygyro = static_cast<float>(w_B.y());
    m.zgyro = static_cast<float>(w_B.z());
    m.temperature = 25.0f;
    m.fields_updated = kHighresImuAccelGyro | 0x1000;  // accel, gyro, temperature
    encode(encoder_, m, out);
    next_imu_ = imu_.next();
  }
}

void SimFc::receive(std::span<const std::uint8_t> bytes) {
  const auto on_frame = [&](const Frame& f) {
    ++report_.frames_in;
    switch (f.msgid) {
      case Heartbeat::kInfo.id:
        ++report_.heartbeats_in;
        break;
      case LandingTarget::kInfo.id: {
        LandingTarget lt;
        decode(f, lt);
        ++report_.landing_targets_in;
        if (lt.position_valid != 1 || lt.frame != kMavFrameLocalNed) {
          ++report_.landing_targets_bad_form;
          break;
        }
        const double err = (Eigen::Vector3d(lt.x, lt.y, lt.z) - pad_N_).norm();
        report_.max_pad_error_m = std::max(report_.max_pad_error_m, err);
        report_.sum_pad_error_m += err;
        break;
      }
      case VisionPositionEstimate::kInfo.id:
        ++report_.vision_positions_in;
        break;
      default:
        break;
    }
  };
  parser_.feed(bytes, on_frame);
  parser_.flush(on_frame);
  report_.skipped_in = parser_.counters().skipped_total();
}

}  // namespace mmeloc::flight_link
