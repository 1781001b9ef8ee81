#pragma once
/// @file
/// GAJO, Graph-informed Adaptive Joint Optimization (paper §4.2 and §5.1): from the tracker's
/// measurements (event box centre, radar range/direction/translation) and the drone's IMU to a
/// position t_ED^i per measurement with its covariance.
///
/// Per measurement i (feed_measurement):
///  1. short-term inter-SAE tracking (eq. 15, ShortTermProblem): Gauss-Newton on t_ED^i alone,
///     with the motion prior and translation marginalised over the window's estimates;
///  2. t_ED^i joins the window with its factors (Givens update of R; the oldest variable is
///     marginalised once the window holds W);
///  3. motion-aware scheme (§4.2.4): from each window estimate at i-j (j = 1..W) and the IMU,
///  predict
///     t_ED^i; if some prediction misses the short-term output by more than Delta, the local
///     location optimisation (eq. 16) runs over [i-j, i] for the largest such j, and its estimate
///     is the output. Adaptive off: the whole window is optimised after every measurement.
/// Missing modalities degrade the status and widen the covariance; with neither, predict() (or a
/// measurement carrying nothing usable) extrapolates at constant velocity; after lost_timeout the
/// track is Lost and the next radar-bearing measurement starts a new one.

#include <cstdint>
#include <deque>
#include <vector>

#include "mmeloc/geometry/calibration.hpp"
#include "mmeloc/optimizer/imu.hpp"
#include "mmeloc/optimizer/incremental_solver.hpp"
#include "mmeloc/optimizer/params.hpp"
#include "mmeloc/optimizer/short_term.hpp"
#include "mmeloc/optimizer/types.hpp"

namespace mmeloc::optimizer {

/// Counters since construction.
struct GajoStats {
  std::uint64_t measurements = 0;          ///< feed_measurement calls
  std::uint64_t variables = 0;             ///< variables created (measurements with a modality)
  std::uint64_t rejected = 0;              ///< out-of-order measurements dropped
  std::uint64_t predictions = 0;           ///< outputs extrapolated without a measurement
  std::uint64_t window_optimisations = 0;  ///< local location optimisations run
  std::uint64_t motion_triggers = 0;       ///< of those, triggered by the IMU disagreeing
  std::uint64_t imu_unavailable = 0;       ///< of those, run because the IMU did not cover
  std::uint64_t radar_scans_used = 0;      ///< new radar scans that became factors
  std::uint64_t translations_used = 0;     ///< U_E factors added
  std::uint64_t resets = 0;                ///< tracks lost and restarted
};

/// What the motion-aware check found for the last measurement.
struct MotionCheck {
  bool evaluated = false;  ///< the adaptive scheme ran for this measurement
  /// The check could be made: the IMU covered every anchor's interval and some anchor had a
  /// velocity. When not, the whole window is optimised.
  bool imu_available = false;
  int trigger_span = 0;              ///< j of the optimised set [i-j, i]; 0 = not triggered
  double max_deviation_m = 0;        ///< [m] largest |prediction from i-j - output| over j
  std::vector<double> deviations_m;  ///< [m] |prediction from i-j - output| for j = 1, 2, ...
};

class Gajo {
 public:
  Gajo(const Params& params, const geometry::Calibration& calibration);

  /// Buffers one IMU sample (any rate; newer than the last one).
  void feed_imu(const ImuSample& sample);

  /// Processes one measurement and returns the output for its stamp.
  Location feed_measurement(const Measurement& measurement);

  /// Output at `stamp_ns` without a measurement: constant-velocity prediction from the newest
  /// estimate, with the covariance grown accordingly (for a node's timer when data stop).
  Location predict(std::int64_t stamp_ns);

  /// Forgets the track, the IMU and all timing state.
  void reset();

  const Params& params() const { return params_; }
  const GajoStats& stats() const { return stats_; }
  const IncrementalSolver& window() const { return solver_; }
  const MotionCheck& last_motion_check() const { return motion_; }

 private:
  struct HistoryEntry {
    std::int64_t stamp_ns;
    std::int64_t id;    // window variable id
    Eigen::Vector3d x;  // [m] latest estimate (synced while in the window)
  };
  struct Velocity {
    Eigen::Vector3d v_E = Eigen::Vector3d::Zero();  // [m/s]
    double baseline_s = 0.0;                        // [s] 0 = no estimate
  };

  EventFactor event_factor(const Measurement& m) const;
  RangeFactor range_factor(const Measurement& m) const;
  DirectionFactor direction_factor(const Measurement& m) const;
  ShortTermProblem short_term_problem(const Measurement& m, bool event_ok, bool radar_ok,
                                      bool use_U, int radar_index) const;
  void add_measurement_factors(std::int64_t id, const Measurement& m, bool event_ok, bool radar_ok);
  // Secant velocity over at least velocity_baseline_s, corrected by the IMU when it covers the
  // interval [m, k]: x_k - x_m = v_m T + dp  =>  v_m = (x_k - x_m - dp) / T,  v_k = v_m + dv.
  Velocity velocity_at(std::int64_t stamp_ns, const Eigen::Vector3d& x_E) const;
  const HistoryEntry* history_before(std::int64_t target_ns, std::int64_t stamp_ns) const;
  void motion_check(std::int64_t stamp_ns, const Eigen::Vector3d& t_ED);
  void sync_history(int first);
  Status status_at(std::int64_t stamp_ns) const;
  void lose_track();
  Location make_location(std::int64_t stamp_ns, const Eigen::Vector3d& t_ED,
                         const Eigen::Matrix3d& covariance_E, const Eigen::Vector3d& velocity_E,
                         Status status) const;

  Params params_;
  geometry::Calibration calibration_;
  Eigen::Matrix3d R_WE_;
  RobustLoss loss_;
  IncrementalSolver solver_;
  ImuIntegrator imu_;
  std::deque<HistoryEntry> history_;

  bool have_event_ = false;
  bool have_radar_ = false;
  std::int64_t last_event_ns_ = 0;       // [ns] last measurement with an event box
  std::int64_t last_radar_scan_ns_ = 0;  // [ns] stamp of the last radar scan used
  std::int64_t radar_var_id_ = -1;       // variable that carried that scan
  bool lost_ = false;
  Location last_{};
  MotionCheck motion_;
  GajoStats stats_;
};

}  // namespace mmeloc::optimizer
