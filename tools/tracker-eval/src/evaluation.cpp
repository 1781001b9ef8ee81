#include "mmeloc/tracker_eval/evaluation.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <cstdio>
#include <cstdlib>

#include "mmeloc/event_driver/event_driver_params.hpp"
#include "mmeloc/event_driver/sim_camera.hpp"
#include "mmeloc/geometry/calibration.hpp"
#include "mmeloc/geometry/camera.hpp"
#include "mmeloc/radar_driver/chirp_config.hpp"
#include "mmeloc/radar_driver/fmcw_processor.hpp"
#include "mmeloc/radar_driver/driver_config.hpp"
#include "mmeloc/radar_driver/sim_source.hpp"
#include "mmeloc/scenario/scenario_config.hpp"
#include "mmeloc/scenario/world.hpp"
#include "mmeloc/tracker/cct.hpp"
#include "mmeloc/tracker/params.hpp"

namespace mmeloc::tracker_eval {

namespace ed = event_driver;
namespace rd = radar_driver;

namespace {

// The radar chain's parameters for an evaluation: FFTW plans by estimate, not by measurement. A
// measured plan is chosen by timing, and two plans round differently (1e-8 m in the points), so
// the figures would not repeat from process to process.
rd::ProcessingParams evaluation_processing(const std::string& file) {
  rd::ProcessingParams p = rd::load_processing_params(file);
  p.fft_planning = rd::FftPlanning::kEstimate;
  return p;
}

double ratio(std::uint64_t num, std::uint64_t den) {
  return den > 0 ? static_cast<double>(num) / static_cast<double>(den) : 1.0;
}

std::string resolve(const std::string& root, const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty() || fs::path(path).is_absolute()) return path;
  return (fs::path(root) / path).lexically_normal().string();
}

// One radar scan waiting for its delivery time, with its labels kept for the final comparison.
struct PendingScan {
  std::int64_t stamp_ns = 0;
  std::int64_t deliver_ns = 0;  // frame start + frame period: when the driver publishes it
  std::vector<rd::RadarPoint> points;
  std::vector<rd::PointLabel> labels;
};

struct ScanRecord {
  std::vector<rd::PointLabel> labels;
  std::vector<tracker::PointDecision> decisions;  // final decision (highest revision seen)
  std::uint32_t revision = 0;
};

// The centre of the drone's image: the middle of the tight box around its projected rotor discs
// (each the circle of radius f r / Z about its hub's projection), which is what the camera sees of
// it from below. Differs from the projected body origin by the rotor plane's height above it
// (a few px off the optical axis at 3-4 m).
struct TrueImage {
  Eigen::Vector2d centre;
  tracker::Box box;  // tight box of the projected rotor discs
};
std::optional<TrueImage> true_image(const scenario::DroneState& d,
                                    const geometry::PinholeCamera& camera,
                                    const Eigen::Isometry3d& T_EW) {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const scenario::RotorState& rotor : d.rotors) {
    const Eigen::Vector3d hub_E = T_EW * rotor.hub_W;
    const auto px = camera.project(hub_E);
    if (!px) return std::nullopt;
    const double r_px = camera.intrinsics().fx * rotor.radius_m / hub_E.z();
    x0 = std::min(x0, px->x() - r_px);
    x1 = std::max(x1, px->x() + r_px);
    y0 = std::min(y0, px->y() - r_px);
    y1 = std::max(y1, px->y() + r_px);
  }
  if (d.rotors.empty()) {
    const auto px = camera.project(T_EW * d.p_W);
    if (!px) return std::nullopt;
    return TrueImage{*px, tracker::Box::from_centre(px->x(), px->y(), 1.0, 1.0)};
  }
  return TrueImage{Eigen::Vector2d(0.5 * (x0 + x1), 0.5 * (y0 + y1)),
                   tracker::Box{x0, y0, x1 - x0, y1 - y0}};
}

std::optional<Eigen::Vector2d> true_image_centre(const scenario::DroneState& d,
                                                 const geometry::PinholeCamera& camera,
                                                 const Eigen::Isometry3d& T_EW) {
  const auto t = true_image(d, camera, T_EW);
  if (!t) return std::nullopt;
  return t->centre;
}

void count(Confusion& c, bool truth, bool kept) {
  if (truth) {
    kept ? ++c.drone_kept : ++c.drone_removed;
  } else {
    kept ? ++c.background_kept : ++c.background_removed;
  }
}

}  // namespace

double Confusion::filter_recall() const {
  return ratio(background_removed, background_removed + background_kept);
}
double Confusion::filter_precision() const {
  return ratio(background_removed, background_removed + drone_removed);
}
double Confusion::drone_recall() const { return ratio(drone_kept, drone_kept + drone_removed); }
double Confusion::drone_precision() const {
  return ratio(drone_kept, drone_kept + background_kept);
}

Distribution distribution(std::vector<double> v) {
  Distribution d;
  d.n = v.size();
  if (v.empty()) {
    d.median = d.p90 = d.max = d.mean = std::numeric_limits<double>::quiet_NaN();
    return d;
  }
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {
    const double pos = q * static_cast<double>(v.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(pos));
    const std::size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
  };
  d.median = at(0.5);
  d.p90 = at(0.9);
  d.max = v.back();
  double s = 0.0;
  for (double x : v) s += x;
  d.mean = s / static_cast<double>(v.size());
  return d;
}

EvalResult evaluate(const EvalOptions& o) {
  const std::string root = o.root_dir;
  const tracker::Params tparams = tracker::load_params(resolve(root, o.tracker_config));
  const ed::EventDriverParams ecfg =
      ed::load_event_driver_params(resolve(root, o.event_driver_config));
  const rd::RadarDriverConfig rcfg =
      rd::load_radar_driver_config(resolve(root, o.radar_driver_config));
  // The tracker node's calibration is the one both drivers name (the pad's).
  const geometry::Calibration calibration =
      geometry::load_calibration(resolve(root, rcfg.calibration));
  const geometry::PinholeCamera camera(calibration.camera);
  const Eigen::Isometry3d T_EW = calibration.T_WE.inverse();

  const std::uint64_t event_seed = o.seed >= 0 ? static_cast<std::uint64_t>(o.seed) : ecfg.sim.seed;
  const std::uint64_t radar_seed = o.seed >= 0 ? static_cast<std::uint64_t>(o.seed) : rcfg.sim.seed;
  const scenario::ScenarioConfig sc = scenario::load_scenario(resolve(root, o.scenario_file));
  // Each driver builds its own world from the scenario and its seed (deterministic, const).
  const scenario::World event_world(sc, event_seed);
  const scenario::World radar_world(sc, radar_seed);

  ed::sim::EventCameraSimulator event_sim(event_world, calibration, ecfg.sim.camera, event_seed);
  const rd::ChirpConfig chirp = rd::load_chirp_config(resolve(root, rcfg.chirp_cfg));
  const std::int64_t start_ns = std::llround(o.start_s * 1e9);
  rd::SimulatedRadarSource radar_sim(radar_world, calibration, chirp,
                                     evaluation_processing(resolve(root, rcfg.processing)),
                                     rcfg.sim.params, radar_seed, start_ns);
  const auto period_ns = static_cast<std::int64_t>(std::llround(chirp.frame_period_s * 1e9));

  tracker::Cct cct(tparams, calibration);

  EvalResult r;
  r.scenario = sc.name.empty() ? o.scenario_file : sc.name;
  r.seconds = o.seconds;
  const std::int64_t slice_us = ecfg.slice_us;
  const std::int64_t start_us = std::llround(o.start_s * 1e6);
  const std::int64_t end_us = start_us + std::llround(o.seconds * 1e6);
  const std::int64_t warmup_end_ns = (start_us + std::llround(o.warmup_s * 1e6)) * 1000;

  std::vector<ed::Event> events;
  std::vector<ed::sim::EventLabel> labels;
  std::deque<PendingScan> pending;
  std::map<std::int64_t, ScanRecord> scans;  // by stamp
  rd::RadarFrame frame;
  std::vector<rd::PointLabel> point_labels;
  bool radar_done = false;

  auto record_decisions = [&](const tracker::ScanDecisions* d) {
    if (d == nullptr) return;
    auto it = scans.find(d->stamp_ns);
    if (it == scans.end()) return;
    if (d->revision >= it->second.revision) {
      it->second.decisions = d->decisions;
      it->second.revision = d->revision;
    }
  };

  std::vector<double> box_errors, origin_errors;
  const std::int64_t radar_stop_ns =
      o.radar_stop_s >= 0 ? start_ns + std::llround(o.radar_stop_s * 1e9) : -1;
  const std::int64_t silent_from_ns =
      radar_stop_ns >= 0 ? radar_stop_ns + std::llround(tparams.radar.timeout_ms * 1e6) + period_ns
                         : std::numeric_limits<std::int64_t>::max();
  const char* trace_env = std::getenv("MMELOC_TRACKER_EVAL_TRACE");  // every N ms, to stderr
  const long trace = trace_env != nullptr ? std::atol(trace_env) : 0;
  bool have_landing = false;
  std::uint32_t last_landing = 0;

  for (std::int64_t t = start_us; t + slice_us <= end_us; t += slice_us) {
    const std::int64_t slice_end_ns = (t + slice_us) * 1000;
    // Radar frames that are complete (published) by this slice's end arrive first.
    while (!radar_done && (pending.empty() || pending.back().stamp_ns + period_ns <= slice_end_ns)) {
      if (radar_sim.next_frame_start_ns() + period_ns > slice_end_ns) break;
      if (!radar_sim.next(frame, point_labels)) {
        radar_done = true;
        break;
      }
      PendingScan s;
      s.stamp_ns = frame.stamp_ns;
      s.deliver_ns = frame.stamp_ns + period_ns;
      s.points = frame.points;
      s.labels = point_labels;
      pending.push_back(std::move(s));
    }
    while (!pending.empty() && pending.front().deliver_ns <= slice_end_ns) {
      PendingScan& s = pending.front();
      if (radar_stop_ns >= 0 && s.deliver_ns > radar_stop_ns) {
        pending.pop_front();
        continue;
      }
      if (o.inject_bad_input) {
        rd::RadarPoint nan_point;
        nan_point.x = std::numeric_limits<float>::quiet_NaN();
        nan_point.range = 3.0f;
        rd::RadarPoint fast_point;
        fast_point.z = 3.0f;
        fast_point.range = 3.0f;
        fast_point.doppler = 100.0f;
        s.points.push_back(nan_point);
        s.points.push_back(fast_point);
        s.labels.resize(s.points.size());  // kNoise: background
        r.injected_points += 2;
      }
      ScanRecord rec;
      rec.labels = std::move(s.labels);
      rec.decisions.assign(s.points.size(), tracker::PointDecision::kInvalid);
      scans[s.stamp_ns] = std::move(rec);
      r.radar_points += s.points.size();
      ++r.scans;
      const auto m = cct.feed_radar(s.stamp_ns, s.points);
      // Radar-only measurements: while the events are silent, or of a radar-acquired target.
      if (m && (m->flags & tracker::flags::kRadarAcquired)) ++r.radar_target_measurements;
      record_decisions(cct.radar_decisions());
      pending.pop_front();
    }

    event_sim.simulate(t, t + slice_us, events, labels);
    // The node's EventPacket round trip: times relative to the slice start, early ones clamped.
    for (ed::Event& e : events) e.t_us = std::max(e.t_us, t);
    if (o.inject_bad_input) {
      const auto w = static_cast<std::uint16_t>(calibration.camera.width);
      events.push_back({t + slice_us - 1, w, 100, 1});
      events.push_back({t + slice_us - 10'000, 100, 100, 0});
      labels.resize(events.size());  // kNoise: background
      r.injected_events += 2;
    }
    const auto m = cct.feed_events(events, slice_end_ns);
    record_decisions(cct.radar_decisions());
    ++r.slices;
    r.events += events.size();

    // Events: CCT's answer against the labels.
    const auto decisions = cct.event_decisions();
    const bool after_warmup = slice_end_ns >= warmup_end_ns;
    std::uint64_t box_target = 0, box_other = 0;
    for (std::size_t i = 0; i < events.size(); ++i) {
      const tracker::EventDecision d = decisions[i];
      const bool in_box = d.region() == tracker::EventRegion::kLandingDrone &&
                          d.filter() != tracker::EventFilterResult::kInvalid;
      const bool kept = in_box && d.filter() != tracker::EventFilterResult::kNoise;
      const bool truth = ed::sim::is_target_drone(labels[i]);
      count(r.event_confusion_all, truth, kept);
      if (after_warmup) {
        count(r.event_confusion, truth, kept);
        if (truth && !kept) {
          in_box ? ++r.drone_events_filtered_in_box : ++r.drone_events_outside_box;
        }
      }
      if (in_box) {
        if (truth) {
          ++box_target;
        } else if (labels[i].source == ed::sim::EventSource::kDistractor ||
                   labels[i].source == ed::sim::EventSource::kOtherDrone) {
          ++box_other;
        }
      }
    }

    // Tracking against the projected true centre at the slice end.
    if (slice_end_ns < warmup_end_ns) {
      if (m && r.first_measurement_s < 0) r.first_measurement_s = 1e-9 * (slice_end_ns - start_ns);
      continue;
    }
    ++r.eval_slices;
    const scenario::DroneState truth = event_world.drone_at_ns(slice_end_ns);
    const std::optional<TrueImage> true_img = true_image(truth, camera, T_EW);
    const std::optional<Eigen::Vector2d> px =
        true_img ? std::optional<Eigen::Vector2d>(true_img->centre) : std::nullopt;
    const std::optional<Eigen::Vector2d> origin_px = camera.project(T_EW * truth.p_W);
    const bool visible = px && px->x() >= 0 && px->y() >= 0 &&
                         px->x() < calibration.camera.width && px->y() < calibration.camera.height;
    if (visible) ++r.visible_slices;
    for (const scenario::DroneState& other : event_world.other_drones(1e-9 * slice_end_ns)) {
      const std::optional<Eigen::Vector2d> other_px = camera.project(T_EW * other.p_W);
      constexpr double kInside = 30.0;  // [px]
      if (!other_px || other_px->x() < kInside || other_px->y() < kInside ||
          other_px->x() >= calibration.camera.width - kInside ||
          other_px->y() >= calibration.camera.height - kInside) {
        continue;
      }
      ++r.other_drone_visible_slices;
      const auto& tracks = cct.tracks();
      if (std::any_of(tracks.begin(), tracks.end(), [&](const tracker::ObjectTrack& tr) {
            return tr.is_drone && !tr.is_landing && tr.box.contains(other_px->x(), other_px->y());
          })) {
        ++r.other_drone_tracked_slices;
      }
    }
    if (m && r.first_measurement_s < 0) r.first_measurement_s = 1e-9 * (slice_end_ns - start_ns);
    if (visible && r.first_measurement_s >= 0) ++r.visible_since_first;
    const bool silent_part = slice_end_ns >= silent_from_ns;
    if (silent_part && visible) ++r.silent_visible_slices;
    if (trace && ((trace > 0 && (slice_end_ns / 1000000) % trace == 0) || (trace < 0 && !m))) {
      std::fprintf(stderr, "t %.3f truth (%.1f, %.1f)%s", 1e-9 * slice_end_ns, px ? px->x() : -1.0,
                   px ? px->y() : -1.0, visible ? "" : " out");
      for (const auto& tr : cct.tracks()) {
        std::fprintf(stderr, " | id %u c(%.1f, %.1f) %.0fx%.0f st %d d%d l%d mm %.2f sym %.2f rs %d",
                     tr.id, tr.box.cx(), tr.box.cy(), tr.box.w, tr.box.h,
                     static_cast<int>(tr.state), tr.is_drone, tr.is_landing,
                     tr.micro_motion_score, tr.symmetry_score, tr.radar_supported);
      }
      const Eigen::Vector3d truth_E = T_EW * truth.p_W;
      std::fprintf(stderr, " || truth_E (%.2f %.2f %.2f)", truth_E.x(), truth_E.y(), truth_E.z());
      if (m) std::fprintf(stderr, " m D %.2f p_E (%.2f %.2f %.2f)", m->radar_distance_m,
                          m->p_E.x(), m->p_E.y(), m->p_E.z());
      for (const auto& rt : cct.radar_targets().targets()) {
        if (rt.hits < 20) continue;
        std::fprintf(stderr, " | rt %u p(%.2f %.2f %.2f) |v| %.2f rr %.2f dop %.2f h %u/%u%s", rt.id,
                     rt.p_E.x(), rt.p_E.y(), rt.p_E.z(), rt.v_E.norm(), rt.range_rate_mps,
                     rt.doppler_mps, rt.hits, rt.scans, rt.confirmed ? " C" : "");
      }
      std::fprintf(stderr, "\n");
    }
    if (!m) continue;
    if (r.first_measurement_s < 0) r.first_measurement_s = 1e-9 * (slice_end_ns - start_ns);
    ++r.measured_slices;
    r.mean_symmetry_score += m->symmetry_score;
    r.mean_confidence += m->confidence;
    if (m->flags & tracker::flags::kRadarSilent) ++r.measurements_radar_silent;
    if (m->flags & tracker::flags::kRadarValid) ++r.measurements_with_radar;
    if (m->flags & tracker::flags::kRadarAcquired) ++r.measurements_radar_acquired;
    const tracker::Box box = tracker::Box::from_centre(m->box_cx, m->box_cy, m->box_width,
                                                       m->box_height);
    // On the drone: the measurement's box centre lies within the drone's true image (a box
    // on the visible part of a half-occluded drone counts; one on a nearby object does not).
    const bool contains = visible && true_img->box.contains(m->box_cx, m->box_cy);
    (void)box;
    if (visible && contains) ++r.tracked_slices;
    if (visible && contains) ++r.tracked_since_first;
    if (silent_part && visible && contains) ++r.silent_tracked_slices;
    if (silent_part && (m->flags & tracker::flags::kRadarSilent)) ++r.silent_flagged_measurements;
    if (visible && (m->flags & tracker::flags::kEventValid)) {
      box_errors.push_back(std::hypot(m->box_cx - px->x(), m->box_cy - px->y()));
      if (origin_px) {
        origin_errors.push_back(
            std::hypot(m->box_cx - origin_px->x(), m->box_cy - origin_px->y()));
      }
    }
    if (box_other > box_target) ++r.wrong_object_slices;
    if (box_target == 0 && !contains) ++r.off_target_slices;
    if (have_landing && m->track_id != last_landing) ++r.id_switches;
    if (std::find(r.landing_ids.begin(), r.landing_ids.end(), m->track_id) == r.landing_ids.end()) {
      r.landing_ids.push_back(m->track_id);
    }
    have_landing = true;
    last_landing = m->track_id;
  }

  // Radar: each scan's final decisions against its labels; scans delivered but never used by a
  // slice keep kInvalid (removed), frames never delivered are not counted.
  for (const auto& [stamp, rec] : scans) {
    for (std::size_t i = 0; i < rec.labels.size(); ++i) {
      const bool kept = rec.decisions[i] == tracker::PointDecision::kLandingDrone;
      const bool truth = rd::is_target_drone(rec.labels[i].kind);
      count(r.radar_confusion_all, truth, kept);
      if (stamp >= warmup_end_ns) count(r.radar_confusion, truth, kept);
    }
  }
  if (r.measured_slices > 0) {
    r.mean_symmetry_score /= static_cast<double>(r.measured_slices);
    r.mean_confidence /= static_cast<double>(r.measured_slices);
  }
  r.box_error_px = distribution(std::move(box_errors));
  r.origin_error_px = distribution(std::move(origin_errors));
  const tracker::Counters& k = cct.counters();
  r.events_invalid = k.events_out_of_range + k.events_time_backwards + k.events_after_slice;
  r.radar_points_invalid =
      k.radar_points_non_finite + k.radar_points_out_of_range + k.radar_points_inconsistent;
  return r;
}

std::string format_report(const EvalResult& r) {
  std::string s;
  auto pct = [](double x) { return 100.0 * x; };
  s += fmt::format("scenario            {} ({:.2f} s: {} slices, {} events, {} scans, {} points)\n",
                   r.scenario, r.seconds, r.slices, r.events, r.scans, r.radar_points);
  auto conf = [&](const char* name, const Confusion& c) {
    s += fmt::format(
        "{:<8} filtering (Fig. 2c)  recall {:6.2f} %  precision {:6.2f} %   identification "
        "(§6.3)  recall {:6.2f} %  precision {:6.2f} %\n",
        name, pct(c.filter_recall()), pct(c.filter_precision()), pct(c.drone_recall()),
        pct(c.drone_precision()));
    s += fmt::format(
        "         drone kept {} / removed {}, background kept {} / removed {}\n", c.drone_kept,
        c.drone_removed, c.background_kept, c.background_removed);
  };
  s += "after the warm-up:\n";
  conf("events", r.event_confusion);
  s += fmt::format("         drone events removed: {} outside the landing box, {} in it (SAE noise)\n",
                   r.drone_events_outside_box, r.drone_events_filtered_in_box);
  conf("radar", r.radar_confusion);
  s += "whole span, acquisition included:\n";
  conf("events", r.event_confusion_all);
  conf("radar", r.radar_confusion_all);
  s += fmt::format("first measurement   {:.3f} s\n", r.first_measurement_s);
  s += fmt::format(
      "after warm-up       {} slices, drone in view {}, measured {}, tracked {} ({:.2f} %)\n",
      r.eval_slices, r.visible_slices, r.measured_slices, r.tracked_slices,
      pct(r.tracked_fraction()));
  s += fmt::format("since acquisition   {} slices in view, tracked {} ({:.2f} %)\n",
                   r.visible_since_first, r.tracked_since_first,
                   pct(r.tracked_fraction_since_acquisition()));
  s += fmt::format("box centre error    median {:.2f} px, p90 {:.2f} px, max {:.2f} px (n {})\n",
                   r.box_error_px.median, r.box_error_px.p90, r.box_error_px.max,
                   r.box_error_px.n);
  s += fmt::format("  vs body origin    median {:.2f} px, p90 {:.2f} px\n", r.origin_error_px.median,
                   r.origin_error_px.p90);
  std::string ids;
  for (std::uint32_t id : r.landing_ids) ids += fmt::format(" {}", id);
  s += fmt::format("landing track       ids{}, {} switches, {} slices on another object, {} off target\n",
                   ids.empty() ? " none" : ids, r.id_switches, r.wrong_object_slices,
                   r.off_target_slices);
  s += fmt::format("measurement scores  symmetry {:.3f}, confidence {:.3f} (means)\n",
                   r.mean_symmetry_score, r.mean_confidence);
  if (r.other_drone_visible_slices > 0) {
    s += fmt::format("other drone         in view {} slices, tracked as a non-landing drone {} "
                     "({:.2f} %)\n",
                     r.other_drone_visible_slices, r.other_drone_tracked_slices,
                     100.0 * static_cast<double>(r.other_drone_tracked_slices) /
                         static_cast<double>(r.other_drone_visible_slices));
  }
  if (r.injected_events + r.injected_points > 0) {
    s += fmt::format("injected bad input  {} events, {} points\n", r.injected_events,
                     r.injected_points);
  }
  if (r.silent_visible_slices > 0) {
    s += fmt::format("radar stopped       {} slices in view after the timeout, tracked {}, {} "
                     "measurements flagged radar-silent\n",
                     r.silent_visible_slices, r.silent_tracked_slices,
                     r.silent_flagged_measurements);
  }
  s += fmt::format(
      "measurements        {} with radar, {} radar-silent; skipped inputs: {} events, {} points\n",
      r.measurements_with_radar, r.measurements_radar_silent, r.events_invalid,
      r.radar_points_invalid);
  s += fmt::format("radar-first         {} slice measurements of a radar-acquired drone, {} of "
                   "the radar target alone\n",
                   r.measurements_radar_acquired, r.radar_target_measurements);
  return s;
}

}  // namespace mmeloc::tracker_eval

namespace mmeloc::tracker_eval {

std::vector<Encounter> encounters(const EvalOptions& o, double t_from_s, double t_to_s) {
  const ed::EventDriverParams ecfg =
      ed::load_event_driver_params(resolve(o.root_dir, o.event_driver_config));
  const rd::RadarDriverConfig rcfg =
      rd::load_radar_driver_config(resolve(o.root_dir, o.radar_driver_config));
  const geometry::Calibration calibration =
      geometry::load_calibration(resolve(o.root_dir, rcfg.calibration));
  const geometry::PinholeCamera camera(calibration.camera);
  const Eigen::Isometry3d T_EW = calibration.T_WE.inverse();
  const std::uint64_t seed = o.seed >= 0 ? static_cast<std::uint64_t>(o.seed) : ecfg.sim.seed;
  const scenario::World world(scenario::load_scenario(resolve(o.root_dir, o.scenario_file)), seed);
  t_to_s = std::min(t_to_s, world.duration_s());
  std::map<int, Encounter> best;
  const double fx = calibration.camera.fx;
  for (double t = t_from_s; t <= t_to_s; t += 0.01) {
    const Eigen::Vector3d drone_E = T_EW * world.drone(t).p_W;
    const auto drone_px = camera.project(drone_E);
    if (!drone_px) continue;
    for (const scenario::DistractorState& d : world.distractors(t)) {
      if (!d.active) continue;
      double dist = std::numeric_limits<double>::infinity();
      if (const auto* sh = std::get_if<scenario::ShadowDetail>(&d.detail)) {
        // The ray to the drone meets the shadow's surface; the edge's signed distance from that
        // point, scaled to pixels at the surface's depth.
        const Eigen::Vector3d o_W = calibration.T_WE.translation();
        const Eigen::Vector3d ray_W = world.drone(t).p_W - o_W;
        if (std::abs(ray_W.z()) < 1e-9) continue;
        const double s = (d.p_W.z() - o_W.z()) / ray_W.z();
        if (s <= 0) continue;
        const Eigen::Vector3d hit = o_W + s * ray_W;
        dist = std::abs((hit - d.p_W).dot(sh->shadow_side_W)) * fx / (hit - o_W).norm();
      } else {
        const auto px = camera.project(T_EW * d.p_W);
        if (!px) continue;
        dist = (*px - *drone_px).norm();
      }
      auto it = best.find(d.id);
      if (it == best.end() || dist < it->second.distance_px) {
        best[d.id] = {d.id, std::string(scenario::to_string(d.kind)), t, dist};
      }
    }
  }
  std::vector<Encounter> out;
  for (const auto& [id, e] : best) {
    (void)id;
    out.push_back(e);
  }
  std::sort(out.begin(), out.end(),
            [](const Encounter& a, const Encounter& b) { return a.distance_px < b.distance_px; });
  return out;
}

}  // namespace mmeloc::tracker_eval

namespace mmeloc::tracker_eval {

double find_in_view_window(const EvalOptions& o, double seconds, double margin_px,
                           double t_from_s, double t_to_s) {
  const ed::EventDriverParams ecfg =
      ed::load_event_driver_params(resolve(o.root_dir, o.event_driver_config));
  const rd::RadarDriverConfig rcfg =
      rd::load_radar_driver_config(resolve(o.root_dir, o.radar_driver_config));
  const geometry::Calibration calibration =
      geometry::load_calibration(resolve(o.root_dir, rcfg.calibration));
  const geometry::PinholeCamera camera(calibration.camera);
  const Eigen::Isometry3d T_EW = calibration.T_WE.inverse();
  const std::uint64_t seed = o.seed >= 0 ? static_cast<std::uint64_t>(o.seed) : ecfg.sim.seed;
  const scenario::World world(scenario::load_scenario(resolve(o.root_dir, o.scenario_file)), seed);
  const double w = calibration.camera.width, h = calibration.camera.height;
  t_to_s = std::min(t_to_s, world.duration_s() - seconds);
  double run_start = -1.0;
  const auto steps = static_cast<long>(std::ceil((t_to_s + seconds - t_from_s) / 0.01 - 1e-9));
  for (long k = 0; k <= steps; ++k) {
    const double t = t_from_s + 0.01 * static_cast<double>(k);
    const auto px = camera.project(T_EW * world.drone(t).p_W);
    const bool in = px && px->x() >= margin_px && px->y() >= margin_px &&
                    px->x() < w - margin_px && px->y() < h - margin_px;
    if (!in) {
      run_start = -1.0;
      continue;
    }
    if (run_start < 0) run_start = t;
    if (run_start > t_to_s) return -1.0;
    if (t - run_start >= seconds - 1e-6) return run_start;
  }
  return -1.0;
}

}  // namespace mmeloc::tracker_eval

namespace mmeloc::tracker_eval {

void simulate_inputs(
    const EvalOptions& o,
    const std::function<void(std::int64_t, std::int64_t, std::span<const ed::Event>)>& on_slice,
    const std::function<void(std::int64_t, std::span<const rd::RadarPoint>)>& on_scan,
    const std::function<void(std::int64_t, std::int64_t, std::span<const ed::Event>)>&
        on_second_slice) {
  const std::string root = o.root_dir;
  const ed::EventDriverParams ecfg =
      ed::load_event_driver_params(resolve(root, o.event_driver_config));
  const rd::RadarDriverConfig rcfg =
      rd::load_radar_driver_config(resolve(root, o.radar_driver_config));
  const geometry::Calibration calibration =
      geometry::load_calibration(resolve(root, rcfg.calibration));
  const std::uint64_t event_seed = o.seed >= 0 ? static_cast<std::uint64_t>(o.seed) : ecfg.sim.seed;
  const std::uint64_t radar_seed = o.seed >= 0 ? static_cast<std::uint64_t>(o.seed) : rcfg.sim.seed;
  const scenario::ScenarioConfig sc = scenario::load_scenario(resolve(root, o.scenario_file));
  const scenario::World event_world(sc, event_seed);
  const scenario::World radar_world(sc, radar_seed);
  ed::sim::EventCameraSimulator event_sim(event_world, calibration, ecfg.sim.camera, event_seed);
  std::unique_ptr<ed::sim::EventCameraSimulator> second_sim;
  if (on_second_slice) {
    const std::optional<geometry::Calibration> view = geometry::second_camera_view(calibration);
    if (!view) {
      throw std::invalid_argument("calibration " + resolve(root, rcfg.calibration) +
                                  " has no second_camera (the stereo baseline needs one)");
    }
    // The same scene from the second camera; its own sensor noise.
    second_sim = std::make_unique<ed::sim::EventCameraSimulator>(event_world, *view,
                                                                 ecfg.sim.camera, event_seed + 1);
  }
  const rd::ChirpConfig chirp = rd::load_chirp_config(resolve(root, rcfg.chirp_cfg));
  const std::int64_t start_ns = std::llround(o.start_s * 1e9);
  rd::SimulatedRadarSource radar_sim(radar_world, calibration, chirp,
                                     evaluation_processing(resolve(root, rcfg.processing)),
                                     rcfg.sim.params, radar_seed, start_ns);
  const auto period_ns = static_cast<std::int64_t>(std::llround(chirp.frame_period_s * 1e9));
  const std::int64_t slice_us = ecfg.slice_us;
  const std::int64_t start_us = std::llround(o.start_s * 1e6);
  const std::int64_t end_us = start_us + std::llround(o.seconds * 1e6);
  std::vector<ed::Event> events;
  std::vector<ed::sim::EventLabel> labels;
  rd::RadarFrame frame;
  std::vector<rd::PointLabel> point_labels;
  for (std::int64_t t = start_us; t + slice_us <= end_us; t += slice_us) {
    const std::int64_t slice_end_ns = (t + slice_us) * 1000;
    while (radar_sim.next_frame_start_ns() + period_ns <= slice_end_ns &&
           radar_sim.next(frame, point_labels)) {
      on_scan(frame.stamp_ns, frame.points);
    }
    event_sim.simulate(t, t + slice_us, events, labels);
    on_slice(t, t + slice_us, events);
    if (second_sim) {
      second_sim->simulate(t, t + slice_us, events, labels);
      on_second_slice(t, t + slice_us, events);
    }
  }
}

struct DroneTruth::Impl {
  geometry::Calibration calibration;
  geometry::PinholeCamera camera;
  Eigen::Isometry3d T_EW;
  scenario::World world;
};

DroneTruth::DroneTruth(const EvalOptions& o) {
  const ed::EventDriverParams ecfg =
      ed::load_event_driver_params(resolve(o.root_dir, o.event_driver_config));
  const rd::RadarDriverConfig rcfg =
      rd::load_radar_driver_config(resolve(o.root_dir, o.radar_driver_config));
  const geometry::Calibration calibration =
      geometry::load_calibration(resolve(o.root_dir, rcfg.calibration));
  const std::uint64_t seed = o.seed >= 0 ? static_cast<std::uint64_t>(o.seed) : ecfg.sim.seed;
  impl_ = std::make_unique<Impl>(Impl{
      calibration, geometry::PinholeCamera(calibration.camera), calibration.T_WE.inverse(),
      scenario::World(scenario::load_scenario(resolve(o.root_dir, o.scenario_file)), seed)});
}

DroneTruth::~DroneTruth() = default;

std::optional<Eigen::Vector2d> DroneTruth::image_centre(std::int64_t t_ns) const {
  return true_image_centre(impl_->world.drone_at_ns(t_ns), impl_->camera, impl_->T_EW);
}

}  // namespace mmeloc::tracker_eval
