#include "mmeloc/radar_driver/driver_config.hpp"

#include "mmeloc/io/serial.hpp"

#include "mmeloc/config/reader.hpp"

namespace mmeloc::radar_driver {

namespace {

using config::Reader;

// Baud rates the IWR1843's XDS110 ports and termios both offer.
constexpr config::Range<int> kBaud{1200, 3'000'000};

std::string required_path(const Reader& r, std::string_view key) {
  std::string s = r.required<std::string>(key);
  if (s.empty()) r.fail(key, "expected a non-empty path");
  return s;
}

}  // namespace

const char* to_string(RadarSourceKind kind) {
  switch (kind) {
    case RadarSourceKind::kUart:
      return "uart";
    case RadarSourceKind::kDca1000:
      return "dca1000";
    case RadarSourceKind::kSim:
      return "sim";
  }
  return "?";
}

RadarDriverConfig parse_radar_driver_config(const config::Reader& r) {
  RadarDriverConfig c;
  const std::string source = r.choice("source", {"uart", "dca1000", "sim"});
  c.source = source == "uart"      ? RadarSourceKind::kUart
             : source == "dca1000" ? RadarSourceKind::kDca1000
                                   : RadarSourceKind::kSim;
  c.chirp_cfg = required_path(r, "chirp_cfg");
  c.processing = required_path(r, "processing");
  c.calibration = required_path(r, "calibration");

  // Every source's section is read (and so checked) whichever is selected: switching the source
  // must not uncover a broken section.
  const Reader u = r.section("uart");
  c.uart.cli_device = required_path(u, "cli_device");
  c.uart.cli_baud = u.required<int>("cli_baud", kBaud, "baud");
  if (!io::is_supported_baud(c.uart.cli_baud)) u.fail("cli_baud", "not a termios line rate (e.g. 115200)");
  c.uart.data_device = required_path(u, "data_device");
  c.uart.data_baud = u.required<int>("data_baud", kBaud, "baud");
  if (!io::is_supported_baud(c.uart.data_baud)) u.fail("data_baud", "not a termios line rate (e.g. 921600)");
  c.uart.send_cfg = u.required<bool>("send_cfg");
  c.uart.cli_reply_timeout_s = u.required<double>("cli_reply_timeout_s", {0.01, 60.0}, "s");

  const Reader d = r.section("dca1000");
  c.dca1000.file = required_path(d, "file");
  c.dca1000.loop = d.required<bool>("loop");

  const Reader s = r.section("sim");
  c.sim.scenario = required_path(s, "scenario");
  c.sim.seed = s.required<std::uint64_t>("seed");
  c.sim.start_time_s = s.required<double>("start_time_s", {0.0, 1e6}, "s");
  c.sim.realtime = s.required<bool>("realtime");
  c.sim.params = parse_sim_params(s);
  return c;
}

RadarDriverConfig load_radar_driver_config(const std::string& file) {
  return config::load<RadarDriverConfig>(file, 1, parse_radar_driver_config);
}

}  // namespace mmeloc::radar_driver
