/// @file
/// The event-driver's configuration (config/event-driver/event_driver.yaml, `version: 1`): which
/// source feeds the events (the simulator by default, or a recording), how slices are cut and
/// paced, and the simulator's parameters. Read strictly: a missing, unknown, mistyped or
/// out-of-range key is a config::ConfigError naming it.
#pragma once

#include <cstdint>
#include <string>

#include "mmeloc/event_driver/sim_params.hpp"

namespace mmeloc::config {
class Reader;
}

namespace mmeloc::event_driver {

/// Version of event_driver.yaml this code reads.
inline constexpr int kEventDriverParamsVersion = 1;

enum class SourceKind : std::uint8_t {
  kSim,   ///< the simulated camera
  kRaw,   ///< a RAW recording (EVT 3.0 / EVT 2.0)
  kText,  ///< a text recording (`t x y p` per line)
};

enum class Pacing : std::uint8_t {
  kRealtime,  ///< one slice per slice length of wall-clock time
  kFast,      ///< as fast as possible
  kRate,      ///< rate_factor times real time
};

struct ReplayParams {
  Pacing pacing = Pacing::kRealtime;
  double rate_factor = 1.0;  ///< [-] speed-up for Pacing::kRate (2 = twice real time)
};

/// Where the simulator's world comes from.
struct SimSourceParams {
  std::string scenario_file;     ///< scenario YAML (resolved against the config file's folder)
  std::string calibration_file;  ///< calibration YAML (same)
  std::uint64_t seed = 1;        ///< world and sensor seed
  double start_s = 0.0;          ///< [s] scenario time of the first slice
  sim::SimParams camera;         ///< the simulator's own parameters
};

struct EventDriverParams {
  SourceKind source = SourceKind::kSim;
  std::string file_path;         ///< recording for raw/text (resolved; empty for sim)
  std::int64_t slice_us = 1000;  ///< [us] events are published in slices of this length
  ReplayParams replay;
  SimSourceParams sim;
};

/// "sim", "raw", "text" / "realtime", "fast", "rate".
std::string to_string(SourceKind kind);
std::string to_string(Pacing pacing);

/// Reads everything but `version`. Relative paths are resolved against `base_dir` (the folder
/// of the YAML file; empty = leave them as written). A file source needs an existing file.
EventDriverParams parse_event_driver_params(const config::Reader& r, const std::string& base_dir);

/// Loads and checks a whole file; throws config::ConfigError.
EventDriverParams load_event_driver_params(const std::string& file);

}  // namespace mmeloc::event_driver
