#pragma once
// Seeded random streams. Every random consumer of the scenario (IMU noise, ball launches, rotor
// phases, and the sensor simulators built on the world model) draws from its own
// std::mt19937_64, seeded from the scenario seed and a per-purpose salt, so adding a consumer, or
// drawing more numbers in one, never changes another consumer's stream.

#include <cstdint>
#include <random>
#include <string_view>

namespace mmeloc::scenario {

/// 64-bit FNV-1a hash of a purpose name ("imu", "balls.3", ...): a stable salt.
constexpr std::uint64_t salt_of(std::string_view purpose) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : purpose) {
    h ^= static_cast<std::uint8_t>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

/// SplitMix64 finaliser: decorrelates nearby seeds before they seed a Mersenne Twister.
constexpr std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t salt) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (salt | 1ULL) + salt;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// The random stream for one purpose of one seeded scenario.
inline std::mt19937_64 make_rng(std::uint64_t seed, std::string_view purpose) {
  return std::mt19937_64(mix_seed(seed, salt_of(purpose)));
}

}  // namespace mmeloc::scenario
