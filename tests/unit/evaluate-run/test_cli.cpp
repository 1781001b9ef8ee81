// GIVEN the mmeloc-evaluate command line WHEN run with a short span or a bad method name THEN
// the JSON holds the documented fields, and an unknown method is a clear error with exit code 2.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "mmeloc/test_support/run_command.hpp"

namespace fs = std::filesystem;

namespace {
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(MMELOC_BINARY_DIR) / "testing" / "evaluate-run";
  fs::create_directories(dir);
  return dir / name;
}
int run_tool(const std::string& args, const fs::path& output) {
  return mmeloc::test_support::run_program(MMELOC_EVALUATE_TOOL, args, output);
}
std::string read(const fs::path& p) { return mmeloc::test_support::read_text(p); }
}  // namespace

TEST(EvaluateRunCli, GivenAnUnknownMethodThenExitCodeTwoAndTheMessageNamesIt) {
  const fs::path out = scratch("unknown_method.txt");
  EXPECT_EQ(run_tool("run --scenario indoor_default --method mmeloc,stereo --seconds 0.1", out), 2);
  const std::string text = read(out);
  EXPECT_NE(text.find("unknown method 'stereo'"), std::string::npos) << text;
  EXPECT_NE(text.find("mmeloc-fixed"), std::string::npos) << text;  // the valid names listed
}

TEST(EvaluateRunCli, GivenAMissingScenarioThenExitCodeTwo) {
  const fs::path out = scratch("missing_scenario.txt");
  EXPECT_EQ(run_tool("run --scenario /nonexistent.yaml --seconds 0.1", out), 2) << read(out);
}

TEST(EvaluateRunCli, GivenARunWithJsonThenEveryDocumentedFieldIsThere) {
  const fs::path json_file = scratch("run.json");
  fs::remove(json_file);
  const fs::path out = scratch("run.txt");
  ASSERT_EQ(run_tool("run --scenario indoor_default --method mmeloc,radar-only,event-mono "
                     "--seconds 0.6 --json " +
                         json_file.string(),
                     out),
            0)
      << read(out);
  const nlohmann::json j = nlohmann::json::parse(read(json_file));
  EXPECT_EQ(j.at("version").get<int>(), 1);
  const auto& run = j.at("runs").at(0);
  EXPECT_EQ(run.at("scenario").get<std::string>(), "indoor_default");
  for (const char* key : {"slices", "scans", "events", "radar_points", "measurements"}) {
    EXPECT_TRUE(run.at("inputs").contains(key)) << key;
  }
  for (const char* key : {"event_recall", "event_precision", "radar_recall", "radar_precision"}) {
    EXPECT_TRUE(run.at("cct").contains(key)) << key;
  }
  for (const char* method : {"mmeloc", "radar-only", "event-mono"}) {
    const auto& m = run.at("methods").at(method);
    for (const char* key :
         {"count", "mean_error_m", "median_error_m", "p90_error_m", "max_error_m", "rmse_m",
          "mean_abs_error_axis_m", "rmse_axis_m", "outputs", "updates_per_s", "latency_p50_ms",
          "latency_p99_ms", "latency_max_ms", "cpu_cores", "rss_mb"}) {
      EXPECT_TRUE(m.contains(key)) << method << ": " << key;
    }
    EXPECT_EQ(m.at("mean_abs_error_axis_m").size(), 3u);
  }
  // Recall and precision per modality belong to the methods CCT feeds.
  EXPECT_TRUE(run.at("methods").at("mmeloc").contains("event_recall"));
  EXPECT_TRUE(run.at("methods").at("event-mono").contains("radar_precision"));
  EXPECT_FALSE(run.at("methods").at("radar-only").contains("event_recall"));
  // The table names every method.
  const std::string text = read(out);
  EXPECT_NE(text.find("radar-only"), std::string::npos) << text;
}

// GIVEN two separate processes WHEN they evaluate the same span THEN every accuracy figure is
// bit-identical: nothing in the simulated sensors or the methods depends on timing (FFTW plans in
// particular are chosen by estimate, not by measured timing, in an evaluation).
TEST(EvaluateRunCli, GivenTwoProcessesThenTheAccuracyFiguresAreIdentical) {
  std::vector<nlohmann::json> runs;
  for (const char* name : {"repeat_a", "repeat_b"}) {
    const fs::path json_file = scratch(std::string(name) + ".json");
    fs::remove(json_file);
    ASSERT_EQ(run_tool("run --scenario indoor_default --method mmeloc,radar-only --seconds 0.5 "
                       "--no-cct-stats --json " + json_file.string(),
                       scratch(std::string(name) + ".txt")),
              0);
    runs.push_back(nlohmann::json::parse(read(json_file)));
  }
  const auto& a = runs[0]["runs"][0];
  const auto& b = runs[1]["runs"][0];
  EXPECT_EQ(a["inputs"], b["inputs"]);
  for (const char* method : {"mmeloc", "radar-only"}) {
    for (const char* key : {"count", "mean_error_m", "max_error_m", "mean_error_axis_m"}) {
      EXPECT_EQ(a["methods"][method][key], b["methods"][method][key]) << method << " " << key;
    }
  }
}
