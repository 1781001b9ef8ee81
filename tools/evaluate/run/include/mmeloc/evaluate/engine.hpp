#pragma once
/// @file
/// The method engine of the evaluation: CCT and every selected method (run.hpp) fed from an
/// InputSource, each output aligned to the source's ground truth by its own stamp. One engine,
/// two sources: the simulator (run() in run.hpp) and files from a pad (run_files() in
/// tools/evaluate/files). A source only delivers inputs; how they reach CCT, the optimizer
/// node's input rules, the IMU feed, the prediction timer on sensor time and the scoring are the
/// engine's, the same for every source.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mmeloc/evaluate/monocular_depth.hpp"
#include "mmeloc/evaluate/run.hpp"
#include "mmeloc/evaluation/trajectory.hpp"
#include "mmeloc/event_driver/event.hpp"
#include "mmeloc/geometry/calibration.hpp"
#include "mmeloc/optimizer/params.hpp"
#include "mmeloc/optimizer/types.hpp"
#include "mmeloc/radar_driver/radar_frame.hpp"
#include "mmeloc/scenario/drone_model.hpp"
#include "mmeloc/tracker/params.hpp"

namespace mmeloc::evaluate {

/// Where an evaluation's inputs come from. All stamps are on the one pad clock.
class InputSource {
 public:
  using SliceFn = std::function<void(std::int64_t begin_us, std::int64_t end_us,
                                     std::span<const event_driver::Event> events)>;
  using ScanFn =
      std::function<void(std::int64_t stamp_ns, std::span<const radar_driver::RadarPoint> points)>;
  virtual ~InputSource() = default;
  /// Every event slice and radar scan in the order the tracker node receives them: a slice at
  /// its end, a scan once complete (its stamp, the frame start, + the frame period). With a
  /// second camera (has_second_camera()) and `on_second_slice` non-empty, that camera's slice of
  /// each interval right after the first camera's.
  virtual void play(const SliceFn& on_slice, const ScanFn& on_scan,
                    const SliceFn& on_second_slice) = 0;
  /// True when play() can deliver the calibration's second camera (the stereo baseline).
  virtual bool has_second_camera() const { return false; }
  /// The next IMU sample stamped at or before `t_ns` (stamp order, each once); nullopt when
  /// there is none up to `t_ns`. Called with non-decreasing `t_ns`.
  virtual std::optional<optimizer::ImuSample> next_imu(std::int64_t t_ns) = 0;
  /// Ground truth, the drone body origin in W, in stamp order. Called after play().
  virtual evaluation::Trajectory truth() = 0;
  /// [s] The span played: updates_per_s and cpu_cores are per second of it. After play().
  virtual double span_s() const = 0;
};

/// What the engine needs besides the inputs.
struct EngineSetup {
  std::vector<std::string> methods;  ///< names of method_names(), each once, in report order
  tracker::Params tracker;
  optimizer::Params optimizer;
  geometry::Calibration calibration;
  MonocularDepthParams mono;  ///< the drone's extent as event-mono knows it
  std::int64_t start_ns = 0;  ///< [ns] sensor time before the first input (prediction timer)
};

/// Feeds the source's inputs through CCT and every method, then scores each method against
/// source.truth(). Fills `result`'s input counts (slices, scans, events, radar_points,
/// measurements, imu_samples), `methods` and `truth`; the rest (names, span, CCT statistics,
/// rss_mb, wall_s) is the caller's. Throws std::invalid_argument for an unknown method, or for
/// event-stereo without a second camera in the calibration and the source.
void run_methods(const EngineSetup& setup, InputSource& source, RunResult& result);

/// The extent event-mono takes as the drone's known geometry: the span of its rotor discs and
/// body box seen straight from below, level, at yaw 0, along the image axes of E (R_EW: the
/// rotation E <- W of the calibration), times the share of it CCT's box spans (0.82, measured on
/// indoor_default; see tools/evaluate/README.md).
MonocularDepthParams drone_extent(const scenario::DroneModel& model, const Eigen::Matrix3d& R_EW);
/// The same share applied to a given nominal extent [m] along the image x and y axes.
MonocularDepthParams drone_extent(double extent_x_m, double extent_y_m);

}  // namespace mmeloc::evaluate
