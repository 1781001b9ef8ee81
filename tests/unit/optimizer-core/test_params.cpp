// GIVEN the shipped optimizer YAML (and broken variants) WHEN parsed through the strict reader THEN
// the shipped file yields the documented values and every mistake names its key.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "mmeloc/config/reader.hpp"
#include "mmeloc/optimizer/params.hpp"

using mmeloc::config::ConfigError;
using mmeloc::config::Document;
using mmeloc::optimizer::LossKind;
using mmeloc::optimizer::Params;
using mmeloc::optimizer::parse_params;

namespace {
const char* kShipped = "config/optimizer/optimizer.yaml";

std::string shipped_text() {
  std::ifstream in(kShipped);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Parses `text` as a whole document; returns the error message or "".
std::string error_of(const std::string& text) {
  try {
    Document doc = Document::load_string(text, "optimizer.yaml");
    const auto r = doc.root();
    r.required<int>("version", {1, 1});
    parse_params(r);
    doc.finish();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}
}  // namespace

TEST(OptimizerParams, GivenShippedFileWhenLoadedThenValuesAreTheDocumentedOnes) {
  const Params p = mmeloc::optimizer::load_params(kShipped);
  EXPECT_DOUBLE_EQ(p.factors.sigma_event_px, 1.5);
  EXPECT_DOUBLE_EQ(p.factors.sigma_range_m, 0.05);
  EXPECT_DOUBLE_EQ(p.factors.sigma_direction_rad, 0.05);
  EXPECT_DOUBLE_EQ(p.factors.sigma_translation_m, 0.05);
  EXPECT_DOUBLE_EQ(p.factors.accel_psd, 4.0);
  EXPECT_EQ(p.robust.kind, LossKind::Huber);
  EXPECT_DOUBLE_EQ(p.robust.scale, 3.0);
  EXPECT_EQ(p.window.size, 30);
  EXPECT_TRUE(p.window.adaptive);
  EXPECT_DOUBLE_EQ(p.window.motion_threshold_m, 0.03);
  EXPECT_DOUBLE_EQ(p.window.relinearise_threshold_m, 1e-6);
  EXPECT_DOUBLE_EQ(p.window.relinearise_weight_tolerance, 1e-5);
  EXPECT_DOUBLE_EQ(p.imu.velocity_baseline_s, 0.2);
  EXPECT_DOUBLE_EQ(p.modalities.lost_timeout_s, 1.0);
  EXPECT_DOUBLE_EQ(p.output.predict_after_s, 0.02);
  EXPECT_DOUBLE_EQ(p.output.predict_rate_hz, 200.0);
}

TEST(OptimizerParams, GivenShippedTextWhenParsedAsStringThenNoError) {
  EXPECT_EQ(error_of(shipped_text()), "");
}

TEST(OptimizerParams, GivenUnknownKeyThenErrorNamesIt) {
  const auto text =
      replace(shipped_text(), "  sigma_event_px:", "  sigma_evnt_px: 1.0\n  sigma_event_px:");
  EXPECT_NE(error_of(text).find("factors.sigma_evnt_px"), std::string::npos) << error_of(text);
}

TEST(OptimizerParams, GivenMissingKeyThenErrorNamesIt) {
  const auto text = replace(shipped_text(), "  sigma_range_m: 0.05", "");
  EXPECT_NE(error_of(text).find("factors.sigma_range_m"), std::string::npos) << error_of(text);
}

TEST(OptimizerParams, GivenOutOfRangeValueThenErrorNamesIt) {
  const auto text = replace(shipped_text(), "  size: 30", "  size: 2");
  EXPECT_NE(error_of(text).find("window.size"), std::string::npos) << error_of(text);
}

TEST(OptimizerParams, GivenUnknownLossThenErrorNamesIt) {
  const auto text = replace(shipped_text(), "loss: huber", "loss: tukey");
  EXPECT_NE(error_of(text).find("robust.loss"), std::string::npos) << error_of(text);
}

TEST(OptimizerParams, GivenLostTimeoutShorterThanRadarTimeoutThenError) {
  const auto text = replace(shipped_text(), "lost_timeout_s: 1.0", "lost_timeout_s: 0.05");
  EXPECT_NE(error_of(text).find("lost_timeout_s"), std::string::npos) << error_of(text);
}

TEST(OptimizerParams, GivenPredictAfterLongerThanLostTimeoutThenError) {
  const auto text = replace(shipped_text(), "predict_after_s: 0.02", "predict_after_s: 2.0");
  EXPECT_NE(error_of(text).find("output.predict_after_s"), std::string::npos) << error_of(text);
}
