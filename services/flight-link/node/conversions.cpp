#include "conversions.hpp"

namespace mmeloc::flight_link {

LocationFix from_msg(const msg::DroneLocation& in) {
  LocationFix f;
  f.stamp_ns = in.header().stamp_ns();
  f.p_W = {in.p_W()[0], in.p_W()[1], in.p_W()[2]};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) f.covariance_W(r, c) = in.covariance_W()[3 * r + c];
  }
  switch (in.status()) {
    case msg::LOCATION_TRACKING:
    case msg::LOCATION_DEGRADED_NO_RADAR:
    case msg::LOCATION_DEGRADED_NO_EVENTS:
    case msg::LOCATION_DEGRADED:
      f.usable = f.p_W.allFinite() && f.covariance_W.allFinite();
      break;
    default:
      f.usable = false;
  }
  return f;
}

msg::ImuSample to_msg(const ImuReading& r, const std::string& pad_id, std::uint64_t seq,
                      std::int64_t t_received_ns) {
  msg::ImuSample m;
  m.header().pad_id(pad_id);
  m.header().frame_id("D");
  m.header().stamp_ns(r.stamp_ns);
  m.header().seq(seq);
  m.header().t_source_complete_ns(t_received_ns);
  for (int i = 0; i < 3; ++i) {
    m.angular_velocity()[i] = r.gyro_D[i];
    m.linear_acceleration()[i] = r.accel_D[i];
  }
  m.orientation_valid(r.orientation_valid);
  m.orientation()[0] = r.q_WD.w();
  m.orientation()[1] = r.q_WD.x();
  m.orientation()[2] = r.q_WD.y();
  m.orientation()[3] = r.q_WD.z();
  return m;
}

}  // namespace mmeloc::flight_link
