#include "mmeloc/tracker/landing_selector.hpp"

#include <cmath>

namespace mmeloc::tracker {

LandingSelector::LandingSelector(const LandingParams& params) : params_(params) {}

void LandingSelector::reset() {
  current_.reset();
  challenger_ = 0;
  challenger_slices_ = 0;
}

MotionClass LandingSelector::classify(const LandingCandidate& c) const {
  if (!c.motion_known) return MotionClass::kUnknown;
  if (std::isfinite(c.range_rate_mps) && c.range_rate_mps < -params_.descent_rate_min_mps) {
    return MotionClass::kDescending;
  }
  if (std::isfinite(c.speed_mps) && c.speed_mps > params_.hover_speed_max_mps) {
    return MotionClass::kMoving;
  }
  return MotionClass::kHovering;
}

bool LandingSelector::better(const LandingCandidate& a, const LandingCandidate& b) const {
  const MotionClass ca = classify(a), cb = classify(b);
  if (ca != cb) return ca > cb;
  const auto finite_or = [](double v, double fallback) { return std::isfinite(v) ? v : fallback; };
  if (ca == MotionClass::kDescending) {
    const double ra = finite_or(a.range_rate_mps, 0.0), rb = finite_or(b.range_rate_mps, 0.0);
    if (ra != rb) return ra < rb;
  }
  if (ca == MotionClass::kMoving || ca == MotionClass::kDescending) {
    const double sa = finite_or(a.speed_mps, 0.0), sb = finite_or(b.speed_mps, 0.0);
    if (sa != sb) return sa > sb;
  }
  if (a.off_axis_rad != b.off_axis_rad) return a.off_axis_rad < b.off_axis_rad;
  return a.id < b.id;
}

std::optional<std::uint32_t> LandingSelector::select(std::span<const LandingCandidate> drones) {
  const LandingCandidate* best = nullptr;
  const LandingCandidate* cur = nullptr;
  bool any_unknown = false;
  for (const LandingCandidate& c : drones) {
    if (best == nullptr || better(c, *best)) best = &c;
    if (current_ && c.id == *current_) cur = &c;
    any_unknown = any_unknown || !c.motion_known;
  }
  if (best == nullptr) {
    current_.reset();
    challenger_slices_ = 0;
    return std::nullopt;
  }
  if (cur == nullptr) {
    // No landing drone yet, or it is gone: a single drone is the landing one whatever its motion
    // (it may hover before descending); among several, wait until every motion is known.
    challenger_slices_ = 0;
    if (drones.size() > 1 && any_unknown) {
      current_.reset();
      return std::nullopt;
    }
    current_ = best->id;
    return current_;
  }
  if (best != cur && classify(*best) > classify(*cur)) {
    if (challenger_ == best->id) {
      ++challenger_slices_;
    } else {
      challenger_ = best->id;
      challenger_slices_ = 1;
    }
    if (challenger_slices_ >= params_.switch_slices) {
      current_ = best->id;
      challenger_slices_ = 0;
    }
  } else {
    challenger_slices_ = 0;
  }
  return current_;
}

}  // namespace mmeloc::tracker
