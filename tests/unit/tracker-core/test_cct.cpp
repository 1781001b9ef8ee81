// GIVEN a synthetic scene (quadcopters with spinning rotors, balls, background noise, radar
// points with clutter and multipath ghosts; the truth known here) WHEN run through CCT THEN the
// landing drone is measured with the right box, range and direction, noise boxes and clutter
// points are dropped, several drones keep their own ids with the descending one chosen, and bad
// input or a silent modality is counted, skipped and flagged.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "mmeloc/tracker/cct.hpp"
#include "scene.hpp"

using mmeloc::tracker::DroneMeasurement;
using mmeloc::tracker::EventRegion;
using mmeloc::tracker::ObjectTrack;
using mmeloc::tracker::PointDecision;
using mmeloc::tracker::test::Scene;
using mmeloc::tracker::test::SimBall;
using mmeloc::tracker::test::SimDrone;
namespace flags = mmeloc::tracker::flags;

namespace {
SimDrone drone_at(double x, double y, double z) {
  SimDrone d;
  d.p0_E = {x, y, z};
  return d;
}
}  // namespace

TEST(Cct, GivenOneMovingDroneWithRadarWhenTrackedThenMeasuredWithItsBoxRangeAndTranslation) {
  Scene scene;
  SimDrone d = drone_at(-0.3, 0.2, 4.0);
  d.v_E = {0.3, 0.0, 0.0};  // [m/s] 0.3 m/s lateral: 110 px/s, 1.5 mm per scan
  scene.drones = {d};
  std::vector<DroneMeasurement> ms;
  scene.on_slice = [&](std::int64_t, const std::optional<DroneMeasurement>& m) {
    if (m) ms.push_back(*m);
  };
  scene.run(0.1);
  ASSERT_FALSE(ms.empty()) << "a single drone is measured within 100 ms";
  ms.clear();
  scene.run(0.3);
  ASSERT_EQ(ms.size(), 300u) << "one measurement per slice once the drone is established";

  const auto& cam = scene.camera();
  std::set<std::uint32_t> ids;
  int with_translation = 0;
  for (const DroneMeasurement& m : ms) {
    ids.insert(m.track_id);
    const double t = Scene::scene_time(m.event_stamp_ns);
    EXPECT_TRUE(m.flags & flags::kEventValid);
    EXPECT_TRUE(m.flags & flags::kRadarValid);
    EXPECT_FALSE(m.flags & (flags::kRadarStale | flags::kEventStale | flags::kRadarSilent));
    // Box centre: the window of c_dt = 5 ms lags by half of it (110 px/s x 2.5 ms = 0.3 px).
    const Eigen::Vector2d truth = *cam.project(d.at(t));
    EXPECT_NEAR(m.box_cx, truth.x(), 3.0);
    EXPECT_NEAR(m.box_cy, truth.y(), 3.0);
    // Box: hubs +-0.08 / +-0.0725 m plus the 0.06 m discs at 4 m: (0.28, 0.265) m x 368 px/m.
    EXPECT_NEAR(m.box_width, 0.28 * 1471.9 / 4.0, 6.0);
    EXPECT_NEAR(m.box_height, 0.265 * 1471.9 / 4.0, 6.0);
    // Radar: the three scatterers (the ghost 1.2 m behind is not the drone's).
    EXPECT_EQ(m.radar_point_count, 3u);
    // Scans arrive when their stamp has passed: a slice uses one at most one period old.
    const double ts = Scene::scene_time(m.radar_stamp_ns);
    EXPECT_GE(t - ts, 0.0);
    EXPECT_LE(t - ts, 0.005 + 1e-9);
    const Eigen::Vector3d centroid = d.at(ts) + Eigen::Vector3d(0.0, 0.01, 0.02 / 3.0);
    EXPECT_NEAR((m.radar_point_E - centroid).norm(), 0.0, 1e-4);
    const Eigen::Vector3d p_R = scene.calibration().T_ER.inverse() * d.at(ts);
    EXPECT_NEAR(m.radar_distance_m, p_R.norm(), 0.03);  // median of the three ranges
    EXPECT_NEAR(m.radar_direction_R.dot(p_R.normalized()), 1.0, 1e-4);
    EXPECT_NEAR(m.p_E.z(), centroid.z(), 0.02);
    if (m.flags & flags::kTranslationValid) {
      ++with_translation;
      // Eq. 5: U_E = P_E^k - P_E^{k-1} = v * 5 ms.
      EXPECT_NEAR(m.radar_translation_E.x(), 0.3 * 0.005, 1e-4);
      EXPECT_NEAR(m.radar_translation_E.y(), 0.0, 1e-4);
      EXPECT_NEAR(m.radar_translation_E.z(), 0.0, 1e-4);
    }
    EXPECT_GT(m.micro_motion_score, 0.5f);
    EXPECT_GT(m.symmetry_score, 0.5f);
    EXPECT_GT(m.confidence, 0.5f);
  }
  EXPECT_EQ(ids.size(), 1u) << "a stable track id";
  EXPECT_EQ(with_translation, 300);

  // Per-event decisions: events in the box are the drone's, the noise outside is not.
  const auto decisions = scene.cct().event_decisions();
  const auto& events = scene.last_events();
  ASSERT_EQ(decisions.size(), events.size());
  const DroneMeasurement& last = ms.back();
  std::size_t drone_kept = 0;
  for (std::size_t i = 0; i < events.size(); ++i) {
    // Clearly outside the box (a pixel of margin for the float box in the measurement).
    const bool outside = std::abs(events[i].x - last.box_cx) > 0.5 * last.box_width + 1.0 ||
                         std::abs(events[i].y - last.box_cy) > 0.5 * last.box_height + 1.0;
    if (outside) {
      EXPECT_EQ(decisions[i].region(), EventRegion::kNone);
    }
    if (decisions[i].kept_as_drone()) ++drone_kept;
  }
  EXPECT_GT(drone_kept, events.size() / 2);  // the rotors dominate the 1 ms slice

  // Per-point decisions of the last scan: the drone's three, the ghost and the clutter dropped.
  const auto* pd = scene.cct().radar_decisions();
  ASSERT_NE(pd, nullptr);
  ASSERT_EQ(pd->decisions.size(), 5u);  // 3 scatterers, ghost, clutter
  EXPECT_EQ(pd->decisions[0], PointDecision::kLandingDrone);
  EXPECT_EQ(pd->decisions[1], PointDecision::kLandingDrone);
  EXPECT_EQ(pd->decisions[2], PointDecision::kLandingDrone);
  EXPECT_EQ(pd->decisions[3], PointDecision::kClutter);
  EXPECT_EQ(pd->decisions[4], PointDecision::kClutter);
  EXPECT_EQ(pd->track_ids[0], last.track_id);

  // The track list names it.
  const auto& tracks = scene.cct().tracks();
  const auto it = std::find_if(tracks.begin(), tracks.end(),
                               [&](const ObjectTrack& o) { return o.id == last.track_id; });
  ASSERT_NE(it, tracks.end());
  EXPECT_TRUE(it->is_drone && it->is_landing && it->radar_supported);
  EXPECT_NEAR(it->velocity_px_s.x(), 0.3 * 1471.9 / 4.0, 15.0);  // 110 px/s
  EXPECT_NEAR(it->lateral_speed_mps, 0.3, 0.05);
  EXPECT_EQ(it->rotor_count, 4);
  EXPECT_EQ(scene.cct().counters().events_out_of_range, 0u);
}

TEST(Cct, GivenADroneLikeBoxWithoutAnyRadarEchoWhenTrackedThenDroppedAsNoise) {
  Scene scene;
  SimDrone d = drone_at(0.2, -0.1, 3.5);
  d.radar_echo = false;  // e.g. a drone's reflection on a window: light but no echo
  scene.drones = {d};
  int measurements = 0;
  scene.on_slice = [&](std::int64_t, const std::optional<DroneMeasurement>& m) {
    measurements += m.has_value();
  };
  scene.run(0.3);
  EXPECT_EQ(measurements, 0);
  ASSERT_FALSE(scene.cct().tracks().empty());
  for (const ObjectTrack& o : scene.cct().tracks()) {
    EXPECT_FALSE(o.radar_supported);
    EXPECT_FALSE(o.is_drone);
  }
  EXPECT_GT(scene.cct().counters().boxes_without_radar, 0u);
  // The clutter point is supported by no box.
  const auto* pd = scene.cct().radar_decisions();
  ASSERT_NE(pd, nullptr);
  ASSERT_EQ(pd->decisions.size(), 1u);
  EXPECT_EQ(pd->decisions[0], PointDecision::kClutter);
}

TEST(Cct, GivenTheCeilingBehindTheDroneFoundFirstThenTheRangeMovesToTheNearerDroneOnceItIsSeen) {
  // GIVEN a drone 4 m up whose echo the first scans miss (walls at its range hide it until the
  // radar has learned the static scene) and a static reflector 2.5 m behind it on its ray
  Scene scene;
  SimDrone d = drone_at(0.3, -0.2, 4.0);
  d.radar_echo = false;
  scene.drones = {d};
  scene.multipath_ghost = false;
  scene.clutter_E = {d.p0_E * (6.5 / d.p0_E.norm())};
  std::vector<std::pair<std::int64_t, DroneMeasurement>> ms;
  scene.on_slice = [&](std::int64_t t, const std::optional<DroneMeasurement>& m) {
    if (m) ms.emplace_back(t, *m);
  };
  scene.run(0.2);
  // the box is supported by the only return in its cone: the range is the ceiling's
  ASSERT_FALSE(ms.empty());
  EXPECT_NEAR(ms.back().second.radar_distance_m, 6.5, 0.1);
  // WHEN the drone's echo comes
  const std::int64_t echo_ns = scene.now_ns();
  scene.drones[0].radar_echo = true;
  ms.clear();
  scene.run(0.4);
  // THEN within nearer_return_age_s (0.1 s) and a few scans the range is the drone's, and stays
  const double drone_range = d.p0_E.norm();
  int late = 0;
  for (const auto& [t, m] : ms) {
    if (t - echo_ns < 150'000'000) continue;
    ++late;
    EXPECT_NEAR(m.radar_distance_m, drone_range, 0.15) << 1e-9 * static_cast<double>(t - echo_ns);
  }
  EXPECT_GT(late, 200);
  EXPECT_GE(scene.cct().counters().range_priors_moved_nearer, 1u);
}

TEST(Cct, GivenNoRadarAtAllWhenTrackedThenEventsOnlyMeasurementsSaySo) {
  Scene scene;
  scene.radar_on = false;
  scene.drones = {drone_at(0.0, 0.0, 4.0)};
  std::optional<DroneMeasurement> last;
  int measurements = 0;
  scene.on_slice = [&](std::int64_t, const std::optional<DroneMeasurement>& m) {
    if (m) {
      last = m;
      ++measurements;
    }
  };
  scene.run(0.3);
  ASSERT_GT(measurements, 200);
  EXPECT_TRUE(last->flags & flags::kEventValid);
  EXPECT_TRUE(last->flags & flags::kRadarSilent);
  EXPECT_TRUE(last->flags & flags::kRadarStale);
  EXPECT_FALSE(last->flags & flags::kRadarValid);
  EXPECT_EQ(last->radar_point_count, 0u);
  EXPECT_FLOAT_EQ(last->association_score, 0.0f);
  EXPECT_EQ(scene.cct().counters().slices_without_radar, 300u);
}

TEST(Cct, GivenTwoDronesOneDescendingOneHoveringWhenTrackedThenTheDescendingOneLandsAndKeepsItsId) {
  Scene scene;
  SimDrone landing = drone_at(-0.7, 0.0, 4.0);
  landing.v_E = {0.0, 0.0, -0.5};  // [m/s] descending towards the upward-looking camera
  SimDrone hovering = drone_at(0.8, 0.1, 3.5);
  hovering.rev_per_s = 110.0;
  scene.drones = {landing, hovering};
  std::vector<DroneMeasurement> ms;
  scene.on_slice = [&](std::int64_t, const std::optional<DroneMeasurement>& m) {
    if (m) ms.push_back(*m);
  };
  scene.run(0.25);
  ms.clear();
  scene.run(0.45);
  ASSERT_EQ(ms.size(), 450u);
  const auto& cam = scene.camera();
  const std::uint32_t id = ms.front().track_id;
  for (const DroneMeasurement& m : ms) {
    ASSERT_EQ(m.track_id, id) << "the landing id never changes";
    const Eigen::Vector2d truth = *cam.project(landing.at(Scene::scene_time(m.event_stamp_ns)));
    EXPECT_NEAR(m.box_cx, truth.x(), 4.0) << "and it is the descending drone";
    EXPECT_NEAR(m.box_cy, truth.y(), 4.0);
  }
  // Both drones are drones with their own tracks; only one lands.
  int drones = 0, landings = 0;
  std::uint32_t hover_id = 0;
  for (const ObjectTrack& o : scene.cct().tracks()) {
    if (!o.is_drone) continue;
    ++drones;
    landings += o.is_landing;
    if (!o.is_landing) {
      hover_id = o.id;
      EXPECT_NEAR(o.range_rate_mps, 0.0, 0.05);
    } else {
      EXPECT_NEAR(o.range_rate_mps, -0.5, 0.05);
    }
  }
  EXPECT_EQ(drones, 2);
  EXPECT_EQ(landings, 1);
  EXPECT_NE(hover_id, id);
  EXPECT_EQ(scene.cct().landing_track_id(), id);
  // The hovering drone's radar points are kept as a drone's but not as the landing one's.
  const auto* pd = scene.cct().radar_decisions();
  ASSERT_NE(pd, nullptr);
  ASSERT_EQ(pd->decisions.size(), 9u);  // 2 x (3 + ghost) + clutter
  EXPECT_EQ(pd->decisions[0], PointDecision::kLandingDrone);
  EXPECT_EQ(pd->decisions[4], PointDecision::kHoveringDrone);
  EXPECT_EQ(pd->track_ids[4], hover_id);
}

TEST(Cct, GivenTheLandingDroneVanishesBesideAHoveringOneThenNoInstantSwitchAndTheSwitchIsFlagged) {
  // GIVEN a descending drone chosen as the landing one beside a hovering drone
  Scene scene;
  SimDrone landing = drone_at(-0.7, 0.0, 4.0);
  landing.v_E = {0.0, 0.0, -0.5};
  SimDrone hovering = drone_at(0.8, 0.1, 3.5);
  hovering.rev_per_s = 110.0;
  scene.drones = {landing, hovering};
  std::vector<std::pair<std::int64_t, DroneMeasurement>> ms;
  scene.on_slice = [&](std::int64_t t, const std::optional<DroneMeasurement>& m) {
    if (m) ms.emplace_back(t, *m);
  };
  scene.run(0.5);
  ASSERT_FALSE(ms.empty());
  const std::uint32_t landing_id = ms.back().second.track_id;
  for (const auto& [t, m] : ms) EXPECT_FALSE(m.flags & flags::kTrackSwitched);
  // WHEN the landing drone vanishes (it left the view; its events and echoes stop)
  ms.clear();
  const std::int64_t gone_ns = scene.now_ns();
  scene.drones = {hovering};
  scene.run(1.0);
  // THEN the hovering drone, known not to be the landing one, is not measured at once: only after
  // it has been the only drone for switch_slices (300 ms) after the landing track ended, and its
  // first measurement says that the track changed
  const auto& cam = scene.camera();
  const Eigen::Vector2d hover_px = *cam.project(hovering.at(0.0));
  std::optional<std::int64_t> first_hover_ns;
  int flagged = 0;
  for (const auto& [t, m] : ms) {
    if (m.track_id == landing_id) {
      EXPECT_LT(t - gone_ns, 150'000'000) << "the lost track coasts briefly, then ends";
      continue;
    }
    EXPECT_NEAR(m.box_cx, hover_px.x(), 6.0);
    EXPECT_NEAR(m.box_cy, hover_px.y(), 6.0);
    if (!first_hover_ns) {
      first_hover_ns = t;
      EXPECT_TRUE(m.flags & flags::kTrackSwitched);
    } else {
      flagged += (m.flags & flags::kTrackSwitched) != 0;
    }
  }
  ASSERT_TRUE(first_hover_ns.has_value()) << "the only drone left becomes the landing one";
  EXPECT_GE(*first_hover_ns - gone_ns, 300'000'000);
  EXPECT_EQ(flagged, 0) << "one switch, flagged once";
  EXPECT_EQ(scene.cct().counters().track_switches, 1u);
}

TEST(Cct, GivenAThrownBallWithARadarEchoWhenTrackedThenAnObjectButNotADrone) {
  Scene scene;
  SimBall ball;
  ball.p0_E = {-0.8, 0.0, 3.0};
  ball.v_E = {2.0, 0.0, 0.0};  // [m/s] ~980 px/s across the sky
  scene.balls = {ball};
  scene.drones = {drone_at(0.3, 0.3, 4.0)};
  std::set<std::uint32_t> landing_ids;
  bool saw_ball_track = false;
  scene.on_slice = [&](std::int64_t t, const std::optional<DroneMeasurement>& m) {
    if (m) landing_ids.insert(m->track_id);
    const Eigen::Vector2d bp = *scene.camera().project(ball.at(Scene::scene_time(t)));
    for (const ObjectTrack& o : scene.cct().tracks()) {
      if (std::abs(o.box.cx() - bp.x()) < 30.0 && std::abs(o.box.cy() - bp.y()) < 30.0 &&
          o.hits > 20) {
        saw_ball_track = true;
        EXPECT_FALSE(o.is_drone) << "a ball is no drone";
        EXPECT_LT(o.micro_motion_score, 0.3f);
      }
    }
  };
  scene.run(0.4);
  EXPECT_TRUE(saw_ball_track);
  EXPECT_EQ(landing_ids.size(), 1u);
}

TEST(Cct, GivenBadInputWhenFedThenCountedSkippedAndTrackingContinues) {
  Scene scene;
  scene.drones = {drone_at(0.1, 0.0, 4.0)};
  int slices = 0;
  // Each slice: an out-of-range pixel, an event 50 us back (readout order: processed), one 10 ms
  // back (skipped), one 5 ms after the slice end (skipped).
  scene.tamper_events = [&](std::int64_t end_ns, std::vector<mmeloc::tracker::test::Event>& ev) {
    ++slices;
    const std::int64_t t = end_ns / 1000 - 10;
    ev.push_back({t, 1280, 100, 1});
    ev.push_back({t, 100, 720, 0});
    ev.push_back({t - 50, 640, 360, 1});
    ev.push_back({t - 10'000, 640, 360, 1});
    ev.push_back({t + 5'000, 640, 360, 1});
  };
  // Each scan: a NaN point and one at 500 m.
  int scans = 0;
  scene.tamper_points = [&](std::vector<mmeloc::radar_driver::RadarPoint>& pts) {
    ++scans;
    mmeloc::radar_driver::RadarPoint nan_point;
    nan_point.x = std::numeric_limits<float>::quiet_NaN();
    nan_point.range = 3.0f;
    pts.push_back(nan_point);
    mmeloc::radar_driver::RadarPoint far_point;
    far_point.z = 500.0f;
    far_point.range = 500.0f;
    pts.push_back(far_point);
  };
  int measurements = 0, with_radar = 0;
  scene.on_slice = [&](std::int64_t, const std::optional<DroneMeasurement>& m) {
    if (!m) return;
    ++measurements;
    with_radar += (m->flags & flags::kRadarValid) != 0;
  };
  scene.run(0.3);
  const auto& c = scene.cct().counters();
  EXPECT_EQ(c.events_out_of_range, 2u * static_cast<unsigned>(slices));
  EXPECT_EQ(c.events_time_backwards, static_cast<unsigned>(slices));
  EXPECT_GE(c.events_reordered, static_cast<unsigned>(slices));
  EXPECT_EQ(c.events_after_slice, static_cast<unsigned>(slices));
  EXPECT_EQ(c.radar_points_non_finite, static_cast<unsigned>(scans));
  EXPECT_EQ(c.radar_points_out_of_range, static_cast<unsigned>(scans));
  EXPECT_GT(measurements, 250);
  EXPECT_EQ(with_radar, measurements);
  // The last slice's injected events are marked invalid (the reordered one is processed).
  const auto d = scene.cct().event_decisions();
  const std::size_t n = d.size();
  using mmeloc::tracker::EventFilterResult;
  EXPECT_EQ(d[n - 5].filter(), EventFilterResult::kInvalid);
  EXPECT_EQ(d[n - 4].filter(), EventFilterResult::kInvalid);
  EXPECT_NE(d[n - 3].filter(), EventFilterResult::kInvalid);
  EXPECT_EQ(d[n - 2].filter(), EventFilterResult::kInvalid);
  EXPECT_EQ(d[n - 1].filter(), EventFilterResult::kInvalid);

  // A slice ending before the previous one is skipped whole.
  const std::vector<mmeloc::tracker::test::Event> none;
  EXPECT_FALSE(scene.cct().feed_events(none, scene.now_ns() - 2'000'000).has_value());
  EXPECT_EQ(scene.cct().counters().slices_time_backwards, 1u);
  // And so is a scan stamped before the newest.
  EXPECT_FALSE(scene.cct().feed_radar(scene.now_ns() - 100'000'000, {}).has_value());
  EXPECT_EQ(scene.cct().counters().radar_scans_time_backwards, 1u);
  // Tracking goes on afterwards.
  measurements = 0;
  scene.run(0.05);
  EXPECT_EQ(measurements, 50);
}

TEST(Cct, GivenTheEventsStopWhenTheRadarGoesOnThenRadarOnlyMeasurementsOfTheSameDrone) {
  Scene scene;
  SimDrone d = drone_at(0.0, 0.2, 4.0);
  d.v_E = {0.0, 0.0, -0.4};
  scene.drones = {d};
  std::optional<DroneMeasurement> last_event_m;
  scene.on_slice = [&](std::int64_t, const std::optional<DroneMeasurement>& m) {
    if (m) last_event_m = m;
  };
  std::vector<DroneMeasurement> radar_only;
  scene.on_scan = [&](std::int64_t, const std::optional<DroneMeasurement>& m,
                      const std::vector<mmeloc::radar_driver::RadarPoint>&) {
    if (m) radar_only.push_back(*m);
  };
  scene.run(0.3);
  ASSERT_TRUE(last_event_m.has_value());
  EXPECT_TRUE(radar_only.empty()) << "no radar-only output while events flow";
  scene.events_on = false;
  scene.run(0.2);
  // event_timeout 50 ms: the scans of the last ~150 ms give radar-only measurements.
  ASSERT_GE(radar_only.size(), 25u);
  for (const DroneMeasurement& m : radar_only) {
    EXPECT_EQ(m.track_id, last_event_m->track_id);
    EXPECT_EQ(m.flags & (flags::kRadarOnly | flags::kRadarValid | flags::kEventStale),
              flags::kRadarOnly | flags::kRadarValid | flags::kEventStale);
    EXPECT_FALSE(m.flags & flags::kEventValid);
    EXPECT_EQ(m.radar_point_count, 3u);  // the ghost is 1.2 m away: outside the 0.5 m gate
    const double t = Scene::scene_time(m.radar_stamp_ns);
    const Eigen::Vector3d p_R = scene.calibration().T_ER.inverse() * d.at(t);
    EXPECT_NEAR(m.radar_distance_m, p_R.norm(), 0.03);
    EXPECT_EQ(m.event_stamp_ns, m.radar_stamp_ns);
  }
  EXPECT_EQ(scene.cct().counters().radar_only_measurements, radar_only.size());
}

TEST(Cct, GivenTheRadarStopsWhenEventsGoOnThenTheDroneIsStillTrackedAndFlagsSayWhy) {
  Scene scene;
  scene.drones = {drone_at(0.0, 0.0, 4.0)};
  std::map<std::int64_t, std::uint32_t> flags_at;  // slice end -> flags
  std::set<std::uint32_t> ids;
  scene.on_slice = [&](std::int64_t t, const std::optional<DroneMeasurement>& m) {
    if (!m) return;
    flags_at[t] = m->flags;
    ids.insert(m->track_id);
  };
  scene.run(0.3);
  const std::int64_t stop = scene.now_ns();
  scene.radar_on = false;
  scene.run(0.4);
  EXPECT_EQ(ids.size(), 1u);
  int stale = 0, silent = 0, missing = 0;
  for (std::int64_t t = stop + 1'000'000; t <= scene.now_ns(); t += 1'000'000) {
    const auto it = flags_at.find(t);
    if (it == flags_at.end()) {
      ++missing;
      continue;
    }
    const std::uint32_t f = it->second;
    EXPECT_TRUE(f & flags::kEventValid);
    const double since_ms = 1e-6 * static_cast<double>(t - stop);
    if (since_ms > 30.0) {
      EXPECT_TRUE(f & flags::kRadarStale) << since_ms;
      EXPECT_FALSE(f & flags::kRadarValid) << since_ms;
      ++stale;
    }
    if (since_ms > 205.0) {
      EXPECT_TRUE(f & flags::kRadarSilent) << since_ms;
      ++silent;
    }
  }
  EXPECT_EQ(missing, 0) << "no gap in the measurements when the radar stops";
  EXPECT_GT(stale, 300);
  EXPECT_GT(silent, 150);
}

TEST(Cct, GivenTheClockJumpsBackWhenFedThenTheTrackerRestartsAndTracksAgain) {
  Scene scene;
  scene.drones = {drone_at(0.0, 0.0, 4.0)};
  scene.run(0.2);
  const std::vector<mmeloc::tracker::test::Event> none;
  // 10 s back: a restarted camera clock, not a late packet.
  EXPECT_FALSE(scene.cct().feed_events(none, scene.now_ns() - 10'000'000'000).has_value());
  EXPECT_EQ(scene.cct().counters().clock_resets, 1u);
  EXPECT_TRUE(scene.cct().tracks().empty());
}

TEST(Cct, GivenNoEventsAtAllWhenADroneApproachesInTheRadarThenItIsMeasuredFromItsRadarTarget) {
  // GIVEN a night pad: the camera shows nothing, the radar a drone descending at 0.5 m/s (with
  // its multipath ghost 1.2 m behind it) and a static reflector
  Scene scene;
  SimDrone d = drone_at(0.3, -0.2, 4.5);
  d.v_E = {0.0, 0.0, -0.5};
  scene.drones = {d};
  scene.events_on = false;
  std::vector<DroneMeasurement> ms;
  scene.on_scan = [&](std::int64_t, const std::optional<DroneMeasurement>& m,
                      const std::vector<mmeloc::radar_driver::RadarPoint>&) {
    if (m) ms.push_back(*m);
  };
  // WHEN 0.45 s pass: THEN nothing yet (a target is confirmed after 0.5 s of drone-like motion)
  scene.run(0.45);
  EXPECT_TRUE(ms.empty());
  // AND WHEN 0.3 s more pass: THEN one measurement per scan, flagged radar-only and
  // radar-acquired, of the drone (not its ghost), under a radar-target track id
  scene.run(0.3);
  ASSERT_GE(ms.size(), 40u);
  for (const DroneMeasurement& m : ms) {
    EXPECT_EQ(m.flags & (flags::kRadarOnly | flags::kRadarAcquired | flags::kRadarValid |
                         flags::kEventStale),
              flags::kRadarOnly | flags::kRadarAcquired | flags::kRadarValid | flags::kEventStale);
    EXPECT_FALSE(m.flags & flags::kEventValid);
    EXPECT_NE(m.track_id & mmeloc::tracker::kRadarTargetIdBit, 0u);
    EXPECT_EQ(m.track_id, ms.front().track_id);
    const double t = Scene::scene_time(m.radar_stamp_ns);
    const Eigen::Vector3d centroid = d.at(t) + Eigen::Vector3d(0.0, 0.01, 0.02 / 3.0);
    EXPECT_NEAR((m.radar_point_E - centroid).norm(), 0.0, 1e-4);
    EXPECT_EQ(m.radar_point_count, 3u);
    EXPECT_EQ(m.event_stamp_ns, m.radar_stamp_ns);
  }
  EXPECT_EQ(scene.cct().counters().radar_acquired_measurements, ms.size());
}

TEST(Cct, GivenADroneWhoseEventsShowNoRotorCuesThenTheTrackLinedUpWithItsRadarTargetIsTheDrone) {
  // GIVEN a dark pad: the drone's rotors do not flicker in the events (the photoreceptor is too
  // slow at this light), so only its outline fires as it moves (a disc of 0.15 m here, leading
  // edge ON, trailing edge OFF: no micro-motion, no rotor symmetry), while the radar follows it
  Scene scene;
  SimBall body;
  body.p0_E = {-0.6, 0.1, 4.0};
  body.v_E = {1.5, 0.0, -0.3};
  body.radius_m = 0.15;
  scene.balls = {body};
  std::vector<DroneMeasurement> ms;
  scene.on_slice = [&](std::int64_t, const std::optional<DroneMeasurement>& m) {
    if (m) ms.push_back(*m);
  };
  scene.run(0.45);
  EXPECT_TRUE(ms.empty()) << "no event cues and no confirmed radar target yet";
  // WHEN its radar target is confirmed
  scene.run(0.3);
  // THEN the slices measure it with its event box, flagged radar-acquired, under the event
  // track's id
  ASSERT_GE(ms.size(), 200u);
  const auto& cam = scene.camera();
  for (const DroneMeasurement& m : ms) {
    EXPECT_TRUE(m.flags & flags::kRadarAcquired);
    EXPECT_TRUE(m.flags & flags::kRadarValid);
    EXPECT_EQ(m.track_id & mmeloc::tracker::kRadarTargetIdBit, 0u);
    const Eigen::Vector2d truth = *cam.project(body.at(Scene::scene_time(m.event_stamp_ns)));
    EXPECT_NEAR(m.box_cx, truth.x(), 6.0);
    EXPECT_NEAR(m.box_cy, truth.y(), 6.0);
  }
}

TEST(Cct, GivenARadarTargetMovingOutsideTheCamerasViewThenItIsNotMeasured) {
  // GIVEN a dark pad and a target moving like a drone 45 deg off the optical axis, outside the
  // image (the camera's view is the pad's approach; the walls' returns lie out there)
  Scene scene;
  SimDrone d = drone_at(3.0, 0.2, 3.0);
  d.v_E = {0.0, 0.0, -0.5};
  scene.drones = {d};
  scene.events_on = false;
  int measured = 0;
  scene.on_scan = [&](std::int64_t, const std::optional<DroneMeasurement>& m,
                      const std::vector<mmeloc::radar_driver::RadarPoint>&) {
    if (m) ++measured;
  };
  scene.run(1.0);
  // THEN it is tracked and confirmed in the radar, but nothing is measured from it
  bool confirmed = false;
  for (const auto& t : scene.cct().radar_targets().targets()) confirmed = confirmed || t.confirmed;
  EXPECT_TRUE(confirmed);
  EXPECT_EQ(measured, 0);
}

TEST(Cct, GivenTheLandingRadarTargetFadesThenAFarTargetTakesOverOnlyOnceTheDroneCouldBeThere) {
  // GIVEN a night pad: the drone measured from its radar target alone at ~4 m, and another
  // drone-like mover 5 m beyond it in the camera's view (another drone, a ghost)
  Scene scene;
  SimDrone a = drone_at(0.3, -0.2, 4.5);
  a.v_E = {0.0, 0.0, -0.5};
  SimDrone b = drone_at(0.5, 0.3, 9.5);
  b.v_E = {0.4, 0.0, 0.0};
  scene.drones = {a, b};
  scene.events_on = false;
  std::vector<DroneMeasurement> ms;
  scene.on_scan = [&](std::int64_t, const std::optional<DroneMeasurement>& m,
                      const std::vector<mmeloc::radar_driver::RadarPoint>&) {
    if (m) ms.push_back(*m);
  };
  scene.run(0.8);
  ASSERT_FALSE(ms.empty());
  const DroneMeasurement last_a = ms.back();
  EXPECT_LT(last_a.radar_point_E.z(), 5.0) << "the near drone is the landing one";
  // WHEN the near drone's returns stop (it sinks below the radar's minimum range on touchdown)
  const double gone_s = Scene::scene_time(last_a.radar_stamp_ns);
  scene.drones = {b};
  ms.clear();
  scene.run(1.5);
  // THEN the far target is not measured before the drone could have flown there at the fastest
  // approach (5 m/s) from where it was last located, beyond the target gate (0.6 m)
  ASSERT_FALSE(ms.empty()) << "the far mover is a drone-like target in view: measured in the end";
  const DroneMeasurement& first_b = ms.front();
  const double distance = (first_b.radar_point_E - last_a.radar_point_E).norm();
  EXPECT_GT(distance, 4.0);
  const double earliest_s = gone_s + (distance - 0.6 - 0.3) / 5.0;  // 0.3 m: its centroid's motion
  EXPECT_GE(Scene::scene_time(first_b.radar_stamp_ns), earliest_s);
  // and when it is, under another track id, flagged as a switch
  EXPECT_NE(first_b.track_id, last_a.track_id);
  EXPECT_TRUE(first_b.flags & flags::kTrackSwitched);
}
