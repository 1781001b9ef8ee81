#pragma once
/// @file
/// Accuracy of an estimated trajectory against ground truth, aligned by the estimates' own
/// timestamps (never by order): the ground truth is interpolated linearly at each estimate's stamp
/// between its two neighbouring samples. Estimates outside the ground truth's span, or between two
/// samples further apart than `max_gap_s`, cannot be aligned and are counted, not scored.

#include <cstdint>
#include <vector>

#include "mmeloc/evaluation/trajectory.hpp"

namespace mmeloc::evaluation {

/// Order statistic by linear interpolation between the closest ranks (numpy's default): for
/// sorted x_0..x_{n-1}, q in [0, 1] gives x at fractional rank q (n - 1). `values` need not be
/// sorted. Returns 0 for an empty set.
double percentile(std::vector<double> values, double q);

/// Summary of a set of errors.
struct ErrorStats {
  std::size_t count = 0;
  double mean = 0, median = 0, p90 = 0, max = 0, rmse = 0;  ///< [m] of the 3D error norm
  Eigen::Vector3d mean_abs_axis = Eigen::Vector3d::Zero();  ///< [m] mean |error| per axis
  Eigen::Vector3d rmse_axis = Eigen::Vector3d::Zero();      ///< [m] RMS error per axis
};

/// Statistics of error vectors (estimate - truth).
ErrorStats error_stats(const std::vector<Eigen::Vector3d>& errors);

struct AlignmentParams {
  double max_gap_s = 0.05;  ///< [s] ground-truth samples further apart cannot bracket an estimate
};

/// One estimate with the ground truth at its stamp.
struct AlignedPair {
  std::int64_t stamp_ns = 0;
  Eigen::Vector3d estimate = Eigen::Vector3d::Zero();
  Eigen::Vector3d truth = Eigen::Vector3d::Zero();
};

struct Alignment {
  std::vector<AlignedPair> pairs;
  std::size_t unaligned = 0;  ///< estimates outside the truth's span or in one of its gaps
};

/// Ground truth (increasing stamps; throws std::invalid_argument otherwise) interpolated at every
/// estimate's stamp.
Alignment align(const Trajectory& estimate, const Trajectory& truth,
                const AlignmentParams& params = {});

/// error_stats() of the aligned pairs' errors.
ErrorStats trajectory_error(const Alignment& alignment);

}  // namespace mmeloc::evaluation
