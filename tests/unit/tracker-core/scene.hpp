#pragma once
// A small 3D scene for end-to-end CCT tests: quadcopters (and balls) moving in the camera frame E,
// rendered into events slice by slice (synthetic.hpp's propeller model) and into radar scans
// with known points, fed to a Cct in arrival order. Ground truth stays here.

#include <functional>
#include <mmeloc/geometry/calibration.hpp>
#include <mmeloc/geometry/camera.hpp>
#include <optional>
#include <random>
#include <vector>

#include "mmeloc/tracker/cct.hpp"
#include "synthetic.hpp"

namespace mmeloc::tracker::test {

struct SimDrone {
  Eigen::Vector3d p0_E{0.0, 0.0, 4.0};  // [m] position at t = 0, camera frame
  Eigen::Vector3d v_E{0.0, 0.0, 0.0};   // [m/s]
  // Hubs at (+-hub_dx, +-hub_dy): discs 2 cm apart across, 4 cm along (nearly touching, as on
  // real airframes).
  double hub_dx_m = 0.08, hub_dy_m = 0.0725, rotor_radius_m = 0.06;
  double rev_per_s = 100.0;
  bool radar_echo = true;  // the radar sees it

  Eigen::Vector3d at(double t_s) const { return p0_E + v_E * t_s; }
  DroneSprite sprite(double t_s, const geometry::PinholeCamera& cam) const {
    const Eigen::Vector3d p = at(t_s);
    const Eigen::Vector2d px = *cam.project(p);
    const double s = cam.intrinsics().fx / p.z();  // [px/m] at the drone's depth
    return DroneSprite::quad(px.x(), px.y(), hub_dx_m * s, hub_dy_m * s, rotor_radius_m * s,
                             rev_per_s);
  }
  // The radar's points on the drone: three scatterers a few cm around its centre.
  std::vector<Eigen::Vector3d> scatterers_E(double t_s) const {
    const Eigen::Vector3d c = at(t_s);
    return {c + Eigen::Vector3d(0.03, 0.0, 0.0), c + Eigen::Vector3d(-0.03, 0.0, 0.0),
            c + Eigen::Vector3d(0.0, 0.03, 0.02)};
  }
};

// A ball: a bright disc moving across the sky; its leading edge fires ON, its trailing edge OFF.
struct SimBall {
  Eigen::Vector3d p0_E{0.0, 0.0, 3.0};
  Eigen::Vector3d v_E{1.5, 0.0, 0.0};
  double radius_m = 0.05;
  bool radar_echo = true;
  Eigen::Vector3d at(double t_s) const { return p0_E + v_E * t_s; }
};

class Scene {
 public:
  explicit Scene(const Params& params = load_params("config/tracker/tracker.yaml"))
      : calib_(geometry::load_calibration("config/calibration/pad_default.yaml")),
        cam_(calib_.camera),
        cct_(params, calib_) {}

  std::vector<SimDrone> drones;
  std::vector<SimBall> balls;
  double noise_rate_per_s = 100'000.0;  // [ev/s] background activity
  double radar_period_s = 0.005;        // 200 Hz
  double radar_offset_s = 0.0003;       // scans are not aligned with the slices
  bool radar_on = true;
  bool events_on = true;
  std::vector<Eigen::Vector3d> clutter_E = {{-2.0, 1.5, 4.5}};  // static reflector, no box
  bool multipath_ghost = true;  // a ghost of each drone 1.2 m behind it along its ray
  // Extra events / points appended to each slice / scan (bad-input tests).
  std::function<void(std::int64_t slice_end_ns, std::vector<Event>&)> tamper_events;
  std::function<void(std::vector<radar_driver::RadarPoint>&)> tamper_points;

  // Called after every slice / scan with what Cct returned.
  std::function<void(std::int64_t t_ns, const std::optional<DroneMeasurement>&)> on_slice;
  std::function<void(std::int64_t t_ns, const std::optional<DroneMeasurement>&,
                     const std::vector<radar_driver::RadarPoint>&)>
      on_scan;

  // Runs [t_ns, t_ns + duration) in 1 ms slices.
  void run(double duration_s) {
    if (!started_) {
      started_ = true;
      next_scan_s_ = kStartS + radar_offset_s;
    }
    const auto slices = static_cast<int>(std::lround(duration_s * 1000.0));
    for (int i = 0; i < slices; ++i) {
      const std::int64_t t0_us = now_us_, t1_us = now_us_ + 1000;
      // Radar scans stamped up to the slice end arrive before it.
      while (radar_on && next_scan_s_ * 1e6 <= static_cast<double>(t1_us)) {
        feed_scan(next_scan_s_);
        next_scan_s_ += radar_period_s;
      }
      if (!radar_on) {
        while (next_scan_s_ * 1e6 <= static_cast<double>(t1_us)) next_scan_s_ += radar_period_s;
      }
      now_us_ = t1_us;
      if (!events_on) continue;
      events_.clear();
      const double t_mid = 1e-6 * (static_cast<double>(t0_us) + 500.0) - kStartS;
      for (const SimDrone& d : drones) {
        d.sprite(t_mid, cam_)
            .emit(t0_us, t1_us, calib_.camera.width, calib_.camera.height, events_);
      }
      for (const SimBall& b : balls) emit_ball(b, t0_us, t1_us);
      emit_noise(noise_rate_per_s, t0_us, t1_us, calib_.camera.width, calib_.camera.height, rng_,
                 events_);
      sort_by_time(events_);
      const std::int64_t end_ns = t1_us * 1000;
      if (tamper_events) tamper_events(end_ns, events_);
      const auto m = cct_.feed_events(events_, end_ns);
      if (on_slice) on_slice(end_ns, m);
    }
  }

  Cct& cct() { return cct_; }
  const geometry::PinholeCamera& camera() const { return cam_; }
  const geometry::Calibration& calibration() const { return calib_; }
  const std::vector<Event>& last_events() const { return events_; }
  std::int64_t now_ns() const { return now_us_ * 1000; }
  // [s] scene time (drones' and balls' t) of a pad-clock stamp.
  static double scene_time(std::int64_t stamp_ns) {
    return 1e-9 * static_cast<double>(stamp_ns) - kStartS;
  }

 private:
  void feed_scan(double t_abs_s) {
    const double t_s = t_abs_s - kStartS;
    std::vector<radar_driver::RadarPoint> pts;
    for (const SimDrone& d : drones) {
      if (!d.radar_echo) continue;
      for (const Eigen::Vector3d& P : d.scatterers_E(t_s))
        pts.push_back(radar_point_at(P, calib_.T_ER));
      if (multipath_ghost) {
        const Eigen::Vector3d c = d.at(t_s);
        pts.push_back(radar_point_at(c + 1.2 * c.normalized(), calib_.T_ER));
      }
    }
    for (const SimBall& b : balls) {
      if (b.radar_echo) pts.push_back(radar_point_at(b.at(t_s), calib_.T_ER));
    }
    for (const Eigen::Vector3d& P : clutter_E) pts.push_back(radar_point_at(P, calib_.T_ER));
    if (tamper_points) tamper_points(pts);
    const auto stamp = static_cast<std::int64_t>(std::llround(t_abs_s * 1e9));
    const auto m = cct_.feed_radar(stamp, pts);
    if (on_scan) on_scan(stamp, m, pts);
  }

  // Pixels entering the ball's disc during the slice fire ON, those leaving fire OFF.
  void emit_ball(const SimBall& b, std::int64_t t0_us, std::int64_t t1_us) {
    const double ta = 1e-6 * static_cast<double>(t0_us) - kStartS;
    const double tb = 1e-6 * static_cast<double>(t1_us) - kStartS;
    const auto pa = *cam_.project(b.at(ta)), pb = *cam_.project(b.at(tb));
    const double r = cam_.intrinsics().fx * b.radius_m / b.at(ta).z();
    const int x0 = static_cast<int>(std::floor(std::min(pa.x(), pb.x()) - r));
    const int x1 = static_cast<int>(std::ceil(std::max(pa.x(), pb.x()) + r));
    const int y0 = static_cast<int>(std::floor(std::min(pa.y(), pb.y()) - r));
    const int y1 = static_cast<int>(std::ceil(std::max(pa.y(), pb.y()) + r));
    for (int y = std::max(0, y0); y <= std::min(calib_.camera.height - 1, y1); ++y) {
      for (int x = std::max(0, x0); x <= std::min(calib_.camera.width - 1, x1); ++x) {
        const bool in_a = std::hypot(x - pa.x(), y - pa.y()) <= r;
        const bool in_b = std::hypot(x - pb.x(), y - pb.y()) <= r;
        if (in_a == in_b) continue;
        events_.push_back({(t0_us + t1_us) / 2, static_cast<std::uint16_t>(x),
                           static_cast<std::uint16_t>(y), static_cast<std::uint8_t>(in_b ? 1 : 0)});
      }
    }
  }

  geometry::Calibration calib_;
  geometry::PinholeCamera cam_;
  Cct cct_;
  std::mt19937_64 rng_{42};
  std::vector<Event> events_;
  static constexpr double kStartS = 1.0;  // [s] pad time of the scene's t = 0
  std::int64_t now_us_ = 1'000'000;       // [us]
  double next_scan_s_ = 0.0;
  bool started_ = false;
};

}  // namespace mmeloc::tracker::test
