#pragma once
/// @file
/// The landing drone among several (paper's discussion, "multi-drone discrimination"): a pad lets
/// one drone land at a time while others hover nearby awaiting clearance. Each drone keeps its own
/// track (its box position and size in the image, its radar range); the landing one is told from
/// the hovering ones by its motion:
///   descending  range decreasing faster than descent_rate_min (dD/dt from the radar, or from the
///               box growing: D'/D = -w'/w), by more than twice the rate's standard error,
///   moving      3D speed (range rate and image speed scaled by the range) above hover_speed_max,
///               by more than twice its standard error,
///   hovering    otherwise.
/// The margins make a class a measured fact, not a noise excursion: a hovering drone with a few
/// radar points has a range-rate error of ~0.1 m/s over a 0.3 s fit, as large as the thresholds.
/// The candidate of the highest class wins (ties: faster descent, then faster motion, then
/// nearer the optical axis, which points up from the pad). A chosen drone is kept until another
/// of a strictly higher class has won for switch_slices consecutive slices, so the landing id is
/// stable. When its track ends (the drone clipped by the image border, occluded), a track born
/// since then takes over at once (the same drone found again), while a drone that was already
/// tracked beside it, known not to be the landing one, must first win switch_slices in a row.
/// While several drones are present and some motion is still unknown, no drone is chosen.

#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "mmeloc/tracker/params.hpp"

namespace mmeloc::tracker {

/// A drone track as the selector sees it.
struct LandingCandidate {
  std::uint32_t id = 0;
  bool motion_known = false;  ///< enough history for the rates below
  double range_rate_mps = std::numeric_limits<double>::quiet_NaN();  ///< [m/s] dD/dt
  double range_rate_se_mps = 0.0;  ///< [m/s] its standard error
  double speed_mps = std::numeric_limits<double>::quiet_NaN();       ///< [m/s] 3D speed
  double speed_se_mps = 0.0;       ///< [m/s] its standard error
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
  /// Counts `id` winning one more slice; true once it has won switch_slices in a row.
  bool challenge(std::uint32_t id);
  /// The drones beside the current landing one, remembered for when its track ends.
  void remember_others(std::span<const LandingCandidate> drones);
  LandingParams params_;
  std::optional<std::uint32_t> current_;
  std::uint32_t challenger_ = 0;
  int challenger_slices_ = 0;
  std::vector<std::uint32_t> others_;  // drones tracked beside the landing one when last seen
};

}  // namespace mmeloc::tracker
