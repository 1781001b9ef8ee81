#include "mmeloc/tracker/grid_detector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace mmeloc::tracker {

GridDetector::GridDetector(const GridParams& params, int width, int height) : params_(params) {
  if (params.c_w_px <= 0 || params.c_h_px <= 0 || width <= 0 || height <= 0) {
    throw std::invalid_argument("GridDetector: cell and sensor sizes must be positive");
  }
  cols_ = (width + params.c_w_px - 1) / params.c_w_px;
  rows_ = (height + params.c_h_px - 1) / params.c_h_px;
  // Lookup tables instead of two divisions per event.
  cell_of_x_.resize(static_cast<std::size_t>(width));
  for (int x = 0; x < width; ++x)
    cell_of_x_[static_cast<std::size_t>(x)] = static_cast<std::uint32_t>(x / params.c_w_px);
  cell_of_y_.resize(static_cast<std::size_t>(height));
  for (int y = 0; y < height; ++y) {
    cell_of_y_[static_cast<std::size_t>(y)] =
        static_cast<std::uint32_t>((y / params.c_h_px) * cols_);
  }
  counts_.assign(static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rows_), 0);
  on_counts_.assign(counts_.size(), 0);
  label_.assign(counts_.size(), -1);
  // Buckets of c_dt / (K - 2): the window (now - c_dt, now] then spans at most K - 1 of them.
  bucket_us_ =
      std::max<std::int64_t>(1, (params.c_dt_us + kExtentBuckets - 3) / (kExtentBuckets - 2));
  extents_.assign(counts_.size() * kExtentBuckets, Extent{});
}

void GridDetector::reset() {
  std::fill(counts_.begin(), counts_.end(), 0u);
  std::fill(on_counts_.begin(), on_counts_.end(), 0u);
  std::fill(extents_.begin(), extents_.end(), Extent{});
  bucket_end_us_ = std::numeric_limits<std::int64_t>::min();
  window_.clear();
  proposals_.clear();
}

void GridDetector::advance_bucket(std::int64_t t_us) {
  const std::int64_t q = t_us / bucket_us_;
  const std::int64_t b = (t_us % bucket_us_ != 0 && t_us < 0) ? q - 1 : q;
  const std::size_t cells = counts_.size();
  const bool first = bucket_end_us_ == std::numeric_limits<std::int64_t>::min();
  // Clear the slots of the buckets now starting (all of them after a long gap).
  const std::int64_t n_new =
      first ? kExtentBuckets : std::min<std::int64_t>(b - bucket_, kExtentBuckets);
  for (std::int64_t k = 0; k < n_new; ++k) {
    const auto slot =
        static_cast<std::size_t>(((b - k) % kExtentBuckets + kExtentBuckets) % kExtentBuckets);
    std::fill_n(extents_.begin() + static_cast<std::ptrdiff_t>(slot * cells), cells, Extent{});
  }
  bucket_ = b;
  bucket_end_us_ = (b + 1) * bucket_us_;
  bucket_slot_ =
      static_cast<std::size_t>((b % kExtentBuckets + kExtentBuckets) % kExtentBuckets) * cells;
}

void GridDetector::expire(std::int64_t now_us) {
  const std::int64_t oldest_kept = now_us - params_.c_dt_us;  // events at or before are out
  if (!window_.empty() && now_us - newest_us_ > (std::int64_t{1} << 30)) {
    reset();  // nothing for ~18 min: every event is out, and 32-bit times could wrap
    return;
  }
  while (!window_.empty() && window_.front().at_or_before(oldest_kept)) {
    const WindowEvent& e = window_.front();
    const std::uint32_t cell = cell_of_x_[e.x] + cell_of_y_[e.y];
    --counts_[cell];
    on_counts_[cell] -= e.p;
    window_.pop_front();
  }
}

const std::vector<Proposal>& GridDetector::detect(std::int64_t now_us) {
  expire(now_us);
  proposals_.clear();
  clusters_.clear();
  std::fill(label_.begin(), label_.end(), -1);

  // The extent buckets that can hold events of the window (now - c_dt, now].
  const std::int64_t oldest = now_us - params_.c_dt_us + 1;
  const std::int64_t b_oldest =
      oldest >= 0 ? oldest / bucket_us_ : -((-oldest + bucket_us_ - 1) / bucket_us_);
  const std::int64_t b_first = std::max(b_oldest, bucket_ - (kExtentBuckets - 1));
  const std::size_t n_cells = counts_.size();

  // Connected components of the active cells (count > c_thres), neighbours within the link
  // radius (1 = the 8-neighbourhood); each cluster's counts and event extents on the way.
  const auto threshold = static_cast<std::uint32_t>(params_.c_thres_events);
  const int r = std::max(1, params_.link_radius_cells);
  for (int row = 0; row < rows_; ++row) {
    for (int col = 0; col < cols_; ++col) {
      const std::size_t start =
          static_cast<std::size_t>(row) * cols_ + static_cast<std::size_t>(col);
      if (label_[start] >= 0 || counts_[start] <= threshold) continue;
      const auto id = static_cast<std::int32_t>(clusters_.size());
      Cluster cl{std::numeric_limits<int>::max(), std::numeric_limits<int>::max(), -1, -1, 0, 0, 0};
      label_[start] = id;
      stack_.clear();
      stack_.push_back(static_cast<std::uint32_t>(start));
      while (!stack_.empty()) {
        const std::uint32_t c = stack_.back();
        stack_.pop_back();
        ++cl.cells;
        cl.events += counts_[c];
        cl.on += on_counts_[c];
        if (bucket_end_us_ != std::numeric_limits<std::int64_t>::min()) {
          for (std::int64_t b = b_first; b <= bucket_; ++b) {
            const auto slot =
                static_cast<std::size_t>((b % kExtentBuckets + kExtentBuckets) % kExtentBuckets);
            const Extent& e = extents_[slot * n_cells + c];
            if (e.x0 > e.x1) continue;
            cl.x0 = std::min(cl.x0, static_cast<int>(e.x0));
            cl.x1 = std::max(cl.x1, static_cast<int>(e.x1));
            cl.y0 = std::min(cl.y0, static_cast<int>(e.y0));
            cl.y1 = std::max(cl.y1, static_cast<int>(e.y1));
          }
        }
        const int cr = static_cast<int>(c) / cols_;
        const int cc = static_cast<int>(c) % cols_;
        for (int dr = -r; dr <= r; ++dr) {
          const int nr = cr + dr;
          if (nr < 0 || nr >= rows_) continue;
          for (int dc = -r; dc <= r; ++dc) {
            const int nc = cc + dc;
            if (nc < 0 || nc >= cols_) continue;
            const std::size_t n =
                static_cast<std::size_t>(nr) * cols_ + static_cast<std::size_t>(nc);
            if (label_[n] >= 0 || counts_[n] <= threshold) continue;
            label_[n] = id;
            stack_.push_back(static_cast<std::uint32_t>(n));
          }
        }
      }
      clusters_.push_back(cl);
    }
  }

  for (const Cluster& x : clusters_) {
    if (x.events == 0 || x.x1 < x.x0) continue;
    Proposal p;
    p.box = {x.x0 - 0.5, x.y0 - 0.5, static_cast<double>(x.x1 - x.x0 + 1),
             static_cast<double>(x.y1 - x.y0 + 1)};
    p.events = x.events;
    p.on_events = x.on;
    p.cells = x.cells;
    proposals_.push_back(p);
  }
  if (params_.merge_gap_ratio > 0.0 || params_.rotor_band_max_spacing > 0.0) {
    merge_close_proposals();
  }
  return proposals_;
}

namespace {

// A multirotor's rotor pairs seen from below: two elongated clusters side by side, parallel (long
// along the same image axis), congruent (the pairs of a symmetric airframe are alike: lengths
// within 1.5x, overlapping along their length by half the shorter) and, across their long axis,
// centres at most max_spacing mean thicknesses apart (a rotor pair is a disc diameter thick, and
// multirotor arms put neighbouring hubs 1-2.5 diameters apart). Two discs side by side are at
// least 1.5x as long as thick even when they overlap by half a radius; a single disc, a ball or
// a whole drone's cluster is not elongated. In units of the bands themselves: any size, any range.
bool rotor_band_pair(const Box& a, const Box& b, double max_spacing) {
  if (max_spacing <= 0.0) return false;
  constexpr double kMinAspect = 1.5;
  constexpr double kMaxLengthRatio = 1.5;
  for (const bool horizontal : {true, false}) {
    const double la = horizontal ? a.w : a.h, ta = horizontal ? a.h : a.w;
    const double lb = horizontal ? b.w : b.h, tb = horizontal ? b.h : b.w;
    if (la < kMinAspect * ta || lb < kMinAspect * tb) continue;
    if (std::max(la, lb) > kMaxLengthRatio * std::min(la, lb)) continue;
    const double a0 = horizontal ? a.x : a.y, b0 = horizontal ? b.x : b.y;
    const double overlap = std::min(a0 + la, b0 + lb) - std::max(a0, b0);
    if (overlap < 0.5 * std::min(la, lb)) continue;
    const double spacing = horizontal ? std::abs(a.cy() - b.cy()) : std::abs(a.cx() - b.cx());
    if (spacing <= max_spacing * 0.5 * (ta + tb)) return true;
  }
  return false;
}

}  // namespace

// One object can fall apart into several clusters (a drone's left and right rotor pairs with its
// quiet body between them). Clusters closer than merge_gap_ratio times the smaller one's larger
// side are joined; the ratio is scale-free, so it holds at every range. Rotor pairs farther apart
// than that (long arms, a large body) are joined by their layout (rotor_band_pair).
void GridDetector::merge_close_proposals() {
  bool merged_any = true;
  while (merged_any && proposals_.size() > 1) {
    merged_any = false;
    for (std::size_t i = 0; i < proposals_.size() && !merged_any; ++i) {
      for (std::size_t j = i + 1; j < proposals_.size() && !merged_any; ++j) {
        const Box& a = proposals_[i].box;
        const Box& b = proposals_[j].box;
        const double gap_x = std::max(0.0, std::max(a.x, b.x) - std::min(a.x + a.w, b.x + b.w));
        const double gap_y = std::max(0.0, std::max(a.y, b.y) - std::min(a.y + a.h, b.y + b.h));
        const double gap = std::max(gap_x, gap_y);
        const double scale = std::min(std::max(a.w, a.h), std::max(b.w, b.h));
        if (gap > params_.merge_gap_ratio * scale &&
            !rotor_band_pair(a, b, params_.rotor_band_max_spacing)) {
          continue;
        }
        Proposal& keep = proposals_[i];
        keep.box = bounding_box(a, b);
        keep.events += proposals_[j].events;
        keep.on_events += proposals_[j].on_events;
        keep.cells += proposals_[j].cells;
        proposals_.erase(proposals_.begin() + static_cast<std::ptrdiff_t>(j));
        merged_any = true;
      }
    }
  }
}

}  // namespace mmeloc::tracker
