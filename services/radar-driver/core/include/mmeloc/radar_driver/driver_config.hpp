#pragma once
// The radar driver's configuration file (config/radar-driver/radar_driver.yaml, `version: 1`):
// which source feeds the driver (the sensor's UART point cloud, a DCA1000 raw capture through the
// host chain, or the raw-signal simulator through the same chain), where its devices and files
// are, whether the .cfg is sent to the sensor at start-up, and the simulator's parameters (their
// own struct and parser: sim_params.hpp). Strict: every key is required, unknown keys are errors.
// Relative paths are taken as given (relative to the working directory; the shipped file names
// paths from the repository root).

#include <cstdint>
#include <string>

#include "mmeloc/radar_driver/sim_params.hpp"

namespace mmeloc::config {
class Reader;
}

namespace mmeloc::radar_driver {

enum class RadarSourceKind { kUart, kDca1000, kSim };
/// "uart", "dca1000", "sim" (the YAML names).
const char* to_string(RadarSourceKind kind);

/// The IWR1843 board's two USB serial ports. At start-up the driver sends the configuration's
/// `chirp_cfg` (the one .cfg that also describes the frames it will parse) to the CLI port, one
/// command at a time, each answered "Done" before the next (send_cfg in cfg_sender.hpp).
struct RadarUartSourceParams {
  std::string cli_device = "/dev/ttyACM0";   ///< configuration (CLI) port
  int cli_baud = 115200;                     ///< [baud] the demo's CLI runs at 115200
  std::string data_device = "/dev/ttyACM1";  ///< data port (TLV stream)
  int data_baud = 921600;                    ///< [baud]
  bool send_cfg = true;                      ///< send the .cfg at start-up (else: already running)
  double cli_reply_timeout_s = 1.0;          ///< [s] per command, for its whole reply
};

/// A DCA1000 `.bin` capture replayed through the host chain at the configuration's frame rate.
struct RadarDca1000SourceParams {
  std::string file;   ///< the capture (its layout from chirp_cfg)
  bool loop = false;  ///< start over at the end instead of stopping
};

/// The raw-signal simulator (RadarSimulator) drawing from a scenario world.
struct RadarSimSourceParams {
  std::string scenario = "config/scenarios/indoor_default.yaml";
  std::uint64_t seed = 1;     ///< world and simulator seed
  double start_time_s = 0.0;  ///< [s] scenario time of the first frame
  bool realtime = true;       ///< pace frames at the frame period (false: as fast as possible)
  SimParams params;
};

struct RadarDriverConfig {
  RadarSourceKind source = RadarSourceKind::kSim;
  std::string chirp_cfg = "config/radar/iwr1843_200hz.cfg";         ///< TI CLI .cfg
  std::string processing = "config/radar/processing_default.yaml";  ///< host chain
  std::string calibration = "config/calibration/pad_default.yaml";  ///< antenna layout
  RadarUartSourceParams uart;
  RadarDca1000SourceParams dca1000;
  RadarSimSourceParams sim;
};

/// Reads the configuration from its root mapping (after `version`).
RadarDriverConfig parse_radar_driver_config(const config::Reader& r);
/// Loads and checks a radar driver configuration file; throws config::ConfigError naming the
/// file, line and key of the first problem.
RadarDriverConfig load_radar_driver_config(const std::string& file);

}  // namespace mmeloc::radar_driver
