#pragma once
// Periodic 1-D motion built from constant-velocity legs joined by smooth velocity transitions,
// the building block of the zigzag and square-spiral trajectories.
//
// Model. Within a transition of duration w from velocity v0 to v1 the velocity follows the
// septic smoothstep
//   v(tau) = v0 + (v1 - v0) s(u),  u = tau / w,  s(u) = 35u^4 - 84u^5 + 70u^6 - 20u^7,
// whose first three derivatives vanish at u = 0 and u = 1, so position, velocity, acceleration
// and jerk are all continuous across every leg/transition joint (a multirotor following it has a
// continuous body rate). Position is the exact integral
//   x(tau) = x0 + v0 tau + (v1 - v0) w I(u),  I(u) = 7u^5 - 14u^6 + 10u^7 - 2.5u^8,  I(1) = 1/2,
// acceleration (v1 - v0) s'(u) / w and jerk (v1 - v0) s''(u) / w^2, with
//   s'(u) = 140 u^3 (1 - u)^3,  s''(u) = 420 u^2 - 1680 u^3 + 2100 u^4 - 840 u^5.
// Peak |acceleration| of a transition is (35/16) |v1 - v0| / w.

#include <vector>

namespace mmeloc::scenario {

/// Septic smoothstep and its integral and derivatives on u in [0, 1] (clamped outside).
struct Septic {
  static double s(double u);
  static double ds(double u);        ///< s'(u)
  static double dds(double u);       ///< s''(u)
  static double ddds(double u);      ///< s'''(u) = 840 u - 5040 u^2 + 8400 u^3 - 4200 u^4
  static double integral(double u);  ///< I(u) = int_0^u s
};

/// Value and analytic derivatives of a 1-D motion at one instant.
struct WaveSample {
  double x = 0.0;  ///< [m]
  double v = 0.0;  ///< [m/s]
  double a = 0.0;  ///< [m/s^2]
  double j = 0.0;  ///< [m/s^3]
};

/// A periodic sequence of segments; each either holds a velocity (v0 == v1) or blends v0 -> v1
/// with the septic profile. The segments must return the position to its start over one period.
class SmoothWave {
 public:
  struct Segment {
    double duration_s;  ///< [s] > 0
    double v0_mps;      ///< [m/s] velocity at the segment start
    double v1_mps;      ///< [m/s] velocity at the segment end (== v0 for a constant leg)
  };

  /// Throws std::invalid_argument if a duration is not positive, consecutive segments do not
  /// join in velocity, or the net displacement over a period is not zero.
  SmoothWave(std::vector<Segment> segments, double x_start_m);

  /// Triangle wave between -amplitude and +amplitude at leg speed `speed_mps`, each reversal a
  /// septic transition of `turn_s`. At t = 0 it is at -(amplitude - e) moving up, the end of a
  /// reversal, where e = (1/2 - 2 I(1/2)) speed turn_s = 0.36328125 speed turn_s is how far a
  /// reversal carries beyond the straight leg.
  static SmoothWave triangle(double amplitude_m, double speed_mps, double turn_s);
  /// Distance a reversal at `speed_mps` lasting `turn_s` travels beyond the leg end [m].
  static double turn_overshoot(double speed_mps, double turn_s);

  WaveSample at(double t_s) const;
  double period_s() const { return period_; }

 private:
  std::vector<Segment> segments_;
  std::vector<double> t_start_;  // [s] start time of each segment within the period
  std::vector<double> x_start_;  // [m] position at each segment start
  double period_ = 0.0;
};

}  // namespace mmeloc::scenario
