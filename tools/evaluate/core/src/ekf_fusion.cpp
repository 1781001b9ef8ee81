#include "mmeloc/evaluate/ekf_fusion.hpp"

namespace mmeloc::evaluate {

void radar_point_and_covariance(const geometry::Calibration& calibration, double D_m,
                                const Eigen::Vector3d& v_R, double sigma_range_m,
                                double sigma_direction_rad, Eigen::Vector3d& P_E,
                                Eigen::Matrix3d& cov_E) {
  const Eigen::Vector3d v = v_R.normalized();
  P_E = calibration.T_ER * (D_m * v);
  const Eigen::Matrix3d along = v * v.transpose();
  const Eigen::Matrix3d cov_R =
      sigma_range_m * sigma_range_m * along +
      (D_m * sigma_direction_rad) * (D_m * sigma_direction_rad) *
          (Eigen::Matrix3d::Identity() - along);
  const Eigen::Matrix3d R_ER = calibration.T_ER.linear();
  cov_E = R_ER * cov_R * R_ER.transpose();
}

EkfFusion::EkfFusion(const optimizer::FactorParams& noise, const geometry::Calibration& calibration)
    : noise_(noise),
      calibration_(calibration),
      camera_(calibration.camera),
      kf_(noise.accel_psd) {}

optimizer::Location EkfFusion::feed(const optimizer::Measurement& m) {
  // A radar scan is used once: measurements between scans repeat the last one.
  const bool new_radar = m.has_radar && m.radar_stamp_ns != last_radar_ns_;
  if (!kf_.initialised()) {
    if (!new_radar) {
      optimizer::Location out;
      out.stamp_ns = m.stamp_ns;
      out.status = optimizer::Status::Initialising;
      return out;
    }
    Eigen::Vector3d P_E;
    Eigen::Matrix3d cov;
    radar_point_and_covariance(calibration_, m.D_m, m.v_R, noise_.sigma_range_m,
                               noise_.sigma_direction_rad, P_E, cov);
    kf_.initialise(m.stamp_ns, P_E, cov, noise_.initial_speed_sigma_mps);
    last_radar_ns_ = m.radar_stamp_ns;
    ++stats_.radar_updates;
  } else {
    kf_.predict(m.stamp_ns);
    if (new_radar) {
      Eigen::Vector3d P_E;
      Eigen::Matrix3d cov;
      radar_point_and_covariance(calibration_, m.D_m, m.v_R, noise_.sigma_range_m,
                                 noise_.sigma_direction_rad, P_E, cov);
      last_radar_ns_ = m.radar_stamp_ns;
      if (kf_.update_position(P_E, cov, kChi2Gate3)) {
        ++stats_.radar_updates;
      } else {
        ++stats_.radar_gated;
      }
    }
  }
  if (m.has_event) {
    const Eigen::Vector3d p = kf_.position();
    const auto projected = camera_.project(p);
    if (projected) {
      Eigen::Matrix<double, 2, 6> H = Eigen::Matrix<double, 2, 6>::Zero();
      H.leftCols<3>() = camera_.project_jacobian(p);
      const Eigen::Vector2d innovation = m.x_px - *projected;
      const Eigen::Matrix2d R =
          Eigen::Matrix2d::Identity() * noise_.sigma_event_px * noise_.sigma_event_px;
      if (kf_.update<2>(innovation, H, R, kChi2Gate2)) {
        ++stats_.event_updates;
      } else {
        ++stats_.event_gated;
      }
    }
  }
  optimizer::Location out;
  out.stamp_ns = m.stamp_ns;
  out.t_ED = kf_.position();
  out.velocity_E = kf_.velocity();
  out.covariance_E = kf_.position_covariance();
  const Eigen::Matrix3d R_WE = calibration_.T_WE.linear();
  out.p_W = calibration_.T_WE * out.t_ED;
  out.velocity = R_WE * out.velocity_E;
  out.covariance = R_WE * out.covariance_E * R_WE.transpose();
  out.status = optimizer::Status::Tracking;
  out.track_id = m.track_id;
  out.window_size = 1;
  return out;
}

}  // namespace mmeloc::evaluate
