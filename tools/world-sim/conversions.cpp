#include "conversions.hpp"

#include <cmath>
#include <numbers>

namespace mmeloc::world_sim {

namespace {
template <class Array>
void put(Array& dst, const Eigen::Vector3d& v) {
  dst[0] = v.x();
  dst[1] = v.y();
  dst[2] = v.z();
}
template <class Array>
void put(Array& dst, const Eigen::Quaterniond& q) {
  dst[0] = q.w();
  dst[1] = q.x();
  dst[2] = q.y();
  dst[3] = q.z();
}
}  // namespace

msg::GroundTruth to_msg(const scenario::GroundTruth& gt, const scenario::DroneState& drone,
                        const std::string& pad_id, std::uint64_t seq) {
  msg::GroundTruth m;
  m.header().pad_id(pad_id);
  m.header().frame_id("W");
  m.header().stamp_ns(gt.stamp_ns);
  m.header().seq(seq);
  m.object_id(static_cast<std::uint32_t>(drone.id));
  put(m.p_W(), gt.p_W);
  put(m.v_W(), gt.v_W);
  put(m.q_WD(), gt.q_WD);
  put(m.angular_velocity_D(), gt.omega_D);
  for (const auto& rotor : drone.rotors) {
    if (m.rotor_phase().size() >= 8) break;  // MAX_ROTORS in GroundTruth.idl
    m.rotor_phase().push_back(std::fmod(std::fmod(rotor.phase_rad, 2 * std::numbers::pi) +
                                            2 * std::numbers::pi,
                                        2 * std::numbers::pi));
  }
  return m;
}

msg::ImuSample to_msg(const scenario::ImuSample& imu, const Eigen::Quaterniond& q_WD,
                      const std::string& pad_id, std::uint64_t seq) {
  msg::ImuSample m;
  m.header().pad_id(pad_id);
  m.header().frame_id("D");
  m.header().stamp_ns(imu.stamp_ns);
  m.header().seq(seq);
  put(m.angular_velocity(), imu.gyro_D);
  put(m.linear_acceleration(), imu.accel_D);
  m.orientation_valid(true);
  put(m.orientation(), q_WD);
  return m;
}

}  // namespace mmeloc::world_sim
