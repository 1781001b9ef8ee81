#include "mmeloc/tracker/structure.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>  // cv::fitEllipseDirect

namespace mmeloc::tracker {

namespace {

double ratio(double a, double b) {
  const double hi = std::max(a, b), lo = std::min(a, b);
  return hi > 0.0 ? lo / hi : 0.0;
}

// P * Dc of the first m ellipses (sorted by events, largest first).
double pairing_and_distance(std::span<const RotorEllipse> e, const Eigen::Vector2d& c,
                            const StructureParams& p) {
  const std::size_t m = e.size();
  if (m < 2) return 0.0;
  double rbar = 0.0;
  for (const auto& q : e) rbar += (q.centre - c).norm();
  rbar /= static_cast<double>(m);
  if (rbar < 1.0) return 0.0;  // [px] every cluster on the centre: no layout to speak of
  double pairing = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    const Eigen::Vector2d mirrored = 2.0 * c - e[i].centre;
    double best = 0.0;
    for (std::size_t j = 0; j < m; ++j) {
      if (j == i) continue;
      const double err = (e[j].centre - mirrored).norm() / (p.mirror_sigma * rbar);
      const double axes = ratio(e[i].major_px, e[j].major_px) * ratio(e[i].minor_px, e[j].minor_px);
      best = std::max(best, std::exp(-err * err) * axes);
    }
    pairing += best;
  }
  pairing /= static_cast<double>(m);
  double var = 0.0;
  for (const auto& q : e) {
    const double d = (q.centre - c).norm() - rbar;
    var += d * d;
  }
  const double cv = std::sqrt(var / static_cast<double>(m)) / rbar;
  const double z = cv / p.radius_sigma;
  return pairing * std::exp(-z * z);
}

}  // namespace

SymmetryScore score_symmetry(std::span<const RotorEllipse> ellipses, const Eigen::Vector2d& centre,
                             const StructureParams& params) {
  std::vector<RotorEllipse> sorted(ellipses.begin(), ellipses.end());
  std::stable_sort(sorted.begin(), sorted.end(), [](const RotorEllipse& a, const RotorEllipse& b) {
    return a.events > b.events;
  });
  SymmetryScore best;
  for (int k : params.rotor_counts) {
    if (k < 2) continue;
    const std::size_t m = std::min(sorted.size(), static_cast<std::size_t>(k));
    const double s = pairing_and_distance(std::span(sorted).first(m), centre, params) *
                     static_cast<double>(m) / static_cast<double>(k);
    if (s > best.score) best = {s, k};
  }
  // Two discs side by side merge into one cluster each side; and where only two rotors are seen
  // (half the drone hidden, the box on the visible half) the pair may come with fragments of a
  // disc split by its quiet hub or by the occluder's edge: the two largest clusters are scored
  // as a pair whatever else was found.
  if (params.accept_merged_pairs && sorted.size() >= 2) {
    const double s = pairing_and_distance(std::span(sorted).first(2), centre, params);
    if (s > best.score) best = {s, 2};
  }
  return best;
}

struct StructureExtractor::Scratch {
  std::vector<std::uint8_t> mask;   // propeller bins of the box
  std::vector<std::int32_t> label;  // cluster per bin (cluster bins and their rim), -1 none
  std::vector<std::uint32_t> stack;
  struct Cluster {
    int c0, r0, c1, r1;  // bin bounds, inclusive (rim included)
    std::uint32_t bins = 0;
    std::uint32_t events = 0;
    double sum_x = 0.0, sum_y = 0.0;  // [px x events] event-weighted bin centres
  };
  std::vector<Cluster> clusters;
  std::vector<RotorEllipse> projected;  // centres on the uncut axis of a border-cut box
  // One cluster's pixel mask with a one-pixel frame, and the work images of its outline.
  std::vector<std::uint8_t> blob, tmp, comp, outside;
  std::vector<std::uint32_t> candidates;
  std::vector<cv::Point2f> outline;
};

namespace {

// Masks carry a frame of kFrame background pixels: neighbours of any pixel a flood fill visits
// stay inside the array, so the fills need neither bounds checks nor divisions.
constexpr int kFrame = 2;

// 3 x 3 binary closing (dilate then erode, each as a row pass and a column pass) of a w x h mask
// whose frame is 0: fills the pinholes of pixels that did not fire in the window. The frame is 0
// again afterwards (its outer ring never dilates, so the inner ring erodes).
void close3x3(std::vector<std::uint8_t>& m, std::vector<std::uint8_t>& tmp, int w, int h) {
  const auto at = [w](int x, int y) { return static_cast<std::size_t>(y * w + x); };
  tmp.assign(m.size(), 0);
  for (int y = 1; y < h - 1; ++y) {
    for (int x = 1; x < w - 1; ++x) tmp[at(x, y)] = m[at(x - 1, y)] | m[at(x, y)] | m[at(x + 1, y)];
  }
  for (int y = 1; y < h - 1; ++y) {
    for (int x = 1; x < w - 1; ++x)
      m[at(x, y)] = tmp[at(x, y - 1)] | tmp[at(x, y)] | tmp[at(x, y + 1)];
  }
  for (int y = 1; y < h - 1; ++y) {
    for (int x = 1; x < w - 1; ++x) tmp[at(x, y)] = m[at(x - 1, y)] & m[at(x, y)] & m[at(x + 1, y)];
  }
  for (int y = 1; y < h - 1; ++y) {
    for (int x = 1; x < w - 1; ++x)
      m[at(x, y)] = tmp[at(x, y - 1)] & tmp[at(x, y)] & tmp[at(x, y + 1)];
  }
  for (int x = 0; x < w; ++x) m[at(x, 1)] = m[at(x, h - 2)] = 0;
  for (int y = 0; y < h; ++y) m[at(1, y)] = m[at(w - 2, y)] = 0;
}

}  // namespace

StructureExtractor::StructureExtractor(const StructureParams& params)
    : params_(params), scratch_(std::make_unique<Scratch>()) {}
StructureExtractor::~StructureExtractor() = default;
StructureExtractor::StructureExtractor(StructureExtractor&&) noexcept = default;
StructureExtractor& StructureExtractor::operator=(StructureExtractor&&) noexcept = default;

StructureResult StructureExtractor::extract(const Box& box, const MicroMotionHistogram& hist,
                                            const SaeFilter& sae, std::int64_t now_us) {
  Scratch& s = *scratch_;
  StructureResult out;
  out.micro_motion = hist.analyse(box, &s.mask);
  const BinRect br = out.micro_motion.bins;
  if (out.micro_motion.propeller_bins == 0 || br.cols <= 0 || br.rows <= 0) return out;
  const auto n_bins = static_cast<std::size_t>(br.cols) * static_cast<std::size_t>(br.rows);
  const auto at = [&br](int c, int r) {
    return static_cast<std::size_t>(r) * static_cast<std::size_t>(br.cols) +
           static_cast<std::size_t>(c);
  };

  // 8-connected clusters of propeller bins.
  s.label.assign(n_bins, -1);
  s.clusters.clear();
  for (int r = 0; r < br.rows; ++r) {
    for (int c = 0; c < br.cols; ++c) {
      if (!s.mask[at(c, r)] || s.label[at(c, r)] >= 0) continue;
      const auto id = static_cast<std::int32_t>(s.clusters.size());
      Scratch::Cluster cl{c, r, c, r};
      s.label[at(c, r)] = id;
      s.stack.assign(1, static_cast<std::uint32_t>(at(c, r)));
      while (!s.stack.empty()) {
        const std::uint32_t b = s.stack.back();
        s.stack.pop_back();
        const int bc = static_cast<int>(b) % br.cols, brow = static_cast<int>(b) / br.cols;
        ++cl.bins;
        const std::uint32_t n_bin =
            hist.on(br.bx0 + bc, br.by0 + brow) + hist.off(br.bx0 + bc, br.by0 + brow);
        cl.events += n_bin;
        cl.sum_x += n_bin * ((br.bx0 + bc + 0.5) * hist.bin_px());
        cl.sum_y += n_bin * ((br.by0 + brow + 0.5) * hist.bin_px());
        cl.c0 = std::min(cl.c0, bc);
        cl.c1 = std::max(cl.c1, bc);
        cl.r0 = std::min(cl.r0, brow);
        cl.r1 = std::max(cl.r1, brow);
        for (int dr = -1; dr <= 1; ++dr) {
          for (int dc = -1; dc <= 1; ++dc) {
            const int nc = bc + dc, nr = brow + dr;
            if (nc < 0 || nr < 0 || nc >= br.cols || nr >= br.rows) continue;
            if (!s.mask[at(nc, nr)] || s.label[at(nc, nr)] >= 0) continue;
            s.label[at(nc, nr)] = id;
            s.stack.push_back(static_cast<std::uint32_t>(at(nc, nr)));
          }
        }
      }
      s.clusters.push_back(cl);
    }
  }

  // The rim: a disc's edge bins are only partly covered, so they miss the count threshold while
  // still being balanced. Non-propeller bins next to a cluster with balanced polarity join it, so
  // that the fitted ellipse reaches the disc's edge instead of stopping up to a bin inside it.
  for (std::size_t id = 0; id < s.clusters.size(); ++id) {
    Scratch::Cluster& cl = s.clusters[id];
    if (cl.bins < static_cast<std::uint32_t>(params_.min_cluster_bins)) continue;
    const int c0 = std::max(0, cl.c0 - 1), c1 = std::min(br.cols - 1, cl.c1 + 1);
    const int r0 = std::max(0, cl.r0 - 1), r1 = std::min(br.rows - 1, cl.r1 + 1);
    for (int r = r0; r <= r1; ++r) {
      for (int c = c0; c <= c1; ++c) {
        if (s.label[at(c, r)] >= 0) continue;
        bool touches = false;
        for (int dr = -1; dr <= 1 && !touches; ++dr) {
          for (int dc = -1; dc <= 1 && !touches; ++dc) {
            const int nc = c + dc, nr = r + dr;
            if (nc < 0 || nr < 0 || nc >= br.cols || nr >= br.rows) continue;
            touches = s.mask[at(nc, nr)] && s.label[at(nc, nr)] == static_cast<std::int32_t>(id);
          }
        }
        if (!touches) continue;
        const std::uint32_t n_on = hist.on(br.bx0 + c, br.by0 + r);
        const std::uint32_t n = n_on + hist.off(br.bx0 + c, br.by0 + r);
        if (n == 0) continue;
        const double on_share = static_cast<double>(n_on) / static_cast<double>(n);
        if (on_share < hist.params().on_fraction_min || on_share > hist.params().on_fraction_max) {
          continue;
        }
        s.label[at(c, r)] = static_cast<std::int32_t>(id);
      }
    }
    cl.c0 = c0;
    cl.c1 = c1;
    cl.r0 = r0;
    cl.r1 = r1;
  }

  const int bin = hist.bin_px();
  const int ox = br.bx0 * bin, oy = br.by0 * bin;
  const std::int64_t since_us = now_us - hist.params().window_us;
  const int width = sae.width(), height = sae.height();

  for (std::size_t id = 0; id < s.clusters.size(); ++id) {
    const Scratch::Cluster& cl = s.clusters[id];
    if (cl.bins < static_cast<std::uint32_t>(params_.min_cluster_bins)) continue;
    // The cluster's active pixels, in a mask with a background frame.
    const int x0 = cl.c0 * bin, y0 = cl.r0 * bin;  // ROI origin, relative to (ox, oy)
    const int w = (cl.c1 - cl.c0 + 1) * bin + 2 * kFrame,
              h = (cl.r1 - cl.r0 + 1) * bin + 2 * kFrame;
    const auto n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
    const auto idx = [w](int x, int y) {
      return static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
             static_cast<std::size_t>(x);
    };
    s.blob.assign(n, 0);
    for (int r = cl.r0; r <= cl.r1; ++r) {
      for (int c = cl.c0; c <= cl.c1; ++c) {
        if (s.label[at(c, r)] != static_cast<std::int32_t>(id)) continue;
        const int bx = (c - cl.c0) * bin + kFrame, by = (r - cl.r0) * bin + kFrame;
        for (int y = by; y < by + bin; ++y) {
          const int py = oy + y0 + y - kFrame;
          if (py >= height) break;
          for (int x = bx; x < bx + bin; ++x) {
            const int px = ox + x0 + x - kFrame;
            if (px >= width) break;
            s.blob[idx(x, y)] = sae.edge_since(px, py, since_us) ? 1 : 0;
          }
        }
      }
    }
    close3x3(s.blob, s.tmp, w, h);
    // Outside = background seen from the frame along a row or a column. Holes (a rotor's quiet
    // hub) are never seen, so their rims are no outline; a concave waist (two merged discs) is
    // partly hidden, which only drops some of its outline points.
    s.outside.assign(n, 1);
    for (int y = kFrame; y < h - kFrame; ++y) {
      int first = -1, last = -1;
      for (int x = kFrame; x < w - kFrame; ++x) {
        if (s.blob[idx(x, y)]) {
          if (first < 0) first = x;
          last = x;
        }
      }
      for (int x = first; first >= 0 && x <= last; ++x) s.outside[idx(x, y)] = 0;
    }
    for (int x = kFrame; x < w - kFrame; ++x) {
      int first = -1, last = -1;
      for (int y = kFrame; y < h - kFrame; ++y) {
        if (s.blob[idx(x, y)]) {
          if (first < 0) first = y;
          last = y;
        }
      }
      for (int y = kFrame; y < h - kFrame; ++y) {
        if (first < 0 || y < first || y > last) s.outside[idx(x, y)] = 1;
      }
    }
    // Outline candidates: blob pixels with a 4-neighbour outside (the pixels cv::findContours
    // would trace on the outer border).
    s.stack.clear();
    s.comp.assign(n, 0);
    for (int y = kFrame; y < h - kFrame; ++y) {
      for (int x = kFrame; x < w - kFrame; ++x) {
        const std::size_t i = idx(x, y);
        if (!s.blob[i]) continue;
        if (s.outside[i - 1] || s.outside[i + 1] || s.outside[i - static_cast<std::size_t>(w)] ||
            s.outside[i + static_cast<std::size_t>(w)]) {
          s.comp[i] = 255;  // candidate, not yet in a chain
          s.stack.push_back(static_cast<std::uint32_t>(i));
        }
      }
    }
    // The longest 8-connected chain of candidates is the cluster's outline; specks in the rim
    // bins form short chains of their own and are dropped.
    const auto sw = static_cast<std::ptrdiff_t>(w);
    const std::ptrdiff_t n8[8] = {-sw - 1, -sw, -sw + 1, -1, 1, sw - 1, sw, sw + 1};
    s.candidates.swap(s.stack);
    std::uint8_t best_chain = 0, next_chain = 1;
    std::size_t best_len = 0;
    for (const std::uint32_t seed : s.candidates) {
      if (s.comp[seed] != 255 || next_chain == 255) continue;
      std::size_t len = 0;
      s.comp[seed] = next_chain;
      s.stack.assign(1, seed);
      while (!s.stack.empty()) {
        const auto q = static_cast<std::ptrdiff_t>(s.stack.back());
        s.stack.pop_back();
        ++len;
        for (const std::ptrdiff_t d : n8) {
          const auto nb = static_cast<std::size_t>(q + d);  // the frame keeps these in range
          if (s.comp[nb] == 255) {
            s.comp[nb] = next_chain;
            s.stack.push_back(static_cast<std::uint32_t>(nb));
          }
        }
      }
      if (len > best_len) {
        best_len = len;
        best_chain = next_chain;
      }
      ++next_chain;
    }
    s.outline.clear();
    for (const std::uint32_t i : s.candidates) {
      if (s.comp[i] != best_chain) continue;
      const int x = static_cast<int>(i % static_cast<std::uint32_t>(w));
      const int y = static_cast<int>(i / static_cast<std::uint32_t>(w));
      s.outline.emplace_back(static_cast<float>(ox + x0 + x - kFrame),
                             static_cast<float>(oy + y0 + y - kFrame));
    }
    if (s.outline.size() < 5) continue;
    // Fitzgibbon's direct least-squares fit, constrained to ellipses: cv::fitEllipse's sibling,
    // ~3x cheaper here (no SVD through LAPACK) and never a hyperbola for a partial outline.
    const cv::RotatedRect rr = cv::fitEllipseDirect(s.outline);
    RotorEllipse e;
    // Outline points are the centres of the blob's boundary pixels, half a pixel inside its edge.
    double a = static_cast<double>(rr.size.width) + 1.0;
    double b = static_cast<double>(rr.size.height) + 1.0;
    double angle = static_cast<double>(rr.angle);
    if (b > a) {
      std::swap(a, b);
      angle += 90.0;
    }
    angle = std::fmod(angle, 180.0);
    if (angle < 0.0) angle += 180.0;
    e.major_px = a;
    e.minor_px = b;
    e.angle_deg = angle;
    e.fit_centre = {static_cast<double>(rr.center.x), static_cast<double>(rr.center.y)};
    // The symmetry test's point is the cluster's centroid, not the fit's centre: for two discs
    // merged side by side the outline's longest chain may trace one disc only (the waist hides
    // part of it), and the fit sits on that disc, while the centroid is the pair's midpoint,
    // which a point-symmetric layout mirrors like a hub.
    e.centre = cl.events > 0 ? Eigen::Vector2d(cl.sum_x / cl.events, cl.sum_y / cl.events)
                             : e.fit_centre;
    e.bins = cl.bins;
    e.events = cl.events;
    if (!(e.minor_px >= params_.min_axis_px) || !std::isfinite(e.major_px)) continue;
    out.ellipses.push_back(e);
  }
  std::stable_sort(
      out.ellipses.begin(), out.ellipses.end(),
      [](const RotorEllipse& x, const RotorEllipse& y) { return x.events > y.events; });
  out.symmetry = score_symmetry(out.ellipses, box.centre(), params_);
  // A box at the image border may hold only the drone's part on one side of it: along that axis
  // the box centre and the cut discs' centroids both shift inwards, so the layout is also tested
  // along the other axis alone (the centres projected onto it), and the better of the two holds.
  // A box that merely touches the border keeps its full test (pairs stacked across the border
  // collapse onto one point in the projection and score nothing there).
  const BoxCoverage border = box_coverage(box, width, height, std::nullopt);
  if (border.clipped_x || border.clipped_y) {
    s.projected.assign(out.ellipses.begin(), out.ellipses.end());
    for (RotorEllipse& e : s.projected) {
      if (border.clipped_x) e.centre.x() = box.cx();
      if (border.clipped_y) e.centre.y() = box.cy();
    }
    const SymmetryScore along = score_symmetry(s.projected, box.centre(), params_);
    if (along.score > out.symmetry.score) out.symmetry = along;
  }
  return out;
}

}  // namespace mmeloc::tracker
