#pragma once
/// @file
/// The landing drone among several (paper's discussion, "multi-drone discrimination"): a pad lets
/// one drone land at a time while others hover nearby awaiting clearance. Each drone keeps its own
/// track (its box position and size in the image, its radar range); the landing one is told from
/// the hovering ones by its motion:
///   descending  range decreasing faster than descent_rate_min (dD/dt from the radar, or from the
///               box growing: D'/D = -w'/w),
///   moving      3D speed (range rate and image speed scaled by the range) above hover_speed_max,
///   hovering    otherwise.
/// The candidate of the highest class wins (ties: faster descent, then faster motion, then
/// nearer the optical axis, which points up from the pad). A chosen drone is kept until another
/// of a strictly higher class has won for switch_slices consecutive slices, so the landing id is
/// stable; when it is no longer a drone track, the best candidate takes over at once. While
/// several drones are present and some motion is still unknown, no drone is chosen.

#include <cstdint>
#include <limits>
#include <optional>
#include <span>

#include "mmeloc/tracker/params.hpp"

namespace mmeloc::tracker {

/// A drone track as the selector sees it.
struct LandingCandidate {
  std::uint32_t id = 0;
  bool motion_known = false;  ///< enough history for the rates below
  double range_rate_mps = std::numeric_limits<double>::quiet_NaN();  ///< [m/s] dD/dt
  double speed_mps = std::numeric_limits<double>::quiet_NaN();       ///< [m/s] 3D speed
  double off_axis_rad = 0.0;  ///< [rad] angle of the box ray from the optical axis
};

enum class MotionClass : std::uint8_t { kUnknown, kHovering, kMoving, kDescending };

class LandingSelector {
 public:
  explicit LandingSelector(const LandingParams& params);

  [[nodiscard]] MotionClass classify(const LandingCandidate& c) const;
  /// The landing drone's id among this slice's drone tracks, or nullopt.
  std::optional<std::uint32_t> select(std::span<const LandingCandidate> drones);
  [[nodiscard]] std::optional<std::uint32_t> current() const { return current_; }
  void reset();

 private:
  [[nodiscard]] bool better(const LandingCandidate& a, const LandingCandidate& b) const;
  LandingParams params_;
  std::optional<std::uint32_t> current_;
  std::uint32_t challenger_ = 0;
  int challenger_slices_ = 0;
};

}  // namespace mmeloc::tracker
