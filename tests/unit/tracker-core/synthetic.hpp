#pragma once
// Synthetic event-camera and radar input with known answers, for the CCT tests and benchmark.
//
// Propeller model: a disc of radius R (px) whose B blades, each blade_width_rad wide, turn at
// rev_per_s. The blades are darker than the sky behind them, so when a blade's leading edge
// reaches a pixel the pixel fires OFF, and when its trailing edge leaves it fires ON: every pixel
// of the disc fires one OFF and one ON per blade pass, at the pixel's polar angle's crossing time.
// A disc tilted by `tilt_rad` about the image x axis is seen as an ellipse whose rows are
// compressed by cos(tilt): minor/major = cos(tilt), major = 2R.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <mmeloc/event_driver/event.hpp>
#include <mmeloc/radar_driver/radar_frame.hpp>
#include <numbers>
#include <random>
#include <vector>

namespace mmeloc::tracker::test {

using event_driver::Event;

struct Disc {
  double cx = 0.0;          // [px] centre
  double cy = 0.0;          // [px]
  double radius_px = 20.0;  // [px]
  double tilt_rad = 0.0;    // [rad] about the image x axis
  int blades = 2;
  double rev_per_s = 100.0;       // [rev/s]
  double phase_rad = 0.0;         // [rad] blade 0 angle at t = 0
  double blade_width_rad = 0.35;  // [rad]
};

// Appends the events of `d` with t in [t0_us, t1_us) (unsorted) for a sensor of w x h px.
inline void emit_disc(const Disc& d, std::int64_t t0_us, std::int64_t t1_us, int w, int h,
                      std::vector<Event>& out) {
  const double c = std::cos(d.tilt_rad);
  const double omega = 2.0 * std::numbers::pi * d.rev_per_s;  // [rad/s]
  const double period_us = 1e6 / (d.rev_per_s * d.blades);    // [us] between passes
  const double dwell_us = d.blade_width_rad / omega * 1e6;    // [us] blade over a pixel
  const int x0 = std::max(0, static_cast<int>(std::floor(d.cx - d.radius_px)));
  const int x1 = std::min(w - 1, static_cast<int>(std::ceil(d.cx + d.radius_px)));
  const int y0 = std::max(0, static_cast<int>(std::floor(d.cy - d.radius_px * c)));
  const int y1 = std::min(h - 1, static_cast<int>(std::ceil(d.cy + d.radius_px * c)));
  const double t0 = static_cast<double>(t0_us), t1 = static_cast<double>(t1_us);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const double u = x - d.cx, v = (y - d.cy) / c;
      if (u * u + v * v > d.radius_px * d.radius_px) continue;
      const double phi = std::atan2(v, u);
      double offset = std::fmod((phi - d.phase_rad) / omega * 1e6, period_us);
      if (offset < 0.0) offset += period_us;
      const double n0 = std::floor((t0 - dwell_us - offset) / period_us);
      for (double n = n0;; n += 1.0) {
        const double t_off = offset + n * period_us;
        if (t_off >= t1) break;
        if (t_off >= t0) {
          out.push_back({static_cast<std::int64_t>(std::floor(t_off)),
                         static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y), 0});
        }
        const double t_on = t_off + dwell_us;
        if (t_on >= t0 && t_on < t1) {
          out.push_back({static_cast<std::int64_t>(std::floor(t_on)), static_cast<std::uint16_t>(x),
                         static_cast<std::uint16_t>(y), 1});
        }
      }
    }
  }
}

// A multirotor seen from below: rotor discs around (cx, cy).
struct DroneSprite {
  double cx = 640.0, cy = 360.0;      // [px] centre
  std::vector<Eigen::Vector2d> hubs;  // [px] hub offsets from the centre
  double radius_px = 20.0;
  double rev_per_s = 100.0;
  double tilt_rad = 0.0;

  // Quad-X: hubs at (+-dx, +-dy).
  static DroneSprite quad(double cx, double cy, double dx, double dy, double radius_px,
                          double rev_per_s = 100.0) {
    DroneSprite s;
    s.cx = cx;
    s.cy = cy;
    s.hubs = {{dx, dy}, {-dx, dy}, {dx, -dy}, {-dx, -dy}};
    s.radius_px = radius_px;
    s.rev_per_s = rev_per_s;
    return s;
  }
  // Hexacopter: six hubs on a circle at 30 + 60 k deg.
  static DroneSprite hex(double cx, double cy, double hub_radius, double radius_px) {
    DroneSprite s;
    s.cx = cx;
    s.cy = cy;
    for (int k = 0; k < 6; ++k) {
      const double a = (30.0 + 60.0 * k) * std::numbers::pi / 180.0;
      s.hubs.emplace_back(hub_radius * std::cos(a), hub_radius * std::sin(a));
    }
    s.radius_px = radius_px;
    return s;
  }

  void emit(std::int64_t t0_us, std::int64_t t1_us, int w, int h, std::vector<Event>& out) const {
    for (std::size_t i = 0; i < hubs.size(); ++i) {
      Disc d;
      d.cx = cx + hubs[i].x();
      d.cy = cy + hubs[i].y();
      d.radius_px = radius_px;
      d.tilt_rad = tilt_rad;
      d.rev_per_s = rev_per_s * (1.0 + 0.013 * static_cast<double>(i));  // rotors never in step
      d.phase_rad = 0.7 * static_cast<double>(i);
      emit_disc(d, t0_us, t1_us, w, h, out);
    }
  }
};

// Uniform background noise at `rate_per_s` over the whole sensor.
inline void emit_noise(double rate_per_s, std::int64_t t0_us, std::int64_t t1_us, int w, int h,
                       std::mt19937_64& rng, std::vector<Event>& out) {
  const double expected = rate_per_s * 1e-6 * static_cast<double>(t1_us - t0_us);
  std::poisson_distribution<int> count(expected);
  std::uniform_int_distribution<std::int64_t> t(t0_us, t1_us - 1);
  std::uniform_int_distribution<int> x(0, w - 1), y(0, h - 1), p(0, 1);
  const int n = count(rng);
  for (int i = 0; i < n; ++i) {
    out.push_back({t(rng), static_cast<std::uint16_t>(x(rng)), static_cast<std::uint16_t>(y(rng)),
                   static_cast<std::uint8_t>(p(rng))});
  }
}

// A straight edge moving right at speed_px_s across rows [y0, y1], brighter behind: every pixel
// it crosses fires ON (a burst of `burst` events 50 us apart), nothing else. A thrown ball's
// leading edge is like this.
inline void emit_moving_edge(double x_start, double speed_px_s, int y0, int y1, int x_end,
                             std::int64_t t0_us, std::int64_t t1_us, int burst,
                             std::vector<Event>& out) {
  for (int x = std::max(0, static_cast<int>(std::ceil(x_start))); x <= x_end; ++x) {
    const double t = (x - x_start) / speed_px_s * 1e6;  // [us] since t = 0
    for (int b = 0; b < burst; ++b) {
      const auto tb = static_cast<std::int64_t>(std::floor(t)) + 50 * b;
      if (tb < t0_us || tb >= t1_us) continue;
      for (int y = y0; y <= y1; ++y) {
        out.push_back({tb, static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y), 1});
      }
    }
  }
}

inline void sort_by_time(std::vector<Event>& events) {
  std::stable_sort(events.begin(), events.end(),
                   [](const Event& a, const Event& b) { return a.t_us < b.t_us; });
}

// A radar point at P_E (camera frame) as the radar reports it (radar frame R).
inline radar_driver::RadarPoint radar_point_at(const Eigen::Vector3d& P_E,
                                               const Eigen::Isometry3d& T_ER,
                                               float doppler = 0.0f) {
  const Eigen::Vector3d p_R = T_ER.inverse() * P_E;
  radar_driver::RadarPoint q;
  q.x = static_cast<float>(p_R.x());
  q.y = static_cast<float>(p_R.y());
  q.z = static_cast<float>(p_R.z());
  q.range = static_cast<float>(p_R.norm());
  q.doppler = doppler;
  q.snr_db = 20.0f;
  q.noise_db = 10.0f;
  return q;
}

}  // namespace mmeloc::tracker::test
