#pragma once
// The pad's calibration (config/calibration/*.yaml): event camera intrinsics, radar-to-camera
// extrinsics T_ER, radar antenna geometry, and the pad pose T_WE in the world frame W.

#include "mmeloc/geometry/camera.hpp"

#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

namespace mmeloc::config {
class Reader;
}

namespace mmeloc::geometry {

/// One antenna element's position in the radar's antenna plane (radar frame R, x and y), in
/// units of half the design wavelength (lambda/2 at `design_frequency_hz`).
struct AntennaElement {
  double x_half_lambda = 0.0;
  double y_half_lambda = 0.0;
};

struct RadarAntennaGeometry {
  double design_frequency_hz = 77e9;     ///< [Hz] frequency the spacings are expressed at
  std::vector<AntennaElement> tx;        ///< transmitters, in TDM order (TX1, TX2, TX3)
  std::vector<AntennaElement> rx;        ///< receivers (RX1..RX4)
  /// Virtual array (TDM-MIMO): element k = tx[k / rx.size()] + rx[k % rx.size()].
  std::vector<AntennaElement> virtual_array() const;
};

/// A second event camera beside the first (frame E2): what the stereo baseline of the
/// evaluation (EventDodge-D) needs. The services use the first camera only.
struct SecondCamera {
  CameraIntrinsics camera;
  Eigen::Isometry3d T_EE2 = Eigen::Isometry3d::Identity();  ///< p_E = T_EE2 * p_E2
};

struct Calibration {
  CameraIntrinsics camera;
  Eigen::Isometry3d T_ER = Eigen::Isometry3d::Identity();  ///< p_E = T_ER * p_R
  RadarAntennaGeometry radar;
  Eigen::Isometry3d T_WE = Eigen::Isometry3d::Identity();  ///< p_W = T_WE * p_E (pad pose)
  std::optional<SecondCamera> second_camera;  ///< optional key `second_camera`
};

/// The pad as seen from the second camera: its intrinsics as `camera`, T_ER and T_WE re-expressed
/// for E2 (T_E2R = T_EE2^-1 T_ER, T_WE2 = T_WE T_EE2), no second camera. nullopt without one.
std::optional<Calibration> second_camera_view(const Calibration& c);

/// Reads a calibration section (the keys documented in config/calibration/README.md).
Calibration parse_calibration(const config::Reader& r);
/// Loads a calibration file (`version: 1` + the calibration keys); throws config::ConfigError.
Calibration load_calibration(const std::string& file);

}  // namespace mmeloc::geometry
