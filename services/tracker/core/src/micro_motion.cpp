#include "mmeloc/tracker/micro_motion.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mmeloc::tracker {

MicroMotionHistogram::MicroMotionHistogram(const MicroMotionParams& params, int width, int height)
    : params_(params), width_(width), height_(height) {
  if (params.bin_px <= 0 || width <= 0 || height <= 0) {
    throw std::invalid_argument("MicroMotionHistogram: bin and sensor sizes must be positive");
  }
  cols_ = (width + params.bin_px - 1) / params.bin_px;
  rows_ = (height + params.bin_px - 1) / params.bin_px;
  bin_of_x_.resize(static_cast<std::size_t>(width));
  for (int x = 0; x < width; ++x)
    bin_of_x_[static_cast<std::size_t>(x)] = static_cast<std::uint32_t>(x / params.bin_px);
  bin_of_y_.resize(static_cast<std::size_t>(height));
  for (int y = 0; y < height; ++y) {
    bin_of_y_[static_cast<std::size_t>(y)] =
        static_cast<std::uint32_t>((y / params.bin_px) * cols_);
  }
  counts_.assign(2 * static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rows_), 0);
  bin_col_of_x_.resize(static_cast<std::size_t>(width));
  for (int x = 0; x < width; ++x)
    bin_col_of_x_[static_cast<std::size_t>(x)] = static_cast<std::uint16_t>(x / params.bin_px);
  bin_row_of_y_.resize(static_cast<std::size_t>(height));
  for (int y = 0; y < height; ++y)
    bin_row_of_y_[static_cast<std::size_t>(y)] = static_cast<std::uint16_t>(y / params.bin_px);
}

void MicroMotionHistogram::reset() {
  std::fill(counts_.begin(), counts_.end(), 0u);
  window_.clear();
}

void MicroMotionHistogram::advance(std::int64_t now_us) {
  const std::int64_t oldest_kept = now_us - params_.window_us;
  if (!window_.empty() && now_us - newest_us_ > (std::int64_t{1} << 30)) {
    reset();  // nothing for ~18 min: every event is out, and 32-bit times could wrap
    return;
  }
  while (!window_.empty() && window_.front().at_or_before(oldest_kept)) {
    const WindowEvent& e = window_.front();
    --counts_[2 * (bin_of_x_[e.x] + bin_of_y_[e.y]) + e.p];
    window_.pop_front();
  }
}

bool MicroMotionHistogram::is_propeller(std::uint32_t on_count, std::uint32_t off_count) const {
  const std::uint32_t n = on_count + off_count;
  if (n == 0 || n < static_cast<std::uint32_t>(params_.bin_min_events)) return false;
  const double on_share = static_cast<double>(on_count) / static_cast<double>(n);
  return on_share >= params_.on_fraction_min && on_share <= params_.on_fraction_max;
}

BinRect MicroMotionHistogram::bins_of(const Box& box) const {
  // Pixels inside the box: centres in [x, x + w).
  const int px0 = std::max(0, static_cast<int>(std::ceil(box.x)));
  const int py0 = std::max(0, static_cast<int>(std::ceil(box.y)));
  const int px1 = std::min(width_ - 1, static_cast<int>(std::ceil(box.x + box.w)) - 1);
  const int py1 = std::min(height_ - 1, static_cast<int>(std::ceil(box.y + box.h)) - 1);
  BinRect r;
  if (px1 < px0 || py1 < py0) return r;
  r.bx0 = px0 / params_.bin_px;
  r.by0 = py0 / params_.bin_px;
  r.cols = px1 / params_.bin_px - r.bx0 + 1;
  r.rows = py1 / params_.bin_px - r.by0 + 1;
  return r;
}

MicroMotionResult MicroMotionHistogram::analyse(const Box& box,
                                                std::vector<std::uint8_t>* mask) const {
  MicroMotionResult res;
  res.bins = bins_of(box);
  if (mask != nullptr) {
    mask->assign(static_cast<std::size_t>(res.bins.cols) * static_cast<std::size_t>(res.bins.rows),
                 0);
  }
  for (int r = 0; r < res.bins.rows; ++r) {
    for (int c = 0; c < res.bins.cols; ++c) {
      const int bx = res.bins.bx0 + c, by = res.bins.by0 + r;
      const std::uint32_t n_on = on(bx, by), n_off = off(bx, by);
      const std::uint32_t n = n_on + n_off;
      if (n == 0) continue;
      ++res.occupied_bins;
      res.events += n;
      if (is_propeller(n_on, n_off)) {
        ++res.propeller_bins;
        res.propeller_events += n;
        if (mask != nullptr) {
          (*mask)[static_cast<std::size_t>(r) * static_cast<std::size_t>(res.bins.cols) +
                  static_cast<std::size_t>(c)] = 1;
        }
      }
    }
  }
  if (res.events >= static_cast<std::uint32_t>(std::max(1, params_.min_box_events))) {
    res.score = static_cast<double>(res.propeller_events) / static_cast<double>(res.events);
  }
  return res;
}

}  // namespace mmeloc::tracker
