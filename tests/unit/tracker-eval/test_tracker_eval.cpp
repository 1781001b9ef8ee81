// CCT (paper §4.1) on the shipped scenarios, judged against the simulators' ground truth: the
// per-event and per-point labels of the simulated event camera and radar, and the true drone
// position projected through the calibration. The figures are the paper's (Fig. 2c, §6.3, Fig. 24).
#include <gtest/gtest.h>

#include <algorithm>

#include "mmeloc/tracker_eval/evaluation.hpp"

namespace te = mmeloc::tracker_eval;

namespace {

te::EvalResult run(const std::string& scenario, double seconds, double start_s) {
  te::EvalOptions o;
  o.scenario_file = "config/scenarios/" + scenario + ".yaml";
  o.seconds = seconds;
  o.start_s = start_s;
  const te::EvalResult r = te::evaluate(o);
  std::printf("%s from %.2f s\n%s", scenario.c_str(), start_s, te::format_report(r).c_str());
  return r;
}

// The first window of `seconds` in which the drone's true centre stays 100 px inside the image
// (the zigzag takes it beyond the field of view at the ends of its legs), from the world alone.
te::EvalResult run_in_view(const std::string& scenario, double seconds) {
  te::EvalOptions o;
  o.scenario_file = "config/scenarios/" + scenario + ".yaml";
  const double t0 = te::find_in_view_window(o, seconds, 100.0, 0.0, 20.0);
  EXPECT_GE(t0, 0.0) << scenario;
  return run(scenario, seconds, std::max(0.0, t0));
}

void expect_filtering_figures(const te::EvalResult& r) {
  // Paper Fig. 2c (noise filtering) and §6.3 (drone identification), both >= 90 %.
  for (const auto* c : {&r.event_confusion, &r.radar_confusion}) {
    const char* what = c == &r.event_confusion ? "events" : "radar points";
    EXPECT_GT(c->drone_kept, 0u) << what;
    EXPECT_GE(c->filter_recall(), 0.90) << what;
    EXPECT_GE(c->filter_precision(), 0.90) << what;
    EXPECT_GE(c->drone_recall(), 0.90) << what;
    EXPECT_GE(c->drone_precision(), 0.90) << what;
  }
}

// The window around the closest image approach of a distractor of `kind` to the drone, among
// those whose window [t - lead, t - lead + 1.6 s] keeps the drone's centre in the image (so the
// drone's track is acquired before the distractor comes), from the world alone.
double encounter_start(const std::string& scenario, const std::string& kind, double lead_s) {
  te::EvalOptions o;
  o.scenario_file = "config/scenarios/" + scenario + ".yaml";
  const auto list = te::encounters(o, 0.5, 22.0);
  auto it = list.end();
  for (double lead : {lead_s, 0.6 * lead_s, 0.4 * lead_s}) {  // shorter leads if need be
    it = std::find_if(list.begin(), list.end(), [&](const te::Encounter& e) {
      const double t0 = e.t_s - lead;
      return e.kind == kind && t0 >= 0.0 &&
             te::find_in_view_window(o, 1.6, 0.0, t0, t0 + 0.005) >= 0.0;
    });
    if (it != list.end()) {
      lead_s = lead;
      break;
    }
  }
  if (it == list.end()) {
    ADD_FAILURE() << "no " << kind << " in " << scenario;
    return 0.0;
  }
  std::printf("%s: %s %d closest %.1f px from the drone at %.2f s\n", scenario.c_str(),
              kind.c_str(), it->id, it->distance_px, it->t_s);
  return std::max(0.0, it->t_s - lead_s);
}

// The landing track never sits on another object: no measurement's box holds more events of a
// distractor than of the drone, or neither the drone's events nor its true centre.
void expect_landing_track_stays_on_the_drone(const te::EvalResult& r) {
  EXPECT_GT(r.measured_slices, 0u);
  EXPECT_EQ(r.wrong_object_slices, 0u);
  EXPECT_EQ(r.off_target_slices, 0u);
}

void expect_one_landing_id(const te::EvalResult& r) {
  EXPECT_EQ(r.id_switches, 0u);
  EXPECT_EQ(r.landing_ids.size(), 1u);
}

void expect_identification_figures(const te::EvalResult& r) {
  // §6.3 drone identification >= 90 % for both modalities (Fig. 24's goal on every airframe).
  for (const auto* c : {&r.event_confusion, &r.radar_confusion}) {
    const char* what = c == &r.event_confusion ? "events" : "radar points";
    EXPECT_GE(c->drone_recall(), 0.90) << what;
    EXPECT_GE(c->drone_precision(), 0.90) << what;
  }
}

}  // namespace

TEST(ConfusionCounts, GivenHandCountsThenRecallAndPrecisionFollowTheirDefinitions) {
  te::Confusion c;
  c.drone_kept = 90;
  c.drone_removed = 10;
  c.background_kept = 5;
  c.background_removed = 45;
  EXPECT_DOUBLE_EQ(c.filter_recall(), 45.0 / 50.0);     // background removed / background
  EXPECT_DOUBLE_EQ(c.filter_precision(), 45.0 / 55.0);  // background removed / removed
  EXPECT_DOUBLE_EQ(c.drone_recall(), 90.0 / 100.0);     // drone kept / drone
  EXPECT_DOUBLE_EQ(c.drone_precision(), 90.0 / 95.0);   // drone kept / kept
  const te::Distribution d = te::distribution({4.0, 1.0, 3.0, 2.0, 5.0});
  EXPECT_DOUBLE_EQ(d.median, 3.0);
  EXPECT_DOUBLE_EQ(d.p90, 4.6);
  EXPECT_DOUBLE_EQ(d.max, 5.0);
}

// GIVEN the indoor default (Mini 3 Pro zigzag at 3-4 m, mesh, ~31 radar points per frame)
// WHEN 2 s go through both simulators and CCT
// THEN >= 90 % recall and precision for events and radar points, box centre within 3 px median
// (2 s from the first window in which the drone stays in view)
TEST(TrackerEval, GivenIndoorDefaultThenDroneEventsAndPointsAndBoxCentreMeetTheFigures) {
  const te::EvalResult r = run_in_view("indoor_default", 2.0);
  expect_filtering_figures(r);
  EXPECT_LE(r.box_error_px.median, 3.0);
  EXPECT_GE(r.tracked_fraction(), 0.95);
  expect_landing_track_stays_on_the_drone(r);
  expect_one_landing_id(r);
}

// GIVEN the outdoor default (M30T at 5-6 m against a 20000 lx overcast sky, the real airframe's
//       rotor geometry; ~45 M ev/s, 99.5 % of them the drone's: its dark blades against the sky
//       are the scene's only contrast, background activity ~0.1 Hz/px in daylight)
// WHEN 1.3 s go through both simulators and CCT (1 s after the warm-up; a longer window costs
//      seconds of simulation per second at this rate)
// THEN >= 90 % recall and precision for events and radar points, both readings.
// Fig. 2c precision (background removed / removed) is a thin figure here: ~13 background radar
// points in the window against ~900 drone points, so two drone points removed would bring it
// under 90 %; hence the §6.3 drone recall of the points is asked to be >= 99 % as well.
TEST(TrackerEval, GivenOutdoorDefaultThenDroneEventsAndPointsMeetTheFigures) {
  const te::EvalResult r = run_in_view("outdoor_default", 1.3);
  expect_filtering_figures(r);
  EXPECT_GE(r.radar_confusion.drone_recall(), 0.99);
  EXPECT_GE(r.tracked_fraction(), 0.95);
  expect_landing_track_stays_on_the_drone(r);
  expect_one_landing_id(r);
}

// GIVEN half the drone hidden by an occluder  THEN still tracked in >= 95 % of slices
TEST(TrackerEval, GivenFiftyPercentOcclusionThenTrackedInAtLeast95PercentOfSlices) {
  const te::EvalResult r = run_in_view("occlusion_50", 2.0);
  // Acquired within the warm-up: the two visible rotors score as a pair even when fragments of
  // a disc come with them (0.07 s to the first measurement; 0.06 s unoccluded).
  EXPECT_GE(r.first_measurement_s, 0.0);
  EXPECT_LT(r.first_measurement_s, 0.3);
  EXPECT_GE(r.tracked_fraction(), 0.95);
  EXPECT_GE(r.tracked_fraction_since_acquisition(), 0.95);
  expect_landing_track_stays_on_the_drone(r);
  expect_one_landing_id(r);
}

// GIVEN thrown balls, a bird, a blinking light and a shadow, each evaluated over its closest
// approach to the drone in the image  THEN the landing track never moves onto it
// background_light's balls never pass the drone while it stays in view for the window above:
// the first 2 s window with the drone in view and a ball in flight instead.
TEST(TrackerEval, GivenBallsInBackgroundLightThenTheLandingTrackStaysOnTheDrone) {
  te::EvalOptions o;
  o.scenario_file = "config/scenarios/background_light.yaml";
  double t0 = -1.0;
  for (double from = 0.0; from < 20.0 && t0 < 0.0; from += 0.5) {
    const double t = te::find_in_view_window(o, 2.0, 0.0, from, 20.0);
    if (t < 0.0) break;
    const auto list = te::encounters(o, t, t + 2.0);
    if (std::any_of(list.begin(), list.end(),
                    [](const te::Encounter& e) { return e.kind == "tennis_ball"; })) {
      t0 = t;
      std::printf("background_light: ball %d closest %.1f px from the drone at %.2f s\n",
                  list.front().id, list.front().distance_px, list.front().t_s);
    }
    from = std::max(from, t);
  }
  ASSERT_GE(t0, 0.0);
  expect_landing_track_stays_on_the_drone(run("background_light", 2.0, t0));
}

TEST(TrackerEval, GivenBallsInBackgroundSevereThenTheLandingTrackStaysOnTheDrone) {
  const double t0 = encounter_start("background_severe", "football", 1.0);
  expect_landing_track_stays_on_the_drone(run("background_severe", 1.6, t0));
}

TEST(TrackerEval, GivenABirdThenTheLandingTrackStaysOnTheDrone) {
  const double t0 = encounter_start("distractors_all", "bird", 1.0);
  expect_landing_track_stays_on_the_drone(run("distractors_all", 1.6, t0));
}

TEST(TrackerEval, GivenABlinkingLightThenTheLandingTrackStaysOnTheDrone) {
  const double t0 = encounter_start("distractors_all", "blinking_light", 1.0);
  expect_landing_track_stays_on_the_drone(run("distractors_all", 1.6, t0));
}

TEST(TrackerEval, GivenAShadowEdgeThenTheLandingTrackStaysOnTheDrone) {
  const double t0 = encounter_start("distractors_all", "shadow", 1.0);
  expect_landing_track_stays_on_the_drone(run("distractors_all", 1.6, t0));
}

// GIVEN a second drone hovering beside the area (outside the image: seen by the radar only)
// THEN the landing one keeps one track id
TEST(TrackerEval, GivenASecondDroneHoveringThenTheLandingDroneKeepsItsId) {
  const te::EvalResult r = run_in_view("multi_drone", 2.0);
  expect_landing_track_stays_on_the_drone(r);
  expect_one_landing_id(r);
  EXPECT_GE(r.tracked_fraction(), 0.95);
}

// GIVEN a second drone hovering in view (a Mavic 2 over the area's corner, 0.2 m above the
//       landing drone's altitude band) while the landing one flies its zigzag
// WHEN 2 s go through both simulators and CCT
// THEN both are seen as drones (the hovering one has a non-landing drone track over its true
//      image), the landing one keeps one id, and every measurement names it (its box on the
//      landing drone, never holding mostly the hovering one's events)
TEST(TrackerEval, GivenASecondDroneHoveringInViewThenBothAreTrackedAndTheLandingOneKeepsItsId) {
  const te::EvalResult r = run_in_view("multi_drone_in_view", 2.0);
  EXPECT_GE(r.other_drone_visible_slices, r.eval_slices);  // in view throughout
  EXPECT_GE(static_cast<double>(r.other_drone_tracked_slices),
            0.8 * static_cast<double>(r.other_drone_visible_slices));
  expect_landing_track_stays_on_the_drone(r);
  expect_one_landing_id(r);
  EXPECT_GE(r.tracked_fraction(), 0.95);
  EXPECT_EQ(r.measured_slices, r.tracked_slices);
}

// GIVEN the indoor default with bad input in every packet and scan (a pixel out of range, an
//       event 10 ms back in time, a NaN point, a 100 m/s Doppler), and the radar stopping after
//       1 s
// WHEN 2 s go through CCT
// THEN every bad datum is counted and skipped, the drone stays tracked throughout, and once the
//      radar has been silent for its timeout every measurement says so (events-only tracking)
TEST(TrackerEval, GivenBadInputAndTheRadarStoppingThenCountedSkippedAndTrackedOnEventsAlone) {
  te::EvalOptions o;
  o.scenario_file = "config/scenarios/indoor_default.yaml";
  o.seconds = 2.0;
  o.start_s = std::max(0.0, te::find_in_view_window(o, o.seconds, 100.0, 0.0, 20.0));
  o.inject_bad_input = true;
  o.radar_stop_s = 1.0;
  const te::EvalResult r = te::evaluate(o);
  std::printf("%s", te::format_report(r).c_str());
  EXPECT_EQ(r.injected_events, 2 * r.slices);
  EXPECT_EQ(r.events_invalid, r.injected_events);
  EXPECT_GT(r.injected_points, 0u);
  EXPECT_EQ(r.radar_points_invalid, r.injected_points);
  EXPECT_GE(r.tracked_fraction(), 0.95);
  EXPECT_GT(r.silent_visible_slices, 500u);
  EXPECT_GE(static_cast<double>(r.silent_tracked_slices), 0.95 * r.silent_visible_slices);
  EXPECT_GE(r.silent_flagged_measurements, r.silent_tracked_slices);
  expect_one_landing_id(r);
}

// GIVEN descent_landing's Mini 3 Pro hovering before its descent, whose front and rear rotor
//       pairs the grid detection sees as two bands with the quiet body between them (gap 1.4
//       band thicknesses, beyond merge_gap_ratio)
// THEN one whole-airframe box: its centre within 3 px of the drone's true image centre (on one
//      rotor pair it was 39 px off), the events and points of both pairs the landing drone's
TEST(TrackerEval, GivenADroneSeenAsTwoRotorBandsThenTheBoxCoversTheWholeAirframe) {
  const te::EvalResult r = run_in_view("descent_landing", 2.0);
  EXPECT_LE(r.box_error_px.median, 3.0);
  EXPECT_GE(r.tracked_fraction(), 0.95);
  expect_identification_figures(r);
  expect_landing_track_stays_on_the_drone(r);
  expect_one_landing_id(r);
}

// GIVEN a Mini 3 Pro in bright light (1000 lx), whose discs' events reach the full blade span so
//       that each rotor pair is one propeller-bin cluster, near the image's right edge (10.6 s)
// THEN the events alone show it a drone within 0.3 s, before the radar target's 0.5 s
//      confirmation could (the symmetry test mirrors the clusters' centroids, the pairs' midpoints)
TEST(TrackerEval, GivenRotorPairsMergedInBrightLightThenTheDroneIsFoundFromItsEvents) {
  const te::EvalResult r = run("illumination_light", 1.0, 10.61);
  ASSERT_GE(r.first_measurement_s, 0.0);
  EXPECT_LT(r.first_measurement_s, 0.3);
  EXPECT_EQ(r.measurements_radar_acquired, 0u);
  EXPECT_GE(r.tracked_fraction(), 0.95);
}

// GIVEN large airframes on the indoor default trajectory: the 0.6 m Holybro X500 and the 1.35 m
//       eight-rotor S1000 (a 480 px box at 3 m whose cone holds the ceiling mesh and walls)
// THEN events and radar points identified at >= 90 % recall and precision, tracked throughout
TEST(TrackerEval, GivenAFourAndAnEightRotorLargeAirframeThenIdentifiedAndTracked) {
  for (const char* scenario : {"drone_x500", "drone_s1000_octo"}) {
    SCOPED_TRACE(scenario);
    const te::EvalResult r = run_in_view(scenario, 2.0);
    expect_identification_figures(r);
    EXPECT_GE(r.tracked_fraction(), 0.95);
    expect_landing_track_stays_on_the_drone(r);
    expect_one_landing_id(r);
  }
}
