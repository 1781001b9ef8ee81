#pragma once
// Counter-based random numbers for the simulated camera. Every draw is a hash of (seed, purpose,
// indices), so results do not depend on the order pixels are processed in, nor on how the caller
// slices time; and the streams are the same on every platform (no std:: distributions).

#include <cmath>
#include <cstdint>

#include "mmeloc/scenario/random.hpp"

namespace mmeloc::event_driver::sim::detail {

/// SplitMix64 finaliser.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// Hash of a key and up to three counters.
constexpr std::uint64_t hash_key(std::uint64_t key, std::uint64_t a, std::uint64_t b = 0,
                                 std::uint64_t c = 0) {
  std::uint64_t h = mix64(key + 0x9e3779b97f4a7c15ULL * (a + 1));
  h = mix64(h ^ (0xd1b54a32d192ed03ULL * (b + 1)));
  return mix64(h ^ (0xa0761d6478bd642fULL * (c + 1)));
}

/// Key of one purpose of one seed.
constexpr std::uint64_t stream_key(std::uint64_t seed, const char* purpose) {
  return scenario::mix_seed(seed, scenario::salt_of(purpose));
}

/// Uniform in [0, 1) from the top 53 bits.
inline double to_unit(std::uint64_t bits) {
  return static_cast<double>(bits >> 11) * (1.0 / 9007199254740992.0);
}

/// Approximately standard normal from one hash: Irwin-Hall sum of four 16-bit uniforms, scaled
/// to unit variance (tails cut at +-3.46; enough for shot noise and threshold spread).
inline double to_normal4(std::uint64_t bits) {
  const std::uint64_t sum =
      (bits & 0xFFFF) + ((bits >> 16) & 0xFFFF) + ((bits >> 32) & 0xFFFF) + (bits >> 48);
  // Four uniforms (k + 1/2) / 65536: mean 2, variance 1/3.
  return ((static_cast<double>(sum) + 2.0) * (1.0 / 65536.0) - 2.0) * 1.7320508075688772;
}

/// Sequential generator for Poisson processes (exponential gaps).
class Rng {
 public:
  explicit Rng(std::uint64_t key) : state_(key) {}
  std::uint64_t next() {
    state_ += 0x9e3779b97f4a7c15ULL;
    return mix64(state_);
  }
  double uniform() { return to_unit(next()); }
  /// Exponential with mean 1.
  double exponential() { return -std::log1p(-uniform()); }

 private:
  std::uint64_t state_;
};

}  // namespace mmeloc::event_driver::sim::detail
