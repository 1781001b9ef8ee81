#include "mmeloc/event_driver/sim_pixel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mmeloc::event_driver::sim {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// One stretch of constant input slope, anchored where y and u are known.
struct Piece {
  double t0;   // [us] anchor
  double y0;   // output at t0
  double u0;   // input at t0
  double k;    // [1/us] input slope
  double tau;  // [us] 0 = no filter
  double end;  // [us] the stretch ends here
};

double input_at(const Piece& p, double t) { return p.u0 + p.k * (t - p.t0); }

// y(t) = u(t) - k tau + (y0 - u0 + k tau) exp(-(t - t0) / tau).
double output_at(const Piece& p, double t) {
  const double u = input_at(p, t);
  if (p.tau <= 0.0) return u;
  return u - p.k * p.tau + (p.y0 - p.u0 + p.k * p.tau) * std::exp(-(t - p.t0) / p.tau);
}

double output_slope_at(const Piece& p, double t) {
  if (p.tau <= 0.0) return p.k;
  return p.k - (p.y0 - p.u0 + p.k * p.tau) / p.tau * std::exp(-(t - p.t0) / p.tau);
}

// First time in [lo, hi] where the monotone y reaches x (y(lo) and y(hi) on either side of x).
double solve_crossing(const Piece& p, double lo, double hi, double x) {
  if (p.tau <= 0.0) return std::clamp(p.t0 + (x - p.u0) / p.k, lo, hi);
  if (p.k == 0.0) {
    // y = u0 + (y0 - u0) e^{-dt/tau}  =>  dt = tau ln((y0 - u0) / (x - u0)).
    return std::clamp(p.t0 + p.tau * std::log((p.y0 - p.u0) / (x - p.u0)), lo, hi);
  }
  // A ramp through the filter has no closed form: safeguarded Newton inside the bracket.
  double f_lo = output_at(p, lo) - x;
  const double f_hi = output_at(p, hi) - x;
  double t = lo + (hi - lo) * (f_lo / (f_lo - f_hi));
  for (int i = 0; i < 60; ++i) {
    const double f = output_at(p, t) - x;
    if (std::abs(f) < 1e-9 || hi - lo < 1e-6) break;
    if ((f < 0.0) == (f_lo < 0.0)) {
      lo = t;
      f_lo = f;
    } else {
      hi = t;
    }
    const double d = output_slope_at(p, t);
    double next = d != 0.0 ? t - f / d : lo - 1.0;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    t = next;
  }
  return t;
}

// The earliest time in (a, b] at which y reaches up or down; a is known to lie strictly
// between the two levels.
PixelCrossing first_crossing(const Piece& p, double a, double b, double up, double down) {
  double split[3] = {a, b, b};
  int n = 2;
  if (p.k != 0.0 && p.tau > 0.0) {
    // y' = 0 where exp(-(t - t0) / tau) = k tau / (y0 - u0 + k tau): at most one extremum.
    const double A = p.y0 - p.u0 + p.k * p.tau;
    const double r = A != 0.0 ? p.k * p.tau / A : -1.0;
    if (r > 0.0 && r < 1.0) {
      const double tx = p.t0 - p.tau * std::log(r);
      if (tx > a && tx < b) {
        split[1] = tx;
        split[2] = b;
        n = 3;
      }
    }
  }
  for (int i = 0; i + 1 < n; ++i) {
    const double lo = split[i], hi = split[i + 1];
    const double ylo = output_at(p, lo), yhi = output_at(p, hi);
    if (yhi > ylo && yhi >= up) return {solve_crossing(p, lo, hi, up), true, true};
    if (yhi < ylo && yhi <= down) return {solve_crossing(p, lo, hi, down), false, true};
  }
  return {};
}

// The pieces of the state's future up to t_end: the ramp (if any), then constant input.
int pieces_of(const PixelState& s, double t_end, Piece out[2]) {
  const bool ramping = s.slope_per_us != 0.0f && s.ramp_end_us > s.t_us;
  const double ramp_end = ramping ? s.ramp_end_us : kInf;
  out[0] = {s.t_us,   s.y,
            s.u,      ramping ? static_cast<double>(s.slope_per_us) : 0.0,
            s.tau_us, std::min(ramp_end, t_end)};
  if (ramp_end >= t_end) return 1;
  out[1] = {ramp_end, output_at(out[0], ramp_end), input_at(out[0], ramp_end), 0.0, s.tau_us,
            t_end};
  return 2;
}

}  // namespace

void reset_pixel(PixelState& s, double t_us, float level, float tau_us) {
  s.t_us = t_us;
  s.ramp_end_us = t_us;
  s.last_event_us = -1e300;
  s.y = s.u = s.ref = s.nominal = level;
  s.slope_per_us = 0.0f;
  s.tau_us = tau_us;
}

void set_pixel_input(PixelState& s, float level, double rise_us, float tau_us) {
  s.tau_us = tau_us;
  if (rise_us <= 0.0) {
    s.u = level;
    s.slope_per_us = 0.0f;
    s.ramp_end_us = s.t_us;
    if (tau_us <= 0.0f) s.y = level;  // no filter: the output follows the step at once
    return;
  }
  s.slope_per_us = static_cast<float>((static_cast<double>(level) - s.u) / rise_us);
  s.ramp_end_us = s.t_us + rise_us;
}

double pixel_output_at(const PixelState& s, double t_us) {
  Piece p[2];
  const int n = pieces_of(s, std::max(t_us, s.t_us), p);
  return output_at(p[n - 1], t_us);
}

double pixel_input_at(const PixelState& s, double t_us) {
  Piece p[2];
  const int n = pieces_of(s, std::max(t_us, s.t_us), p);
  return input_at(p[n - 1], t_us);
}

namespace detail {

// Threshold crossings and moves while the input ramps (the state's own fast paths, inline in
// the header, handle constant input).
PixelCrossing next_event_ramp(const PixelState& s, const PixelThresholds& c, double t_from,
                              double t_end_us) {
  const double up = static_cast<double>(s.ref) + c.on;
  const double down = static_cast<double>(s.ref) - c.off;
  Piece p[2];
  const int n = pieces_of(s, t_end_us, p);
  for (int i = 0; i < n; ++i) {
    const double a = std::max(t_from, p[i].t0);
    const double b = p[i].end;
    if (a >= b) continue;
    const double ya = output_at(p[i], a);
    if (ya >= up) return {a, true, true};
    if (ya <= down) return {a, false, true};
    PixelCrossing e = first_crossing(p[i], a, b, up, down);
    if (e.found && e.t_us < t_end_us) return e;
  }
  return {};
}

void move_ramp(PixelState& s, double t_us) {
  Piece p[2];
  const int n = pieces_of(s, t_us, p);
  const Piece& last = p[n - 1];
  s.y = static_cast<float>(output_at(last, t_us));
  s.u = static_cast<float>(input_at(last, t_us));
  if (n == 2 || s.ramp_end_us <= t_us) s.slope_per_us = 0.0f;
  s.t_us = t_us;
}

}  // namespace detail

bool pixel_pending(const PixelState& s, const PixelThresholds& c) {
  if (s.slope_per_us != 0.0f && s.ramp_end_us > s.t_us) return true;
  const float up = s.ref + c.on, down = s.ref - c.off;
  return s.u > up || s.u < down || s.y >= up || s.y <= down;
}

}  // namespace mmeloc::event_driver::sim
