#pragma once
// Helpers shared by the scenario tests: shipped files, edited copies of the indoor default, and
// finite differences.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "mmeloc/scenario/scenario_config.hpp"
#include "mmeloc/scenario/trajectory.hpp"

namespace mmeloc::scenario::test {

inline std::string scenario_path(const std::string& name) {
  return std::string(MMELOC_SOURCE_DIR) + "/config/scenarios/" + name + ".yaml";
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The indoor default's text with each `from` replaced (once; the test fails if absent).
inline std::string edited_default(const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string text = read_text(scenario_path("indoor_default"));
  for (const auto& [from, to] : edits) {
    const auto pos = text.find(from);
    EXPECT_NE(pos, std::string::npos) << "edit target not found: " << from;
    if (pos != std::string::npos) text.replace(pos, from.size(), to);
  }
  return text;
}

inline ScenarioConfig load_edited(const std::vector<std::pair<std::string, std::string>>& edits) {
  return load_scenario_text(edited_default(edits), "edited.yaml");
}

/// Rotation vector of R (log map), for finite differences of orientation.
inline Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

}  // namespace mmeloc::scenario::test
