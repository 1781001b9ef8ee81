#pragma once
/// @file
/// The in-process, deterministic evaluation (paper §6): one scenario file, seed and span
/// through the simulated sensors (tracker_eval::simulate_inputs: the event slices and radar scans
/// exactly as the tracker node receives them), CCT, and every selected method on the same data,
/// each output aligned to the scenario's ground truth by its own stamp. run() is the simulator
/// source of the method engine (engine.hpp); run_files() (tools/evaluate/files) is the other.
///
/// Methods (by name, see method_names()):
///  - `mmeloc`       CCT + GAJO, motion-aware adaptive window on (optimizer.yaml as shipped);
///  - `mmeloc-fixed` CCT + GAJO, adaptive off: the whole window optimised after every measurement;
///  - `batch-graph`  CCT + the same factor graph (GAJO's window, adaptive off) solved in full by
///                   Ceres after every measurement, the newest variable as output (the paper's
///                   "GO", Fig. 25): no incremental QR, no adaptive window;
///  - `ekf`          CCT + extended Kalman filter on the same measurements (EkfFusion);
///  - `cct-only`     ablation (Fig. 23, "+ CCT" without GAJO): CCT's preliminary position, the
///                   box-centre ray scaled to the associated radar range, per measurement;
///  - `gajo-no-cct`  ablation (Fig. 23, "+ GAJO" without CCT): GAJO (adaptive, as mmeloc) fed by
///                   NaiveFrontEnd, no detection: every event and moving radar point is the drone;
///  - `event-mono`   EventDodge-S-like: CCT's event box, depth from its size and the drone's known
///                   dimensions (monocular_position), per measurement with a current box;
///  - `event-stereo` EventDodge-D-like: the calibration's second camera simulated too, CCT's box in
///                   each camera (a second CCT on the second camera's view), the two box centres
///                   triangulated (triangulate_midpoint) per slice with a current box in both;
///  - `radar-only`   mDrone-like: the radar points of each scan clustered, one Kalman track
///                   (RadarClusterTracker), no events and no CCT.
///
/// Feeding (as the nodes do): CCT gets every slice and scan in arrival order; every
/// DroneMeasurement goes through the optimizer node's conversion rules (measurement_from_tracker)
/// to the fusion methods; the IMU (common/scenario ImuSimulator with the world's seed, orientation
/// included as mmeloc-world-sim publishes it) reaches GAJO up to the sensor time of each input. The
/// optimizer node's prediction timer (outputs at predict_rate_hz after predict_after_s without a
/// measurement, until Lost) runs on sensor time instead of the host clock, so it is deterministic.
///
/// Determinism: for one scenario, seed and span every count, position and error is identical from
/// run to run; only the wall-time figures (latency, cpu_cores, rss_mb, wall_s) vary.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mmeloc/evaluation/metrics.hpp"
#include "mmeloc/evaluation/trajectory.hpp"
#include "mmeloc/optimizer/types.hpp"
#include "mmeloc/tracker/types.hpp"

namespace mmeloc::evaluate {

/// Every method this library runs, in the order reports list them.
const std::vector<std::string>& method_names();
/// True for a name of method_names().
bool is_method(std::string_view name);
/// Splits "a,b,c" (spaces ignored) into method names; "all" gives every method. Throws
/// std::invalid_argument naming the unknown name and listing the valid ones.
std::vector<std::string> parse_methods(std::string_view csv);
/// `names` checked (each a method name; std::invalid_argument naming the unknown one and listing
/// the valid ones) and without repeats, in their order; throws when empty.
std::vector<std::string> validated_methods(const std::vector<std::string>& names);
/// True when the method's input is CCT's output (every method but radar-only and gajo-no-cct).
bool uses_cct(std::string_view name);

struct RunOptions {
  std::string scenario_file = "config/scenarios/indoor_default.yaml";
  double seconds = 4.0;  ///< [s] simulated span
  double start_s = 0.0;  ///< [s] scenario time of the first slice
  /// [px] >= 0: start instead at the first time from start_s on from which the drone's true
  /// centre stays this far inside the image for the whole span (tracker_eval::find_in_view_window,
  /// 10 ms steps); start_s when there is no such window. Negative: off.
  double in_view_margin_px = -1.0;
  std::int64_t seed = -1;  ///< world and sensor seed (-1: the configurations' own seeds)
  std::vector<std::string> methods = method_names();
  /// Run tracker_eval::evaluate on the same span for CCT's recall and precision per modality
  /// (a second pass of the simulators and CCT).
  bool cct_stats = true;
  double cct_warmup_s = 0.3;  ///< [s] acquisition excluded from the recall / precision figures
  std::string tracker_config = "config/tracker/tracker.yaml";
  std::string optimizer_config = "config/optimizer/optimizer.yaml";
  std::string calibration = "config/calibration/pad_default.yaml";
  std::string event_driver_config = "config/event-driver/event_driver.yaml";
  std::string radar_driver_config = "config/radar-driver/radar_driver.yaml";
  /// Relative paths above are relative to this folder (the repository root).
  std::string root_dir = ".";
  double truth_rate_hz = 1000.0;  ///< [Hz] ground-truth samples for the alignment
};

/// [ms] latency distribution (nearest-rank-interpolated percentiles, evaluation::percentile).
struct LatencyStats {
  std::size_t count = 0;
  double mean_ms = 0.0, p50_ms = 0.0, p99_ms = 0.0, max_ms = 0.0;
};
LatencyStats latency_stats(const std::vector<double>& latencies_ms);

/// One scored output: its stamp, position in W and the truth there.
struct ScoredOutput {
  std::int64_t stamp_ns = 0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();      ///< [m]
  Eigen::Vector3d truth_W = Eigen::Vector3d::Zero();  ///< [m] interpolated at the stamp
  double range_m = 0.0;    ///< [m] truth's distance from the camera (error vs distance)
  double speed_mps = 0.0;  ///< [m/s] truth's speed there (error vs velocity; truth_speed_at)
};

/// [m/s] The speed of `truth` at `stamp_ns`: the displacement over the truth interval that holds
/// the stamp (the first or last interval outside the span), divided by its duration; 0 with
/// fewer than two samples.
double truth_speed_at(const evaluation::Trajectory& truth, std::int64_t stamp_ns);

struct MethodResult {
  std::string method;
  std::size_t outputs = 0;       ///< every output produced (Initialising ones included)
  std::size_t predictions = 0;   ///< of which timer predictions (GAJO methods)
  std::size_t scored = 0;        ///< outputs with a position (not Initialising / Lost), aligned
  std::size_t unaligned = 0;     ///< outputs with a position outside the truth's span
  evaluation::ErrorStats error;  ///< 3D error of the scored outputs [m]
  Eigen::Vector3d bias_W = Eigen::Vector3d::Zero();  ///< [m] mean signed error per axis of W
  double updates_per_s = 0.0;  ///< [Hz] outputs with a position per simulated second
  /// [ms] wall time from the start of processing the input (slice or scan) that triggered an
  /// output to the output: CCT's time for that input plus the method's (predictions excluded).
  LatencyStats latency;
  /// [cores] wall time spent in CCT (all inputs) and the method, per simulated second: the
  /// share of one core the method needs to keep up in real time (simulators excluded).
  double cpu_cores = 0.0;
  std::vector<ScoredOutput> track;  ///< scored outputs in stamp order
  std::vector<double> latencies_ms;
};

/// CCT against the simulators' labels (tracker_eval definitions, after the warm-up): recall and
/// precision of "this sample is the landing drone" (paper §6.3, Fig. 24) and of the filtering
/// (Fig. 2c), per modality.
struct CctStats {
  bool available = false;
  /// Why the figures are not available when they cannot be (files carry no labels); empty
  /// when they were simply not asked for.
  std::string unavailable_reason;
  double warmup_s = 0.0;  ///< [s] excluded from the figures
  double event_recall = 0, event_precision = 0, radar_recall = 0, radar_precision = 0;
  double event_filter_recall = 0, event_filter_precision = 0;
  double radar_filter_recall = 0, radar_filter_precision = 0;
  double box_error_median_px = 0;
  double tracked_fraction = 0;
};

/// The landing drone of a simulated run, as the scenario's world model has it.
struct Airframe {
  std::string model;                                 ///< catalogue name; empty for runs on files
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();  ///< [m] length x width x height, props out
  int rotors = 0;
  double rev_per_s = 0.0;  ///< [rev/s] nominal rotor speed (the first rotor's)
};

struct RunResult {
  std::string scenario;  ///< scenario name (file stem)
  Airframe airframe;
  std::string scenario_file;
  double seconds = 0.0;
  double start_s = 0.0;  ///< [s] the start used (after the in-view search)
  bool in_view = false;  ///< the in-view search was asked for and found a window
  std::int64_t seed = -1;
  std::uint64_t slices = 0, scans = 0, events = 0, radar_points = 0;
  std::uint64_t measurements = 0;     ///< DroneMeasurements from CCT
  std::uint64_t imu_samples = 0;      ///< fed to each GAJO
  std::vector<MethodResult> methods;  ///< in the order of RunOptions::methods
  CctStats cct;
  evaluation::Trajectory truth;  ///< ground truth in W (simulator: at truth_rate_hz over the span)
  /// Input files by role ("events", "radar_uart", "truth", ...) for runs on files; empty for the
  /// simulator.
  std::vector<std::pair<std::string, std::string>> files;
  double rss_mb = 0.0;  ///< [MiB] peak resident memory of this process so far
  double wall_s = 0.0;  ///< [s] wall time of the whole run (simulators included)

  const MethodResult* find(std::string_view method) const;
};

/// Runs the evaluation. Throws config::ConfigError for a bad configuration or scenario file,
/// std::invalid_argument for an unknown method.
RunResult run(const RunOptions& options);

/// The optimizer node's conversion of a tracker measurement (tracker node to_msg, then optimizer
/// node from_msg, without DDS): nullopt when the node would skip it (a NaN or an absurd value in
/// a field its flags declare valid, or a bad stamp).
std::optional<optimizer::Measurement> measurement_from_tracker(const tracker::DroneMeasurement& m);

}  // namespace mmeloc::evaluate
