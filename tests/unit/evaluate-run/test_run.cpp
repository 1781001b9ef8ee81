// GIVEN the shipped scenarios and configurations WHEN the in-process evaluation runs THEN it
// locates the drone, repeats itself exactly, and applies the optimizer node's input rules.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

#include "mmeloc/evaluate/results_json.hpp"
#include "mmeloc/evaluate/run.hpp"

namespace ev = mmeloc::evaluate;
namespace tf = mmeloc::tracker::flags;

TEST(EvaluateRunMethodNames, GivenAListThenEachNameOnceInOrder) {
  EXPECT_EQ(ev::parse_methods("mmeloc, ekf,mmeloc"), (std::vector<std::string>{"mmeloc", "ekf"}));
  EXPECT_EQ(ev::parse_methods("all"), ev::method_names());
  EXPECT_TRUE(ev::is_method("radar-only"));
  EXPECT_FALSE(ev::uses_cct("radar-only"));
  EXPECT_TRUE(ev::uses_cct("event-mono"));
}

TEST(EvaluateRunMethodNames, GivenAnUnknownNameThenTheErrorNamesItAndTheValidOnes) {
  try {
    ev::parse_methods("mmeloc,stereo");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'stereo'"), std::string::npos) << what;
    EXPECT_NE(what.find("radar-only"), std::string::npos) << what;
  }
  EXPECT_THROW(ev::parse_methods(" , "), std::invalid_argument);
}

TEST(EvaluateRunLatencyStats, GivenKnownValuesThenPercentilesByLinearInterpolation) {
  // 0..100: p50 = 50, p99 = 99, max 100, mean 50.
  std::vector<double> v;
  for (int i = 100; i >= 0; --i) v.push_back(i);
  const ev::LatencyStats s = ev::latency_stats(v);
  EXPECT_EQ(s.count, 101u);
  EXPECT_DOUBLE_EQ(s.p50_ms, 50.0);
  EXPECT_DOUBLE_EQ(s.p99_ms, 99.0);
  EXPECT_DOUBLE_EQ(s.max_ms, 100.0);
  EXPECT_DOUBLE_EQ(s.mean_ms, 50.0);
  EXPECT_EQ(ev::latency_stats({}).count, 0u);
}

TEST(EvaluateRunTruthSpeed, GivenSamplesThenSpeedOfTheIntervalHoldingTheStamp) {
  // 0 -> 10 ms: 3 cm along x and 4 cm along z (5 cm in 10 ms: 5 m/s); 10 -> 30 ms: still.
  const mmeloc::evaluation::Trajectory t{{0, {0, 0, 1}}, {10'000'000, {0.03, 0, 1.04}},
                                         {30'000'000, {0.03, 0, 1.04}}};
  EXPECT_NEAR(ev::truth_speed_at(t, 4'000'000), 5.0, 1e-12);
  EXPECT_NEAR(ev::truth_speed_at(t, 0), 5.0, 1e-12);            // the first sample's interval
  EXPECT_NEAR(ev::truth_speed_at(t, 20'000'000), 0.0, 1e-12);   // the still interval
  EXPECT_NEAR(ev::truth_speed_at(t, 90'000'000), 0.0, 1e-12);   // after the span: the last one
  EXPECT_NEAR(ev::truth_speed_at(t, -5'000'000), 5.0, 1e-12);   // before it: the first one
  EXPECT_EQ(ev::truth_speed_at({{0, {0, 0, 0}}}, 0), 0.0);
}

namespace {
mmeloc::tracker::DroneMeasurement full_measurement() {
  mmeloc::tracker::DroneMeasurement m;
  m.event_stamp_ns = 1'000'000;
  m.box_cx = 640.5f;
  m.box_cy = 360.25f;
  m.radar_distance_m = 3.5;
  m.radar_direction_R = {0.0, 0.6, 0.8};
  m.radar_translation_E = {0.01, 0.0, -0.02};
  m.radar_stamp_ns = 995'000;
  m.flags = tf::kEventValid | tf::kRadarValid | tf::kTranslationValid;
  return m;
}
}  // namespace

TEST(EvaluateRunMeasurementFromTracker, GivenEveryModalityThenEveryFieldCarriedOver) {
  const auto m = ev::measurement_from_tracker(full_measurement());
  ASSERT_TRUE(m);
  EXPECT_EQ(m->stamp_ns, 1'000'000);
  EXPECT_TRUE(m->has_event);
  EXPECT_DOUBLE_EQ(m->x_px.x(), 640.5);
  EXPECT_DOUBLE_EQ(m->x_px.y(), 360.25);
  EXPECT_TRUE(m->has_radar);
  EXPECT_DOUBLE_EQ(m->D_m, 3.5);
  EXPECT_NEAR(m->v_R.y(), 0.6, 1e-12);
  EXPECT_TRUE(m->has_U);
  EXPECT_DOUBLE_EQ(m->U_E.z(), -0.02);
  EXPECT_EQ(m->radar_stamp_ns, 995'000);
}

TEST(EvaluateRunMeasurementFromTracker, GivenStaleFlagsThenThoseModalitiesDropped) {
  auto d = full_measurement();
  d.flags |= tf::kEventStale | tf::kRadarStale;
  const auto m = ev::measurement_from_tracker(d);
  ASSERT_TRUE(m);
  EXPECT_FALSE(m->has_event);
  EXPECT_FALSE(m->has_radar);
  EXPECT_FALSE(m->has_U);
}

TEST(EvaluateRunMeasurementFromTracker, GivenANonUnitDirectionThenNormalisedOrSkipped) {
  auto d = full_measurement();
  d.radar_direction_R = {0.0, 0.0, 1.2};
  const auto m = ev::measurement_from_tracker(d);
  ASSERT_TRUE(m);
  EXPECT_DOUBLE_EQ(m->v_R.z(), 1.0);
  d.radar_direction_R = {0.0, 0.0, 2.0};  // outside [0.5, 1.5]: corrupt
  EXPECT_FALSE(ev::measurement_from_tracker(d));
}

TEST(EvaluateRunMeasurementFromTracker, GivenANanOrAbsurdValueThenSkipped) {
  auto d = full_measurement();
  d.radar_distance_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(ev::measurement_from_tracker(d));
  d = full_measurement();
  d.box_cx = 1e6f;
  EXPECT_FALSE(ev::measurement_from_tracker(d));
  d = full_measurement();
  d.event_stamp_ns = 0;
  EXPECT_FALSE(ev::measurement_from_tracker(d));
  // An invalid modality's fields are not looked at.
  d = full_measurement();
  d.flags = tf::kEventValid;
  d.radar_distance_m = std::numeric_limits<double>::quiet_NaN();
  const auto m = ev::measurement_from_tracker(d);
  ASSERT_TRUE(m);
  EXPECT_FALSE(m->has_radar);
}

// A few seconds of the indoor default, twice: mmE-Loc locates the drone within a generous bound
// (a regression that breaks localisation fails here), and every count, position and error is
// the same in both runs.
TEST(EvaluateRunEndToEnd, GivenTheIndoorDefaultThenMmeLocLocatesTheDroneAndRepeatsExactly) {
  ev::RunOptions o;
  o.scenario_file = "config/scenarios/indoor_default.yaml";
  o.seconds = 1.5;
  o.methods = {"mmeloc", "radar-only"};
  o.cct_stats = false;
  const ev::RunResult a = ev::run(o);
  const ev::RunResult b = ev::run(o);

  const ev::MethodResult* m = a.find("mmeloc");
  ASSERT_NE(m, nullptr);
  EXPECT_GT(a.measurements, 0u);
  // At least the 150 Hz a flight controller needs (paper §1), over the whole span.
  EXPECT_GT(m->updates_per_s, 150.0);
  EXPECT_LT(m->error.mean, 0.3);
  EXPECT_EQ(m->unaligned, 0u);
  ASSERT_NE(a.find("radar-only"), nullptr);
  // The scored outputs carry the truth's speed: the indoor default flies at medium speed
  // (paper Fig. 21: 0.5-1 m/s), never faster than 2 m/s.
  double speed_sum = 0.0;
  for (const auto& o : m->track) {
    ASSERT_TRUE(o.speed_mps >= 0.0 && o.speed_mps < 2.0) << o.speed_mps;
    speed_sum += o.speed_mps;
  }
  EXPECT_GT(speed_sum / static_cast<double>(m->track.size()), 0.1);

  EXPECT_EQ(a.slices, b.slices);
  EXPECT_EQ(a.events, b.events);
  EXPECT_EQ(a.scans, b.scans);
  EXPECT_EQ(a.measurements, b.measurements);
  ASSERT_EQ(a.methods.size(), b.methods.size());
  for (std::size_t k = 0; k < a.methods.size(); ++k) {
    const auto& x = a.methods[k];
    const auto& y = b.methods[k];
    EXPECT_EQ(x.outputs, y.outputs) << x.method;
    EXPECT_EQ(x.scored, y.scored) << x.method;
    EXPECT_EQ(x.error.mean, y.error.mean) << x.method;
    EXPECT_EQ(x.error.max, y.error.max) << x.method;
    ASSERT_EQ(x.track.size(), y.track.size()) << x.method;
    for (std::size_t i = 0; i < x.track.size(); ++i) {
      ASSERT_EQ(x.track[i].stamp_ns, y.track[i].stamp_ns);
      ASSERT_EQ(x.track[i].p_W, y.track[i].p_W) << x.method << " output " << i;
    }
  }

  // The JSON carries the documented names.
  const nlohmann::json j = ev::results_json({a});
  ASSERT_EQ(j.at("runs").size(), 1u);
  const auto& mj = j.at("runs").at(0).at("methods").at("mmeloc");
  for (const char* key :
       {"mean_error_m", "median_error_m", "p90_error_m", "max_error_m", "updates_per_s",
        "latency_p50_ms", "latency_p99_ms", "cpu_cores", "rss_mb"}) {
    EXPECT_TRUE(mj.contains(key)) << key;
  }
  EXPECT_EQ(mj.at("mean_error_m").get<double>(), m->error.mean);
}

// A far pass (6.2-7 m, distance_far): the drone crosses above the radar, its radial speed in the
// zero-Doppler bin with the hall's walls at its range, which used to hide it from the radar
// (precision 0.4 %, mmE-Loc 1.41 m). The moving-target pass finds it: 2 s in view, mmE-Loc at most
// the 0.08 m robustness goal, at the tracker's full rate.
namespace {
// mmE-Loc alone on the first 2 s of `scenario` with the drone in view.
ev::MethodResult mmeloc_in_view(const std::string& scenario) {
  ev::RunOptions o;
  o.scenario_file = "config/scenarios/" + scenario + ".yaml";
  o.seconds = 2.0;
  o.in_view_margin_px = 50.0;
  o.methods = {"mmeloc"};
  o.cct_stats = false;
  const ev::RunResult r = ev::run(o);
  EXPECT_TRUE(r.in_view) << scenario;
  const ev::MethodResult* m = r.find("mmeloc");
  return m != nullptr ? *m : ev::MethodResult{};
}
}  // namespace

TEST(EvaluateRunEndToEnd, GivenTheFarPassThenMmeLocLocatesTheDroneWithin8Centimetres) {
  const ev::MethodResult m = mmeloc_in_view("distance_far");
  ASSERT_GT(m.scored, 0u);
  EXPECT_LE(m.error.mean, 0.08);
  EXPECT_LE(m.error.p90, 0.15);
  EXPECT_GT(m.updates_per_s, 900.0);
}

// Moderate rain (4 mm/h, 3.6 Mev/s of drops streaking across the image beside the drone's own
// events): 2 s in view, mmE-Loc within the 0.08 m robustness goal, acquired within 0.4 s and
// then located at the tracker's full rate.
TEST(EvaluateRunEndToEnd, GivenModerateRainThenMmeLocLocatesTheDroneWithin8Centimetres) {
  const ev::MethodResult m = mmeloc_in_view("rain");
  ASSERT_GT(m.scored, 0u);
  EXPECT_LE(m.error.mean, 0.08);
  EXPECT_GT(m.updates_per_s, 800.0);
}

// The two baselines added for Figs. 13 and 23 on a second of the indoor default with the drone in
// view: EventDodge-D (a second simulated camera, triangulated) and GAJO without CCT locate the
// drone, and a method's results do not depend on which other methods run beside it (each has its
// own state; the shared CCT is the same).
TEST(EvaluateRunEndToEnd, GivenStereoAndNoCctAblationThenEachLocatesAloneAsInCompany) {
  ev::RunOptions o;
  o.scenario_file = "config/scenarios/indoor_default.yaml";
  o.seconds = 1.0;
  o.in_view_margin_px = 50.0;
  o.cct_stats = false;
  o.methods = {"mmeloc", "gajo-no-cct", "event-mono", "event-stereo"};
  const ev::RunResult all = ev::run(o);
  o.methods = {"event-stereo"};
  const ev::RunResult stereo = ev::run(o);
  o.methods = {"gajo-no-cct"};
  const ev::RunResult no_cct = ev::run(o);
  ASSERT_TRUE(all.in_view);

  const ev::MethodResult* s = all.find("event-stereo");
  ASSERT_NE(s, nullptr);
  EXPECT_GT(s->scored, 500u);  // a box in both cameras in most of the 1000 slices
  EXPECT_LT(s->error.mean, 0.3);
  EXPECT_EQ(s->latency.count, s->outputs);  // every stereo output is timed
  EXPECT_FALSE(ev::uses_cct("gajo-no-cct"));
  EXPECT_TRUE(ev::uses_cct("event-stereo"));

  const ev::MethodResult* g = all.find("gajo-no-cct");
  ASSERT_NE(g, nullptr);
  EXPECT_GT(g->scored, 100u);
  EXPECT_TRUE(std::isfinite(g->error.mean));

  for (const auto& [alone, name] : {std::pair{&stereo, "event-stereo"}, {&no_cct, "gajo-no-cct"}}) {
    const ev::MethodResult* a = alone->find(name);
    const ev::MethodResult* b = all.find(name);
    ASSERT_NE(a, nullptr);
    ASSERT_EQ(a->track.size(), b->track.size()) << name;
    for (std::size_t i = 0; i < a->track.size(); ++i) {
      ASSERT_EQ(a->track[i].stamp_ns, b->track[i].stamp_ns) << name;
      ASSERT_EQ(a->track[i].p_W, b->track[i].p_W) << name << " output " << i;
    }
  }
  // Without CCT no measurement comes from the tracker.
  EXPECT_EQ(no_cct.measurements, 0u);
}

TEST(EvaluateRunEndToEnd, GivenACalibrationWithoutSecondCameraThenStereoIsRefusedWithTheReason) {
  // The shipped calibration up to its second_camera section.
  std::ifstream in("config/calibration/pad_default.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const auto pos = text.find("second_camera:");
  ASSERT_NE(pos, std::string::npos);
  text.resize(pos);
  const std::string path = ::testing::TempDir() + "/one_camera.yaml";
  std::ofstream(path) << text;

  ev::RunOptions o;
  o.seconds = 0.05;
  o.cct_stats = false;
  o.calibration = path;
  o.methods = {"event-stereo"};
  try {
    ev::run(o);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("second camera"), std::string::npos) << e.what();
  }
  o.methods = {"event-mono"};  // one camera is enough for the others
  EXPECT_NO_THROW(ev::run(o));
}
