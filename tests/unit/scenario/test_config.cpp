// GIVEN scenario files WHEN loaded through the strict reader THEN every shipped case loads with
// the settings its comment names, and mistakes are ConfigErrors naming the offending key.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>

#include "mmeloc/config/reader.hpp"
#include "mmeloc/scenario/scenario_config.hpp"
#include "scenario_test_util.hpp"

namespace mmeloc::scenario {
namespace {

using test::edited_default;
using test::load_edited;
using test::scenario_path;

// The message of the ConfigError loading `text` throws, or "" if it loads.
std::string error_of(const std::string& text) {
  try {
    load_scenario_text(text, "bad.yaml");
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioConfigFiles, GivenTheScenarioFolderWhenEveryFileIsLoadedThenAllLoad) {
  std::set<std::string> names;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(MMELOC_SOURCE_DIR) + "/config/scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    ScenarioConfig s;
    EXPECT_NO_THROW(s = load_scenario(entry.path().string()));
    names.insert(s.name);
  }
  for (const char* expected :
       {"indoor_default",    "outdoor_default",    "drone_mavic2",       "drone_m30t",
        "illumination_weak", "illumination_light", "background_light",   "background_severe",
        "distance_near",     "distance_far",       "occlusion_25",       "occlusion_50",
        "velocity_slow",     "velocity_rapid",     "descent_landing",    "square_spiral",
        "multi_drone",       "distractors_all",    "illumination_night", "illumination_dusk"}) {
    EXPECT_EQ(names.count(expected), 1u) << expected;
  }
}

TEST(ScenarioConfigFiles, GivenIndoorDefaultWhenLoadedThenItIsThePapersIndoorSetting) {
  const ScenarioConfig s = load_scenario(scenario_path("indoor_default"));
  EXPECT_EQ(s.name, "indoor_default");
  EXPECT_EQ(s.drone.model.name, "dji_mini_3_pro");
  const auto& z = std::get<ZigzagConfig>(s.trajectory.shape);
  EXPECT_EQ(z.area_m, Eigen::Vector2d(3.0, 2.0));
  EXPECT_DOUBLE_EQ(z.altitude_min_m, 3.0);
  EXPECT_DOUBLE_EQ(z.altitude_max_m, 4.0);
  EXPECT_EQ(s.trajectory.speed_band, SpeedBand::kMedium);
  EXPECT_EQ(s.scene.environment, Environment::kIndoor);
  EXPECT_DOUBLE_EQ(s.scene.illuminance_lux, 400.0);
  ASSERT_TRUE(s.scene.ceiling_mesh.has_value());
  EXPECT_DOUBLE_EQ(s.scene.ceiling_mesh->height_m, 5.0);
  EXPECT_NE(s.scene.find_plane("ground"), nullptr);
  EXPECT_NE(s.scene.find_plane("ceiling"), nullptr);
  EXPECT_EQ(s.scene.planes.size(), 6u);
  EXPECT_TRUE(s.distractors.empty());
  EXPECT_DOUBLE_EQ(s.occlusion.fraction, 0.0);
  EXPECT_DOUBLE_EQ(s.imu.rate_hz, 400.0);
  EXPECT_LE(s.duration_s, 30.0);
}

TEST(ScenarioConfigFiles, GivenEachCaseWhenLoadedThenItDiffersFromTheDefaultAsDocumented) {
  auto load = [](const char* n) { return load_scenario(scenario_path(n)); };
  const ScenarioConfig outdoor = load("outdoor_default");
  EXPECT_EQ(outdoor.drone.model.name, "dji_m30t");
  EXPECT_EQ(outdoor.scene.environment, Environment::kOutdoor);
  EXPECT_FALSE(outdoor.scene.ceiling_mesh.has_value());
  EXPECT_EQ(outdoor.scene.planes.size(), 1u);
  EXPECT_GT(outdoor.scene.illuminance_lux, 1000.0);
  EXPECT_DOUBLE_EQ(std::get<ZigzagConfig>(outdoor.trajectory.shape).altitude_min_m, 5.0);
  EXPECT_DOUBLE_EQ(std::get<ZigzagConfig>(outdoor.trajectory.shape).altitude_max_m, 6.0);

  EXPECT_EQ(load("drone_mavic2").drone.model.name, "dji_mavic_2");
  EXPECT_EQ(load("drone_m30t").drone.model.name, "dji_m30t");
  EXPECT_DOUBLE_EQ(load("illumination_weak").scene.illuminance_lux, 50.0);
  EXPECT_DOUBLE_EQ(load("illumination_dusk").scene.illuminance_lux, 20.0);
  EXPECT_DOUBLE_EQ(load("illumination_night").scene.illuminance_lux, 5.0);
  EXPECT_DOUBLE_EQ(load("illumination_light").scene.illuminance_lux, 1000.0);
  EXPECT_DOUBLE_EQ(load("occlusion_25").occlusion.fraction, 0.25);
  EXPECT_DOUBLE_EQ(load("occlusion_50").occlusion.fraction, 0.5);
  EXPECT_EQ(load("velocity_slow").trajectory.speed_band, SpeedBand::kSlow);
  EXPECT_EQ(load("velocity_rapid").trajectory.speed_band, SpeedBand::kRapid);
  EXPECT_EQ(load("background_light").distractors.size(), 1u);
  EXPECT_EQ(load("background_severe").distractors.size(), 2u);
  EXPECT_EQ(load("distractors_all").distractors.size(), 4u);
  EXPECT_EQ(load("multi_drone").distractors.size(), 1u);
  EXPECT_TRUE(std::holds_alternative<DescentConfig>(load("descent_landing").trajectory.shape));
  EXPECT_TRUE(std::holds_alternative<SquareSpiralConfig>(load("square_spiral").trajectory.shape));
  {
    const ScenarioConfig wet = load("rain");
    EXPECT_EQ(wet.scene.environment, Environment::kOutdoor);
    ASSERT_TRUE(wet.scene.rain.has_value());
    EXPECT_DOUBLE_EQ(wet.scene.rain->rate_mm_per_h, 4.0);
    EXPECT_FALSE(outdoor.scene.rain.has_value());
  }
  {
    // the far approach starts beyond the radar's 10 m and ends at 2 m, outdoors
    const ScenarioConfig far = load("approach_far");
    EXPECT_EQ(far.scene.environment, Environment::kOutdoor);
    const DescentTrajectory d(std::get<DescentConfig>(far.trajectory.shape), far.trajectory.yaw);
    EXPECT_GT(d.path(0.0).p_W.norm(), 12.0);
    EXPECT_NEAR(d.path(far.duration_s).p_W.z(), 2.0, 1e-9);
  }

  // Distance classes: every point of the flight nearer than 3 m / farther than 6 m.
  for (const auto& [name, near] : {std::pair{"distance_near", true}, {"distance_far", false}}) {
    const ScenarioConfig s = load(name);
    const auto traj = make_trajectory(s.trajectory, s.duration_s);
    for (double t = 0.0; t <= s.duration_s; t += 0.01) {
      const double d = traj->path(t).p_W.norm();
      if (near) {
        EXPECT_LT(d, 3.0) << name << " t = " << t;
      } else {
        EXPECT_GT(d, 6.0) << name << " t = " << t;
      }
    }
  }
}

TEST(ScenarioConfigErrors, GivenUnknownDroneModelWhenLoadedThenTheErrorNamesDroneModel) {
  const std::string msg =
      error_of(edited_default({{"model: dji_mini_3_pro", "model: dji_phantom_9"}}));
  EXPECT_NE(msg.find("bad.yaml:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'drone.model'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("dji_mini_3_pro"), std::string::npos) << msg;  // lists the choices
}

TEST(ScenarioConfigErrors, GivenUnknownKeyWhenLoadedThenTheErrorNamesIt) {
  const std::string msg = error_of(
      edited_default({{"  legs_per_sweep: 6\n", "  legs_per_sweep: 6\n  leg_count: 4\n"}}));
  EXPECT_NE(msg.find("'trajectory.leg_count'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key"), std::string::npos) << msg;
  // A key of another trajectory kind is unknown too.
  const std::string other = error_of(
      edited_default({{"  legs_per_sweep: 6\n", "  legs_per_sweep: 6\n  start_m: [0, 0, 4]\n"}}));
  EXPECT_NE(other.find("'trajectory.start_m'"), std::string::npos) << other;
}

TEST(ScenarioConfigErrors, GivenOutOfRangeAltitudeWhenLoadedThenTheErrorNamesTheAltitudeKey) {
  const std::string range =
      error_of(edited_default({{"altitude_m: [3.0, 4.0]", "altitude_m: [3.0, 400.0]"}}));
  EXPECT_NE(range.find("'trajectory.altitude_m[1]'"), std::string::npos) << range;
  EXPECT_NE(range.find("out of range"), std::string::npos) << range;
  // In range for the reader, but into the ceiling mesh at 5 m.
  const std::string mesh =
      error_of(edited_default({{"altitude_m: [3.0, 4.0]", "altitude_m: [3.0, 4.98]"}}));
  EXPECT_NE(mesh.find("'trajectory.altitude_m'"), std::string::npos) << mesh;
  EXPECT_NE(mesh.find("ceiling mesh"), std::string::npos) << mesh;
  const std::string order =
      error_of(edited_default({{"altitude_m: [3.0, 4.0]", "altitude_m: [4.0, 3.0]"}}));
  EXPECT_NE(order.find("'trajectory.altitude_m'"), std::string::npos) << order;
}

TEST(ScenarioConfigErrors, GivenOtherMistakesWhenLoadedThenEachErrorNamesItsKey) {
  struct Case {
    std::string from, to, key;
  };
  const Case cases[] = {
      {"duration_s: 25.0", "duration_s: long", "'duration_s'"},
      {"version: 1", "version: 2", "'version'"},
      {"  rate_hz: 400.0", "  rate_hz: 100.0", "'imu.rate_hz'"},
      {"  noise: true\n", "", "'imu.noise'"},
      {"speed: medium", "speed: ludicrous", "'trajectory.speed'"},
      {"  speed: medium", "  mean_speed_mps: 0.8\n  speed: medium", "'trajectory."},
      {"    mode: fixed\n    initial_rad: 0.0", "    mode: heading", ""},
      {"  fraction: 0.0", "  fraction: 0.95", "'occlusion.fraction'"},
      {"  side: \"+x\"", "  side: up", "'occlusion.side'"},
      {"  illuminance_lux: 400.0", "  illuminance_lux: -3", "'scene.illuminance_lux'"},
      {"  area_m: [3.0, 2.0]", "  area_m: [12.0, 2.0]", "'trajectory.area_m'"},
      {"  model: dji_mini_3_pro\n", "  model: dji_mini_3_pro\n  rotor_radius_m: 0.2\n",
       "'drone.rotor_radius_m'"},
      {"    height_m: 5.0 ", "    height_m: 6.5 ", "'scene.ceiling_mesh.height_m'"},
  };
  for (const Case& c : cases) {
    const std::string msg = error_of(edited_default({{c.from, c.to}}));
    if (c.key.empty()) {
      // A heading yaw over the zigzag is fine (it never stops): no error.
      EXPECT_EQ(msg, "") << c.to;
    } else {
      EXPECT_NE(msg.find(c.key), std::string::npos) << c.to << " -> " << msg;
    }
  }
}

TEST(ScenarioConfigErrors, GivenHeadingYawOnAHoverWhenLoadedThenTheErrorNamesTheYawMode) {
  const std::string msg = error_of(edited_default(
      {{"    mode: fixed\n    initial_rad: 0.0", "    mode: heading"},
       {"  kind: zigzag\n  speed: medium             # slow | medium | rapid, or mean_speed_mps\n",
        "  kind: hover\n  position_m: [0.0, 0.0, 3.0]\n"},
       {"  center_m: [0.0, 0.0]      # [m] area centre over the pad (x, y in W)\n"
        "  area_m: [3.0, 2.0]        # [m] extent along x (legs) and y (sweep)\n"
        "  altitude_m: [3.0, 4.0]    # [m] band\n"
        "  altitude_period_s: 12.0   # [s]\n"
        "  legs_per_sweep: 6\n"
        "  turn_overshoot_m: 0.4     # [m] distance a leg reversal travels beyond the straight "
        "leg\n",
        ""}}));
  EXPECT_NE(msg.find("'trajectory.yaw.mode'"), std::string::npos) << msg;
}

TEST(ScenarioConfigErrors, GivenDescentLongerThanTheScenarioWhenLoadedThenDurationIsNamed) {
  std::string text = test::read_text(scenario_path("descent_landing"));
  text.replace(text.find("duration_s: 20.0"), 16, "duration_s: 10.0");
  const std::string msg = error_of(text);
  EXPECT_NE(msg.find("'duration_s'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("touches down"), std::string::npos) << msg;
}

TEST(ScenarioConfigFiles, GivenTouchdownWhenLoadedThenItsScoredSpanCoversTheWholeDescent) {
  const ScenarioConfig s = load_scenario(scenario_path("touchdown"));
  ASSERT_TRUE(s.scored_span.has_value());
  const DescentTrajectory descent(std::get<DescentConfig>(s.trajectory.shape), s.trajectory.yaw);
  // from 5 m (the descent's smooth start) to at least half a second at rest on the pad
  EXPECT_NEAR(descent.path(s.scored_span->start_s).p_W.z(), 5.0, 0.01);
  const double end_s = s.scored_span->start_s + s.scored_span->seconds;
  EXPECT_GE(end_s, descent.touchdown_time_s() + 0.5);
  EXPECT_LE(end_s, s.duration_s);
  EXPECT_NEAR(descent.path(end_s).p_W.z(), 0.3, 1e-9);
  // the other shipped scenarios leave the window to the evaluator
  EXPECT_FALSE(load_scenario(scenario_path("descent_landing")).scored_span.has_value());
}

TEST(ScenarioConfigErrors, GivenAScoredSpanPastTheEndWhenLoadedThenItsKeyIsNamed) {
  std::string text = test::read_text(scenario_path("touchdown"));
  text.replace(text.find("seconds: 17.0"), 13, "seconds: 18.5");
  const std::string msg = error_of(text);
  EXPECT_NE(msg.find("'scored_span.seconds'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("after the scenario"), std::string::npos) << msg;
}

TEST(ScenarioConfigErrors, GivenRainIndoorsOrWithoutARateWhenLoadedThenTheErrorNamesRain) {
  const std::string indoors = error_of(edited_default(
      {{"  ceiling_mesh:\n", "  rain:\n    rate_mm_per_h: 4.0\n  ceiling_mesh:\n"}}));
  EXPECT_NE(indoors.find("'scene.rain'"), std::string::npos) << indoors;
  EXPECT_NE(indoors.find("outdoor"), std::string::npos) << indoors;
  std::string text = test::read_text(scenario_path("rain"));
  text.replace(text.find("rate_mm_per_h: 4.0"), 18, "rate_mm_per_h: -1.0");
  const std::string rate = error_of(text);
  EXPECT_NE(rate.find("rate_mm_per_h"), std::string::npos) << rate;
}

TEST(ScenarioConfigErrors, GivenMissingFileWhenLoadedThenConfigErrorIsThrown) {
  EXPECT_THROW(load_scenario(scenario_path("no_such_case")), config::ConfigError);
}

TEST(ScenarioConfigFiles, GivenDroneOverridesWhenLoadedThenTheyReplaceTheCatalogueFigures) {
  const ScenarioConfig s =
      load_edited({{"  model: dji_mini_3_pro\n",
                    "  model: dji_mini_3_pro\n  rotor_rev_per_s: 100.0\n  blade_count: 3\n"
                    "  rcs_m2: 0.02\n  phase_offsets_rad: [0.0, 1.0, 2.0, 3.0]\n"}});
  EXPECT_DOUBLE_EQ(s.drone.model.rotors[1].rev_per_s, 100.0);
  EXPECT_EQ(s.drone.model.rotors[3].blade_count, 3);
  EXPECT_DOUBLE_EQ(s.drone.model.rcs_m2, 0.02);
  ASSERT_TRUE(s.drone.phase_offsets_rad.has_value());
  EXPECT_DOUBLE_EQ((*s.drone.phase_offsets_rad)[2], 2.0);
}

TEST(ScenarioConfigFiles, GivenCustomRotorsWhenLoadedThenTheyReplaceTheLayoutAndMustFit) {
  const std::string rotors =
      "  model: hexacopter\n"
      "  rotors:\n"
      "    - {position_m: [0.15, 0.0, 0.07], spin: ccw}\n"
      "    - {position_m: [-0.15, 0.0, 0.07], spin: cw}\n";
  const ScenarioConfig s = load_edited({{"  model: dji_mini_3_pro\n", rotors}});
  ASSERT_EQ(s.drone.model.rotors.size(), 2u);
  EXPECT_EQ(s.drone.model.layout, RotorLayout::kCustom);
  EXPECT_EQ(s.drone.model.rotors[1].spin, SpinDirection::kClockwise);
  EXPECT_DOUBLE_EQ(s.drone.model.rotors[0].radius_m, 0.10);
  std::string outside = rotors;
  outside.replace(outside.find("0.15, 0.0"), 9, "0.25, 0.0");
  const std::string msg = error_of(edited_default({{"  model: dji_mini_3_pro\n", outside}}));
  EXPECT_NE(msg.find("'drone.rotors'"), std::string::npos) << msg;
}

}  // namespace
}  // namespace mmeloc::scenario
