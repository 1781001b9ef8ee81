#pragma once
// Scenario time: double seconds from the scenario start in the maths, integer nanoseconds on the
// wire. Conversions round to the nearest nanosecond.

#include <cmath>
#include <cstdint>

namespace mmeloc::scenario {

inline constexpr std::int64_t kNanosecondsPerSecond = 1'000'000'000;

/// [ns] -> [s] from the scenario start.
inline constexpr double to_seconds(std::int64_t t_ns) {
  return static_cast<double>(t_ns) / static_cast<double>(kNanosecondsPerSecond);
}

/// [s] -> [ns], rounded to the nearest nanosecond.
inline std::int64_t to_nanoseconds(double t_s) {
  return std::llround(t_s * static_cast<double>(kNanosecondsPerSecond));
}

}  // namespace mmeloc::scenario
