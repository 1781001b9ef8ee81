#pragma once
/// @file
/// Filter-based detection (paper §4.1.2): the field of view is cut into cells of c_w x c_h px; a
/// cell whose count of kept events in the last c_dt exceeds c_thres is active, and connected
/// active cells form clusters, the object proposals.
///
/// The counts are exact sliding-window counts: every kept event increments its cell and is
/// queued; at each slice end the events older than c_dt are popped and decremented. A proposal's
/// box is the tight box of its cells' events (not of the cells), so it does not snap to the grid.
/// For speed the per-cell event extents are kept in kExtentBuckets short time buckets of
/// ceil(c_dt / (kExtentBuckets - 2)) each, so a box may include events up to one bucket older
/// than c_dt (0.84 ms at c_dt = 5 ms); the counts, and so the activity, are exact.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "mmeloc/tracker/event_ring.hpp"
#include "mmeloc/tracker/params.hpp"
#include "mmeloc/tracker/types.hpp"

namespace mmeloc::tracker {

class GridDetector {
 public:
  GridDetector(const GridParams& params, int width, int height);

  static constexpr int kExtentBuckets = 8;

  /// Adds one kept event (pixel in range; times non-decreasing).
  void add(std::int64_t t_us, int x, int y, int p) {
    const std::uint32_t cell =
        cell_of_x_[static_cast<std::size_t>(x)] + cell_of_y_[static_cast<std::size_t>(y)];
    ++counts_[cell];
    on_counts_[cell] += static_cast<std::uint32_t>(p);
    window_.push(WindowEvent::make(t_us, x, y, p));
    newest_us_ = t_us;
    if (t_us >= bucket_end_us_) [[unlikely]] {
      advance_bucket(t_us);
    }
    Extent& e = extents_[bucket_slot_ + cell];
    const auto ux = static_cast<std::uint16_t>(x), uy = static_cast<std::uint16_t>(y);
    e.x0 = std::min(e.x0, ux);
    e.x1 = std::max(e.x1, ux);
    e.y0 = std::min(e.y0, uy);
    e.y1 = std::max(e.y1, uy);
  }

  /// Drops events at or before now_us - c_dt, then clusters the active cells. The returned
  /// proposals (ordered by their first cell in row-major order) stay valid until the next call.
  const std::vector<Proposal>& detect(std::int64_t now_us);

  /// Kept events of cell (col, row) in the current window.
  [[nodiscard]] std::uint32_t cell_count(int col, int row) const {
    return counts_[static_cast<std::size_t>(row) * cols_ + static_cast<std::size_t>(col)];
  }
  [[nodiscard]] int cols() const { return cols_; }
  [[nodiscard]] int rows() const { return rows_; }
  [[nodiscard]] std::size_t window_size() const { return window_.size(); }
  void reset();

 private:
  struct Extent {  // pixel bounds of a cell's events in one bucket; empty when x0 > x1
    std::uint16_t x0 = 0xFFFF, y0 = 0xFFFF, x1 = 0, y1 = 0;
  };
  void expire(std::int64_t now_us);
  void merge_close_proposals();
  void advance_bucket(std::int64_t t_us);

  GridParams params_;
  int cols_;
  int rows_;
  std::vector<std::uint32_t> cell_of_x_;  // column index per x
  std::vector<std::uint32_t> cell_of_y_;  // row index * cols per y
  std::vector<std::uint32_t> counts_;
  std::vector<std::uint32_t> on_counts_;
  EventRing window_;
  std::int64_t newest_us_ = 0;  // [us] time of the newest event added
  std::int64_t bucket_us_ = 1;  // [us] bucket length
  std::int64_t bucket_ = 0;     // index (t / bucket_us_) of the current bucket
  std::int64_t bucket_end_us_ = std::numeric_limits<std::int64_t>::min();  // none yet
  std::size_t bucket_slot_ = 0;  // (bucket_ % kExtentBuckets) * cells
  std::vector<Extent> extents_;  // kExtentBuckets x cells
  // Scratch reused between calls.
  std::vector<std::int32_t> label_;
  std::vector<std::uint32_t> stack_;
  std::vector<Proposal> proposals_;
  struct Cluster {
    int x0, y0, x1, y1;
    std::uint32_t events, on, cells;
  };
  std::vector<Cluster> clusters_;
};

}  // namespace mmeloc::tracker
