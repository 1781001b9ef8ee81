#include "mmeloc/flight_link/params.hpp"

#include "mmeloc/io/serial.hpp"

#include <string>

#include "mmeloc/config/reader.hpp"
#include "mmeloc/flight_link/link_budget.hpp"

namespace mmeloc::flight_link {

namespace {
std::uint8_t id_key(const config::Reader& r, std::string_view key, int min) {
  return static_cast<std::uint8_t>(r.required<int>(key, {min, 255}));
}
}  // namespace

Params parse_params(const config::Reader& r) {
  Params p;
  const auto link = r.section("link");
  p.transport =
      link.choice("transport", {"udp", "serial"}) == "udp" ? Transport::Udp : Transport::Serial;
  const auto udp = link.section("udp");
  p.udp.bind_address = udp.required<std::string>("bind_address");
  p.udp.bind_port = udp.required<int>("bind_port", {0, 65535});
  p.udp.remote_address = udp.required<std::string>("remote_address");
  p.udp.remote_port = udp.required<int>("remote_port", {0, 65535});
  if (!p.udp.remote_address.empty() && p.udp.remote_port == 0) {
    udp.fail("remote_port", "must be set (1..65535) when remote_address is given");
  }
  const auto serial = link.section("serial");
  p.serial.device = serial.required<std::string>("device");
  p.serial.baud = serial.required<int>("baud", {1200, 3000000}, "baud");
  if (!io::is_supported_baud(p.serial.baud)) {
    serial.fail("baud", "not a termios line rate (e.g. 57600, 115200, 921600)");
  }

  const auto mav = r.section("mavlink");
  p.own_system_id = id_key(mav, "own_system_id", 1);
  p.own_component_id = id_key(mav, "own_component_id", 1);
  p.fc_system_id = id_key(mav, "fc_system_id", 1);
  p.fc_component_id = id_key(mav, "fc_component_id", 1);
  p.heartbeat_rate_hz = mav.required<double>("heartbeat_rate_hz", {0.2, 50.0}, "Hz");
  p.link_timeout_s = mav.required<double>("link_timeout_s", {0.1, 60.0}, "s");

  const auto out = r.section("output");
  p.landing_target_max_rate_hz =
      out.required<double>("landing_target_max_rate_hz", {0.1, 1000.0}, "Hz");
  p.target_num = static_cast<std::uint8_t>(out.required<int>("target_num", {0, 255}));
  p.send_vision_position = out.required<bool>("send_vision_position");
  p.vision_position_max_rate_hz =
      out.required<double>("vision_position_max_rate_hz", {0.1, 1000.0}, "Hz");
  p.local_position_max_extrapolation_s =
      out.required<double>("local_position_max_extrapolation_s", {0.0, 2.0}, "s");
  p.max_serial_utilisation = out.required<double>("max_serial_utilisation", {0.05, 1.0});

  const auto frames = r.section("frames");
  p.heading_W_x_deg = frames.required<double>("heading_W_x_deg", {-360.0, 360.0}, "deg");

  const auto in = r.section("input");
  const std::string src = in.choice("imu_source", {"auto", "highres", "scaled"});
  p.imu_source = src == "auto"      ? ImuSource::Auto
                 : src == "highres" ? ImuSource::Highres
                                    : ImuSource::Scaled;
  p.attitude_max_age_s = in.required<double>("attitude_max_age_s", {0.0, 5.0}, "s");
  p.clock = in.choice("clock", {"fc_boot", "host_monotonic"}) == "fc_boot"
                ? ClockMode::FcBoot
                : ClockMode::HostMonotonic;

  // The serial line must carry our output (the receive direction is the FC's to budget).
  if (p.transport == Transport::Serial) {
    const double need = output_bytes_per_second(
        p.landing_target_max_rate_hz, p.send_vision_position ? p.vision_position_max_rate_hz : 0.0,
        p.heartbeat_rate_hz);
    const double have = serial_bytes_per_second(p.serial.baud) * p.max_serial_utilisation;
    if (need > have) {
      serial.fail("baud", std::to_string(p.serial.baud) + " baud carries " +
                              std::to_string(static_cast<int>(have)) +
                              " B/s at max_serial_utilisation, the output needs " +
                              std::to_string(static_cast<int>(need)) + " B/s (at least " +
                              std::to_string(static_cast<int>(required_baud(need) /
                                                              p.max_serial_utilisation)) +
                              " baud): raise the baud or lower output rates");
    }
  }
  return p;
}

Params load_params(const std::string& file) { return config::load<Params>(file, 1, parse_params); }

}  // namespace mmeloc::flight_link
