#pragma once
/// @file
/// Fusion baseline: an extended Kalman filter over the same measurements GAJO takes (the paper's
/// Fig. 24 compares mmE-Loc with EKF fusion). Constant-velocity state in E; the event box centre
/// is a nonlinear measurement through the calibrated pinhole (eq. 6-7), the radar range and
/// direction a position measurement P_E = T_ER (D v) whose covariance is sigma_D along the ray and
/// D sigma_v across it. The noise model is GAJO's (optimizer.yaml `factors`), so the comparison is
/// of the estimator, not of the tuning. The radar translation U_E is not used: it is a difference
/// of the same scans' positions and would be counted twice by a filter.

#include "mmeloc/evaluate/kalman.hpp"
#include "mmeloc/geometry/calibration.hpp"
#include "mmeloc/geometry/camera.hpp"
#include "mmeloc/optimizer/params.hpp"
#include "mmeloc/optimizer/types.hpp"

namespace mmeloc::evaluate {

struct EkfStats {
  std::uint64_t event_updates = 0, radar_updates = 0;
  std::uint64_t event_gated = 0, radar_gated = 0;  ///< rejected by the innovation gate
};

class EkfFusion {
 public:
  EkfFusion(const optimizer::FactorParams& noise, const geometry::Calibration& calibration);

  /// Processes one measurement; the output is the filtered state at its stamp. Until a radar
  /// range initialises depth, the output is Initialising.
  optimizer::Location feed(const optimizer::Measurement& m);

  const EkfStats& stats() const { return stats_; }

 private:
  optimizer::FactorParams noise_;
  geometry::Calibration calibration_;
  geometry::PinholeCamera camera_;
  ConstantVelocityKalman kf_;
  std::int64_t last_radar_ns_ = -1;
  EkfStats stats_;
};

/// Position in E of a radar observation (range D from the radar origin along unit v_R, frame R),
/// and its covariance: sigma_D^2 along the ray plus (D sigma_v)^2 in the two directions across it.
void radar_point_and_covariance(const geometry::Calibration& calibration, double D_m,
                                const Eigen::Vector3d& v_R, double sigma_range_m,
                                double sigma_direction_rad, Eigen::Vector3d& P_E,
                                Eigen::Matrix3d& cov_E);

}  // namespace mmeloc::evaluate
