#pragma once
/// @file
/// Plain domain types of the CCT core (paper §4.1): boxes and object proposals in the image of the
/// event camera E, tracks, the drone measurement handed to the optimizer, the per-event and
/// per-point decisions that let an evaluation compare the tracker with ground-truth labels, and
/// the counters of bad input. No DDS types here; the node converts at the edge.
///
/// Frames: E = event camera (x right, y down in the image, z along the optical axis), R = radar
/// (p_E = T_ER p_R). Pixel coordinates follow OpenCV: integer values are pixel centres.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

namespace mmeloc::tracker {

/// Axis-aligned box in the image of E. (x, y) is the top-left corner at the pixel edge, so a box
/// around the pixels x0..x1 has x = x0 - 0.5, w = x1 - x0 + 1 and centre (x0 + x1) / 2.
struct Box {
  double x = 0.0;  ///< [px] left edge
  double y = 0.0;  ///< [px] top edge
  double w = 0.0;  ///< [px] width
  double h = 0.0;  ///< [px] height

  [[nodiscard]] double cx() const { return x + 0.5 * w; }
  [[nodiscard]] double cy() const { return y + 0.5 * h; }
  [[nodiscard]] Eigen::Vector2d centre() const { return {cx(), cy()}; }
  [[nodiscard]] double area() const { return w > 0.0 && h > 0.0 ? w * h : 0.0; }
  /// True when pixel (px, py) (its centre) lies inside the box.
  [[nodiscard]] bool contains(double px, double py) const {
    return px >= x && px < x + w && py >= y && py < y + h;
  }
  static Box from_centre(double cx, double cy, double w, double h) {
    return {cx - 0.5 * w, cy - 0.5 * h, w, h};
  }
  friend bool operator==(const Box&, const Box&) = default;
};

/// Intersection over union of two boxes, 0 when either is empty.
double iou(const Box& a, const Box& b);
/// [px^2] area of the intersection of two boxes, 0 when they do not overlap.
double intersection_area(const Box& a, const Box& b);
/// The smallest box containing both.
Box bounding_box(const Box& a, const Box& b);

/// What a box misses of the drone it shows, per image axis.
struct BoxCoverage {
  /// [px] the drone's centre as the box shows it: the box centre, except along an axis where the
  /// box reaches one image border only and the drone's size is expected: there the drone's far
  /// edge is the box's inner one, so its centre lies half the expected size from it.
  Eigen::Vector2d centre_px{0.0, 0.0};
  /// [px^2] variance of centre_px's offset from the drone's centre that the missing part leaves:
  /// ((expected - seen) / 2)^2, the centre being off by up to half the missing size (all of it
  /// on one side, which is unknown unless the border cut it); where the box is clipped and no
  /// size is expected, the drone may extend as far again beyond the border: (seen / 2)^2; where
  /// the centre was placed from the inner edge, half the expected size's spread, squared.
  Eigen::Vector2d extra_var_px2{0.0, 0.0};
  bool clipped_x = false;  ///< the box reaches the left or right image border
  bool clipped_y = false;  ///< the box reaches the top or bottom image border
};
/// `expected_px`: the drone's box size where known (its metric extent at the current depth),
/// or nullopt, with its standard deviation `expected_sd_px`; `width` x `height` the image.
BoxCoverage box_coverage(const Box& box, int width, int height,
                         const std::optional<Eigen::Vector2d>& expected_px,
                         const Eigen::Vector2d& expected_sd_px = Eigen::Vector2d::Zero());

/// One object proposal of the grid detection (§4.1.2): a cluster of connected active cells.
struct Proposal {
  Box box;                      ///< [px] tight box around the cluster's events in the window c_dt
  std::uint32_t events = 0;     ///< events of the cluster in the window c_dt
  std::uint32_t on_events = 0;  ///< of which ON (polarity 1)
  std::uint32_t cells = 0;      ///< active cells in the cluster
};

/// Life cycle of a track, in the order of the ObjectTrack IDL enum.
enum class TrackState : std::uint8_t {
  kTentative,  ///< seen, not yet confirmed
  kConfirmed,  ///< associated in this slice, confirmed
  kCoasting,   ///< confirmed, predicted without association in this slice
  kLost,       ///< deleted in this slice (reported once)
};
std::string_view to_string(TrackState s);

/// Every object the event tracker follows, for monitoring and recording (one per live track per
/// slice). Mirrors the ObjectTrack IDL plus the tracker's preliminary 3D information.
struct ObjectTrack {
  std::uint32_t id = 0;                     ///< stable within one tracker run, never reused
  Box box;                                  ///< [px] Kalman estimate at the slice end
  Eigen::Vector2d velocity_px_s{0.0, 0.0};  ///< [px/s] image velocity of the box centre
  std::int64_t age_ns = 0;                  ///< [ns] since the track was created
  std::uint32_t hits = 0;                   ///< slices with an associated proposal
  std::uint32_t misses = 0;                 ///< consecutive slices without one
  TrackState state = TrackState::kTentative;
  bool associated = false;          ///< a proposal updated the track in this slice
  bool radar_supported = false;     ///< radar points were aligned with the box recently (§4.1.3)
  bool is_drone = false;            ///< micro-motion and rotor symmetry say drone (§4.1.3)
  bool is_landing = false;          ///< the drone chosen as the landing one
  float drone_score = 0.0f;         ///< [0..1] combined drone evidence
  float micro_motion_score = 0.0f;  ///< [0..1] share of the box's events in propeller bins
  float symmetry_score = 0.0f;      ///< [0..1] rotor-ellipse symmetry about the box centre
  float association_score = 0.0f;   ///< [0..1] radar alignment quality (0 without radar)
  int rotor_count = 0;              ///< rotor hypothesis of the best symmetry score (0: none)
  /// [1] unit ray in E from the optical centre through the box centre (eq. 6-7 inverted).
  Eigen::Vector3d ray_E{0.0, 0.0, 1.0};
  /// [m] radar range D of the last aligned points, NaN while none.
  double range_m = std::numeric_limits<double>::quiet_NaN();
  /// [m] preliminary 3D position in E: the ray scaled to the radar depth; NaN while no radar.
  Eigen::Vector3d p_E{std::numeric_limits<double>::quiet_NaN(),
                      std::numeric_limits<double>::quiet_NaN(),
                      std::numeric_limits<double>::quiet_NaN()};
  double range_rate_mps = std::numeric_limits<double>::quiet_NaN();  ///< [m/s] dD/dt, NaN unknown
  double lateral_speed_mps = std::numeric_limits<double>::quiet_NaN();  ///< [m/s] NaN unknown
};

/// Bits of DroneMeasurement::flags. The first four equal the DroneMeasurement IDL's constants
/// (MEASUREMENT_EVENT_VALID .. MEASUREMENT_EVENT_STALE); the others are the core's additions.
namespace flags {
inline constexpr std::uint32_t kEventValid = 1;  ///< box is a current detection of this slice
inline constexpr std::uint32_t kRadarValid = 2;  ///< radar fields hold an associated observation
inline constexpr std::uint32_t kRadarStale = 4;  ///< no radar scan within the max age: the radar
                                                 ///< fields (if set) are an older observation
inline constexpr std::uint32_t kEventStale = 8;  ///< box predicted, not observed, in this slice
inline constexpr std::uint32_t kTranslationValid = 16;  ///< U_E holds eq. 5 between consecutive
                                                        ///< radar scans
inline constexpr std::uint32_t kRadarRepeated = 32;  ///< this radar scan was already reported in an
                                                     ///< earlier measurement of this track
inline constexpr std::uint32_t kRadarSilent = 64;    ///< radar modality silent (no scan for longer
                                                     ///< than its timeout): events-only tracking
inline constexpr std::uint32_t kRadarOnly = 128;  ///< event modality silent: measurement made from
                                                  ///< a radar scan alone (feed_radar)
/// The drone was identified by its radar target (radar-first acquisition, radar_targets.hpp), not
/// by the events' micro-motion and symmetry: with kRadarOnly no box showed it; without, the box is
/// an event track lined up with that target.
inline constexpr std::uint32_t kRadarAcquired = 256;
/// This measurement's track is not the previous measurement's (IDL MEASUREMENT_TRACK_SWITCHED): the
/// landing drone found again under a new track, handed between its radar target and its event
/// track, or another drone chosen as the landing one. Estimators should not carry the previous
/// track's motion over blindly.
inline constexpr std::uint32_t kTrackSwitched = 512;
/// The box reaches the image border: the drone extends beyond it (box_centre_var says how far
/// its centre may be off).
inline constexpr std::uint32_t kBoxClipped = 1024;
/// Part of the drone is nearer than the radar's minimum range (touchdown): its range is that of
/// the part still seen.
inline constexpr std::uint32_t kRadarNearMinRange = 2048;
}  // namespace flags

/// Track ids of measurements made from a radar target alone carry this bit over the target's id,
/// so that they never collide with an event track's id.
inline constexpr std::uint32_t kRadarTargetIdBit = 0x80000000u;

/// The tracker's measurement of the landing drone (one per event slice in which it is tracked,
/// or per radar scan while the events are silent). Mirrors the DroneMeasurement IDL.
struct DroneMeasurement {
  std::int64_t event_stamp_ns = 0;          ///< [ns] pad clock, end of the event slice of the box
  std::uint32_t track_id = 0;               ///< the landing drone's track id
  float box_cx = 0.0f;                      ///< [px] box centre, column, image of E
  float box_cy = 0.0f;                      ///< [px] box centre, row
  float box_width = 0.0f;                   ///< [px]
  float box_height = 0.0f;                  ///< [px]
  /// [px^2] diagonal covariance (x, y) of the box centre's offset from the drone's centre that
  /// the part of the drone outside the box leaves (clipped, occluded; box_coverage); the
  /// detector's own noise is not in it. Zero for a whole box.
  Eigen::Vector2d box_centre_var_px2{0.0, 0.0};
  Eigen::Vector2d velocity_px_s{0.0, 0.0};  ///< [px/s] image velocity of the box centre
  Eigen::Vector3d ray_E{0.0, 0.0, 1.0};     ///< [1] unit ray through the box centre, frame E
  double radar_distance_m = 0.0;            ///< [m] D, median range of the aligned points (eq. 3)
  Eigen::Vector3d radar_direction_R{0.0, 0.0, 1.0};  ///< [1] unit direction v, frame R (eq. 4)
  Eigen::Vector3d radar_point_E{0.0, 0.0, 0.0};  ///< [m] centroid of the aligned points, frame E
  Eigen::Vector3d radar_translation_E{0.0, 0.0, 0.0};  ///< [m] U_E = P_E^k - P_E^{k-1} (eq. 5)
  std::int64_t radar_stamp_ns = 0;      ///< [ns] pad clock, time of the radar scan used
  std::uint32_t radar_point_count = 0;  ///< radar points aligned with the drone
  /// [m] preliminary 3D position in E: the ray through the box centre scaled to the radar depth
  /// (event camera for the direction, radar for the depth); valid with kRadarValid.
  Eigen::Vector3d p_E{0.0, 0.0, 0.0};
  float association_score = 0.0f;   ///< [0..1] event-radar alignment quality
  float micro_motion_score = 0.0f;  ///< [0..1] rotor micro-motion evidence (§4.1.3 (i))
  float symmetry_score = 0.0f;      ///< [0..1] rotor-ellipse symmetry evidence (§4.1.3 (ii))
  float confidence = 0.0f;          ///< [0..1] overall confidence
  std::uint32_t flags = 0;          ///< flags::k* bits
};

/// What the SAE filter did with one event (§4.1.2).
enum class EventFilterResult : std::uint8_t {
  kInvalid = 0,  ///< skipped: pixel out of range, or time out of order (see Counters)
  kNoise = 1,    ///< dropped: no neighbour event within T_n
  kBurst = 2,    ///< dropped: same polarity at the same pixel within T_k (did not update t_r)
  kKept = 3,     ///< kept: updated t_r and has a neighbour within T_n
};

/// Where an event lies relative to the tracks at the end of its slice.
enum class EventRegion : std::uint8_t {
  kNone = 0,           ///< outside every track box
  kObject = 1,         ///< inside the box of a track not classified as a drone
  kHoveringDrone = 2,  ///< inside the box of a drone that is not the landing one
  kLandingDrone = 3,   ///< inside the landing drone's box
};

/// One event's decision, parallel to the events of a slice. Both parts are kept so that an
/// evaluation can pick its rule: `kept_as_drone()` is the tracker's answer (the event passed the
/// filter and lies in the landing drone's box); `in_drone_box()` also counts the drone's events
/// that the SAE thinned as bursts.
struct EventDecision {
  std::uint8_t bits = 0;  ///< filter result in bits 0-1, region in bits 2-3

  [[nodiscard]] EventFilterResult filter() const {
    return static_cast<EventFilterResult>(bits & 0x3u);
  }
  [[nodiscard]] EventRegion region() const { return static_cast<EventRegion>((bits >> 2) & 0x3u); }
  [[nodiscard]] bool kept_as_drone() const {
    return filter() == EventFilterResult::kKept && region() == EventRegion::kLandingDrone;
  }
  [[nodiscard]] bool in_drone_box() const {
    return filter() != EventFilterResult::kInvalid && region() == EventRegion::kLandingDrone;
  }
  static EventDecision make(EventFilterResult f, EventRegion r) {
    return {static_cast<std::uint8_t>(static_cast<unsigned>(f) | (static_cast<unsigned>(r) << 2))};
  }
};

/// What the alignment made of one radar point (§4.1.3), in increasing order of "drone-ness".
enum class PointDecision : std::uint8_t {
  kInvalid = 0,        ///< skipped: NaN/inf or absurd values (see Counters)
  kClutter = 1,        ///< supported by no box: multipath or clutter, dropped
  kObject = 2,         ///< aligned with a box not classified as a drone
  kHoveringDrone = 3,  ///< aligned with a drone that is not the landing one
  kLandingDrone = 4,   ///< aligned with the landing drone
};

/// Per-point decisions of one radar scan, parallel to the points given to feed_radar. A scan is
/// used by several event slices; a point's decision is the highest any of them gave it, so the
/// last report of a scan (largest `revision`) is its final one.
struct ScanDecisions {
  std::int64_t stamp_ns = 0;   ///< [ns] the scan's stamp as given to feed_radar
  std::uint64_t seq = 0;       ///< the tracker's count of accepted scans, 1 for the first
  std::uint32_t revision = 0;  ///< slices (or radar-only updates) that have reported this scan
  std::vector<PointDecision> decisions;  ///< one per input point, input order
  std::vector<std::uint32_t> track_ids;  ///< the track a point was aligned with, 0 for none
  [[nodiscard]] bool kept_as_drone(std::size_t i) const {
    return decisions[i] == PointDecision::kLandingDrone;
  }
};

/// Counts of everything skipped or noteworthy since construction (or the last clock reset for
/// none of them: counters are never reset).
struct Counters {
  // Events
  std::uint64_t events_in = 0;              ///< events given to feed_events
  std::uint64_t events_out_of_range = 0;    ///< x >= width or y >= height: skipped
  std::uint64_t events_reordered = 0;       ///< slightly older than the newest (within the
                                            ///< reorder tolerance): processed at the newest time
  std::uint64_t events_time_backwards = 0;  ///< older than the tolerance allows: skipped
  std::uint64_t events_after_slice = 0;     ///< later than the slice end (+ tolerance): skipped
  std::uint64_t events_noise = 0;           ///< dropped by the T_n neighbour rule
  std::uint64_t events_burst = 0;           ///< dropped by the T_k rule
  std::uint64_t events_kept = 0;            ///< kept by the SAE filter
  // Slices
  std::uint64_t slices = 0;                 ///< feed_events calls processed
  std::uint64_t slices_time_backwards = 0;  ///< slice end before the previous one: skipped
  std::uint64_t slices_without_radar = 0;   ///< no usable radar scan within the max age
  std::uint64_t clock_resets = 0;           ///< time jumped back by more than the reset limit
  // Radar
  std::uint64_t radar_scans = 0;                 ///< feed_radar calls
  std::uint64_t radar_scans_time_backwards = 0;  ///< stamp not after the previous scan: skipped
  std::uint64_t radar_points_in = 0;             ///< points given to feed_radar
  std::uint64_t radar_points_non_finite = 0;     ///< NaN/inf coordinates or range: skipped
  std::uint64_t radar_points_out_of_range = 0;   ///< range or Doppler outside the limits: skipped
  std::uint64_t radar_points_inconsistent = 0;   ///< |xyz| disagrees with range: skipped
  // Tracks and outputs
  std::uint64_t tracks_created = 0;
  std::uint64_t tracks_deleted = 0;
  std::uint64_t boxes_without_radar = 0;          ///< box-slices with a scan but no aligned point
  std::uint64_t range_priors_moved_nearer = 0;    ///< a box's range moved to a nearer return
  std::uint64_t measurements = 0;                 ///< DroneMeasurements returned by feed_events
  std::uint64_t radar_only_measurements = 0;      ///< DroneMeasurements returned by feed_radar
  std::uint64_t radar_targets_created = 0;        ///< moving radar targets started
  std::uint64_t radar_acquired_measurements = 0;  ///< of all measurements, kRadarAcquired ones
  std::uint64_t track_switches = 0;               ///< measurements flagged kTrackSwitched
};

}  // namespace mmeloc::tracker
