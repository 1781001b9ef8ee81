#pragma once
// Configuration of mmeloc-world-sim (config/world-sim/world_sim.yaml).

#include "mmeloc/app/pacer.hpp"
#include "mmeloc/dds/node_config.hpp"

#include <cstdint>
#include <optional>
#include <string>

namespace mmeloc::world_sim {

struct Params {
  dds::NodeDdsConfig dds;
  std::string scenario_file;
  std::optional<std::uint64_t> seed;  ///< absent: the scenario file's own seed
  double ground_truth_rate_hz = 200.0;  ///< [Hz]
  bool publish_imu = true;
  app::PacingParams pacing;
  double duration_s = 0.0;  ///< [s] 0 = the scenario's duration
};

Params load_params(const std::string& file);

}  // namespace mmeloc::world_sim
