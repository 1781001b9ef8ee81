#include "mmeloc/tracker/sae_filter.hpp"

#include <stdexcept>

namespace mmeloc::tracker {

SaeFilter::SaeFilter(const SaeParams& params, int width, int height)
    : params_(params),
      width_(width),
      height_(height),
      stride_(static_cast<std::size_t>(width) + 2),
      T_k_us_(params.T_k_us),
      T_n_us_(params.T_n_us) {
  if (width <= 0 || height <= 0 || width > 4096 || height > 4096) {
    throw std::invalid_argument("SaeFilter: sensor size out of range");
  }
  pixels_.assign(stride_ * (static_cast<std::size_t>(height) + 2), Pixel{pack(kEmpty, 0), kEmpty});
  surfaces_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height),
                   Surfaces{{kEmpty, kEmpty}, {kEmpty, kEmpty}});
}

void SaeFilter::reset() {
  std::fill(pixels_.begin(), pixels_.end(), Pixel{pack(kEmpty, 0), kEmpty});
  std::fill(surfaces_.begin(), surfaces_.end(), Surfaces{{kEmpty, kEmpty}, {kEmpty, kEmpty}});
  based_ = false;
}

void SaeFilter::rebase(std::int64_t t_us) {
  if (!based_) {
    base_us_ = t_us;
    based_ = true;
    return;
  }
  // Move the base to t_us; stored times move back by the same amount, and those that fall past
  // kEmpty become "never" (they are older than any window by then).
  const std::int64_t delta = t_us - base_us_;
  const auto shift = [delta](std::int32_t s) -> std::int32_t {
    if (s == kEmpty) return kEmpty;
    const std::int64_t moved = static_cast<std::int64_t>(s) - delta;
    return moved <= kEmpty ? kEmpty : static_cast<std::int32_t>(moved);
  };
  for (auto& px : pixels_) {
    px.last = pack(shift(px.last >> 1), px.last & 1);
    px.neighbour = shift(px.neighbour);
  }
  for (auto& sf : surfaces_) {
    for (int p = 0; p < 2; ++p) {
      sf.t_l[p] = shift(sf.t_l[p]);
      sf.t_r[p] = shift(sf.t_r[p]);
    }
  }
  base_us_ = t_us;
}

std::int64_t SaeFilter::t_l(int x, int y, int p) const {
  const std::int32_t s =
      surfaces_[static_cast<std::size_t>(y) * width_ + static_cast<std::size_t>(x)].t_l[p & 1];
  return s == kEmpty ? kNever : base_us_ + s;
}

std::int64_t SaeFilter::t_r(int x, int y, int p) const {
  const std::int32_t s =
      surfaces_[static_cast<std::size_t>(y) * width_ + static_cast<std::size_t>(x)].t_r[p & 1];
  return s == kEmpty ? kNever : base_us_ + s;
}

}  // namespace mmeloc::tracker
