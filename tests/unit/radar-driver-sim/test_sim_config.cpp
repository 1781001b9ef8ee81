// The radar driver's configuration file (source selection, devices, simulator parameters) and
// the ground-truth labelling rule.
#include <gtest/gtest.h>

#include <numbers>

#include "mmeloc/config/reader.hpp"
#include "sim_test_util.hpp"

namespace mmeloc::radar_driver::test {
namespace {

std::string shipped_text() {
  return read_text(source_path("config/radar-driver/radar_driver.yaml"));
}

// The shipped file with `from` replaced by `to` (once), parsed as the driver would.
RadarDriverConfig parse_edited(const std::string& from, const std::string& to) {
  std::string text = shipped_text();
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "edit target not found: " << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  config::Document doc = config::Document::load_string(text, "radar_driver.yaml (edited)");
  const config::Reader r = doc.root();
  EXPECT_EQ(r.required<int>("version"), 1);
  RadarDriverConfig c = parse_radar_driver_config(r);
  doc.finish();
  return c;
}

// The error message of parsing an edited file ("" if it parsed).
std::string error_of(const std::string& from, const std::string& to) {
  try {
    parse_edited(from, to);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(RadarDriverConfig, GivenTheShippedFileThenItLoadsWithTheSimulatorSelected) {
  // WHEN the shipped configuration is loaded
  const RadarDriverConfig c =
      load_radar_driver_config(source_path("config/radar-driver/radar_driver.yaml"));
  // THEN the simulator feeds the driver, through the shipped chirp profile and chain
  EXPECT_EQ(c.source, RadarSourceKind::kSim);
  EXPECT_STREQ(to_string(c.source), "sim");
  EXPECT_EQ(c.chirp_cfg, "config/radar/iwr1843_200hz.cfg");
  EXPECT_EQ(c.processing, "config/radar/processing_default.yaml");
  EXPECT_EQ(c.calibration, "config/calibration/pad_default.yaml");
  EXPECT_EQ(c.uart.cli_device, "/dev/ttyACM0");
  EXPECT_EQ(c.uart.cli_baud, 115200);
  EXPECT_EQ(c.uart.data_baud, 921600);
  EXPECT_TRUE(c.uart.send_cfg);
  EXPECT_EQ(c.uart.cli_reply_timeout_s, 1.0);
  EXPECT_EQ(c.sim.scenario, "config/scenarios/indoor_default.yaml");
  EXPECT_EQ(c.sim.seed, 1u);
  // AND its simulator parameters are the documented defaults
  const SimParams defaults;
  EXPECT_EQ(c.sim.params.radar.reference_snr_db, defaults.radar.reference_snr_db);
  EXPECT_EQ(c.sim.params.radar.noise_power_counts2, defaults.radar.noise_power_counts2);
  EXPECT_EQ(c.sim.params.drone.blade_point_radii, defaults.drone.blade_point_radii);
  EXPECT_EQ(c.sim.params.clutter.mesh_reflectors, defaults.clutter.mesh_reflectors);
  EXPECT_EQ(c.sim.params.clutter.mesh_flutter_amplitude_m,
            defaults.clutter.mesh_flutter_amplitude_m);
  EXPECT_EQ(c.sim.params.platform.vibration_rms_m, defaults.platform.vibration_rms_m);
  EXPECT_EQ(c.sim.params.max_dynamic_scatterers, defaults.max_dynamic_scatterers);
  // AND every file it names exists and loads
  EXPECT_NO_THROW(load_chirp_config(source_path(c.chirp_cfg)));
  EXPECT_NO_THROW(load_processing_params(source_path(c.processing)));
  EXPECT_NO_THROW(geometry::load_calibration(source_path(c.calibration)));
  EXPECT_NO_THROW(scenario::load_scenario(source_path(c.sim.scenario)));
}

TEST(RadarDriverConfig, GivenEachSourceNameThenItIsSelected) {
  EXPECT_EQ(parse_edited("source: sim", "source: uart").source, RadarSourceKind::kUart);
  EXPECT_EQ(parse_edited("source: sim", "source: dca1000").source, RadarSourceKind::kDca1000);
}

TEST(RadarDriverConfig, GivenABadFileThenTheErrorNamesTheKey) {
  // An unknown source
  EXPECT_NE(error_of("source: sim", "source: camera").find("source"), std::string::npos);
  // A baud rate termios does not have (out of range)
  EXPECT_NE(error_of("data_baud: 921600", "data_baud: 10").find("uart.data_baud"),
            std::string::npos);
  // A CLI reply timeout of zero, and a send flag that is not a boolean
  EXPECT_NE(error_of("cli_reply_timeout_s: 1.0", "cli_reply_timeout_s: 0.0")
                .find("uart.cli_reply_timeout_s"),
            std::string::npos);
  EXPECT_NE(error_of("send_cfg: true", "send_cfg: maybe").find("uart.send_cfg"),
            std::string::npos);
  // A negative noise power
  EXPECT_NE(error_of("noise_power_counts2: 16.0", "noise_power_counts2: -1.0")
                .find("sim.radar_equation.noise_power_counts2"),
            std::string::npos);
  // An interval given backwards
  EXPECT_NE(
      error_of("mesh_flutter_frequency_hz: [0.5, 4.0]", "mesh_flutter_frequency_hz: [4.0, 0.5]")
          .find("mesh_flutter_frequency_hz"),
      std::string::npos);
  // A missing key
  EXPECT_NE(error_of("    gate: 3.0                 # [1] normalised distance\n", "").find("gate"),
            std::string::npos);
  // An unknown key
  EXPECT_NE(error_of("  max_dynamic_scatterers: 200", "  max_dynamic_scatterers: 200\n  extra: 1")
                .find("extra"),
            std::string::npos);
  // A platform vibration beyond the first-order model's validity
  EXPECT_NE(error_of("vibration_rms_m: 1.5e-5", "vibration_rms_m: 1.0e-3").find("vibration_rms_m"),
            std::string::npos);
}

TEST(PointLabels, GivenScatterersThenEachPointTakesTheStrongestWithinTheGate) {
  // GIVEN a drone centre, a static reflector at the same place, a weaker ghost farther out and
  // a blade point whose velocity spreads
  LabelMatchScales scales;  // 6.3 cm, 0.62 m/s, 10 deg, +-4.93 m/s, gate 3
  auto scatterer = [](PointLabelKind kind, int id, double range, double v, double amp) {
    ScattererTruth t;
    t.kind = kind;
    t.object_id = id;
    t.range_m = range;
    t.radial_velocity_mps = v;
    t.direction_R = Eigen::Vector3d::UnitZ();
    t.amplitude = t.effective_amplitude = amp;
    return t;
  };
  std::vector<ScattererTruth> truth = {
      scatterer(PointLabelKind::kDrone, 0, 3.50, 0.5, 2.0),
      scatterer(PointLabelKind::kClutter, 7, 3.50, 0.0, 100.0),
      scatterer(PointLabelKind::kMultipath, 0, 5.00, 0.3, 0.5),
      scatterer(PointLabelKind::kPropeller, 0, 3.55, 20.0, 1.0),
  };
  truth[1].is_static = true;
  truth[1].effective_amplitude = 0.0;
  truth[3].doppler_spread = true;
  auto point = [](double range, double v) {
    RadarPoint p;
    p.range = static_cast<float>(range);
    p.z = p.range;
    p.doppler = static_cast<float>(v);
    return p;
  };
  const std::vector<RadarPoint> points = {
      point(3.51, 0.45),  // the drone (the static reflector is cancelled by clutter removal)
      point(3.55, -3.0),  // far from the body's velocity: the blade (its velocity is not used)
      point(5.02, 0.3),   // the ghost
      point(5.02, 0.3 + 9.86),  // the ghost's velocity aliased by one period (2 x 4.93 m/s)
      point(7.00, 0.0),         // nothing near: noise
  };
  // WHEN labelled
  std::vector<PointLabel> labels;
  label_points(points, truth, scales, labels);
  // THEN each gets the scatterer the rule picks
  ASSERT_EQ(labels.size(), points.size());
  EXPECT_EQ(labels[0].kind, PointLabelKind::kDrone);
  EXPECT_EQ(labels[0].scatterer, 0);
  EXPECT_EQ(labels[1].kind, PointLabelKind::kPropeller);
  EXPECT_EQ(labels[2].kind, PointLabelKind::kMultipath);
  EXPECT_EQ(labels[2].object_id, 0);
  EXPECT_EQ(labels[3].kind, PointLabelKind::kMultipath);
  EXPECT_EQ(labels[4].kind, PointLabelKind::kNoise);
  EXPECT_EQ(labels[4].scatterer, -1);
  EXPECT_LT(labels[0].match_distance, 1.0f);
}

TEST(PointLabels, GivenAChainWithoutClutterRemovalThenStaticReflectorsCompeteWithFullAmplitude) {
  // GIVEN a slow drone centre (clutter removal would leave a tenth of it) and, 12 cm nearer and
  // 20x stronger, a static reflector, for a chain that keeps the static scene
  LabelMatchScales scales;
  scales.clutter_removed = false;
  std::vector<ScattererTruth> truth(2);
  truth[0].kind = PointLabelKind::kDrone;
  truth[0].range_m = 3.60;
  truth[0].radial_velocity_mps = 0.05;
  truth[0].amplitude = 5.0;
  truth[0].effective_amplitude = 0.5;
  truth[1].kind = PointLabelKind::kClutter;
  truth[1].object_id = 3;
  truth[1].range_m = 3.48;
  truth[1].amplitude = 100.0;
  truth[1].effective_amplitude = 0.0;
  truth[1].is_static = true;
  RadarPoint on_both, on_drone_only;
  // (range scale 6.27 cm, gate 3: 3.52 m is 0.6 scales from the reflector and 1.3 from the
  // drone; 3.70 m is 1.6 from the drone and 3.5, beyond the gate, from the reflector)
  on_both.range = on_both.z = 3.52f;
  on_drone_only.range = on_drone_only.z = 3.70f;
  // WHEN labelled
  std::vector<PointLabel> labels;
  label_points(std::vector<RadarPoint>{on_both, on_drone_only}, truth, scales, labels);
  // THEN the point between them is the reflector's (it puts the most power there); one the
  // reflector is farther from is still the drone's
  ASSERT_EQ(labels.size(), 2u);
  EXPECT_EQ(labels[0].kind, PointLabelKind::kClutter);
  EXPECT_EQ(labels[0].object_id, 3);
  EXPECT_EQ(labels[1].kind, PointLabelKind::kDrone);
  // AND with clutter removal the same reflector is no candidate
  scales.clutter_removed = true;
  label_points(std::vector<RadarPoint>{on_both}, truth, scales, labels);
  EXPECT_EQ(labels[0].kind, PointLabelKind::kDrone);
}

TEST(PointLabels, GivenTheKindsThenTheirNamesAndTheDroneSplitAreStable) {
  EXPECT_STREQ(to_string(PointLabelKind::kDrone), "drone");
  EXPECT_STREQ(to_string(PointLabelKind::kPropeller), "propeller");
  EXPECT_STREQ(to_string(PointLabelKind::kMultipath), "multipath");
  EXPECT_STREQ(to_string(PointLabelKind::kClutter), "clutter");
  EXPECT_STREQ(to_string(PointLabelKind::kDistractor), "distractor");
  EXPECT_STREQ(to_string(PointLabelKind::kOtherDrone), "other_drone");
  EXPECT_STREQ(to_string(PointLabelKind::kNoise), "noise");
  EXPECT_TRUE(is_target_drone(PointLabelKind::kDrone));
  EXPECT_TRUE(is_target_drone(PointLabelKind::kPropeller));
  for (auto k : {PointLabelKind::kMultipath, PointLabelKind::kClutter, PointLabelKind::kDistractor,
                 PointLabelKind::kOtherDrone, PointLabelKind::kNoise}) {
    EXPECT_FALSE(is_target_drone(k)) << to_string(k);
  }
}

}  // namespace mmeloc::radar_driver::test
