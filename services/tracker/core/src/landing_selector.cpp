#include "mmeloc/tracker/landing_selector.hpp"

#include <algorithm>
#include <cmath>

namespace mmeloc::tracker {

LandingSelector::LandingSelector(const LandingParams& params) : params_(params) {}

namespace {
// One-sided 97.7 % margin: a class needs its rate beyond the threshold by two standard errors.
constexpr double kSignificance = 2.0;
}  // namespace

void LandingSelector::reset() {
  current_.reset();
  challenger_ = 0;
  challenger_slices_ = 0;
  others_.clear();
}

MotionClass LandingSelector::classify(const LandingCandidate& c) const {
  if (!c.motion_known) return MotionClass::kUnknown;
  // A rate with no finite error (a fit through two samples) proves nothing: no class from it.
  if (std::isfinite(c.range_rate_mps) && std::isfinite(c.range_rate_se_mps) &&
      c.range_rate_mps + kSignificance * c.range_rate_se_mps < -params_.descent_rate_min_mps) {
    return MotionClass::kDescending;
  }
  if (std::isfinite(c.speed_mps) && std::isfinite(c.speed_se_mps) &&
      c.speed_mps - kSignificance * c.speed_se_mps > params_.hover_speed_max_mps) {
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

bool LandingSelector::challenge(std::uint32_t id) {
  if (challenger_ == id) {
    ++challenger_slices_;
  } else {
    challenger_ = id;
    challenger_slices_ = 1;
  }
  if (challenger_slices_ < params_.switch_slices) return false;
  challenger_slices_ = 0;
  return true;
}

void LandingSelector::remember_others(std::span<const LandingCandidate> drones) {
  others_.clear();
  for (const LandingCandidate& c : drones) {
    if (c.id != *current_) others_.push_back(c.id);
  }
}

std::optional<std::uint32_t> LandingSelector::select(std::span<const LandingCandidate> drones) {
  const auto known_other = [&](std::uint32_t id) {
    return std::find(others_.begin(), others_.end(), id) != others_.end();
  };
  const LandingCandidate* best = nullptr;      // every drone
  const LandingCandidate* best_new = nullptr;  // drones not tracked beside the lost landing one
  const LandingCandidate* cur = nullptr;
  bool any_unknown = false;
  for (const LandingCandidate& c : drones) {
    if (best == nullptr || better(c, *best)) best = &c;
    if (!known_other(c.id) && (best_new == nullptr || better(c, *best_new))) best_new = &c;
    if (current_ && c.id == *current_) cur = &c;
    any_unknown = any_unknown || !c.motion_known;
  }
  if (best == nullptr) {
    current_.reset();
    challenger_slices_ = 0;
    return std::nullopt;
  }
  if (cur == nullptr) {
    // No landing drone yet, or it is gone. A single drone is the landing one whatever its motion
    // (it may hover before descending); among several, wait until every motion is known.
    current_.reset();
    if (drones.size() > 1 && any_unknown) {
      challenger_slices_ = 0;
      return std::nullopt;
    }
    if (best_new != nullptr) {
      challenger_slices_ = 0;
      current_ = best_new->id;
    } else if (challenge(best->id)) {
      current_ = best->id;  // the known other drone, after winning switch_slices alone
    }
    if (current_) remember_others(drones);
    return current_;
  }
  if (best != cur && classify(*best) > classify(*cur)) {
    if (challenge(best->id)) current_ = best->id;
  } else {
    challenger_slices_ = 0;
  }
  remember_others(drones);  // beside the landing drone as chosen now
  return current_;
}

}  // namespace mmeloc::tracker
