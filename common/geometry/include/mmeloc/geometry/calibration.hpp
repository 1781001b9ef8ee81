#pragma once
// The pad's calibration (config/calibration/*.yaml): event camera intrinsics, radar-to-camera
// extrinsics T_ER, radar antenna geometry, and the pad pose T_WE in the world frame W.

#include "mmeloc/geometry/camera.hpp"

#include <Eigen/Geometry>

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

struct Calibration {
  CameraIntrinsics camera;
  Eigen::Isometry3d T_ER = Eigen::Isometry3d::Identity();  ///< p_E = T_ER * p_R
  RadarAntennaGeometry radar;
  Eigen::Isometry3d T_WE = Eigen::Isometry3d::Identity();  ///< p_W = T_WE * p_E (pad pose)
};

/// Reads a calibration section (the keys documented in config/calibration/README.md).
Calibration parse_calibration(const config::Reader& r);
/// Loads a calibration file (`version: 1` + the calibration keys); throws config::ConfigError.
Calibration load_calibration(const std::string& file);

}  // namespace mmeloc::geometry
