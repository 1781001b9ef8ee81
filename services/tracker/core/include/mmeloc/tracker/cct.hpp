#pragma once
/// @file
/// Consistency-instructed Collaborative Tracking (paper §4.1), the tracker service's core.
///
/// Per event slice (feed_events, typically 1 ms):
///  1. SAE similarity-informed filter (T_k burst thinning, T_n neighbour support);
///  2. kept events into the grid detection (c_w x c_h cells, c_thres in c_dt) and into the
///     micro-motion histogram (5 x 5 px bins over delta_i);
///  3. Kalman box tracks, associated by IoU;
///  4. the radar scan nearest in time (within its max age) aligned with the track boxes along
///     their rays: boxes without radar support are noise, points without box support clutter;
///  5. per track: micro-motion score (propeller bins), rotor-ellipse symmetry score, both
///     accumulated as running averages; drone = radar-supported + micro-motion + symmetry;
///  6. the landing drone among the drones (descending / moving against hovering);
///  7. a DroneMeasurement for the landing drone, every track for monitoring, and per-event and
///     per-point decisions for comparison with ground-truth labels.
/// Per radar scan (feed_radar): the scan is checked, moved into E and stored for the slices, and
/// its moving targets are tracked (radar-first acquisition, radar_targets.hpp); while the events
/// are silent it tracks the landing drone on radar alone, and while no event track shows the drone
/// it measures the confirmed radar target alone (kRadarOnly | kRadarAcquired). While no track shows
/// the drone's event cues (weak light), the confirmed event track lined up with that target is the
/// drone (kRadarAcquired).
///
/// Time: Event::t_us is the pad clock in microseconds (the node converts each packet's
/// slice_begin_ns + dt_ns), slice and scan stamps are pad-clock nanoseconds. Single-threaded:
/// call feed_events and feed_radar from one thread, in arrival order.

#include <cstdint>
#include <memory>
#include <mmeloc/event_driver/event.hpp>
#include <mmeloc/geometry/calibration.hpp>
#include <mmeloc/geometry/camera.hpp>
#include <mmeloc/radar_driver/radar_frame.hpp>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "mmeloc/tracker/alignment.hpp"
#include "mmeloc/tracker/box_tracker.hpp"
#include "mmeloc/tracker/grid_detector.hpp"
#include "mmeloc/tracker/landing_selector.hpp"
#include "mmeloc/tracker/micro_motion.hpp"
#include "mmeloc/tracker/params.hpp"
#include "mmeloc/tracker/radar_model.hpp"
#include "mmeloc/tracker/radar_targets.hpp"
#include "mmeloc/tracker/sae_filter.hpp"
#include "mmeloc/tracker/structure.hpp"
#include "mmeloc/tracker/types.hpp"

namespace mmeloc::tracker {

class Cct {
 public:
  /// Throws std::invalid_argument for a camera size the filter cannot hold.
  Cct(const Params& params, const geometry::Calibration& calibration);

  /// Processes one event slice ending at slice_end_ns (exclusive) and returns the landing drone's
  /// measurement if it is tracked. Events with pixels out of range or times out of order are
  /// skipped and counted; a slice ending before the previous one is skipped (a jump back past
  /// the clock-reset limit resets the tracker instead).
  std::optional<DroneMeasurement> feed_events(std::span<const event_driver::Event> events,
                                              std::int64_t slice_end_ns);

  /// Stores one radar scan (points in the radar frame R). Returns a radar-only measurement of the
  /// landing drone when the event modality is silent (no slice for event_timeout), its
  /// event_stamp_ns then the scan's stamp and its box the last one seen (kEventStale); or, when no
  /// slice measured the drone for event_timeout, one of the confirmed radar target (kRadarOnly |
  /// kRadarAcquired, track id kRadarTargetIdBit | target id, the box its projection, size 0);
  /// else nullopt.
  std::optional<DroneMeasurement> feed_radar(std::int64_t stamp_ns,
                                             std::span<const radar_driver::RadarPoint> points);

  /// Every track after the last feed_events (including those lost in it), creation order.
  [[nodiscard]] const std::vector<ObjectTrack>& tracks() const { return tracks_out_; }
  /// One decision per event of the last feed_events call, in input order.
  [[nodiscard]] std::span<const EventDecision> event_decisions() const { return decisions_; }
  /// Decisions about the points of the scan the last feed_events/feed_radar call used (nullptr if
  /// it used none). Valid until the next call.
  [[nodiscard]] const ScanDecisions* radar_decisions() const { return last_decisions_; }
  [[nodiscard]] const Counters& counters() const { return counters_; }
  [[nodiscard]] const RadarTargetTracker& radar_targets() const { return radar_targets_; }
  [[nodiscard]] std::optional<std::uint32_t> landing_track_id() const {
    return selector_.current();
  }
  [[nodiscard]] const Params& params() const { return params_; }

  /// Forgets all tracking state (counters are kept, track ids keep counting).
  void reset();

 private:
  template <class T, std::size_t N>
  struct Ring {  // fixed-capacity history, oldest overwritten
    T items[N];
    std::size_t head = 0, size = 0;
    void push(const T& v) {
      items[(head + size) % N] = v;
      if (size < N) {
        ++size;
      } else {
        head = (head + 1) % N;
      }
    }
    const T& operator[](std::size_t i) const { return items[(head + i) % N]; }
  };
  struct CentreSample {
    std::int64_t t_ns;
    double cx, cy, size;
  };
  struct RangeSample {
    std::int64_t t_ns;
    double D_m;
  };
  // What CCT accumulates about one track beyond its Kalman state.
  struct Evidence {
    std::uint32_t id = 0;
    double micro = 0.0;
    double symmetry = 0.0;
    int rotor_count = 0;
    double association = 0.0;
    bool structure_done = false;
    std::int64_t last_structure_us = 0;
    bool ever_supported = false;
    int scans_missed = 0;           // consecutive aligned scans without support
    std::uint64_t checked_seq = 0;  // newest scan the box was aligned with
    bool has_obs = false;
    RadarObservation obs;  // newest aligned radar observation
    bool has_U = false;
    Eigen::Vector3d U_E = Eigen::Vector3d::Zero();
    std::uint64_t U_seq = 0;         // scan seq of U_E's newer end
    std::uint64_t reported_seq = 0;  // newest scan seq reported in a measurement
    bool is_drone = false;
    bool radar_acquired = false;  // a drone by its radar target, not by its event cues
    double range_rate = 0.0, lateral_speed = 0.0;        // [m/s]
    double range_rate_se = 0.0, lateral_speed_se = 0.0;  // [m/s] their standard errors
    bool range_rate_known = false, motion_known = false;
    std::unique_ptr<Ring<CentreSample, 512>> centres = std::make_unique<Ring<CentreSample, 512>>();
    std::unique_ptr<Ring<RangeSample, 128>> ranges = std::make_unique<Ring<RangeSample, 128>>();
  };
  // The landing drone as last measured, for radar-only tracking while the events are silent.
  struct LandingMemory {
    bool valid = false;
    std::uint32_t track_id = 0;
    Box box;
    RadarObservation obs;
    Eigen::Vector3d velocity_E = Eigen::Vector3d::Zero();  // [m/s] from consecutive scans
    float micro = 0.0f, symmetry = 0.0f;
  };

  void reset_state();
  void sync_evidence();
  void align_radar(RadarScanE* scan);
  void move_prior_to_nearer_return(const Box& box, const RadarScanE& scan, RangePrior& prior);
  void update_evidence(std::int64_t slice_end_ns);
  void estimate_motion(Evidence& ev, const KfTrack& t, std::int64_t now_ns) const;
  void acquire_by_radar(std::int64_t slice_end_ns);
  const RadarTarget* landing_radar_target(std::int64_t now_ns);
  std::optional<DroneMeasurement> measure_radar_target(RadarScanE& scan);
  /// Sets what `box` misses of the drone (box_centre_var_px2, kBoxClipped) and
  /// kRadarNearMinRange, from the drone's metric extent learned from its whole boxes at
  /// `depth_m` (the radar's, when the measurement has it).
  void describe_coverage(DroneMeasurement& m, const Box& box, std::optional<double> depth_m);
  /// Flags kTrackSwitched when `m` is of another track than the last measurement.
  void note_identity(DroneMeasurement& m);
  void select_landing();
  void fill_outputs(std::span<const event_driver::Event> events, std::int64_t slice_end_ns,
                    RadarScanE* scan);
  std::optional<DroneMeasurement> make_measurement(std::int64_t slice_end_ns, RadarScanE* scan,
                                                   bool radar_silent);
  [[nodiscard]] bool radar_supported(const Evidence& ev, bool silent) const;
  [[nodiscard]] static float confidence(double micro, double symmetry, double association,
                                        bool radar_valid, bool event_valid);

  Params params_;
  geometry::Calibration calibration_;
  geometry::PinholeCamera camera_;
  int width_;
  int height_;
  SaeFilter sae_;
  GridDetector grid_;
  BoxTracker tracker_;
  RadarTrackingModel radar_;
  RadarTargetTracker radar_targets_;
  ConsistencyAlignment alignment_;
  MicroMotionHistogram micro_;
  StructureExtractor structure_;
  LandingSelector selector_;

  std::vector<Evidence> evidence_;  // parallel to tracker_.tracks()
  std::vector<Evidence> evidence_next_;
  LandingMemory landing_;
  Counters counters_;
  bool have_event_time_ = false;
  std::int64_t newest_event_us_ = 0;
  bool have_slice_ = false;
  std::int64_t last_slice_end_ns_ = 0;
  bool have_scan_ = false;
  std::int64_t last_scan_ns_ = 0;
  // The radar target the events last showed as the landing drone: radar-first acquisition keeps
  // to it (a ball or another drone moving like one does not take over), while it lives.
  std::optional<std::uint32_t> last_track_id_;  // track id of the last measurement
  std::optional<std::uint32_t> landing_target_id_;
  // Where and when a measurement last located the landing drone (p_E with radar): bounds where a
  // radar target taking over from a lost one may be.
  std::optional<std::pair<Eigen::Vector3d, std::int64_t>> last_fix_;
  // The landing drone's metric extent (width, height across the optical axis) and its track.
  std::optional<Eigen::Vector2d> extent_m_;
  Eigen::Vector2d extent_var_m2_ = Eigen::Vector2d::Zero();  ///< [m^2] its spread, per axis
  std::uint32_t extent_track_id_ = 0;
  // The drone's last box shown by its event cues and its range then: the size an event track
  // lined up with its radar target must have (scaled by the range) to be taken for it.
  // Newest slice in which a track showed the drone's cues: radar acquisition waits cue_hold_ms
  // after it, so that a drone whose track coasts through a crossing object is not replaced.
  bool have_cue_drone_ = false;
  std::int64_t last_cue_drone_ns_ = 0;
  bool have_cue_box_ = false;
  Box cue_box_;
  double cue_range_m_ = 0.0;
  bool have_measurement_ = false;
  std::int64_t last_measurement_ns_ = 0;  // newest slice that measured the landing drone

  // Outputs and scratch, reused.
  std::vector<ObjectTrack> tracks_out_;
  std::vector<EventDecision> decisions_;
  const ScanDecisions* last_decisions_ = nullptr;
  std::vector<Box> boxes_;
  std::vector<int> box_track_;  // track index per entry of boxes_
  std::vector<BoxAlignment> alignments_;
  std::vector<RangePrior> range_priors_;
  std::vector<int> point_owner_;
  std::vector<LandingCandidate> candidates_;
  std::vector<std::uint32_t> radar_only_points_;
};

}  // namespace mmeloc::tracker
