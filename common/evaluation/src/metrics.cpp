#include "mmeloc/evaluation/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mmeloc::evaluation {

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double rank = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(rank));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (rank - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

ErrorStats error_stats(const std::vector<Eigen::Vector3d>& errors) {
  ErrorStats s;
  s.count = errors.size();
  if (errors.empty()) return s;
  std::vector<double> norms;
  norms.reserve(errors.size());
  double sum_sq = 0.0;
  for (const auto& e : errors) {
    const double n = e.norm();
    norms.push_back(n);
    s.mean += n;
    sum_sq += n * n;
    s.max = std::max(s.max, n);
    s.mean_abs_axis += e.cwiseAbs();
    s.rmse_axis += e.cwiseAbs2();
  }
  const double count = static_cast<double>(errors.size());
  s.mean /= count;
  s.rmse = std::sqrt(sum_sq / count);
  s.mean_abs_axis /= count;
  s.rmse_axis = (s.rmse_axis / count).cwiseSqrt();
  s.median = percentile(norms, 0.5);
  s.p90 = percentile(std::move(norms), 0.9);
  return s;
}

Alignment align(const Trajectory& estimate, const Trajectory& truth,
                const AlignmentParams& params) {
  for (std::size_t k = 1; k < truth.size(); ++k) {
    if (truth[k].stamp_ns <= truth[k - 1].stamp_ns) {
      throw std::invalid_argument("ground truth stamps not increasing at sample " +
                                  std::to_string(k));
    }
  }
  const auto max_gap_ns = static_cast<std::int64_t>(std::llround(params.max_gap_s * 1e9));
  Alignment a;
  a.pairs.reserve(estimate.size());
  for (const auto& e : estimate) {
    // First truth sample at or after the estimate.
    const auto it = std::lower_bound(
        truth.begin(), truth.end(), e.stamp_ns,
        [](const TimedPosition& s, std::int64_t t) { return s.stamp_ns < t; });
    if (it == truth.end()) {
      ++a.unaligned;
      continue;
    }
    if (it->stamp_ns == e.stamp_ns) {
      a.pairs.push_back({e.stamp_ns, e.p, it->p});
      continue;
    }
    if (it == truth.begin() || it->stamp_ns - std::prev(it)->stamp_ns > max_gap_ns) {
      ++a.unaligned;
      continue;
    }
    const auto& s0 = *std::prev(it);
    const double w = static_cast<double>(e.stamp_ns - s0.stamp_ns) /
                     static_cast<double>(it->stamp_ns - s0.stamp_ns);
    a.pairs.push_back({e.stamp_ns, e.p, (1.0 - w) * s0.p + w * it->p});
  }
  return a;
}

ErrorStats trajectory_error(const Alignment& alignment) {
  std::vector<Eigen::Vector3d> errors;
  errors.reserve(alignment.pairs.size());
  for (const auto& p : alignment.pairs) errors.push_back(p.estimate - p.truth);
  return error_stats(errors);
}

}  // namespace mmeloc::evaluation
