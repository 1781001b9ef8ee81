#pragma once
/// @file
/// The stable, documented JSON field names of the evaluation's results (docs/evaluation.md):
/// other tools and CI compare runs by these names, so they change only with a version bump.

#include <nlohmann/json.hpp>

#include "mmeloc/evaluation/metrics.hpp"

namespace mmeloc::evaluation {

inline constexpr int kResultsJsonVersion = 1;

/// {"count", "mean_error_m", "median_error_m", "p90_error_m", "max_error_m", "rmse_m",
///  "mean_abs_error_axis_m": [x, y, z], "rmse_axis_m": [x, y, z]}
nlohmann::json to_json(const ErrorStats& s);

}  // namespace mmeloc::evaluation
