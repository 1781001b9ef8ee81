#pragma once
// Shared set-up of the radar simulator tests: the shipped chirp profile, calibration, chain and
// driver configuration, and scenario worlds.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "mmeloc/geometry/calibration.hpp"
#include "mmeloc/radar_driver/chirp_config.hpp"
#include "mmeloc/radar_driver/fmcw_processor.hpp"
#include "mmeloc/radar_driver/driver_config.hpp"
#include "mmeloc/radar_driver/sim_radar.hpp"
#include "mmeloc/radar_driver/sim_source.hpp"
#include "mmeloc/scenario/scenario_config.hpp"
#include "mmeloc/scenario/world.hpp"

namespace mmeloc::radar_driver::test {

inline std::string source_path(const std::string& relative) {
  return std::string(MMELOC_SOURCE_DIR) + "/" + relative;
}

inline const ChirpConfig& shipped_chirp() {
  static const ChirpConfig c = load_chirp_config(source_path("config/radar/iwr1843_200hz.cfg"));
  return c;
}

inline const geometry::Calibration& shipped_calibration() {
  static const geometry::Calibration c =
      geometry::load_calibration(source_path("config/calibration/pad_default.yaml"));
  return c;
}

inline const RadarDriverConfig& shipped_driver_config() {
  static const RadarDriverConfig c =
      load_radar_driver_config(source_path("config/radar-driver/radar_driver.yaml"));
  return c;
}

/// The shipped chain, planned with FFTW_ESTIMATE (fast start-up; same results in kind).
inline ProcessingParams chain_params() {
  ProcessingParams p = load_processing_params(source_path("config/radar/processing_default.yaml"));
  p.fft_planning = FftPlanning::kEstimate;
  return p;
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A shipped scenario with each `from` replaced once (the test fails if one is absent).
inline scenario::ScenarioConfig edited_scenario(
    const std::string& name, const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string text = read_text(source_path("config/scenarios/" + name + ".yaml"));
  for (const auto& [from, to] : edits) {
    const auto pos = text.find(from);
    EXPECT_NE(pos, std::string::npos) << "edit target not found: " << from;
    if (pos != std::string::npos) text.replace(pos, from.size(), to);
  }
  return scenario::load_scenario_text(text, name + " (edited)");
}

inline scenario::ScenarioConfig shipped_scenario(const std::string& name) {
  return scenario::load_scenario(source_path("config/scenarios/" + name + ".yaml"));
}

/// The shipped simulator parameters with every part of the world switched off: only point
/// targets given to the simulator (and the noise if asked for).
inline SimParams targets_only(bool noise) {
  SimParams p = shipped_driver_config().sim.params;
  p.enable = {};
  p.enable.drone = p.enable.propellers = p.enable.multipath = p.enable.clutter = false;
  p.enable.distractors = p.enable.other_drones = false;
  p.enable.noise = noise;
  return p;
}

inline double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 /
         std::numbers::pi;
}

inline Eigen::Vector3d xyz(const RadarPoint& p) { return {p.x, p.y, p.z}; }

}  // namespace mmeloc::radar_driver::test
