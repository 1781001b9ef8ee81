#include "mmeloc/scenario/distractors.hpp"

#include <algorithm>
#include <random>
#include <string>

#include "mmeloc/scenario/attitude.hpp"
#include "mmeloc/scenario/occlusion.hpp"
#include "mmeloc/scenario/random.hpp"

namespace mmeloc::scenario {

std::string_view to_string(DistractorKind kind) {
  switch (kind) {
    case DistractorKind::kTennisBall:
      return "tennis_ball";
    case DistractorKind::kFootball:
      return "football";
    case DistractorKind::kBird:
      return "bird";
    case DistractorKind::kBlinkingLight:
      return "blinking_light";
    case DistractorKind::kShadow:
      return "shadow";
    case DistractorKind::kDrone:
      return "drone";
  }
  return "?";
}

std::string_view to_string(OcclusionSide side) {
  switch (side) {
    case OcclusionSide::kPlusX:
      return "+x";
    case OcclusionSide::kMinusX:
      return "-x";
    case OcclusionSide::kPlusY:
      return "+y";
    case OcclusionSide::kMinusY:
      return "-y";
  }
  return "?";
}

Eigen::Vector3d direction_W(OcclusionSide side) {
  switch (side) {
    case OcclusionSide::kPlusX:
      return Eigen::Vector3d::UnitX();
    case OcclusionSide::kMinusX:
      return -Eigen::Vector3d::UnitX();
    case OcclusionSide::kPlusY:
      return Eigen::Vector3d::UnitY();
    case OcclusionSide::kMinusY:
      return -Eigen::Vector3d::UnitY();
  }
  return Eigen::Vector3d::UnitX();
}

// From p(T) = p0 + v0 T + g T^2 / 2 = p1.
Eigen::Vector3d ballistic_launch_velocity(const Eigen::Vector3d& from_W,
                                          const Eigen::Vector3d& to_W, double flight_time_s) {
  const double T = flight_time_s;
  return (to_W - from_W - 0.5 * gravity_W() * T * T) / T;
}

std::vector<BallThrow> draw_ball_throws(const BallSourceConfig& source, int source_index,
                                        std::uint64_t seed) {
  std::mt19937_64 rng = make_rng(seed, "balls." + std::to_string(source_index));
  std::vector<double> launches = source.launch_times_s;
  if (launches.empty() && source.rate_hz > 0.0) {
    // Poisson process: exponential gaps of mean 1 / rate.
    std::exponential_distribution<double> gap(source.rate_hz);
    for (double t = source.first_launch_s + gap(rng);
         t <= source.last_launch_s && static_cast<int>(launches.size()) < kMaxThrowsPerSource;
         t += gap(rng)) {
      launches.push_back(t);
    }
  }
  std::sort(launches.begin(), launches.end());
  if (static_cast<int>(launches.size()) > kMaxThrowsPerSource) launches.resize(kMaxThrowsPerSource);

  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<BallThrow> throws;
  for (std::size_t k = 0; k < launches.size(); ++k) {
    // Seven draws per throw, always, so spreads of zero keep the stream aligned.
    Eigen::Vector3d jitter_from, jitter_to;
    for (int i = 0; i < 3; ++i) jitter_from[i] = unit(rng);
    for (int i = 0; i < 3; ++i) jitter_to[i] = unit(rng);
    const double jitter_t = unit(rng);
    BallThrow b;
    b.id = distractor_id(source_index, static_cast<int>(k));
    b.source_index = source_index;
    b.throw_index = static_cast<int>(k);
    b.kind = source.kind;
    b.launch_time_s = launches[k];
    b.flight_time_s = std::max(0.1, source.flight_time_s + source.flight_time_spread_s * jitter_t);
    b.p0_W = source.from_m + source.position_spread_m * jitter_from;
    const Eigen::Vector3d to = source.to_m + source.position_spread_m * jitter_to;
    b.v0_W = ballistic_launch_velocity(b.p0_W, to, b.flight_time_s);
    throws.push_back(b);
  }
  return throws;
}

}  // namespace mmeloc::scenario
