#pragma once
/// @file
/// A radar point at (x, y, z) in the radar frame R with its range |p|, as the sensor reports
/// both: what every test that hand-builds a scan needs. Include only where the radar-driver core
/// types are linked.
#include <cmath>

#include "mmeloc/radar_driver/radar_frame.hpp"

namespace mmeloc::test_support {

inline radar_driver::RadarPoint radar_point(float x, float y, float z, float doppler = 0.0f) {
  radar_driver::RadarPoint p;
  p.x = x;
  p.y = y;
  p.z = z;
  p.range = std::sqrt(x * x + y * y + z * z);
  p.doppler = doppler;
  return p;
}

}  // namespace mmeloc::test_support
