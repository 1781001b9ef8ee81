#pragma once
/// @file
/// Periodic micro-motion extraction (paper §4.1.3 (i)). The kept events of the window
/// [t - delta_i, t] are binned into a 2D histogram of bin_px x bin_px pixels (the paper's 5 x 5),
/// one count per polarity. A spinning propeller's blades pass each pixel of its disc hundreds of
/// times a second, each pass an OFF edge and an ON edge, so its bins hold many events of balanced
/// polarity; a thrown ball, a bird or a shadow sweeps a bin once with one polarity per edge.
/// Propeller bins: count >= bin_min_events AND ON share in [on_fraction_min, on_fraction_max].
/// A box's micro-motion score is the share of its events that fall in propeller bins.
///
/// Like the grid counts, the bins are exact sliding-window counts (events queued and expired).

#include <cstdint>
#include <vector>

#include "mmeloc/tracker/event_ring.hpp"
#include "mmeloc/tracker/params.hpp"
#include "mmeloc/tracker/types.hpp"

namespace mmeloc::tracker {

/// The bins a box covers: [bx0, bx0 + cols) x [by0, by0 + rows), bin indices.
struct BinRect {
  int bx0 = 0;
  int by0 = 0;
  int cols = 0;
  int rows = 0;
};

struct MicroMotionResult {
  BinRect bins;                        ///< the box's bins
  std::uint32_t events = 0;            ///< window events in those bins
  std::uint32_t propeller_events = 0;  ///< of which in propeller bins
  std::uint32_t occupied_bins = 0;     ///< bins with at least one event
  std::uint32_t propeller_bins = 0;
  double score = 0.0;  ///< [0..1] propeller_events / events; 0 below min_box_events
};

class MicroMotionHistogram {
 public:
  MicroMotionHistogram(const MicroMotionParams& params, int width, int height);

  /// Adds one kept event (pixel in range; times non-decreasing).
  void add(std::int64_t t_us, int x, int y, int p) {
    ++counts_[2 * (bin_of_x_[static_cast<std::size_t>(x)] +
                   bin_of_y_[static_cast<std::size_t>(y)]) +
              static_cast<std::size_t>(p)];
    window_.push(WindowEvent::make(t_us, x, y, p));
    newest_us_ = t_us;
  }
  /// Drops the events at or before now_us - delta_i.
  void advance(std::int64_t now_us);

  /// Scores the bins under `box`. With `mask`, it receives one byte per bin of result.bins
  /// (row-major): 1 for a propeller bin, 0 otherwise.
  MicroMotionResult analyse(const Box& box, std::vector<std::uint8_t>* mask = nullptr) const;

  [[nodiscard]] bool is_propeller(std::uint32_t on, std::uint32_t off) const;
  [[nodiscard]] std::uint32_t on(int bx, int by) const { return counts_[2 * index(bx, by) + 1]; }
  [[nodiscard]] std::uint32_t off(int bx, int by) const { return counts_[2 * index(bx, by)]; }
  /// The bins covering the pixels of `box`, clipped to the sensor.
  [[nodiscard]] BinRect bins_of(const Box& box) const;
  [[nodiscard]] int bin_px() const { return params_.bin_px; }
  /// Bin column of pixel column x / bin row of pixel row y (lookup, no division).
  [[nodiscard]] int bin_col(int x) const {
    return static_cast<int>(bin_col_of_x_[static_cast<std::size_t>(x)]);
  }
  [[nodiscard]] int bin_row(int y) const {
    return static_cast<int>(bin_row_of_y_[static_cast<std::size_t>(y)]);
  }
  [[nodiscard]] int cols() const { return cols_; }
  [[nodiscard]] int rows() const { return rows_; }
  /// The window's kept events, oldest first.
  [[nodiscard]] const EventRing& window() const { return window_; }
  [[nodiscard]] const MicroMotionParams& params() const { return params_; }
  void reset();

 private:
  [[nodiscard]] std::size_t index(int bx, int by) const {
    return static_cast<std::size_t>(by) * static_cast<std::size_t>(cols_) +
           static_cast<std::size_t>(bx);
  }
  MicroMotionParams params_;
  int width_;
  int height_;
  int cols_;
  int rows_;
  std::vector<std::uint32_t> bin_of_x_;
  std::vector<std::uint32_t> bin_of_y_;  // row * cols
  std::vector<std::uint16_t> bin_col_of_x_;
  std::vector<std::uint16_t> bin_row_of_y_;
  std::vector<std::uint32_t> counts_;  // [2 * bin + p]
  EventRing window_;
  std::int64_t newest_us_ = 0;  // [us] time of the newest event added
};

}  // namespace mmeloc::tracker
