#include "mmeloc/tracker/types.hpp"

#include <algorithm>

namespace mmeloc::tracker {

double intersection_area(const Box& a, const Box& b) {
  const double ix = std::min(a.x + a.w, b.x + b.w) - std::max(a.x, b.x);
  const double iy = std::min(a.y + a.h, b.y + b.h) - std::max(a.y, b.y);
  return ix > 0.0 && iy > 0.0 ? ix * iy : 0.0;
}

double iou(const Box& a, const Box& b) {
  const double inter = intersection_area(a, b);
  if (inter <= 0.0) return 0.0;
  const double uni = a.area() + b.area() - inter;
  return uni > 0.0 ? inter / uni : 0.0;
}

Box bounding_box(const Box& a, const Box& b) {
  const double x0 = std::min(a.x, b.x), y0 = std::min(a.y, b.y);
  const double x1 = std::max(a.x + a.w, b.x + b.w), y1 = std::max(a.y + a.h, b.y + b.h);
  return {x0, y0, x1 - x0, y1 - y0};
}

std::string_view to_string(TrackState s) {
  switch (s) {
    case TrackState::kTentative:
      return "tentative";
    case TrackState::kConfirmed:
      return "confirmed";
    case TrackState::kCoasting:
      return "coasting";
    case TrackState::kLost:
      return "lost";
  }
  return "?";
}

BoxCoverage box_coverage(const Box& box, int width, int height,
                         const std::optional<Eigen::Vector2d>& expected_px,
                         const Eigen::Vector2d& expected_sd_px) {
  // A box within a pixel of the border holds the border pixels: the drone may go on beyond.
  constexpr double kBorderPx = 1.0;
  BoxCoverage c;
  c.centre_px = box.centre();
  const double lo[2] = {box.x, box.y}, seen[2] = {box.w, box.h};
  const double size[2] = {static_cast<double>(width), static_cast<double>(height)};
  for (int a = 0; a < 2; ++a) {
    const bool at_low = lo[a] <= kBorderPx, at_high = lo[a] + seen[a] >= size[a] - kBorderPx;
    (a == 0 ? c.clipped_x : c.clipped_y) = at_low || at_high;
    double missing = 0.0;
    if (expected_px) {
      missing = std::max(0.0, (*expected_px)[a] - seen[a]);
      if (missing > 0.0 && at_low != at_high) {
        // One border cut the drone: its centre is half its size in from the inner edge.
        const double half = 0.5 * (*expected_px)[a];
        c.centre_px[a] = at_low ? lo[a] + seen[a] - half : lo[a] + half;
        c.extra_var_px2[a] = 0.25 * expected_sd_px[a] * expected_sd_px[a];
        continue;
      }
    } else if (at_low || at_high) {
      missing = seen[a];
    }
    c.extra_var_px2[a] = 0.25 * missing * missing;
  }
  return c;
}

}  // namespace mmeloc::tracker
