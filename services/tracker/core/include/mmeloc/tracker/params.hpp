#pragma once
/// @file
/// CCT parameters (config/tracker/tracker.yaml, `version: 1`), one struct per stage. Every value
/// is required in the YAML, which documents each one; the defaults here are the shipped values,
/// for tests that build a stage by hand. Names follow the paper where it names a parameter
/// (T_k, T_n, c_w, c_h, c_thres, c_dt).

#include <cstdint>
#include <string>
#include <vector>

namespace mmeloc::config {
class Reader;
}

namespace mmeloc::tracker {

/// Similarity-informed event filter (§4.1.2).
struct SaeParams {
  /// [us] T_k: an event at a pixel whose previous event had the same polarity less than T_k
  /// earlier does not update t_r and is dropped (burst thinning).
  std::int64_t T_k_us = 1000;
  /// [us] T_n: an event is kept only if one of its 8 neighbours fired less than T_n earlier.
  std::int64_t T_n_us = 4000;
};

/// Grid-based detection (§4.1.2).
struct GridParams {
  int c_w_px = 16;          ///< [px] c_w, cell width
  int c_h_px = 16;          ///< [px] c_h, cell height
  int c_thres_events = 20;  ///< [events] c_thres: a cell with more kept events in c_dt is active
  std::int64_t c_dt_us = 5000;  ///< [us] c_dt, the counting window ending at the slice end
  /// [cells] active cells at most this far apart (Chebyshev) are connected; 1 = 8-connectivity.
  int link_radius_cells = 1;
  /// [1] clusters whose boxes are closer than this fraction of the smaller box's larger side are
  /// merged (one drone's rotor pairs are separated by its body); 0 disables.
  double merge_gap_ratio = 0.5;
  /// [band thicknesses] two parallel, congruent elongated clusters whose centres lie at most this
  /// many (mean) thicknesses apart across their long axis are one airframe's rotor pairs, each as
  /// thick as a rotor disc, joined whatever the airframe's size; 0 disables.
  double rotor_band_max_spacing = 3.0;
};

/// Kalman box tracking with IoU association (§4.1.2).
struct KalmanParams {
  double iou_threshold = 0.1;    ///< [1] a prediction takes the proposal of largest IoU above this
  int confirm_hits = 3;          ///< [slices] associated slices to confirm a track
  int max_misses = 50;           ///< [slices] consecutive misses after which a confirmed track dies
  int tentative_max_misses = 2;  ///< [slices] same for a tentative track
  double accel_psd_px2_s3 = 1.0e6;          ///< [px^2/s^3] white-acceleration PSD of the box centre
  double size_psd_px2_s = 1.0e4;            ///< [px^2/s] random-walk PSD of the box size
  double sigma_centre_px = 2.0;             ///< [px] measurement noise of a proposal's centre
  double sigma_size_px = 4.0;               ///< [px] measurement noise of a proposal's width/height
  double sigma_init_velocity_px_s = 500.0;  ///< [px/s] velocity uncertainty at birth
  /// [1] a confirmed track takes no proposal whose area differs from its predicted box's by more
  /// than this factor: when another object crosses the drone their events merge into one large
  /// proposal for a few ms, which would otherwise drag the drone's track onto the other object
  /// (the track coasts instead, and the merged proposal starts a track of its own).
  double max_area_ratio = 2.0;
  /// [1] an unassociated proposal with at least this share of its area inside a confirmed track's
  /// predicted box is part of the track's object (a rotor disc split off its airframe's cluster)
  /// and joins the track's proposal, as long as the union passes max_area_ratio; 0 disables.
  double absorb_inside_fraction = 0.5;
};

/// Radar tracking model (§4.1.1) and the radar input checks.
struct RadarParams {
  double min_range_m = 0.3;           ///< [m] points nearer are skipped (antenna leakage)
  double max_range_m = 30.0;          ///< [m] points farther are skipped
  double max_abs_doppler_mps = 40.0;  ///< [m/s] |Doppler| beyond is absurd: skipped
  double range_tolerance_m = 0.15;    ///< [m] |(x,y,z)| must match `range` within this
  double max_age_ms = 25.0;   ///< [ms] a scan serves event slices within this time of its stamp
  int history_scans = 8;      ///< [scans] recent scans kept for the slice-to-scan matching
  double timeout_ms = 200.0;  ///< [ms] no scan for this long: radar silent (kRadarSilent)
};

/// Radar-first acquisition of moving targets (radar_targets.hpp).
struct RadarTargetParams {
  double gate_m = 0.6;         ///< [m] points this near a target's prediction are its own
  double doppler_alpha = 0.1;  ///< [1] weight of a scan's median Doppler in the running mean
  double doppler_tolerance_mps = 1.0;  ///< [m/s] track range rate vs Doppler: drone-like within
  double min_speed_mps = 0.2;          ///< [m/s] slower is not moving: no confirmation
  double max_speed_mps = 5.0;          ///< [m/s] faster is no landing multirotor
  double accel_sigma_mps2 = 3.0;       ///< [m/s^2] white acceleration of the target model
  double sigma_position_m = 0.15;      ///< [m] noise of a scan's centroid of the target's points
  double confirm_age_s = 0.5;          ///< [s] tracked this long before it can be confirmed
  double confirm_seen_ratio = 0.5;     ///< [1] and seen in this share of the scans since its birth
  int max_missed_scans = 40;           ///< [scans] coasting longer ends the target
  /// While no track shows the drone's event cues (weak light), a confirmed event track whose ray
  /// passes within gate_m of the best confirmed target is the drone (flagged kRadarAcquired).
  bool confirm_event_tracks = true;
  /// [ms] after the events last showed a drone by its cues, radar acquisition (of event tracks
  /// and alone) waits this long: short losses are the event tracker's and GAJO's to bridge.
  double cue_hold_ms = 1000.0;
};

/// Consistency-instructed alignment (§4.1.3).
struct AlignmentParams {
  double perp_base_m = 0.2;       ///< [m] perpendicular distance gate from the box ray, at range 0
  double perp_per_m = 0.05;       ///< [m/m] gate growth with the distance along the ray
  double angle_margin_deg = 5.0;  ///< [deg] beyond the box's angular half-extent, still aligned
  double range_gate_m = 0.25;     ///< [m] depth gate beyond the box's metric half-extent
  int min_points = 1;             ///< [points] an object cluster needs at least this many
  /// [scans] a box stays radar-supported through this many consecutive scans without an aligned
  /// point (sparse clouds miss the drone now and then). Counted in scans, not time, so a radar
  /// gap does not demote a drone before the radar counts as silent.
  int support_hold_scans = 40;
  /// [s] a radar target in a box's cone nearer than the box's range for this long takes the
  /// range over (the camera sees the nearest object along the ray)
  double nearer_return_age_s = 0.1;
};

/// Periodic micro-motion extraction (§4.1.3 (i)).
struct MicroMotionParams {
  int bin_px = 5;                  ///< [px] side of a histogram bin (the paper's 5 x 5 px)
  std::int64_t window_us = 10000;  ///< [us] delta i, histogram window ending at the slice end
  int bin_min_events = 40;         ///< [events] a propeller bin has at least this many
  double on_fraction_min = 0.3;    ///< [1] and an ON share of its events within
  double on_fraction_max = 0.7;    ///< [1]   [on_fraction_min, on_fraction_max]
  int min_box_events = 50;         ///< [events] fewer in a box: micro-motion score 0
};

/// Drone structure extraction (§4.1.3 (ii)).
struct StructureParams {
  std::int64_t period_us = 5000;  ///< [us] ellipse fitting per track at most this often
  int min_cluster_bins = 3;       ///< [bins] smaller propeller-bin clusters are ignored
  double min_axis_px = 4.0;       ///< [px] ellipses with a shorter minor axis are ignored
  /// [1] mirror error (distance of an ellipse from the mirror image of its partner through the
  /// box centre, over the mean centre distance) at which a pair scores e^-1.
  double mirror_sigma = 0.25;
  /// [1] coefficient of variation of the ellipses' distances from the centre scoring e^-1.
  double radius_sigma = 0.25;
  std::vector<int> rotor_counts{4, 6};  ///< [rotors] layouts scored
  /// Two side-by-side rotor discs overlap in the image on many airframes and merge into one
  /// cluster: accept two mirrored clusters as a merged four- or six-rotor layout.
  bool accept_merged_pairs = true;
};

/// Drone classification of a track from its accumulated evidence.
struct ClassifierParams {
  double evidence_alpha = 0.2;    ///< [1] weight of a new score in the track's running average
  double micro_motion_min = 0.3;  ///< [0..1] running micro-motion score needed for a drone
  double symmetry_min = 0.4;      ///< [0..1] running symmetry score needed for a drone
  /// [1] hysteresis: a drone stays one until a running score falls below this fraction of its
  /// minimum (scores hovering at a threshold would otherwise make the drone flicker).
  double release_ratio = 0.7;
  /// [1] the same for the symmetry score once a track is a drone. A drone's rotor layout does not
  /// change, only how well a window shows it (discs overlapping, leaving the view, occluded), while
  /// spinning rotors keep their micro-motion: 0 keeps a drone on micro-motion and radar support
  /// alone once its structure has been seen.
  double symmetry_release_ratio = 0.0;
  /// A drone needs radar support while the radar is not silent (a box with no radar point is
  /// noise, §4.1.3).
  bool require_radar = true;
};

/// The landing drone among several (discussion, "multi-drone discrimination").
struct LandingParams {
  double motion_window_ms = 300.0;   ///< [ms] history the range rate and image speed are fitted on
  double motion_min_span_ms = 60.0;  ///< [ms] a track's motion is unknown with less history
  double hover_speed_max_mps = 0.2;  ///< [m/s] 3D speed at or below: hovering
  double descent_rate_min_mps = 0.15;  ///< [m/s] range decreasing faster: descending
  int switch_slices = 300;       ///< [slices] a better candidate must win this long before a switch
  double nominal_range_m = 4.0;  ///< [m] range assumed for image speed while no radar range
};

/// Input checks and the behaviour when a modality stops.
struct InputParams {
  std::int64_t reorder_tolerance_us = 100;  ///< [us] events this much older than the newest are
                                            ///< processed at the newest time (readout order)
  std::int64_t slice_tolerance_us = 1000;   ///< [us] events later than slice end + this: skipped
  double clock_reset_ms = 1000.0;           ///< [ms] time jumping back further resets the tracker
  double event_timeout_ms = 50.0;  ///< [ms] no slice for this long: events silent, radar-only
  /// [ms] the node holds a radar scan until a slice of its time has been taken, or the event
  /// stream stalls, at most this long (ScanReorderBuffer): over DDS the slices lag the scans.
  double radar_hold_ms = 2000.0;
  double radar_only_gate_m = 0.5;  ///< [m] radar-only tracking: points this near the last
                                   ///< drone position (plus its motion) are the drone
};

/// Everything CCT reads from config/tracker/tracker.yaml.
struct Params {
  SaeParams sae;
  GridParams grid;
  KalmanParams kalman;
  RadarParams radar;
  RadarTargetParams radar_targets;
  AlignmentParams alignment;
  MicroMotionParams micro_motion;
  StructureParams structure;
  ClassifierParams classifier;
  LandingParams landing;
  InputParams input;
};

inline constexpr int kParamsVersion = 1;

/// Reads the keys below the document root (everything but `version`); throws
/// config::ConfigError naming the key of the first missing, mistyped or out-of-range value.
Params parse_params(const config::Reader& r);
/// Loads a tracker YAML (`version: 1`); unknown keys are errors.
Params load_params(const std::string& file);

}  // namespace mmeloc::tracker
