#pragma once
/// @file
/// Similarity-informed event filtering on Surfaces of Active Events (paper §4.1.2).
///
/// One SAE per polarity maps a pixel (x, y) to two timestamps (t_l, t_r):
///  - t_l, the time of the latest event of that polarity at the pixel, updates on every event;
///  - t_r updates only when the previous event at the pixel (of either polarity) lies outside the
///    window T_k or had the other polarity. Events that update t_r are retained.
/// Interpretation: this is a refractory / burst-thinning step. One brightness edge crossing a
/// pixel fires a burst of same-polarity events as the log intensity passes several contrast
/// thresholds; only the first of the burst carries new information (the edge's arrival time),
/// so t_r is the "edge arrival" surface and the repeats are dropped. A polarity change (the edge
/// has gone, e.g. a propeller blade passing) always counts as new.
///
/// Neighbourhood similarity: an event is further retained only if the most recent event among
/// its 8 neighbours - read from both polarities' t_l, i.e. raw activity whatever its polarity,
/// because a moving edge's neighbours may fire either way - is less than T_n old. Isolated
/// sensor noise has no such neighbour. Every event (kept or not) updates the surfaces, so the
/// first event of a genuine edge makes its neighbours pass.
///
/// Memory: flat arrays sized to the sensor (plus a one-pixel border so the neighbourhood needs no
/// bounds checks), times stored as 32-bit microseconds from a base that is moved forward every
/// ~18 minutes. No allocation per event. Each pixel also holds the time of its newest neighbour,
/// written by every event into its 8 neighbours (times never decrease, so a plain store is the
/// maximum): the neighbour test is then one load instead of eight, the filter's bottleneck on
/// noise events whose neighbourhood is not cached.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "mmeloc/tracker/params.hpp"
#include "mmeloc/tracker/types.hpp"

namespace mmeloc::tracker {

class SaeFilter {
 public:
  /// [us] returned by t_l()/t_r() for a pixel that never fired.
  static constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::min();

  SaeFilter(const SaeParams& params, int width, int height);

  /// Filters one event. The caller guarantees 0 <= x < width, 0 <= y < height and times that
  /// never decrease (Cct checks both and counts violations).
  [[gnu::always_inline]] EventFilterResult process(std::int64_t t_us, int x, int y, int p) {
    std::int64_t rel = t_us - base_us_;
    // Unsigned: a time before the base (first event, after reset()) also rebases.
    if (static_cast<std::uint64_t>(rel) >= static_cast<std::uint64_t>(kRebaseAfter)) [[unlikely]] {
      rebase(t_us);
      rel = t_us - base_us_;
    }
    const auto s = static_cast<std::int32_t>(rel);
    Pixel* c =
        &pixels_[static_cast<std::size_t>(y + 1) * stride_ + static_cast<std::size_t>(x) + 1];
    const std::ptrdiff_t st = static_cast<std::ptrdiff_t>(stride_);
    const Pixel here = *c;
    const bool neighbour_recent = static_cast<std::int64_t>(s) - here.neighbour < T_n_us_;
    const bool updates_t_r =
        (here.last & 1) != p || static_cast<std::int64_t>(s) - (here.last >> 1) >= T_k_us_;
    c->last = pack(s, p);
    // Times never decrease, so this event is now the newest neighbour of each of its 8
    // neighbours: plain stores (which do not stall like the loads they replace).
    c[-st - 1].neighbour = s;
    c[-st].neighbour = s;
    c[-st + 1].neighbour = s;
    c[-1].neighbour = s;
    c[1].neighbour = s;
    c[st - 1].neighbour = s;
    c[st].neighbour = s;
    c[st + 1].neighbour = s;
    Surfaces& sf = surfaces_[static_cast<std::size_t>(y) * width_ + static_cast<std::size_t>(x)];
    sf.t_l[p] = s;
    if (!updates_t_r) return EventFilterResult::kBurst;
    sf.t_r[p] = s;
    return neighbour_recent ? EventFilterResult::kKept : EventFilterResult::kNoise;
  }

  /// Hints the cache lines process(.., x, y, ..) will touch. Background-noise events land on
  /// random pixels whose neighbourhood rows are not cached; issuing this a few events ahead
  /// overlaps those misses (callers filtering a batch do so).
  void prefetch(int x, int y) const {
    const Pixel* c =
        &pixels_[static_cast<std::size_t>(y + 1) * stride_ + static_cast<std::size_t>(x) + 1];
    __builtin_prefetch(c - stride_, 1);
    __builtin_prefetch(c, 1);
    __builtin_prefetch(c + stride_, 1);
    __builtin_prefetch(
        &surfaces_[static_cast<std::size_t>(y) * width_ + static_cast<std::size_t>(x)], 1);
  }

  /// True when t_r of either polarity at (x, y) is later than since_us: an edge arrived at the
  /// pixel since then (what the structure extraction rasterises rotor discs from).
  [[nodiscard]] bool edge_since(int x, int y, std::int64_t since_us) const {
    const Surfaces& sf =
        surfaces_[static_cast<std::size_t>(y) * width_ + static_cast<std::size_t>(x)];
    return base_us_ + std::max(sf.t_r[0], sf.t_r[1]) > since_us;
  }

  /// [us] t_l of polarity p's SAE at (x, y), kNever if that pixel never fired with p.
  [[nodiscard]] std::int64_t t_l(int x, int y, int p) const;
  /// [us] t_r of polarity p's SAE at (x, y), kNever if never updated.
  [[nodiscard]] std::int64_t t_r(int x, int y, int p) const;

  /// Forgets every event (after a clock reset).
  void reset();

  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  [[nodiscard]] const SaeParams& params() const { return params_; }

 private:
  // Stored times are s = t_us - base_us_; "never" is kEmpty, far enough in the past that every
  // difference exceeds any T while s itself (and 2 s + 1) still fits 32 bits.
  static constexpr std::int32_t kEmpty = -(1 << 30);
  static constexpr std::int64_t kRebaseAfter = std::int64_t{1} << 30;  // [us] ~17.9 min
  static std::int32_t pack(std::int32_t s, int p) {
    return static_cast<std::int32_t>(static_cast<std::uint32_t>(s) << 1) | p;
  }
  struct Pixel {
    std::int32_t last;       // newest event here, packed (time << 1 | polarity)
    std::int32_t neighbour;  // time of the newest event among the 8 neighbours
  };
  struct Surfaces {
    std::int32_t t_l[2];
    std::int32_t t_r[2];
  };
  void rebase(std::int64_t t_us);

  SaeParams params_;
  int width_;
  int height_;
  std::size_t stride_;
  std::int64_t T_k_us_;
  std::int64_t T_n_us_;
  std::int64_t base_us_ = 0;
  bool based_ = false;
  std::vector<Pixel> pixels_;       // padded (width+2) x (height+2)
  std::vector<Surfaces> surfaces_;  // width x height: both SAEs
};

}  // namespace mmeloc::tracker
