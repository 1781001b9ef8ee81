#pragma once
/// @file
/// The report's plots, drawn with OpenCV (core + imgproc: lines, markers, text) and written as PNG
/// with libpng (the Debian image has OpenCV's imgcodecs module missing, so cv::imwrite is not
/// available). Each plot is a small 3-channel image; PNG keeps line art to tens of kB.

#include <string>
#include <vector>

#include "mmeloc/evaluate/run.hpp"

namespace mmeloc::evaluate {

/// Cumulative distribution of the 3D error, one curve per method of `run`.
void plot_error_cdf(const RunResult& run, const std::string& png_file);

/// `method`'s scored outputs against the ground truth: top view (x-y) and side view (x-z) side by
/// side, in W.
void plot_trajectory(const RunResult& run, const std::string& method, const std::string& png_file);

/// Mean 3D error against the drone's distance from the camera (0.5 m bins), one curve per method,
/// pooled over `runs`.
void plot_error_vs_distance(const std::vector<RunResult>& runs, const std::string& png_file);

/// Mean 3D error against the drone's true speed (0.25 m/s bins), one curve per method, pooled
/// over `runs` (the paper's Fig. 21 groups slow < 0.5, medium < 1, rapid < 1.5 m/s).
void plot_error_vs_speed(const std::vector<RunResult>& runs, const std::string& png_file);

/// Latency distribution (CDF of the per-output latency), one curve per method of `run`.
void plot_latency_cdf(const RunResult& run, const std::string& png_file);

}  // namespace mmeloc::evaluate
