/// @file
/// One DVS pixel, solved analytically between input changes.
///
/// Model (per pixel):
///   - input u(t): log irradiance, piecewise linear (a step is a ramp of zero length);
///   - photoreceptor: first-order low-pass, tau dy/dt = u - y (tau = 0: y = u, no filter);
///   - change detector: a memorised level `ref`; an ON event when y >= ref + C_on, an OFF event
///     when y <= ref - C_off, each moving ref by the threshold it crossed (ref += C_on or
///     ref -= C_off), never sooner than the refractory period after the previous event.
/// A step of (k + f) C (0 < f < 1) without a filter therefore gives k events one refractory
/// period apart, and a ramp gives events at the times it crosses ref + C, ref + 2 C, ...
/// Between changes the output is closed form: for u = u0 + k (t - t0),
///   y(t) = u(t) - k tau + (y0 - u0 + k tau) exp(-(t - t0) / tau),
/// so threshold-crossing times are exact (a logarithm for steps, a bracketed Newton solve on a
/// ramp). Nothing is sampled in time.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace mmeloc::event_driver::sim {

/// Contrast thresholds of one pixel [log intensity], after mismatch.
struct PixelThresholds {
  float on = 0.2f;   ///< C_on  > 0
  float off = 0.2f;  ///< C_off > 0
};

/// Full state of one pixel at time `t_us`.
struct PixelState {
  double t_us = 0.0;              ///< [us] time the state refers to
  double ramp_end_us = 0.0;       ///< [us] input slope applies until here, then u is constant
  double last_event_us = -1e300;  ///< [us] time of the last event (refractory)
  float y = 0.0f;                 ///< photoreceptor output (filtered log intensity) at t_us
  float u = 0.0f;                 ///< input log intensity at t_us
  float slope_per_us = 0.0f;      ///< [1/us] du/dt until ramp_end_us
  float tau_us = 0.0f;            ///< [us] photoreceptor time constant of this segment (0: none)
  float ref = 0.0f;               ///< memorised level of the change detector
  float nominal = 0.0f;     ///< noise-free input level the simulator last set (compare, not model)
  std::uint32_t label = 0;  ///< opaque tag of the last input change, given to every event
};

/// Settles the pixel at log intensity `level` at `t_us`: y = u = ref = level, no ramp.
void reset_pixel(PixelState& s, double t_us, float level, float tau_us);

/// Changes the input at s.t_us (advance first): from the current u it ramps linearly to `level`
/// over `rise_us` (<= 0: a step), then stays. `tau_us` is the photoreceptor time constant from now.
void set_pixel_input(PixelState& s, float level, double rise_us, float tau_us);

/// Photoreceptor output at `t_us` (>= s.t_us) under the current input, without changing s.
double pixel_output_at(const PixelState& s, double t_us);

/// Input at `t_us` (>= s.t_us) under the current ramp.
double pixel_input_at(const PixelState& s, double t_us);

/// One threshold crossing found by next_pixel_event().
struct PixelCrossing {
  double t_us = 0.0;
  bool on = false;
  bool found = false;
};

namespace detail {
PixelCrossing next_event_ramp(const PixelState& s, const PixelThresholds& c, double t_from,
                              double t_end_us);
void move_ramp(PixelState& s, double t_us);
}  // namespace detail

/// The next event of `s` at a time in [max(s.t_us, last + refractory), t_end_us), without
/// changing s; `found` false if there is none before t_end_us.
inline PixelCrossing next_pixel_event(const PixelState& s, const PixelThresholds& c,
                                      double refractory_us, double t_end_us) {
  const double t_from = std::max(s.t_us, s.last_event_us + refractory_us);
  if (t_from >= t_end_us) return {};
  if (s.slope_per_us != 0.0f && s.ramp_end_us > s.t_us) {
    return detail::next_event_ramp(s, c, t_from, t_end_us);
  }
  // Constant input (the common case): y relaxes monotonically towards u, so at most one
  // threshold can be reached, at t = t_from + tau ln((y - u) / (level - u)).
  const float up = s.ref + c.on, down = s.ref - c.off;
  const float u = s.u;
  float y = s.y;
  if (y < up && y > down && u < up && u > down) return {};  // stays inside the band
  if (s.tau_us <= 0.0f) {
    y = u;
  } else if (t_from > s.t_us) {
    y = u + (y - u) * std::exp(static_cast<float>(-(t_from - s.t_us) / s.tau_us));
  }
  if (y >= up) return {t_from, true, true};
  if (y <= down) return {t_from, false, true};
  if (s.tau_us <= 0.0f) return {};
  if (u > up) {
    const double t = t_from + s.tau_us * std::log((y - u) / (up - u));
    return t < t_end_us ? PixelCrossing{t, true, true} : PixelCrossing{};
  }
  if (u < down) {
    const double t = t_from + s.tau_us * std::log((y - u) / (down - u));
    return t < t_end_us ? PixelCrossing{t, false, true} : PixelCrossing{};
  }
  return {};
}

/// Moves the state to `t_us` (>= s.t_us) with no event in between (the caller has checked).
inline void move_pixel_to(PixelState& s, double t_us) {
  if (t_us <= s.t_us) return;
  if (s.slope_per_us != 0.0f && s.ramp_end_us > s.t_us) {
    detail::move_ramp(s, t_us);
    return;
  }
  if (s.tau_us > 0.0f && s.y != s.u) {
    s.y = s.u + (s.y - s.u) * std::exp(static_cast<float>(-(t_us - s.t_us) / s.tau_us));
  } else {
    s.y = s.u;
  }
  s.slope_per_us = 0.0f;
  s.t_us = t_us;
}

/// Evolves `s` to `t_end_us` (>= s.t_us), calling emit(t_us, on) for every event with
/// t < t_end_us in time order. The state ends at t_end_us.
template <class Emit>
void advance_pixel(PixelState& s, const PixelThresholds& c, double refractory_us, double t_end_us,
                   Emit&& emit) {
  for (;;) {
    const PixelCrossing e = next_pixel_event(s, c, refractory_us, t_end_us);
    if (!e.found) break;
    move_pixel_to(s, e.t_us);
    s.ref += e.on ? c.on : -c.off;
    s.last_event_us = e.t_us;
    emit(e.t_us, e.on);
  }
  move_pixel_to(s, t_end_us);
}

/// Whether, with the input left as it is, the pixel would still fire at some later time (its
/// input's final level lies beyond a threshold, or a ramp is under way).
bool pixel_pending(const PixelState& s, const PixelThresholds& c);

}  // namespace mmeloc::event_driver::sim
