#include "mmeloc/tracker/cct.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace mmeloc::tracker {

namespace {

std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  const std::int64_t q = a / b;
  return (a % b != 0 && ((a < 0) != (b < 0))) ? q - 1 : q;
}

std::int64_t ms_to_ns(double ms) { return static_cast<std::int64_t>(std::llround(ms * 1e6)); }

// Least-squares slope dy/dt [unit/s] of samples (t_ns, y) with t >= t_min; false if fewer than
// two samples or a span under min_span_ns.
template <class Ring, class Get>
bool fit_slope(const Ring& r, std::int64_t t_min, std::int64_t min_span_ns, Get get, double& slope,
               std::size_t* used = nullptr, double* slope_se = nullptr) {
  double st = 0.0, sy = 0.0, stt = 0.0, sty = 0.0, syy = 0.0;
  std::size_t n = 0;
  std::int64_t t0 = 0, t_first = 0, t_last = 0;
  for (std::size_t i = 0; i < r.size; ++i) {
    const auto& s = r[i];
    if (s.t_ns < t_min) continue;
    if (n == 0) {
      t0 = s.t_ns;
      t_first = s.t_ns;
    }
    t_last = s.t_ns;
    const double t = 1e-9 * static_cast<double>(s.t_ns - t0);
    const double y = get(s);
    st += t;
    sy += y;
    stt += t * t;
    sty += t * y;
    syy += y * y;
    ++n;
  }
  if (used != nullptr) *used = n;
  if (n < 2 || t_last - t_first < min_span_ns) return false;
  const double dn = static_cast<double>(n);
  const double den = dn * stt - st * st;
  if (!(den > 0.0)) return false;
  slope = (dn * sty - st * sy) / den;
  if (slope_se != nullptr) {
    // Standard error of the least-squares slope: residual variance over the spread of the times
    // (infinite with two samples, which fit any line exactly).
    const double s_tt = den / dn, s_ty = sty - st * sy / dn, s_yy = syy - sy * sy / dn;
    const double rss = std::max(0.0, s_yy - slope * s_ty);
    *slope_se =
        n > 2 ? std::sqrt(rss / (dn - 2.0) / s_tt) : std::numeric_limits<double>::infinity();
  }
  return true;
}

// The radar fields of a measurement from one observation.
void set_radar_fields(DroneMeasurement& m, const RadarObservation& obs) {
  m.radar_distance_m = obs.D_m;
  m.radar_direction_R = obs.v_R;
  m.radar_point_E = obs.centroid_E;
  m.radar_stamp_ns = obs.stamp_ns;
  m.radar_point_count = obs.count;
}

}  // namespace

Cct::Cct(const Params& params, const geometry::Calibration& calibration)
    : params_(params),
      calibration_(calibration),
      camera_(calibration.camera),
      width_(calibration.camera.width),
      height_(calibration.camera.height),
      sae_(params.sae, width_, height_),
      grid_(params.grid, width_, height_),
      tracker_(params.kalman),
      radar_(params.radar, calibration.T_ER),
      radar_targets_(params.radar_targets, calibration.T_ER),
      alignment_(params.alignment, camera_),
      micro_(params.micro_motion, width_, height_),
      structure_(params.structure),
      selector_(params.landing) {}

void Cct::reset() { reset_state(); }

void Cct::reset_state() {
  sae_.reset();
  grid_.reset();
  micro_.reset();
  tracker_.reset();
  radar_.reset();
  radar_targets_.reset();
  landing_target_id_.reset();
  last_track_id_.reset();
  last_fix_.reset();
  extent_m_.reset();
  have_cue_box_ = false;
  have_cue_drone_ = false;
  selector_.reset();
  evidence_.clear();
  landing_ = LandingMemory{};
  have_event_time_ = false;
  have_slice_ = false;
  have_scan_ = false;
  have_measurement_ = false;
  tracks_out_.clear();
  last_decisions_ = nullptr;
}

std::optional<DroneMeasurement> Cct::feed_events(std::span<const event_driver::Event> events,
                                                 std::int64_t slice_end_ns) {
  counters_.events_in += events.size();
  decisions_.assign(events.size(),
                    EventDecision::make(EventFilterResult::kInvalid, EventRegion::kNone));
  last_decisions_ = nullptr;
  const std::int64_t reset_ns = ms_to_ns(params_.input.clock_reset_ms);
  if (have_slice_ && slice_end_ns < last_slice_end_ns_) {
    if (last_slice_end_ns_ - slice_end_ns > reset_ns) {
      ++counters_.clock_resets;
      reset_state();
    } else {
      ++counters_.slices_time_backwards;
      return std::nullopt;
    }
  }
  ++counters_.slices;
  have_slice_ = true;
  last_slice_end_ns_ = slice_end_ns;

  // 1-2. Event path: checks, SAE filter, grid and histogram windows. No allocation per event.
  const std::int64_t latest_us = floor_div(slice_end_ns, 1000) + params_.input.slice_tolerance_us;
  const std::int64_t reset_us = floor_div(reset_ns, 1000);
  const std::int64_t reorder_us = params_.input.reorder_tolerance_us;
  const auto width = static_cast<std::uint32_t>(width_);
  const auto height = static_cast<std::uint32_t>(height_);
  std::uint64_t kept = 0, noise = 0, burst = 0;
  constexpr std::size_t kPrefetch = 8;  // events ahead: overlaps the cache misses of noise
  for (std::size_t i = 0; i < events.size(); ++i) {
    const event_driver::Event& e = events[i];
    if (i + kPrefetch < events.size()) {
      const event_driver::Event& ahead = events[i + kPrefetch];
      if (ahead.x < width && ahead.y < height) sae_.prefetch(ahead.x, ahead.y);
    }
    if (e.x >= width || e.y >= height) {
      ++counters_.events_out_of_range;
      continue;
    }
    std::int64_t t = e.t_us;
    if (t > latest_us) {
      ++counters_.events_after_slice;
      continue;
    }
    if (have_event_time_ && t < newest_event_us_) [[unlikely]] {
      const std::int64_t back = newest_event_us_ - t;
      if (back <= reorder_us) {
        ++counters_.events_reordered;
        t = newest_event_us_;
      } else if (back > reset_us) {
        // The camera clock restarted mid-slice: start over from this event.
        ++counters_.clock_resets;
        sae_.reset();
        grid_.reset();
        micro_.reset();
      } else {
        ++counters_.events_time_backwards;
        continue;
      }
    }
    have_event_time_ = true;
    newest_event_us_ = t;
    const int p = e.p != 0 ? 1 : 0;
    const EventFilterResult r = sae_.process(t, e.x, e.y, p);
    decisions_[i] = EventDecision::make(r, EventRegion::kNone);
    if (r == EventFilterResult::kKept) {
      grid_.add(t, e.x, e.y, p);
      micro_.add(t, e.x, e.y, p);
      ++kept;
    } else if (r == EventFilterResult::kNoise) {
      ++noise;
    } else {
      ++burst;
    }
  }
  counters_.events_kept += kept;
  counters_.events_noise += noise;
  counters_.events_burst += burst;

  const std::int64_t now_us = floor_div(slice_end_ns, 1000);
  const std::vector<Proposal>& proposals = grid_.detect(now_us);
  micro_.advance(now_us);

  // 3. Kalman tracks.
  tracker_.update(slice_end_ns, proposals);
  counters_.tracks_created = tracker_.created();
  counters_.tracks_deleted = tracker_.deleted();
  sync_evidence();

  // 4. Radar alignment with the scan nearest in time.
  RadarScanE* scan = radar_.scan_for(slice_end_ns);
  const bool radar_silent =
      !have_scan_ || slice_end_ns - last_scan_ns_ > ms_to_ns(params_.radar.timeout_ms);
  if (scan == nullptr) ++counters_.slices_without_radar;
  align_radar(scan);

  // 5. Micro-motion, structure and drone classification.
  update_evidence(slice_end_ns);
  for (std::size_t k = 0; k < evidence_.size(); ++k) {
    Evidence& ev = evidence_[k];
    const KfTrack& t = tracker_.tracks()[k];
    const bool live = t.state == TrackState::kConfirmed || t.state == TrackState::kCoasting;
    // Hysteresis: a drone keeps its role down to release_ratio x the micro-motion minimum and
    // symmetry_release_ratio x the symmetry minimum (its structure, once seen, does not change).
    // The hysteresis holds only what the cues themselves showed: a track made a drone by its
    // radar target alone must show the cues in full to become one by them.
    const bool was = ev.is_drone && !ev.radar_acquired;
    const double keep_micro = was ? params_.classifier.release_ratio : 1.0;
    const double keep_sym = was ? params_.classifier.symmetry_release_ratio : 1.0;
    ev.is_drone = live && radar_supported(ev, radar_silent) &&
                  ev.micro >= keep_micro * params_.classifier.micro_motion_min &&
                  ev.symmetry >= keep_sym * params_.classifier.symmetry_min;
  }
  acquire_by_radar(slice_end_ns);

  // 6. The landing drone.
  select_landing();

  // 7. Outputs.
  fill_outputs(events, slice_end_ns, scan);
  return make_measurement(slice_end_ns, scan, radar_silent);
}

void Cct::sync_evidence() {
  const auto& tracks = tracker_.tracks();
  evidence_next_.clear();
  for (const KfTrack& t : tracks) {
    auto it = std::find_if(evidence_.begin(), evidence_.end(),
                           [&t](const Evidence& e) { return e.id == t.id; });
    if (it != evidence_.end()) {
      evidence_next_.push_back(std::move(*it));
    } else {
      Evidence ev;
      ev.id = t.id;
      evidence_next_.push_back(std::move(ev));
    }
  }
  evidence_.swap(evidence_next_);
}

bool Cct::radar_supported(const Evidence& ev, bool silent) const {
  if (!params_.classifier.require_radar || silent) return true;
  return ev.ever_supported && ev.scans_missed <= params_.alignment.support_hold_scans;
}

void Cct::align_radar(RadarScanE* scan) {
  if (scan == nullptr) return;
  const auto& tracks = tracker_.tracks();
  boxes_.clear();
  box_track_.clear();
  for (std::size_t k = 0; k < tracks.size(); ++k) {
    if (tracks[k].state == TrackState::kLost) continue;
    boxes_.push_back(tracks[k].box());
    box_track_.push_back(static_cast<int>(k));
  }
  // A box's object is where its last aligned scan put it, moved on at its range rate: while the
  // support holds (a sparse cloud misses the drone for a few scans) nothing else along the box's
  // cone may stand in for it. Slack: the fastest a landing multirotor closes or opens the range
  // (where the Doppler aliases) over the time since.
  range_priors_.assign(boxes_.size(), RangePrior{});
  for (std::size_t b = 0; b < boxes_.size(); ++b) {
    const Evidence& ev = evidence_[static_cast<std::size_t>(box_track_[b])];
    if (!ev.has_obs || ev.scans_missed > params_.alignment.support_hold_scans) continue;
    const double dt = 1e-9 * static_cast<double>(scan->stamp_ns - ev.obs.stamp_ns);
    if (!(dt >= 0.0)) continue;
    const double v_max = params_.radar_targets.max_speed_mps;
    const double rate = ev.range_rate_known ? std::clamp(ev.range_rate, -v_max, v_max) : 0.0;
    RangePrior& p = range_priors_[b];
    p.valid = true;
    p.distance_m = ev.obs.centroid_E.norm() + rate * dt;
    p.slack_m = v_max * dt;
    move_prior_to_nearer_return(boxes_[b], *scan, p);
  }
  alignment_.align(boxes_, *scan, alignments_, point_owner_, range_priors_);
  for (std::size_t b = 0; b < boxes_.size(); ++b) {
    Evidence& ev = evidence_[static_cast<std::size_t>(box_track_[b])];
    const BoxAlignment& a = alignments_[b];
    const bool new_scan = ev.checked_seq != scan->seq;
    ev.checked_seq = scan->seq;
    if (!a.supported()) {
      ++counters_.boxes_without_radar;
      if (new_scan) ++ev.scans_missed;
      continue;
    }
    ev.ever_supported = true;
    ev.scans_missed = 0;
    ev.association = a.score;
    if (ev.has_obs && ev.obs.seq == scan->seq) continue;  // this scan is already in the history
    const RadarObservation obs = RadarTrackingModel::observe(*scan, a.points);
    // Eq. 5 between consecutive scans only: a gap would make U_E span several scan intervals.
    if (ev.has_obs && obs.seq == ev.obs.seq + 1) {
      ev.U_E = obs.centroid_E - ev.obs.centroid_E;
      ev.has_U = true;
      ev.U_seq = obs.seq;
    }
    ev.obs = obs;
    ev.has_obs = true;
    ev.ranges->push({obs.stamp_ns, obs.D_m});
  }
}

// What the camera shows along a box's ray is the nearest object in its cone; the radar also sees
// what lies behind a small drone (ceiling, walls). So a persistent return in the cone nearer than
// the prior's gate means the prior holds on to something behind the drone, which the first scans
// found while the drone itself was not yet detected (at start-up the moving-target pass has no
// scene yet, and walls at the drone's range hide it): the prior moves to the nearer return.
// Persistent: tracked for nearer_return_age_s (longer than anything crossing the cone stays in it)
// and seen in confirm_seen_ratio of its scans, and in this one. Nothing farther ever takes a prior
// over, so the ceiling behind the drone cannot.
void Cct::move_prior_to_nearer_return(const Box& box, const RadarScanE& scan, RangePrior& prior) {
  const Eigen::Vector3d ray = alignment_.ray_through(box);
  const double half_angle = alignment_.angular_half_extent(box, ray);
  const double max_angle = half_angle + params_.alignment.angle_margin_deg * std::numbers::pi / 180.0;
  const double lower =
      prior.distance_m - 0.5 * alignment_.depth_gate(half_angle, prior.distance_m) - prior.slack_m;
  const RadarTargetParams& rp = params_.radar_targets;
  double nearest = lower;
  for (const RadarTarget& t : radar_targets_.targets()) {
    if (t.observed_seq != scan.seq) continue;
    const double age_s = 1e-9 * static_cast<double>(t.stamp_ns - t.born_ns);
    const double seen = static_cast<double>(t.hits) / static_cast<double>(std::max(1u, t.scans));
    if (age_s < params_.alignment.nearer_return_age_s || seen < rp.confirm_seen_ratio) continue;
    const Eigen::Vector3d& c = t.observation.centroid_E;
    const double d = c.norm();
    if (!(d < nearest)) continue;
    if (std::acos(std::clamp(c.dot(ray) / d, -1.0, 1.0)) > max_angle) continue;
    nearest = d;
  }
  if (nearest < lower) {
    prior.distance_m = nearest;
    prior.slack_m = 0.0;
    ++counters_.range_priors_moved_nearer;
  }
}

void Cct::update_evidence(std::int64_t slice_end_ns) {
  const auto& tracks = tracker_.tracks();
  const std::int64_t now_us = floor_div(slice_end_ns, 1000);
  const double alpha = params_.classifier.evidence_alpha;
  for (std::size_t k = 0; k < tracks.size(); ++k) {
    const KfTrack& t = tracks[k];
    Evidence& ev = evidence_[k];
    if (t.state == TrackState::kLost) continue;
    const Box box = t.box();
    ev.centres->push({slice_end_ns, box.cx(), box.cy(), 0.5 * (box.w + box.h)});
    if (t.state == TrackState::kTentative) continue;
    // Micro-motion every slice (cheap: the bins under the box), structure every period.
    const MicroMotionResult mm = micro_.analyse(box);
    ev.micro = (1.0 - alpha) * ev.micro + alpha * mm.score;
    if (!ev.structure_done || now_us - ev.last_structure_us >= params_.structure.period_us) {
      const StructureResult sr = structure_.extract(box, micro_, sae_, now_us);
      ev.symmetry = (1.0 - alpha) * ev.symmetry + alpha * sr.symmetry.score;
      if (sr.symmetry.rotor_count > 0) ev.rotor_count = sr.symmetry.rotor_count;
      ev.structure_done = true;
      ev.last_structure_us = now_us;
    }
    estimate_motion(ev, t, slice_end_ns);
  }
}

void Cct::estimate_motion(Evidence& ev, const KfTrack& t, std::int64_t now_ns) const {
  const std::int64_t window = ms_to_ns(params_.landing.motion_window_ms);
  const std::int64_t span = ms_to_ns(params_.landing.motion_min_span_ms);
  const std::int64_t t_min = now_ns - window;
  const double D = ev.has_obs ? ev.obs.D_m : params_.landing.nominal_range_m;
  double vx = 0.0, vy = 0.0, vs = 0.0, se_x = 0.0, se_y = 0.0, se_s = 0.0;
  const bool have_x = fit_slope(
      *ev.centres, t_min, span, [](const CentreSample& s) { return s.cx; }, vx, nullptr, &se_x);
  const bool have_y = fit_slope(
      *ev.centres, t_min, span, [](const CentreSample& s) { return s.cy; }, vy, nullptr, &se_y);
  const bool have_s = fit_slope(
      *ev.centres, t_min, span, [](const CentreSample& s) { return s.size; }, vs, nullptr, &se_s);
  ev.motion_known = have_x && have_y;
  if (!ev.motion_known) return;
  // [m/s] image speed at the drone's range; f in px.
  const double px_to_mps = D / calibration_.camera.fx;
  ev.lateral_speed = std::hypot(vx, vy) * px_to_mps;
  ev.lateral_speed_se = std::hypot(se_x, se_y) * px_to_mps;
  double dD = 0.0, se_D = 0.0;
  std::size_t n_ranges = 0;
  if (fit_slope(
          *ev.ranges, t_min, span, [](const RangeSample& s) { return s.D_m; }, dD, &n_ranges,
          &se_D) &&
      n_ranges >= 3) {
    ev.range_rate = dD;
    ev.range_rate_se = se_D;
    ev.range_rate_known = true;
  } else if (have_s) {
    // Without radar history: the box scales as 1/D, so D'/D = -s'/s.
    const Box b = t.box();
    const double size = std::max(1.0, 0.5 * (b.w + b.h));
    ev.range_rate = -D * vs / size;
    ev.range_rate_se = D * se_s / size;
    ev.range_rate_known = true;
  } else {
    ev.range_rate_known = false;
  }
}

const RadarTarget* Cct::landing_radar_target(std::int64_t now_ns) {
  // Usable: seen within the radar timeout (a target frozen by a silent radar is not), and in
  // the camera's view. The pad's approach is that view (the sensors look up along it): a target
  // outside the image is no drone coming down to this pad, and is where the walls' returns lie.
  const std::int64_t fresh_ns = ms_to_ns(params_.radar.timeout_ms);
  const auto usable = [this, now_ns, fresh_ns](const RadarTarget& t) {
    if (now_ns - t.observation.stamp_ns > fresh_ns) return false;
    const auto px = camera_.project(t.p_E);
    return px && px->x() >= 0.0 && px->y() >= 0.0 && px->x() < width_ && px->y() < height_;
  };
  if (landing_target_id_) {
    for (const RadarTarget& t : radar_targets_.targets()) {
      if (t.id == *landing_target_id_ && usable(t)) return &t;
    }
    landing_target_id_.reset();  // gone, stale or out of view: the best confirmed one again
  }
  // Another target is the landing drone only where the drone could have got to since it was last
  // located: within the target gate plus the fastest approach over the time elapsed. A return
  // elsewhere (another drone, a ghost) does not take over the moment the drone's own target
  // fades, as on touchdown, where the drone sinks below the radar's minimum range.
  if (last_fix_) {
    const double reach_m =
        params_.radar_targets.gate_m +
        params_.radar_targets.max_speed_mps * 1e-9 * static_cast<double>(now_ns - last_fix_->second);
    return radar_targets_.best([&](const RadarTarget& t) {
      return usable(t) && (t.p_E - last_fix_->first).norm() <= reach_m;
    });
  }
  return radar_targets_.best(usable);
}

void Cct::acquire_by_radar(std::int64_t slice_end_ns) {
  for (Evidence& ev : evidence_) ev.radar_acquired = false;  // judged anew every slice
  // Only while no track shows the drone's own event cues (those always win), and has not for
  // cue_hold_ms: short losses are the event tracker's to bridge.
  if (std::any_of(evidence_.begin(), evidence_.end(),
                  [](const Evidence& e) { return e.is_drone; })) {
    have_cue_drone_ = true;
    last_cue_drone_ns_ = slice_end_ns;
    return;
  }
  if (!params_.radar_targets.confirm_event_tracks) return;
  if (have_cue_drone_ &&
      slice_end_ns - last_cue_drone_ns_ <= ms_to_ns(params_.radar_targets.cue_hold_ms)) {
    return;
  }
  const RadarTarget* target = landing_radar_target(slice_end_ns);
  if (target == nullptr) return;
  const Eigen::Vector3d P = RadarTargetTracker::predict(*target, slice_end_ns);
  // The box the drone would have at the target's range (apparent size ~ 1 / range), once its cues
  // have shown it: a box much larger or smaller is another object, or the drone merged with one.
  const double range = (calibration_.T_ER.inverse() * P).norm();
  const double expected_area =
      have_cue_box_ && range > 0.0
          ? cue_box_.area() * (cue_range_m_ / range) * (cue_range_m_ / range)
          : 0.0;
  // The confirmed event track whose ray passes nearest the target, within its gate; the landing
  // track so far first.
  const auto& tracks = tracker_.tracks();
  const std::optional<std::uint32_t> landing = selector_.current();
  int best = -1;
  double best_perp = params_.radar_targets.gate_m;
  bool best_is_landing = false;
  for (std::size_t k = 0; k < tracks.size(); ++k) {
    const KfTrack& t = tracks[k];
    if (t.state != TrackState::kConfirmed && t.state != TrackState::kCoasting) continue;
    const Box box = t.box();
    if (expected_area > 0.0) {
      const double ratio = box.area() / expected_area;
      if (ratio > params_.kalman.max_area_ratio || ratio * params_.kalman.max_area_ratio < 1.0) {
        continue;
      }
    }
    const Eigen::Vector3d ray = camera_.back_project(box.centre());
    const double along = ray.dot(P);
    if (!(along > 0.0)) continue;
    const double perp = (P - along * ray).norm();
    if (perp > params_.radar_targets.gate_m) continue;
    const bool is_landing = landing && *landing == t.id;
    if ((is_landing && !best_is_landing) || (is_landing == best_is_landing && perp <= best_perp)) {
      best_perp = perp;
      best = static_cast<int>(k);
      best_is_landing = is_landing;
    }
  }
  if (best < 0) return;
  Evidence& ev = evidence_[static_cast<std::size_t>(best)];
  ev.is_drone = true;
  ev.radar_acquired = true;
}

void Cct::select_landing() {
  const auto& tracks = tracker_.tracks();
  candidates_.clear();
  for (std::size_t k = 0; k < tracks.size(); ++k) {
    const Evidence& ev = evidence_[k];
    if (!ev.is_drone) continue;
    LandingCandidate c;
    c.id = ev.id;
    c.motion_known = ev.motion_known;
    if (ev.motion_known) {
      c.range_rate_mps = ev.range_rate_known ? ev.range_rate : 0.0;
      c.range_rate_se_mps = ev.range_rate_known ? ev.range_rate_se : 0.0;
      c.speed_mps = std::hypot(c.range_rate_mps, ev.lateral_speed);
      // First-order propagation of both standard errors into the speed.
      c.speed_se_mps = c.speed_mps > 0.0 ? std::hypot(c.range_rate_mps * c.range_rate_se_mps,
                                                      ev.lateral_speed * ev.lateral_speed_se) /
                                               c.speed_mps
                                         : std::hypot(c.range_rate_se_mps, ev.lateral_speed_se);
    }
    const Eigen::Vector3d ray = camera_.back_project(tracks[k].box().centre());
    c.off_axis_rad = std::acos(std::clamp(ray.z(), -1.0, 1.0));
    candidates_.push_back(c);
  }
  selector_.select(candidates_);
}

float Cct::confidence(double micro, double symmetry, double association, bool radar_valid,
                      bool event_valid) {
  // Equal weights of the three cues; without radar the association cue is missing (at most 2/3),
  // a predicted box halves it.
  double c = (micro + symmetry + (radar_valid ? association : 0.0)) / 3.0;
  if (!event_valid) c *= 0.5;
  return static_cast<float>(std::clamp(c, 0.0, 1.0));
}

void Cct::fill_outputs(std::span<const event_driver::Event> events, std::int64_t slice_end_ns,
                       RadarScanE* scan) {
  const auto& tracks = tracker_.tracks();
  const std::optional<std::uint32_t> landing = selector_.current();
  const std::int64_t max_age = ms_to_ns(params_.radar.max_age_ms);
  tracks_out_.clear();
  for (std::size_t k = 0; k < tracks.size(); ++k) {
    const KfTrack& t = tracks[k];
    const Evidence& ev = evidence_[k];
    ObjectTrack o;
    o.id = t.id;
    o.box = t.box();
    o.velocity_px_s = t.velocity();
    o.age_ns = slice_end_ns - t.created_ns;
    o.hits = t.hits;
    o.misses = t.misses;
    o.state = t.state;
    o.associated = t.proposal >= 0;
    o.radar_supported =
        ev.ever_supported && ev.scans_missed <= params_.alignment.support_hold_scans;
    o.is_drone = ev.is_drone;
    o.is_landing = landing && *landing == t.id && ev.is_drone;
    const bool radar_fresh = ev.has_obs && std::llabs(slice_end_ns - ev.obs.stamp_ns) <= max_age;
    o.micro_motion_score = static_cast<float>(ev.micro);
    o.symmetry_score = static_cast<float>(ev.symmetry);
    o.association_score = o.radar_supported ? static_cast<float>(ev.association) : 0.0f;
    o.drone_score = confidence(ev.micro, ev.symmetry, ev.association, radar_fresh, o.associated);
    o.rotor_count = ev.rotor_count;
    o.ray_E = camera_.back_project(o.box.centre());
    if (ev.has_obs) {
      o.range_m = ev.obs.D_m;
      if (radar_fresh) o.p_E = o.ray_E * o.ray_E.dot(ev.obs.centroid_E);
    }
    if (ev.motion_known) {
      o.lateral_speed_mps = ev.lateral_speed;
      if (ev.range_rate_known) o.range_rate_mps = ev.range_rate;
    }
    tracks_out_.push_back(o);
  }

  // Regions of this slice's events, the landing drone's box first.
  struct Region {
    Box box;
    EventRegion region;
  };
  Region regions[64];
  std::size_t n_regions = 0;
  for (int pass = 0; pass < 3; ++pass) {
    for (const ObjectTrack& o : tracks_out_) {
      if (o.state == TrackState::kLost || n_regions == 64) continue;
      const EventRegion r = o.is_landing ? EventRegion::kLandingDrone
                            : o.is_drone ? EventRegion::kHoveringDrone
                                         : EventRegion::kObject;
      const int want = pass == 0 ? 3 : pass == 1 ? 2 : 1;
      if (static_cast<int>(r) != want) continue;
      regions[n_regions++] = {o.box, r};
    }
  }
  if (n_regions > 0) {
    for (std::size_t i = 0; i < events.size(); ++i) {
      if (decisions_[i].filter() == EventFilterResult::kInvalid) continue;
      const double x = events[i].x, y = events[i].y;
      for (std::size_t k = 0; k < n_regions; ++k) {
        if (regions[k].box.contains(x, y)) {
          decisions_[i] = EventDecision::make(decisions_[i].filter(), regions[k].region);
          break;
        }
      }
    }
  }

  // The scan's point decisions: the highest any slice gave a point (see ScanDecisions).
  if (scan != nullptr) {
    ScanDecisions& d = scan->decisions;
    for (std::size_t b = 0; b < boxes_.size(); ++b) {
      const ObjectTrack& o = tracks_out_[static_cast<std::size_t>(box_track_[b])];
      const PointDecision pd = o.is_landing ? PointDecision::kLandingDrone
                               : o.is_drone ? PointDecision::kHoveringDrone
                                            : PointDecision::kObject;
      for (std::uint32_t pi : alignments_[b].points) {
        const std::uint32_t input = scan->points[pi].index;
        if (pd > d.decisions[input]) {
          d.decisions[input] = pd;
          d.track_ids[input] = o.id;
        }
      }
    }
    ++d.revision;
    last_decisions_ = &d;
  }
}

std::optional<DroneMeasurement> Cct::make_measurement(std::int64_t slice_end_ns, RadarScanE* scan,
                                                      bool radar_silent) {
  const std::optional<std::uint32_t> landing = selector_.current();
  if (!landing) return std::nullopt;
  const auto& tracks = tracker_.tracks();
  std::size_t k = 0;
  while (k < tracks.size() && tracks[k].id != *landing) ++k;
  if (k == tracks.size() || !evidence_[k].is_drone) return std::nullopt;
  const KfTrack& t = tracks[k];
  Evidence& ev = evidence_[k];
  const ObjectTrack& o = tracks_out_[k];

  DroneMeasurement m;
  m.event_stamp_ns = slice_end_ns;
  m.track_id = t.id;
  m.box_cx = static_cast<float>(o.box.cx());
  m.box_cy = static_cast<float>(o.box.cy());
  m.box_width = static_cast<float>(o.box.w);
  m.box_height = static_cast<float>(o.box.h);
  m.velocity_px_s = o.velocity_px_s;
  m.ray_E = o.ray_E;
  m.flags = t.proposal >= 0 ? flags::kEventValid : flags::kEventStale;
  if (ev.radar_acquired) m.flags |= flags::kRadarAcquired;
  if (radar_silent) m.flags |= flags::kRadarSilent;
  if (scan == nullptr) m.flags |= flags::kRadarStale;

  const std::int64_t max_age = ms_to_ns(params_.radar.max_age_ms);
  bool radar_valid = false;
  if (ev.has_obs) {
    m.radar_distance_m = ev.obs.D_m;
    m.radar_direction_R = ev.obs.v_R;
    m.radar_point_E = ev.obs.centroid_E;
    m.radar_stamp_ns = ev.obs.stamp_ns;
    m.radar_point_count = ev.obs.count;
    if (std::llabs(slice_end_ns - ev.obs.stamp_ns) <= max_age) {
      radar_valid = true;
      m.flags |= flags::kRadarValid;
      m.p_E = m.ray_E * m.ray_E.dot(ev.obs.centroid_E);
      if (ev.has_U && ev.U_seq == ev.obs.seq) {
        m.flags |= flags::kTranslationValid;
        m.radar_translation_E = ev.U_E;
      }
      if (ev.reported_seq == ev.obs.seq) m.flags |= flags::kRadarRepeated;
      ev.reported_seq = ev.obs.seq;
      if (!ev.radar_acquired) {
        have_cue_box_ = true;
        cue_box_ = o.box;
        cue_range_m_ = ev.obs.D_m;
        // The events show this drone: remember its radar target (the one holding its points).
        double nearest = params_.radar_targets.gate_m;
        for (const RadarTarget& rt : radar_targets_.targets()) {
          const double d = (rt.observation.centroid_E - ev.obs.centroid_E).norm();
          if (rt.observed_seq == ev.obs.seq && d <= nearest) {
            nearest = d;
            landing_target_id_ = rt.id;
          }
        }
      }
    } else {
      m.flags |= flags::kRadarStale;
    }
  }
  describe_coverage(m, o.box, radar_valid ? std::optional<double>(ev.obs.centroid_E.norm())
                                          : std::nullopt);
  m.association_score = radar_valid ? static_cast<float>(ev.association) : 0.0f;
  m.micro_motion_score = static_cast<float>(ev.micro);
  m.symmetry_score = static_cast<float>(ev.symmetry);
  m.confidence = confidence(ev.micro, ev.symmetry, ev.association, radar_valid, t.proposal >= 0);

  // Remembered for radar-only tracking should the events stop.
  if (ev.has_obs) {
    if (landing_.valid && landing_.track_id == t.id && ev.obs.seq > landing_.obs.seq &&
        ev.obs.stamp_ns > landing_.obs.stamp_ns) {
      landing_.velocity_E = (ev.obs.centroid_E - landing_.obs.centroid_E) /
                            (1e-9 * static_cast<double>(ev.obs.stamp_ns - landing_.obs.stamp_ns));
    } else if (!landing_.valid || landing_.track_id != t.id) {
      landing_.velocity_E.setZero();
    }
    landing_.valid = true;
    landing_.track_id = t.id;
    landing_.box = o.box;
    landing_.obs = ev.obs;
    landing_.micro = m.micro_motion_score;
    landing_.symmetry = m.symmetry_score;
  }
  ++counters_.measurements;
  if (ev.radar_acquired) ++counters_.radar_acquired_measurements;
  have_measurement_ = true;
  last_measurement_ns_ = slice_end_ns;
  note_identity(m);
  return m;
}

void Cct::describe_coverage(DroneMeasurement& m, const Box& box,
                            std::optional<double> depth_m) {
  if (extent_track_id_ != m.track_id) {
    extent_m_.reset();  // another track: another drone, perhaps another size
    extent_track_id_ = m.track_id;
  }
  const geometry::CameraIntrinsics& K = camera_.intrinsics();
  std::optional<Eigen::Vector2d> expected_px;
  Eigen::Vector2d expected_sd_px = Eigen::Vector2d::Zero();
  if (extent_m_ && depth_m && *depth_m > 0.0) {
    expected_px = Eigen::Vector2d(extent_m_->x() * K.fx, extent_m_->y() * K.fy) / *depth_m;
    expected_sd_px = Eigen::Vector2d(std::sqrt(extent_var_m2_.x()) * K.fx,
                                     std::sqrt(extent_var_m2_.y()) * K.fy) / *depth_m;
  }
  const BoxCoverage c = box_coverage(box, width_, height_, expected_px, expected_sd_px);
  m.box_centre_var_px2 = c.extra_var_px2;
  if (c.clipped_x || c.clipped_y) m.flags |= flags::kBoxClipped;
  if (c.centre_px != box.centre()) {
    // The border cut the drone: its centre is where the whole box would have it.
    m.box_cx = static_cast<float>(c.centre_px.x());
    m.box_cy = static_cast<float>(c.centre_px.y());
    m.ray_E = camera_.back_project(c.centre_px);
    if ((m.flags & flags::kRadarValid) != 0) m.p_E = m.ray_E * m.ray_E.dot(m.radar_point_E);
  }
  // The drone's metric extent, from whole boxes at the radar's depth (apparent size ~ 1 / depth);
  // averaged over ~10 measurements, as a box's size jitters by its sparse edge events, and that
  // jitter's spread likewise.
  if (!c.clipped_x && !c.clipped_y && depth_m && *depth_m > 0.0) {
    const Eigen::Vector2d e(box.w * *depth_m / K.fx, box.h * *depth_m / K.fy);
    if (extent_m_) {
      const Eigen::Vector2d d = e - *extent_m_;
      extent_var_m2_ = 0.9 * extent_var_m2_ + 0.1 * d.cwiseProduct(d);
      extent_m_ = Eigen::Vector2d(0.9 * *extent_m_ + 0.1 * e);
    } else {
      extent_m_ = e;
      extent_var_m2_.setZero();
    }
  }
  // The drone's nearest parts lie half its extent nearer than its centre.
  if (depth_m && extent_m_ &&
      *depth_m - 0.5 * extent_m_->maxCoeff() < params_.radar.min_range_m) {
    m.flags |= flags::kRadarNearMinRange;
  }
}

void Cct::note_identity(DroneMeasurement& m) {
  // Another track than the last measurement's: a hand-over (the drone found again under a new
  // track, the radar target and its event track) or another drone; either way never the same
  // track silently.
  if (last_track_id_ && *last_track_id_ != m.track_id) {
    m.flags |= flags::kTrackSwitched;
    ++counters_.track_switches;
  }
  last_track_id_ = m.track_id;
  if ((m.flags & flags::kRadarValid) != 0) last_fix_.emplace(m.p_E, m.event_stamp_ns);
}

std::optional<DroneMeasurement> Cct::measure_radar_target(RadarScanE& scan) {
  const RadarTarget* target = landing_radar_target(scan.stamp_ns);
  if (target == nullptr || target->observed_seq != scan.seq) return std::nullopt;
  // Latched: the target measured alone stays the landing drone while it is usable, so that the
  // output does not jump between two drone-like targets.
  landing_target_id_ = target->id;
  const RadarObservation& obs = target->observation;
  for (std::uint32_t i : target->points) {
    const std::uint32_t input = scan.points[i].index;
    scan.decisions.decisions[input] = PointDecision::kLandingDrone;
    scan.decisions.track_ids[input] = kRadarTargetIdBit | target->id;
  }
  ++scan.decisions.revision;
  last_decisions_ = &scan.decisions;

  DroneMeasurement m;
  m.event_stamp_ns = scan.stamp_ns;  // no event slice: the measurement refers to the scan's time
  m.track_id = kRadarTargetIdBit | target->id;
  if (const auto px = camera_.project(obs.centroid_E)) {
    m.box_cx = static_cast<float>(px->x());
    m.box_cy = static_cast<float>(px->y());
  }
  m.ray_E = obs.centroid_E.normalized();
  set_radar_fields(m, obs);
  m.p_E = obs.centroid_E;
  m.flags = flags::kRadarValid | flags::kEventStale | flags::kRadarOnly | flags::kRadarAcquired;
  m.confidence = confidence(0.0, 0.0, 0.0, true, false);
  ++counters_.radar_only_measurements;
  ++counters_.radar_acquired_measurements;
  note_identity(m);
  return m;
}

std::optional<DroneMeasurement> Cct::feed_radar(std::int64_t stamp_ns,
                                                std::span<const radar_driver::RadarPoint> points) {
  ++counters_.radar_scans;
  last_decisions_ = nullptr;
  if (have_scan_ && stamp_ns < last_scan_ns_ &&
      last_scan_ns_ - stamp_ns > ms_to_ns(params_.input.clock_reset_ms)) {
    // The radar's clock restarted: its history is meaningless against the new stamps.
    ++counters_.clock_resets;
    radar_.reset();
    radar_targets_.reset();
    landing_target_id_.reset();
    last_fix_.reset();  // on the old clock
    landing_.valid = false;
    have_scan_ = false;
  }
  RadarScanE* scan = radar_.add_scan(stamp_ns, points, counters_);
  if (scan == nullptr) return std::nullopt;
  have_scan_ = true;
  last_scan_ns_ = stamp_ns;
  radar_targets_.update(*scan);
  counters_.radar_targets_created = radar_targets_.created();

  const std::int64_t event_timeout_ns = ms_to_ns(params_.input.event_timeout_ms);
  const bool events_silent = !have_slice_ || stamp_ns - last_slice_end_ns_ > event_timeout_ns;
  if (!events_silent || !landing_.valid) {
    // No slice measured the drone lately: the radar target alone, if one behaves like it (not
    // while the events showed the drone within cue_hold_ms: their gaps are bridged by GAJO).
    if (have_measurement_ && stamp_ns - last_measurement_ns_ <= event_timeout_ns)
      return std::nullopt;
    if (have_cue_drone_ &&
        stamp_ns - last_cue_drone_ns_ <= ms_to_ns(params_.radar_targets.cue_hold_ms)) {
      return std::nullopt;
    }
    return measure_radar_target(*scan);
  }

  // Radar-only tracking: the points near where the landing drone should be now.
  const double dt = 1e-9 * static_cast<double>(stamp_ns - landing_.obs.stamp_ns);
  const Eigen::Vector3d predicted = landing_.obs.centroid_E + landing_.velocity_E * dt;
  radar_only_points_.clear();
  for (std::size_t i = 0; i < scan->points.size(); ++i) {
    if ((scan->points[i].p_E - predicted).norm() <= params_.input.radar_only_gate_m) {
      radar_only_points_.push_back(static_cast<std::uint32_t>(i));
    }
  }
  ++scan->decisions.revision;
  last_decisions_ = &scan->decisions;
  if (radar_only_points_.empty()) return std::nullopt;
  const RadarObservation obs = RadarTrackingModel::observe(*scan, radar_only_points_);
  for (std::uint32_t i : radar_only_points_) {
    const std::uint32_t input = scan->points[i].index;
    scan->decisions.decisions[input] = PointDecision::kLandingDrone;
    scan->decisions.track_ids[input] = landing_.track_id;
  }

  DroneMeasurement m;
  m.event_stamp_ns = stamp_ns;  // no event slice: the measurement refers to the scan's time
  m.track_id = landing_.track_id;
  m.box_cx = static_cast<float>(landing_.box.cx());
  m.box_cy = static_cast<float>(landing_.box.cy());
  m.box_width = static_cast<float>(landing_.box.w);
  m.box_height = static_cast<float>(landing_.box.h);
  m.ray_E = camera_.back_project(landing_.box.centre());
  set_radar_fields(m, obs);
  m.p_E = obs.centroid_E;  // no event direction: the radar's own position
  m.flags = flags::kRadarValid | flags::kEventStale | flags::kRadarOnly;
  if (obs.seq == landing_.obs.seq + 1) {
    m.radar_translation_E = obs.centroid_E - landing_.obs.centroid_E;
    m.flags |= flags::kTranslationValid;
  }
  if (dt > 0.0) landing_.velocity_E = (obs.centroid_E - landing_.obs.centroid_E) / dt;
  landing_.obs = obs;
  m.micro_motion_score = landing_.micro;
  m.symmetry_score = landing_.symmetry;
  m.association_score = 0.0f;
  m.confidence = confidence(landing_.micro, landing_.symmetry, 0.0, true, false);
  ++counters_.radar_only_measurements;
  note_identity(m);
  return m;
}

}  // namespace mmeloc::tracker
