// GIVEN the shipped tracker YAML (and broken variants) WHEN parsed through the strict reader THEN
// the shipped file yields the documented values and every mistake names its key.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "mmeloc/config/reader.hpp"
#include "mmeloc/tracker/params.hpp"

using mmeloc::config::ConfigError;
using mmeloc::config::Document;
using mmeloc::tracker::Params;
using mmeloc::tracker::parse_params;

namespace {
const char* kShipped = "config/tracker/tracker.yaml";

std::string shipped_text() {
  std::ifstream in(kShipped);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string error_of(const std::string& text) {
  try {
    Document doc = Document::load_string(text, "tracker.yaml");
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

TEST(TrackerParams, GivenTheShippedFileWhenLoadedThenTheDocumentedValues) {
  const Params p = mmeloc::tracker::load_params(kShipped);
  EXPECT_EQ(p.sae.T_k_us, 1000);
  EXPECT_EQ(p.sae.T_n_us, 4000);
  EXPECT_EQ(p.grid.c_w_px, 16);
  EXPECT_EQ(p.grid.c_h_px, 16);
  EXPECT_EQ(p.grid.c_thres_events, 20);
  EXPECT_EQ(p.grid.c_dt_us, 5000);
  EXPECT_EQ(p.grid.link_radius_cells, 1);
  EXPECT_DOUBLE_EQ(p.grid.merge_gap_ratio, 0.5);
  EXPECT_DOUBLE_EQ(p.grid.rotor_band_max_spacing, 3.0);
  EXPECT_DOUBLE_EQ(p.kalman.iou_threshold, 0.1);
  EXPECT_EQ(p.kalman.confirm_hits, 3);
  EXPECT_EQ(p.kalman.max_misses, 50);
  EXPECT_DOUBLE_EQ(p.radar.max_age_ms, 25.0);
  EXPECT_DOUBLE_EQ(p.radar.timeout_ms, 200.0);
  EXPECT_DOUBLE_EQ(p.alignment.perp_base_m, 0.2);
  EXPECT_EQ(p.alignment.support_hold_scans, 40);
  EXPECT_EQ(p.micro_motion.bin_px, 5);
  EXPECT_EQ(p.micro_motion.window_us, 10000);
  EXPECT_EQ(p.micro_motion.bin_min_events, 40);
  EXPECT_DOUBLE_EQ(p.micro_motion.on_fraction_min, 0.3);
  EXPECT_DOUBLE_EQ(p.micro_motion.on_fraction_max, 0.7);
  EXPECT_EQ(p.structure.rotor_counts, (std::vector<int>{4, 6}));
  EXPECT_TRUE(p.structure.accept_merged_pairs);
  EXPECT_TRUE(p.classifier.require_radar);
  EXPECT_DOUBLE_EQ(p.classifier.release_ratio, 0.7);
  EXPECT_DOUBLE_EQ(p.landing.hover_speed_max_mps, 0.2);
  EXPECT_EQ(p.input.reorder_tolerance_us, 100);
  EXPECT_DOUBLE_EQ(p.input.event_timeout_ms, 50.0);
}

TEST(TrackerParams, GivenTheShippedFileWhenParsedThenItEqualsTheStructDefaults) {
  // The struct defaults document the shipped values for tests that build stages by hand.
  const Params file = mmeloc::tracker::load_params(kShipped);
  const Params defaults;
  EXPECT_EQ(file.sae.T_k_us, defaults.sae.T_k_us);
  EXPECT_EQ(file.grid.c_thres_events, defaults.grid.c_thres_events);
  EXPECT_EQ(file.kalman.max_misses, defaults.kalman.max_misses);
  EXPECT_DOUBLE_EQ(file.kalman.accel_psd_px2_s3, defaults.kalman.accel_psd_px2_s3);
  EXPECT_DOUBLE_EQ(file.kalman.max_area_ratio, defaults.kalman.max_area_ratio);
  EXPECT_DOUBLE_EQ(file.kalman.absorb_inside_fraction, defaults.kalman.absorb_inside_fraction);
  EXPECT_DOUBLE_EQ(file.alignment.range_gate_m, defaults.alignment.range_gate_m);
  EXPECT_DOUBLE_EQ(file.alignment.angle_margin_deg, defaults.alignment.angle_margin_deg);
  EXPECT_EQ(file.micro_motion.min_box_events, defaults.micro_motion.min_box_events);
  EXPECT_DOUBLE_EQ(file.structure.mirror_sigma, defaults.structure.mirror_sigma);
  EXPECT_DOUBLE_EQ(file.classifier.symmetry_min, defaults.classifier.symmetry_min);
  EXPECT_DOUBLE_EQ(file.classifier.release_ratio, defaults.classifier.release_ratio);
  EXPECT_DOUBLE_EQ(file.classifier.symmetry_release_ratio,
                   defaults.classifier.symmetry_release_ratio);
  EXPECT_EQ(file.alignment.support_hold_scans, defaults.alignment.support_hold_scans);
  EXPECT_DOUBLE_EQ(file.alignment.nearer_return_age_s, defaults.alignment.nearer_return_age_s);
  EXPECT_EQ(file.landing.switch_slices, defaults.landing.switch_slices);
  EXPECT_DOUBLE_EQ(file.input.radar_only_gate_m, defaults.input.radar_only_gate_m);
}

TEST(TrackerParams, GivenAnUnknownKeyWhenParsedThenTheErrorNamesIt) {
  const std::string e =
      error_of(replace(shipped_text(), "  T_n_us: 4000", "  T_n_us: 4000\n  T_x_us: 5"));
  EXPECT_NE(e.find("sae.T_x_us"), std::string::npos) << e;
}

TEST(TrackerParams, GivenAMissingKeyWhenParsedThenTheErrorNamesIt) {
  const std::string e = error_of(replace(shipped_text(), "  c_dt_us: 5000 ", "  # c_dt_us gone "));
  EXPECT_NE(e.find("grid.c_dt_us"), std::string::npos) << e;
}

TEST(TrackerParams, GivenOutOfRangeOrInconsistentValuesWhenParsedThenTheErrorNamesTheKey) {
  std::string e = error_of(replace(shipped_text(), "bin_px: 5 ", "bin_px: 0 "));
  EXPECT_NE(e.find("micro_motion.bin_px"), std::string::npos) << e;
  e = error_of(replace(shipped_text(), "on_fraction_max: 0.7", "on_fraction_max: 0.2"));
  EXPECT_NE(e.find("micro_motion.on_fraction_max"), std::string::npos) << e;
  e = error_of(replace(shipped_text(), "max_range_m: 30.0", "max_range_m: 0.2"));
  EXPECT_NE(e.find("radar.max_range_m"), std::string::npos) << e;
  e = error_of(replace(shipped_text(), "rotor_counts: [4, 6]", "rotor_counts: [4, 1]"));
  EXPECT_NE(e.find("structure.rotor_counts"), std::string::npos) << e;
}

TEST(TrackerParams, GivenAnotherVersionWhenLoadedThenRefused) {
  const std::string path = std::string(MMELOC_BINARY_DIR) + "/tracker_v2.yaml";
  {
    std::ofstream out(path);
    out << replace(shipped_text(), "version: 1", "version: 2");
  }
  EXPECT_THROW(mmeloc::tracker::load_params(path), ConfigError);
}
