#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "mmeloc/config/reader.hpp"
#include "mmeloc/flight_link/link_budget.hpp"
#include "mmeloc/flight_link/params.hpp"

namespace fl = mmeloc::flight_link;

namespace {

std::string config_text(const std::string& transport, int baud, double rate_hz) {
  return "version: 1\n"
         "link:\n"
         "  transport: " +
         transport +
         "\n"
         "  udp: {bind_address: 127.0.0.1, bind_port: 14540, remote_address: '', remote_port: 0}\n"
         "  serial: {device: /dev/ttyUSB0, baud: " +
         std::to_string(baud) +
         "}\n"
         "mavlink: {own_system_id: 1, own_component_id: 191, fc_system_id: 1, fc_component_id: 1,\n"
         "          heartbeat_rate_hz: 1.0, link_timeout_s: 3.0}\n"
         "output: {landing_target_max_rate_hz: " +
         std::to_string(rate_hz) +
         ", target_num: 0,\n"
         "         send_vision_position: false, vision_position_max_rate_hz: 30.0,\n"
         "         local_position_max_extrapolation_s: 0.2, max_serial_utilisation: 0.95}\n"
         "frames: {heading_W_x_deg: 90.0}\n"
         "input: {imu_source: auto, attitude_max_age_s: 0.1, clock: host_monotonic}\n";
}

fl::Params load_text(const std::string& text) {
  const auto file =
      std::filesystem::temp_directory_path() /
      ("flight_link_params_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
       "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".yaml");
  std::ofstream(file) << text;
  struct Remove {
    std::filesystem::path p;
    ~Remove() { std::filesystem::remove(p); }
  } remove{file};
  return fl::load_params(file.string());
}

}  // namespace

TEST(FlightLinkParams, ShippedConfigsLoad) {
  for (const char* f :
       {"config/flight-link/flight_link.yaml", "config/flight-link/flight_link_sim.yaml",
        "config/flight-link/flight_link_serial.yaml"}) {
    EXPECT_NO_THROW(fl::load_params(f)) << f;
  }
}

TEST(FlightLinkParams, LinkBudgetOfLandingTargetOnSerial) {
  // 60-byte payload + 12 bytes of framing; 8N1 = 10 bits per byte.
  EXPECT_EQ(fl::kLandingTargetFrameBytes, 72u);
  EXPECT_DOUBLE_EQ(fl::required_baud(150.0 * 72.0), 108000.0);
  EXPECT_DOUBLE_EQ(fl::serial_bytes_per_second(115200), 11520.0);
  // GIVEN 150 Hz of LANDING_TARGET THEN 115200 baud is accepted and 57600 is refused at its key.
  EXPECT_NO_THROW(load_text(config_text("serial", 115200, 150.0)));
  try {
    load_text(config_text("serial", 57600, 150.0));
    FAIL() << "57600 baud accepted for 150 Hz";
  } catch (const mmeloc::config::ConfigError& e) {
    EXPECT_EQ(e.key_path(), "link.serial.baud");
  }
  // UDP has no such limit.
  EXPECT_NO_THROW(load_text(config_text("udp", 57600, 150.0)));
}

TEST(FlightLinkParams, BadValuesNameTheirKey) {
  std::string text = config_text("udp", 115200, 150.0);
  text.replace(text.find("heading_W_x_deg: 90.0"), 21, "heading_W_x_deg: 900");
  try {
    load_text(text);
    FAIL();
  } catch (const mmeloc::config::ConfigError& e) {
    EXPECT_EQ(e.key_path(), "frames.heading_W_x_deg");
  }
  std::string baud = config_text("serial", 100000, 1.0);
  EXPECT_THROW(load_text(baud), mmeloc::config::ConfigError);
}
