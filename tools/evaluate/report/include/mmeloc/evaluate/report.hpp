#pragma once
/// @file
/// docs/results.md from a suite of in-process runs: tables in the layout of the paper's Figs.
/// 13-28 (numbered in the order of the paper's captions, Fig. 12 being the experimental setup)
/// with the paper's own figures beside ours, a table of every scenario and method, the issue's
/// goals checked, and the plots.

#include <string>
#include <vector>

#include "mmeloc/evaluate/run.hpp"

namespace mmeloc::evaluate {

struct ReportSettings {
  std::string command;              ///< the command line that produced the runs
  double seconds = 0.0;             ///< [s] span per scenario
  double start_s = 0.0;             ///< [s]
  double in_view_margin_px = -1.0;  ///< [px] RunOptions::in_view_margin_px of the suite
  std::int64_t seed = -1;           ///< -1: the configurations' seeds
  std::string date_utc;             ///< when it ran
  std::string load_average;         ///< 1 / 5 / 15 min load averages at the end, if known
  /// Plot files, relative to the markdown's folder, with a caption each.
  std::vector<std::pair<std::string, std::string>> plots;
};

/// The whole markdown document.
std::string results_markdown(const std::vector<RunResult>& runs, const ReportSettings& settings);

}  // namespace mmeloc::evaluate
