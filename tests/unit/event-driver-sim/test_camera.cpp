// GIVEN the simulated camera on the shipped scenarios WHEN a short window is simulated THEN the
// labelled stream shows the paper's figures (about 3 Mev/s, a quarter of it noise, in the indoor
// default), the propellers' periodic bipolar bursts at the blade-pass frequency, unipolar ball
// edges, the occluder's and weak light's effects; and the stream is deterministic, independent of
// the slicing, and survives an EVT 3.0 round trip.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <string>
#include <vector>

#include "mmeloc/event_driver/evt_encoders.hpp"
#include "mmeloc/event_driver/file_source.hpp"
#include "sim_test_util.hpp"

namespace mmeloc::event_driver::sim {
namespace {

using test::Recording;

// A window where the drone is wholly in view, at mid altitude (3.3-3.5 m).
constexpr std::int64_t kWindowBeginUs = 11'500'000;
constexpr std::int64_t kWindowEndUs = 11'800'000;

const SimParams& params() { return test::shipped_params().sim.camera; }

// One simulated window per scenario, computed once.
const Recording& window_of(const std::string& scenario, std::int64_t t0 = kWindowBeginUs,
                           std::int64_t t1 = kWindowEndUs) {
  struct Entry {
    std::string name;
    std::int64_t t0, t1;
    Recording rec;
  };
  static std::vector<std::unique_ptr<Entry>> cache;
  for (const auto& e : cache) {
    if (e->name == scenario && e->t0 == t0 && e->t1 == t1) return e->rec;
  }
  EventCameraSimulator cam(test::world(scenario), test::calibration(), params(), 1);
  auto e = std::make_unique<Entry>(Entry{scenario, t0, t1, test::record(cam, t0, t1)});
  cache.push_back(std::move(e));
  return cache.back()->rec;
}

std::size_t count_if_label(const Recording& r, bool (*pred)(const EventLabel&)) {
  return static_cast<std::size_t>(std::count_if(r.labels.begin(), r.labels.end(), pred));
}
bool target(const EventLabel& l) { return is_target_drone(l); }

// --- realism in the indoor default --------------------------------------------------------------

TEST(SimCameraRealism, GivenIndoorDefaultWhenSimulatedThenAboutThreeMillionEventsPerSecond) {
  const Recording& r = window_of("indoor_default");
  const double rate = static_cast<double>(r.events.size()) / 0.3;
  EXPECT_GT(rate, 0.7 * 3.0e6);
  EXPECT_LT(rate, 1.3 * 3.0e6);
}

TEST(SimCameraRealism, GivenIndoorDefaultWhenSimulatedThenAQuarterOfTheEventsAreNoise) {
  const Recording& r = window_of("indoor_default");
  const SimStats s = test::stats_of(r, test::world("indoor_default"));
  EXPECT_NEAR(s.noise_share(), 0.25, 0.05);
  EXPECT_GT(s.count(EventSource::kHotPixel), 0u);
  EXPECT_GT(s.count(EventSource::kDroneBody), 0u);
}

TEST(SimCameraRealism,
     GivenIndoorDefaultWhenSpectraTakenThenEachRotorPeaksAtItsBladePassFrequency) {
  const Recording& r = window_of("indoor_default");
  const scenario::World& w = test::world("indoor_default");
  const SimStats s = test::stats_of(r, w);
  for (std::size_t i = 0; i < w.drone_model().rotors.size(); ++i) {
    const scenario::Rotor& rot = w.drone_model().rotors[i];
    const double bpf = rot.blade_count * rot.rev_per_s;
    const SpectralPeak p = dominant_peak(s.rotor_spectrum(static_cast<int>(i)), 50.0, 2000.0);
    EXPECT_GT(s.rotor_events(static_cast<int>(i)), 10000u) << "rotor " << i;
    EXPECT_NEAR(p.freq_hz, bpf, p.resolution_hz) << "rotor " << i;
    EXPECT_LT(p.resolution_hz, 4.0);
  }
}

TEST(SimCameraRealism, GivenIndoorDefaultWhenPolarityBinnedThenPropellerBinsAreBalanced) {
  const SimStats s = test::stats_of(window_of("indoor_default"), test::world("indoor_default"));
  const PolarityStats p = s.polarity(PolarityClass::kPropeller);
  EXPECT_GT(p.bins, 1000u);
  EXPECT_GT(p.mean_on_fraction, 0.4);
  EXPECT_LT(p.mean_on_fraction, 0.6);
  EXPECT_GT(p.pooled_on_fraction, 0.4);
  EXPECT_LT(p.pooled_on_fraction, 0.6);
}

// --- a thrown ball ----------------------------------------------------------------------------

// background_light: ball 1002 crosses the view with the drone on [17.49, 18.61] s.
constexpr std::int64_t kBallBeginUs = 17'600'000, kBallEndUs = 17'900'000;

TEST(SimCameraBall, GivenThrownBallWhenPolarityBinnedThenBallBinsAreUnipolarAndPropellersNot) {
  const Recording& r = window_of("background_light", kBallBeginUs, kBallEndUs);
  const SimStats s = test::stats_of(r, test::world("background_light"));
  const PolarityStats ball = s.polarity(PolarityClass::kDistractor);
  const PolarityStats prop = s.polarity(PolarityClass::kPropeller);
  ASSERT_GT(ball.bins, 200u);
  EXPECT_GT(ball.unipolar_share, 0.8);
  EXPECT_GT(ball.mean_imbalance, 0.35);
  EXPECT_GT(prop.mean_on_fraction, 0.4);
  EXPECT_LT(prop.mean_on_fraction, 0.6);
  EXPECT_LT(prop.mean_imbalance, 0.25);
}

TEST(SimCameraBall, GivenDarkBallWhenItMovesThenLeadingEdgeFiresOffAndTrailingEdgeOn) {
  const Recording& r = window_of("background_light", kBallBeginUs, kBallEndUs);
  const scenario::World& w = test::world("background_light");
  const geometry::PinholeCamera cam(test::calibration().camera);
  const Eigen::Isometry3d T_EW = test::calibration().T_WE.inverse();
  std::size_t lead = 0, lead_on = 0, trail = 0, trail_on = 0;
  for (std::size_t i = 0; i < r.events.size(); ++i) {
    if (r.labels[i].source != EventSource::kDistractor) continue;
    const double t = static_cast<double>(r.events[i].t_us) * 1e-6;
    for (const auto& d : w.distractors(t)) {
      if (d.id != r.labels[i].id) continue;
      const auto c = cam.project(T_EW * d.p_W);
      const auto c2 = cam.project(T_EW * (d.p_W + 0.01 * d.v_W));
      ASSERT_TRUE(c && c2);
      const Eigen::Vector2d e(r.events[i].x, r.events[i].y);
      const bool ahead = (e - *c).dot(*c2 - *c) > 0.0;
      (ahead ? lead : trail) += 1;
      (ahead ? lead_on : trail_on) += r.events[i].p;
    }
  }
  ASSERT_GT(lead, 500u);
  ASSERT_GT(trail, 500u);
  EXPECT_LT(static_cast<double>(lead_on) / lead, 0.1);    // dark disc arriving: OFF
  EXPECT_GT(static_cast<double>(trail_on) / trail, 0.9);  // dark disc leaving: ON
}

// --- determinism ------------------------------------------------------------------------------

TEST(SimCameraDeterminism, GivenSameSeedWhenRunTwiceOrSlicedDifferentlyThenIdenticalEvents) {
  const scenario::World& w = test::world("indoor_default");
  EventCameraSimulator a(w, test::calibration(), params(), 7),
      b(w, test::calibration(), params(), 7);
  const Recording ra = test::record(a, 12'000'000, 12'040'000, 1000);
  const Recording rb = test::record(b, 12'000'000, 12'040'000, 7000);
  ASSERT_GT(ra.events.size(), 50000u);
  EXPECT_EQ(ra.events, rb.events);
  EXPECT_EQ(ra.labels, rb.labels);
  EXPECT_TRUE(std::is_sorted(ra.events.begin(), ra.events.end(),
                             [](const Event& x, const Event& y) { return x.t_us < y.t_us; }));
}

TEST(SimCameraDeterminism, GivenDifferentSeedWhenRunThenNoiseDiffersButTheSceneDoesNot) {
  const scenario::World& w = test::world("indoor_default");
  EventCameraSimulator a(w, test::calibration(), params(), 1),
      b(w, test::calibration(), params(), 2);
  const Recording ra = test::record(a, 12'000'000, 12'020'000);
  const Recording rb = test::record(b, 12'000'000, 12'020'000);
  auto noise_of = [](const Recording& r) {
    std::vector<Event> n;
    for (std::size_t i = 0; i < r.events.size(); ++i) {
      if (is_noise(r.labels[i])) n.push_back(r.events[i]);
    }
    return n;
  };
  const auto na = noise_of(ra), nb = noise_of(rb);
  EXPECT_NE(na, nb);
  // Same expected amount of noise and of drone events (the world is the same).
  EXPECT_NEAR(static_cast<double>(na.size()) / nb.size(), 1.0, 0.05);
  const double da = static_cast<double>(count_if_label(ra, target));
  const double db = static_cast<double>(count_if_label(rb, target));
  EXPECT_NEAR(da / db, 1.0, 0.1);
}

// --- occlusion ----------------------------------------------------------------------------------

TEST(SimCameraOcclusion, GivenHalfTheDroneHiddenWhenSimulatedThenAboutHalfTheDroneEvents) {
  const double full = static_cast<double>(count_if_label(window_of("indoor_default"), target));
  const double half = static_cast<double>(count_if_label(window_of("occlusion_50"), target));
  EXPECT_GT(half / full, 0.35);
  EXPECT_LT(half / full, 0.65);
}

TEST(SimCameraOcclusion, GivenOccluderWhenSimulatedThenNoDroneEventComesFromAHiddenPoint) {
  const Recording& r = window_of("occlusion_50");
  const scenario::World& w = test::world("occlusion_50");
  const auto& cal = test::calibration();
  const geometry::PinholeCamera cam(cal.camera);
  std::size_t checked = 0, hidden = 0;
  for (std::size_t i = 0; i < r.events.size(); i += 7) {  // a sample keeps the test fast
    const EventLabel& l = r.labels[i];
    if (!is_target_drone(l)) continue;
    const double t = static_cast<double>(r.events[i].t_us) * 1e-6;
    const scenario::DroneState d = w.drone(t);
    const scenario::Occluder o = w.occluder(t);
    // The drone surface the event came from: the rotor plane (top) or the bottom face.
    const Eigen::Vector3d n = d.q_WD * Eigen::Vector3d::UnitZ();
    const double z = (l.source == EventSource::kPropeller ? 0.5 : -0.5) * 0.07;
    const Eigen::Vector3d c = d.p_W + z * n;
    const Eigen::Vector3d o_W = cal.T_WE.translation();
    const Eigen::Vector3d dir =
        cal.T_WE.linear() * cam.back_project(Eigen::Vector2d(r.events[i].x, r.events[i].y));
    const Eigen::Vector3d p = o_W + (n.dot(c - o_W) / n.dot(dir)) * dir;
    ++checked;
    // 1 mm of slack for the interpolation inside a time step.
    if (o.hidden_direction_W.dot(p) > o.boundary_m + 1e-3) ++hidden;
  }
  EXPECT_GT(checked, 10000u);
  EXPECT_EQ(hidden, 0u);
}

// --- illumination -------------------------------------------------------------------------------

TEST(SimCameraIllumination, GivenWeakLightWhenSimulatedThenNoisierAndFewerDroneEvents) {
  const Recording& normal = window_of("indoor_default");
  const Recording& weak = window_of("illumination_weak");
  const SimStats sn = test::stats_of(normal, test::world("indoor_default"));
  const SimStats sw = test::stats_of(weak, test::world("illumination_weak"));
  EXPECT_GT(sw.noise_share(), sn.noise_share() + 0.2);
  EXPECT_LT(static_cast<double>(count_if_label(weak, target)),
            0.6 * static_cast<double>(count_if_label(normal, target)));
  // The propellers still show their blade-pass frequency.
  const scenario::Rotor& rot = test::world("illumination_weak").drone_model().rotors[0];
  const SpectralPeak p = dominant_peak(sw.rotor_spectrum(0), 50.0, 2000.0);
  EXPECT_NEAR(p.freq_hz, rot.blade_count * rot.rev_per_s, p.resolution_hz);
}

TEST(SimCameraIllumination,
     GivenLowerLuxWhenAskedThenSlowerPhotoreceptorAndMoreBackgroundActivity) {
  EventCameraSimulator normal(test::world("indoor_default"), test::calibration(), params(), 1);
  EventCameraSimulator weak(test::world("illumination_weak"), test::calibration(), params(), 1);
  const auto& ba = params().background_activity;
  EXPECT_NEAR(normal.background_activity_hz(), ba.rate_hz, 1e-12);
  EXPECT_NEAR(weak.background_activity_hz(),
              ba.rate_hz * std::pow(400.0 / 50.0, ba.illumination_exponent), 1e-9);
  EXPECT_LT(weak.cutoff_hz(weak.underside_lux(0.25)), normal.cutoff_hz(normal.underside_lux(0.25)));
  // The ceiling is brighter than the drone's underside, in both.
  EXPECT_GT(normal.background_lux(640, 360), normal.underside_lux(0.25));
}

// --- noise and static scene ---------------------------------------------------------------------

// The indoor default's room with nothing moving in it.
SnapshotFunction empty_scene() {
  return [](double) { return SceneSnapshot{}; };
}

TEST(SimCameraNoise, GivenStaticSceneWithoutNoiseWhenSimulatedThenNoEvents) {
  SimParams p = params();
  p.background_activity.rate_hz = 0.0;
  p.hot_pixels.count = 0;
  EventCameraSimulator cam(empty_scene(), test::world("indoor_default").scene(),
                           test::calibration(), p, 1);
  EXPECT_TRUE(test::record(cam, 1'000'000, 1'100'000, 5000).events.empty());
}

TEST(SimCameraNoise, GivenStaticSceneWhenSimulatedThenBackgroundActivityAndHotPixelsAtTheirRates) {
  EventCameraSimulator cam(empty_scene(), test::world("indoor_default").scene(),
                           test::calibration(), params(), 3);
  const Recording r = test::record(cam, 0, 200'000, 1000);
  std::size_t ba = 0, ba_on = 0, hot = 0;
  for (std::size_t i = 0; i < r.events.size(); ++i) {
    if (r.labels[i].source == EventSource::kNoise) {
      ++ba;
      ba_on += r.events[i].p;
    } else {
      ASSERT_EQ(r.labels[i].source, EventSource::kHotPixel);
      ++hot;
    }
  }
  const double expected = params().background_activity.rate_hz * 1280.0 * 720.0 * 0.2;
  EXPECT_NEAR(static_cast<double>(ba), expected, 0.02 * expected);
  EXPECT_NEAR(static_cast<double>(ba_on) / ba, params().background_activity.on_fraction, 0.01);
  double hot_expected = 0.0;
  for (const auto& [pix, rate] : cam.hot_pixels()) hot_expected += rate * 0.2;
  EXPECT_EQ(cam.hot_pixels().size(), static_cast<std::size_t>(params().hot_pixels.count));
  EXPECT_NEAR(static_cast<double>(hot), hot_expected, 5.0 * std::sqrt(hot_expected));
}

TEST(SimCameraNoise, GivenMismatchWhenThresholdsDrawnThenTheirSpreadIsTheConfiguredSigma) {
  EventCameraSimulator cam(empty_scene(), test::world("indoor_default").scene(),
                           test::calibration(), params(), 1);
  double s1 = 0.0, s2 = 0.0;
  int n = 0;
  for (int y = 0; y < 720; y += 3) {
    for (int x = 0; x < 1280; x += 3) {
      const double c = cam.thresholds(x, y).on / params().pixel.contrast_on;
      s1 += c;
      s2 += c * c;
      ++n;
    }
  }
  const double mean = s1 / n, sd = std::sqrt(s2 / n - mean * mean);
  EXPECT_NEAR(mean, 1.0, 0.002);
  EXPECT_NEAR(sd, params().pixel.mismatch_sigma, 0.1 * params().pixel.mismatch_sigma);
}

// --- other distractors --------------------------------------------------------------------------

TEST(SimCameraDistractors, GivenBlinkingLightWhenItSwitchesThenOneOnBurstThenOneOffBurst) {
  // 2 Hz, duty 0.5: on at 0 s, off at 0.25 s, on again at 0.5 s.
  LightView light;
  light.id = 3000;
  light.p_W = Eigen::Vector3d(0.3, 0.2, 4.95);
  light.diameter_m = 0.02;
  light.frequency_hz = 2.0;
  light.duty_cycle = 0.5;
  light.phase_cycles = 0.0;
  light.intensity = 5.0;
  SimParams p = params();
  p.background_activity.rate_hz = 0.0;
  p.hot_pixels.count = 0;
  EventCameraSimulator cam(
      [light](double) {
        SceneSnapshot s;
        s.lights.push_back(light);
        return s;
      },
      test::world("indoor_default").scene(), test::calibration(), p, 1);
  const Recording r = test::record(cam, 100'000, 600'000, 1000);
  ASSERT_GT(r.events.size(), 40u);
  std::size_t on_first = 0, off_first = 0, on_second = 0;
  for (std::size_t i = 0; i < r.events.size(); ++i) {
    EXPECT_EQ(r.labels[i].source, EventSource::kDistractor);
    EXPECT_EQ(r.labels[i].id, 3000);
    const std::int64_t t = r.events[i].t_us;
    if (t < 250'000) ADD_FAILURE() << "event while the light is steadily on";
    if (t >= 250'000 && t < 500'000) (r.events[i].p ? on_first : off_first) += 1;
    if (t >= 500'000) on_second += r.events[i].p;
  }
  EXPECT_EQ(on_first, 0u);  // switching off: OFF only
  EXPECT_GT(off_first, 20u);
  EXPECT_GT(on_second, 20u);                          // switching on: ON
  EXPECT_LT(r.events.front().t_us, 250'000 + 5'000);  // within the photoreceptor's response
}

TEST(SimCameraDistractors, GivenShadowEdgeOnTheCeilingWhenItSweepsThenOffEventsAlongTheEdge) {
  // distractors_all: the edge reaches the view (ceiling at 6 m, x > -2.6 m) after 12.6 s.
  const Recording& r = window_of("distractors_all", 14'000'000, 14'100'000);
  std::size_t shadow = 0, shadow_on = 0;
  for (std::size_t i = 0; i < r.events.size(); ++i) {
    if (r.labels[i].source == EventSource::kDistractor && r.labels[i].id == 4000) {
      ++shadow;
      shadow_on += r.events[i].p;
      // The edge at 14.05 s is at x = -5 + 0.8 * 4.05 = -1.76 m, i.e. column 640 - 1471.9 * 1.76
      // / 5.95 = 205; it moves 20 px in the window.
      EXPECT_NEAR(r.events[i].x, 205.0, 20.0);
    }
  }
  EXPECT_GT(shadow, 1000u);
  EXPECT_LT(static_cast<double>(shadow_on) / shadow, 0.05);
}

TEST(SimCameraDistractors, GivenBirdWhenItFliesThenItFiresBothPolaritiesAsADistractor) {
  const Recording& r = window_of("distractors_all", 5'000'000, 5'100'000);
  std::size_t bird = 0, bird_on = 0;
  for (std::size_t i = 0; i < r.events.size(); ++i) {
    if (r.labels[i].source == EventSource::kDistractor && r.labels[i].id == 2000) {
      ++bird;
      bird_on += r.events[i].p;
    }
  }
  EXPECT_GT(bird, 500u);
  EXPECT_GT(static_cast<double>(bird_on) / bird, 0.2);
  EXPECT_LT(static_cast<double>(bird_on) / bird, 0.8);
}

// --- EVT 3.0 round trip -------------------------------------------------------------------------

TEST(SimCameraRecording, GivenSimulatedSliceWhenSavedAsEvt3AndDecodedThenIdenticalEvents) {
  const Recording& r = window_of("indoor_default");
  std::vector<Event> slice;
  for (const Event& e : r.events) {
    if (e.t_us >= 11'600'000 && e.t_us < 11'620'000) slice.push_back(e);
  }
  ASSERT_GT(slice.size(), 30000u);
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("sim_roundtrip_" + std::to_string(::getpid()) + ".raw"))
                               .string();
  write_evt3_file(path, Geometry{1280, 720}, slice);
  auto opened = FileSource::open(path);
  ASSERT_TRUE(opened.source) << opened.error;
  VectorSink sink;
  opened.source->read_all(sink);
  std::filesystem::remove(path);
  EXPECT_EQ(opened.source->info().format, FileFormat::kEvt3);
  EXPECT_EQ(opened.source->geometry(), (Geometry{1280, 720}));
  EXPECT_EQ(sink.events, slice);
}

}  // namespace
}  // namespace mmeloc::event_driver::sim
