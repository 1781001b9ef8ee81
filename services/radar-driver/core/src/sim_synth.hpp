#pragma once
// The radar simulator's inner loop (private): sums S complex tones into the four receiver rows of
// one chirp, and the receiver noise.

#include <cstdint>

namespace mmeloc::radar_driver::sim_detail {

/// Receivers per chirp the kernel handles at once (the IWR1843 has four; fewer are padded with
/// zero antenna factors).
inline constexpr int kRowsPerChirp = 4;
/// Lanes of the per-sample recurrence: tone values for samples 8b .. 8b + 7 advance together by
/// the eighth power of the per-sample phasor.
inline constexpr int kLanes = 8;

/// acc[r][8 b + k] += sum_s ant[s][r] lane[s][k] step[s]^b for b < blocks, r < kRowsPerChirp.
///
/// lane[s][k] = A_s exp(j (phi_s + k omega_s)) are a scatterer's first eight samples in this
/// chirp, step[s] = exp(j 8 omega_s), ant[s][r] its antenna factor on receiver row r. S must be
/// even (pad with a zero scatterer). acc rows are `stride` floats apart (stride >= 8 blocks).
/// Planar (real and imaginary arrays) so that the eight lanes are one SIMD register.
void accumulate_chirp(int num_scatterers, int blocks, const float* lane_re, const float* lane_im,
                      const float* step_re, const float* step_im, const float* ant_re,
                      const float* ant_im, float* acc_re, float* acc_im, int stride);

/// Receiver noise: xoshiro256++ (Blackman and Vigna; fast, 256-bit state, seeded through
/// SplitMix64) picking values from a table of 65536 standard-normal quantiles, four per 64-bit
/// draw. The frame needs ~10^5 Gaussian draws; std::normal_distribution would cost more than the
/// synthesis. The distribution is the normal one quantised to 2^16 equiprobable values (tails
/// to +-4.3 sigma); after the chain's FFTs (sums over 4096 samples) nothing of the quantisation
/// is left.
class NoiseRng {
 public:
  explicit NoiseRng(std::uint64_t seed);
  std::uint64_t next();
  /// Fills `out` with `n` independent standard-normal values.
  void gaussians(float* out, int n);

 private:
  std::uint64_t s_[4];
};

}  // namespace mmeloc::radar_driver::sim_detail
