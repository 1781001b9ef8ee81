#pragma once
/// @file
/// Rain in front of the pad's upward-looking event camera (an outdoor scene's `rain`).
///
/// Drops: the Marshall-Palmer size distribution N(D) = N0 exp(-Lambda D), N0 = 8000 m^-3 mm^-1,
/// Lambda = 4.1 R^-0.21 mm^-1 (R the rain rate in mm/h; Marshall & Palmer 1948), for diameters
/// D of 0.5-5 mm, falling straight down at their terminal speed v(D) = 3.78 D^0.67 m/s (D in mm;
/// Atlas & Ulbrich 1977), i.e. along the camera's optical axis towards the lens: a drop's image
/// moves radially away from the principal point, slowly near it and faster towards the edge.
///
/// A drop darkens what it covers: it is a wide-angle lens that shows the ground below it against
/// the sky, so its relative contrast is c = 1 - L_ground / L_sky. Far away it covers a fraction
/// fill = (pi / 4) d^2 of a pixel (d = f D / z its image diameter in px, at most 1), and a pixel
/// fires n = floor(-ln(1 - fill c) / theta) events of each polarity (theta the contrast
/// threshold) as the drop enters it (OFF) and leaves it (ON). A drop is born where it first fires
/// (fill c = 1 - e^-theta, at z_vis = f D / d_min), uniformly over the field of view's section
/// there, as a Poisson process of rate sum_D N(D) dD v(D) A(z_vis(D)) (A the section's area: the
/// drops that cross that plane in view per second); it ends when its image leaves the sensor or
/// it reaches min_distance_m (the enclosure's window). A drop is one moving point: the last few
/// centimetres, where its image grows over several pixels, are left out.
///
/// Events bypass the pixel circuit, as the background activity does: the drops' dwell per pixel
/// (a drop 1 m away, 400 px off the centre, moves 1600 px/s: 0.6 ms) is far above a daylight
/// photoreceptor's time constant (tens of us), and a drop falls in front of everything the camera
/// sees, so it is laid over the rendered scene rather than composited in it.
///
/// Deterministic for a seed: each step's births draw from a generator keyed by the step index.

#include <cstdint>
#include <vector>

#include "mmeloc/geometry/camera.hpp"
#include "mmeloc/scenario/scene.hpp"

namespace mmeloc::event_driver::sim {

struct RainEvent {
  std::int64_t t_us = 0;
  std::uint16_t x = 0, y = 0;
  std::uint8_t p = 0;  ///< 1 ON, 0 OFF
};

class RainModel {
 public:
  /// `drop_contrast` is c above (0 < c <= 1), `contrast_threshold` theta [log intensity];
  /// `key` seeds the drops. Throws std::invalid_argument for values outside those ranges.
  RainModel(const scenario::Rain& rain, const geometry::CameraIntrinsics& camera,
            double drop_contrast, double contrast_threshold, std::uint64_t key,
            double min_distance_m = 0.1);

  /// Appends the events of (ta_us, tb_us] in time order per drop (not overall); steps follow on.
  void step(double ta_us, double tb_us, std::vector<RainEvent>& out);

  /// [1/s] drops coming into view per second.
  [[nodiscard]] double drops_per_s() const { return rate_per_s_; }
  /// [m] distance from which a drop of `diameter_mm` fires (z_vis).
  [[nodiscard]] double visible_from_m(double diameter_mm) const;
  /// Drops in view now.
  [[nodiscard]] std::size_t live_drops() const { return drops_.size(); }

 private:
  struct Drop {
    double t0_us;       // [us] at z0
    double X, Y;        // [m] lateral position in the camera frame
    double z0;          // [m] distance along the optical axis at t0
    double v;           // [m/s] fall speed
    double diameter_m;  // [m]
    int px = -1, py = -1;  // pixel it covers, -1 before the first
    int n = 0;             // events of each polarity at that pixel
  };
  // Advances `d` to t_us, emitting at each pixel change; false once it is gone.
  bool advance(Drop& d, double from_us, double to_us, std::vector<RainEvent>& out) const;
  int events_per_crossing(double z_m, double diameter_m) const;

  geometry::CameraIntrinsics cam_;
  double contrast_, threshold_, min_z_;
  double fill_min_;  // fill at which a drop first fires
  std::uint64_t key_;
  double rate_per_s_ = 0.0;
  std::vector<double> cdf_;       // over diameter bins
  std::vector<double> diameter_;  // [mm] bin centres
  std::vector<Drop> drops_;
};

}  // namespace mmeloc::event_driver::sim
