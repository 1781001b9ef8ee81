// GIVEN the event-driver's YAML WHEN read strictly THEN the shipped file loads with its paths
// resolved, and every defect (missing, unknown, mistyped, out-of-range key, a file source without
// a file) is a ConfigError naming the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "mmeloc/config/reader.hpp"
#include "mmeloc/event_driver/event_driver_params.hpp"
#include "sim_test_util.hpp"

namespace mmeloc::event_driver {
namespace {

std::string shipped_text() {
  std::ifstream in(sim::test::source_path("config/event-driver/event_driver.yaml"));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Parses `text` as if it were the shipped file (same folder, so relative paths resolve).
EventDriverParams parse_text(const std::string& text) {
  config::Document doc = config::Document::load_string(text, "event_driver.yaml");
  const config::Reader r = doc.root();
  EXPECT_EQ(r.required<int>("version"), kEventDriverParamsVersion);
  EventDriverParams p = parse_event_driver_params(r, sim::test::source_path("config/event-driver"));
  doc.finish();
  return p;
}

// The shipped text with each (from, to) replaced once.
std::string edited(const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string text = shipped_text();
  for (const auto& [from, to] : edits) {
    const auto pos = text.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    if (pos != std::string::npos) text.replace(pos, from.size(), to);
  }
  return text;
}
std::string edited(const std::string& from, const std::string& to) { return edited({{from, to}}); }

void expect_error_on(const std::string& text, const std::string& key) {
  try {
    parse_text(text);
    ADD_FAILURE() << "no error, expected one on " << key;
  } catch (const config::ConfigError& e) {
    EXPECT_NE(e.key_path().find(key), std::string::npos) << e.what();
  }
}

TEST(EventDriverParams, GivenShippedFileWhenLoadedThenSimSourceWithResolvedExistingPaths) {
  const EventDriverParams p =
      load_event_driver_params(sim::test::source_path("config/event-driver/event_driver.yaml"));
  EXPECT_EQ(p.source, SourceKind::kSim);
  EXPECT_EQ(p.slice_us, 1000);
  EXPECT_EQ(p.replay.pacing, Pacing::kRealtime);
  EXPECT_TRUE(std::filesystem::is_regular_file(p.sim.scenario_file)) << p.sim.scenario_file;
  EXPECT_TRUE(std::filesystem::is_regular_file(p.sim.calibration_file));
  EXPECT_EQ(std::filesystem::path(p.sim.scenario_file).filename(), "indoor_default.yaml");
  const sim::SimParams& c = p.sim.camera;
  EXPECT_GT(c.pixel.contrast_on, 0.0);
  EXPECT_GT(c.pixel.refractory_us, 0.0);
  EXPECT_GT(c.background_activity.rate_hz, 0.0);
  EXPECT_GT(c.hot_pixels.count, 0);
  EXPECT_TRUE(c.photoreceptor.enabled);
  // The struct defaults are the shipped values, so tests can start from SimParams{}.
  const sim::SimParams d;
  EXPECT_EQ(c.pixel.contrast_on, d.pixel.contrast_on);
  EXPECT_EQ(c.photoreceptor.cutoff_hz, d.photoreceptor.cutoff_hz);
  EXPECT_EQ(c.background_activity.rate_hz, d.background_activity.rate_hz);
  EXPECT_EQ(c.radiometry.indoor_underside_lighting, d.radiometry.indoor_underside_lighting);
  EXPECT_EQ(c.time_step_us, d.time_step_us);
  EXPECT_EQ(to_string(p.source), "sim");
  EXPECT_EQ(to_string(p.replay.pacing), "realtime");
}

TEST(EventDriverParams, GivenDefectsWhenParsedThenErrorsNameTheKey) {
  expect_error_on(edited("      refractory_us: 100.0", "      refractory_us: -1.0"),
                  "sim.camera.pixel.refractory_us");
  expect_error_on(edited("      rate_hz: 0.8 ", "      rate_hz: lots "),
                  "sim.camera.background_activity.rate_hz");
  expect_error_on(edited("source: sim ", "source: camera "), "source");
  expect_error_on(edited("slice_us: 1000", "slice_us: 1000\nslices_us: 5"), "slices_us");
  expect_error_on(edited("  pacing: realtime", "  pacing: sometimes"), "replay.pacing");
  expect_error_on(
      edited("      dark_lux: 0.5           # [lx] dark current, white-equivalent\n", ""),
      "sim.camera.photoreceptor.dark_lux");
  expect_error_on(edited("      min_rate_hz: 100.0", "      min_rate_hz: 5000.0"),
                  "sim.camera.hot_pixels.max_rate_hz");
}

TEST(EventDriverParams, GivenFileSourceWhenPathMissingOrEmptyThenErrorOnFilePath) {
  expect_error_on(edited("source: sim ", "source: raw "), "file.path");
  expect_error_on(edited({{"source: sim ", "source: text "}, {"path: \"\"", "path: nowhere.txt"}}),
                  "file.path");
}

TEST(EventDriverParams, GivenRawSourceWithExistingFileWhenParsedThenPathResolved) {
  // Any existing file will do for the parser; relative to the YAML's folder.
  const EventDriverParams p =
      parse_text(edited({{"source: sim ", "source: raw "},
                         {"path: \"\"", "path: ../scenarios/indoor_default.yaml"}}));
  EXPECT_EQ(p.source, SourceKind::kRaw);
  EXPECT_TRUE(std::filesystem::is_regular_file(p.file_path)) << p.file_path;
}

}  // namespace
}  // namespace mmeloc::event_driver
