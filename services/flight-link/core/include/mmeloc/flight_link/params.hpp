#pragma once
// flight-link parameters (config/flight-link/*.yaml, `version: 1`), read strictly through
// common/config: every key documented in services/flight-link/README.md, with its unit.

#include <cstdint>
#include <string>

namespace mmeloc::config {
class Reader;
}

namespace mmeloc::flight_link {

enum class Transport { Udp, Serial };
enum class ImuSource { Auto, Highres, Scaled };
/// How FC timestamps become pad-clock stamps: `FcBoot` keeps the FC's time since boot (the
/// simulated FC boots at scenario time 0, the pad clock of the simulation); `HostMonotonic` maps
/// them to host CLOCK_MONOTONIC with the smallest observed (arrival - FC time) offset.
enum class ClockMode { FcBoot, HostMonotonic };

struct UdpParams {
  std::string bind_address = "0.0.0.0";  ///< local address to receive on
  int bind_port = 14540;                 ///< local UDP port
  std::string remote_address;            ///< FC address; empty = answer the first sender
  int remote_port = 0;                   ///< FC port (with remote_address)
};

struct SerialParams {
  std::string device = "/dev/ttyUSB0";
  int baud = 921600;  ///< [baud] 8N1, no flow control
};

struct Params {
  Transport transport = Transport::Udp;
  UdpParams udp;
  SerialParams serial;

  std::uint8_t own_system_id = 1;       ///< our MAVLink system id (the vehicle's, as a companion)
  std::uint8_t own_component_id = 191;  ///< MAV_COMP_ID_ONBOARD_COMPUTER
  std::uint8_t fc_system_id = 1;        ///< the autopilot's system id; other systems are ignored
  std::uint8_t fc_component_id = 1;     ///< MAV_COMP_ID_AUTOPILOT1
  double heartbeat_rate_hz = 1.0;       ///< [Hz] our HEARTBEAT
  double link_timeout_s = 3.0;          ///< [s] no FC HEARTBEAT for this long = link lost

  double landing_target_max_rate_hz = 150.0;        ///< [Hz] LANDING_TARGET at most this often
  std::uint8_t target_num = 0;                      ///< LANDING_TARGET.target_num
  bool send_vision_position = false;                ///< also VISION_POSITION_ESTIMATE
  double vision_position_max_rate_hz = 30.0;        ///< [Hz]
  double local_position_max_extrapolation_s = 0.2;  ///< [s] vehicle position around a fix
  double max_serial_utilisation = 0.95;  ///< [-] share of the serial line our output may use

  double heading_W_x_deg = 90.0;  ///< [deg] W's x axis clockwise from north (90: W is ENU)

  ImuSource imu_source = ImuSource::Auto;  ///< Auto: HIGHRES_IMU once seen, else SCALED_IMU
  double attitude_max_age_s = 0.1;         ///< [s] ATTITUDE older than this: no orientation
  ClockMode clock = ClockMode::HostMonotonic;
};

Params parse_params(const config::Reader& r);
/// Loads and validates `file`, including the serial link budget (link_budget.hpp); throws
/// config::ConfigError naming the key.
Params load_params(const std::string& file);

}  // namespace mmeloc::flight_link
