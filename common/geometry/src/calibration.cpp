#include "mmeloc/geometry/calibration.hpp"

#include "mmeloc/config/reader.hpp"
#include "mmeloc/geometry/direction.hpp"

#include <cmath>

namespace mmeloc::geometry {

std::vector<AntennaElement> RadarAntennaGeometry::virtual_array() const {
  std::vector<AntennaElement> v;
  v.reserve(tx.size() * rx.size());
  for (const auto& t : tx)
    for (const auto& r : rx) v.push_back({t.x_half_lambda + r.x_half_lambda, t.y_half_lambda + r.y_half_lambda});
  return v;
}

namespace {
// A rigid transform as `rotation_wxyz: [w, x, y, z]` (unit quaternion) and `translation_m`.
Eigen::Isometry3d parse_transform(const config::Reader& r) {
  const auto q = r.sequence<double>("rotation_wxyz", 4, {-1.0, 1.0});
  const auto t = r.sequence<double>("translation_m", 3, {-1000.0, 1000.0}, "m");
  const Eigen::Quaterniond quat(q[0], q[1], q[2], q[3]);
  if (std::abs(quat.norm() - 1.0) > 1e-6) {
    r.fail("rotation_wxyz", "expected a unit quaternion [w, x, y, z] (norm 1 within 1e-6), got norm " +
                                std::to_string(quat.norm()));
  }
  return make_transform(quat, {t[0], t[1], t[2]});
}

std::vector<AntennaElement> parse_elements(const config::Reader& r, std::string_view key) {
  std::vector<AntennaElement> out;
  for (const auto& e : r.sections(key)) {
    const auto xy = e.sequence<double>("position_half_lambda", 2, {-64.0, 64.0}, "lambda/2");
    out.push_back({xy[0], xy[1]});
  }
  if (out.empty()) r.fail(key, "expected at least one antenna element");
  return out;
}

CameraIntrinsics parse_intrinsics(const config::Reader& cam) {
  CameraIntrinsics k;
  k.width = cam.required<int>("width", {16, 8192}, "px");
  k.height = cam.required<int>("height", {16, 8192}, "px");
  k.fx = cam.required<double>("fx", {1.0, 1e5}, "px");
  k.fy = cam.required<double>("fy", {1.0, 1e5}, "px");
  k.cx = cam.required<double>("cx", {0.0, static_cast<double>(k.width)}, "px");
  k.cy = cam.required<double>("cy", {0.0, static_cast<double>(k.height)}, "px");
  const auto d = cam.sequence<double>("distortion_k1_k2_p1_p2_k3", 5, {-10.0, 10.0});
  for (int i = 0; i < 5; ++i) k.distortion[static_cast<std::size_t>(i)] = d[static_cast<std::size_t>(i)];
  return k;
}
}  // namespace

Calibration parse_calibration(const config::Reader& r) {
  Calibration c;
  c.camera = parse_intrinsics(r.section("camera"));

  c.T_ER = parse_transform(r.section("T_ER"));

  const auto radar = r.section("radar_antenna");
  c.radar.design_frequency_hz = radar.required<double>("design_frequency_hz", {1e9, 300e9}, "Hz");
  c.radar.tx = parse_elements(radar, "tx");
  c.radar.rx = parse_elements(radar, "rx");

  c.T_WE = parse_transform(r.section("T_WE"));

  if (const auto second = r.optional_section("second_camera")) {
    SecondCamera s;
    s.camera = parse_intrinsics(second->section("camera"));
    s.T_EE2 = parse_transform(second->section("T_EE2"));
    c.second_camera = s;
  }
  return c;
}

std::optional<Calibration> second_camera_view(const Calibration& c) {
  if (!c.second_camera) return std::nullopt;
  Calibration v;
  v.camera = c.second_camera->camera;
  v.T_ER = c.second_camera->T_EE2.inverse() * c.T_ER;
  v.radar = c.radar;
  v.T_WE = c.T_WE * c.second_camera->T_EE2;
  return v;
}

Calibration load_calibration(const std::string& file) {
  return config::load<Calibration>(file, 1, parse_calibration);
}

}  // namespace mmeloc::geometry
