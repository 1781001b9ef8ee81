#include "mmeloc/scenario/smooth_wave.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mmeloc::scenario {

namespace {
double clamp01(double u) { return std::clamp(u, 0.0, 1.0); }
}  // namespace

double Septic::s(double u) {
  u = clamp01(u);
  const double u2 = u * u;
  const double u4 = u2 * u2;
  return u4 * (35.0 + u * (-84.0 + u * (70.0 - 20.0 * u)));
}

double Septic::ds(double u) {
  u = clamp01(u);
  const double w = u * (1.0 - u);
  return 140.0 * w * w * w;
}

double Septic::dds(double u) {
  u = clamp01(u);
  return u * u * (420.0 + u * (-1680.0 + u * (2100.0 - 840.0 * u)));
}

double Septic::ddds(double u) {
  u = clamp01(u);
  return u * (840.0 + u * (-5040.0 + u * (8400.0 - 4200.0 * u)));
}

double Septic::integral(double u) {
  u = clamp01(u);
  const double u5 = u * u * u * u * u;
  return u5 * (7.0 + u * (-14.0 + u * (10.0 - 2.5 * u)));
}

SmoothWave::SmoothWave(std::vector<Segment> segments, double x_start_m)
    : segments_(std::move(segments)) {
  if (segments_.empty()) throw std::invalid_argument("SmoothWave: no segments");
  double t = 0.0;
  double x = x_start_m;
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const Segment& s = segments_[i];
    if (!(s.duration_s > 0.0)) {
      throw std::invalid_argument("SmoothWave: segment " + std::to_string(i) +
                                  " has a non-positive duration");
    }
    const Segment& next = segments_[(i + 1) % segments_.size()];
    if (std::abs(s.v1_mps - next.v0_mps) > 1e-12) {
      throw std::invalid_argument("SmoothWave: velocity jumps after segment " + std::to_string(i));
    }
    t_start_.push_back(t);
    x_start_.push_back(x);
    // Displacement: v0 w + (v1 - v0) w I(1), I(1) = 1/2.
    x += 0.5 * (s.v0_mps + s.v1_mps) * s.duration_s;
    t += s.duration_s;
  }
  period_ = t;
  if (std::abs(x - x_start_m) > 1e-9 * std::max(1.0, period_)) {
    throw std::invalid_argument("SmoothWave: segments do not return to the start position");
  }
}

SmoothWave SmoothWave::triangle(double amplitude_m, double speed_mps, double turn_s) {
  const double e = turn_overshoot(speed_mps, turn_s);
  const double leg_m = 2.0 * (amplitude_m - e);
  if (!(leg_m > 0.0) || !(speed_mps > 0.0)) {
    throw std::invalid_argument("SmoothWave::triangle: reversal overshoot exceeds the amplitude");
  }
  const double leg_s = leg_m / speed_mps;
  return SmoothWave({{leg_s, speed_mps, speed_mps},
                     {turn_s, speed_mps, -speed_mps},
                     {leg_s, -speed_mps, -speed_mps},
                     {turn_s, -speed_mps, speed_mps}},
                    -(amplitude_m - e));
}

double SmoothWave::turn_overshoot(double speed_mps, double turn_s) {
  // A reversal v -> -v over w: x(tau) = v tau - 2 v w I(tau / w), farthest at tau = w / 2.
  return speed_mps * turn_s * (0.5 - 2.0 * Septic::integral(0.5));
}

WaveSample SmoothWave::at(double t_s) const {
  double t = std::fmod(t_s, period_);
  if (t < 0.0) t += period_;
  // Few segments: a linear search is the simplest correct choice.
  std::size_t i = segments_.size() - 1;
  for (std::size_t k = 1; k < segments_.size(); ++k) {
    if (t < t_start_[k]) {
      i = k - 1;
      break;
    }
  }
  const Segment& s = segments_[i];
  const double tau = std::min(t - t_start_[i], s.duration_s);
  const double w = s.duration_s;
  const double dv = s.v1_mps - s.v0_mps;
  WaveSample out;
  if (dv == 0.0) {
    out.x = x_start_[i] + s.v0_mps * tau;
    out.v = s.v0_mps;
    return out;
  }
  const double u = tau / w;
  out.x = x_start_[i] + s.v0_mps * tau + dv * w * Septic::integral(u);
  out.v = s.v0_mps + dv * Septic::s(u);
  out.a = dv * Septic::ds(u) / w;
  out.j = dv * Septic::dds(u) / (w * w);
  return out;
}

}  // namespace mmeloc::scenario
