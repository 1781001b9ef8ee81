#include "sim_synth.hpp"

#include <cmath>
#include <cstring>
#include <vector>

namespace mmeloc::radar_driver::sim_detail {

namespace {

// Eight floats as one value: GCC / Clang vector extension, one AVX register (two SSE registers on
// the baseline target).
typedef float Lanes __attribute__((vector_size(kLanes * sizeof(float))));

}  // namespace

// Two scatterers on four rows per pass: eight independent recurrences keep the multipliers busy
// (one recurrence alone is latency-bound) and each accumulator block is loaded and stored once
// per pair. Built for x86-64-v3 / v4 (AVX2 + FMA, AVX-512) besides the baseline, chosen at load
// time, so the default portable build still runs the wide version where the CPU has it.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__ELF__)
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#endif
void accumulate_chirp(int num_scatterers, int blocks, const float* lane_re, const float* lane_im,
                      const float* step_re, const float* step_im, const float* ant_re,
                      const float* ant_im, float* acc_re, float* acc_im, int stride) {
  constexpr int R = kRowsPerChirp;
  for (int s0 = 0; s0 + 1 < num_scatterers; s0 += 2) {
    Lanes xr[2][R], xi[2][R];
    float sr[2], si[2];
    for (int p = 0; p < 2; ++p) {
      const int s = s0 + p;
      Lanes lr, li;  // memcpy, not a helper returning a vector: no ABI dependence on the ISA
      std::memcpy(&lr, lane_re + s * kLanes, sizeof lr);
      std::memcpy(&li, lane_im + s * kLanes, sizeof li);
      for (int r = 0; r < R; ++r) {
        const float a = ant_re[s * R + r], b = ant_im[s * R + r];
        xr[p][r] = lr * a - li * b;
        xi[p][r] = lr * b + li * a;
      }
      sr[p] = step_re[s];
      si[p] = step_im[s];
    }
    for (int blk = 0; blk < blocks; ++blk) {
      for (int r = 0; r < R; ++r) {
        float* pr = acc_re + r * stride + blk * kLanes;
        float* pi = acc_im + r * stride + blk * kLanes;
        Lanes ar, ai;
        std::memcpy(&ar, pr, sizeof ar);
        std::memcpy(&ai, pi, sizeof ai);
        for (int p = 0; p < 2; ++p) {
          ar += xr[p][r];
          ai += xi[p][r];
          const Lanes t = xr[p][r] * sr[p] - xi[p][r] * si[p];
          xi[p][r] = xr[p][r] * si[p] + xi[p][r] * sr[p];
          xr[p][r] = t;
        }
        std::memcpy(pr, &ar, sizeof ar);
        std::memcpy(pi, &ai, sizeof ai);
      }
    }
  }
}

namespace {
std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
inline std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
}  // namespace

NoiseRng::NoiseRng(std::uint64_t seed) {
  for (auto& s : s_) s = splitmix64(seed);
}

std::uint64_t NoiseRng::next() {
  const std::uint64_t result = rotl(s_[0] + s_[3], 23) + s_[0];
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

namespace {

// Phi^-1(p), the standard normal quantile: P. J. Acklam's rational approximation (relative error
// below 1.2e-9, far finer than the float table it fills).
double normal_quantile(double p) {
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  constexpr double kLow = 0.02425;
  if (p < kLow || p > 1.0 - kLow) {
    const double q = std::sqrt(-2.0 * std::log(p < kLow ? p : 1.0 - p));
    const double x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
                     ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
    return p < kLow ? x : -x;
  }
  const double q = p - 0.5, r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
}

// Quantiles Phi^-1((i + 0.5) / 65536) of the standard normal: every entry equally likely.
const std::vector<float>& normal_quantiles() {
  static const std::vector<float> table = [] {
    constexpr int kSize = 1 << 16;
    std::vector<float> t(kSize);
    for (int i = 0; i < kSize; ++i) {
      t[static_cast<std::size_t>(i)] = static_cast<float>(normal_quantile((i + 0.5) / kSize));
    }
    return t;
  }();
  return table;
}

}  // namespace

void NoiseRng::gaussians(float* out, int n) {
  const float* q = normal_quantiles().data();
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    const std::uint64_t u = next();
    out[i] = q[u & 0xFFFF];
    out[i + 1] = q[(u >> 16) & 0xFFFF];
    out[i + 2] = q[(u >> 32) & 0xFFFF];
    out[i + 3] = q[u >> 48];
  }
  for (std::uint64_t u = next(); i < n; ++i, u >>= 16) out[i] = q[u & 0xFFFF];
}

}  // namespace mmeloc::radar_driver::sim_detail
