#include "mmeloc/evaluate/plots.hpp"

#include <fmt/format.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace mmeloc::evaluate {
namespace {

// BGR colours per method, fixed so that every plot uses the same one for a method.
cv::Scalar colour_of(const std::string& method) {
  static const std::map<std::string, cv::Scalar> colours{
      {"mmeloc", {40, 40, 220}},       {"mmeloc-fixed", {30, 140, 255}},
      {"batch-graph", {160, 60, 160}}, {"ekf", {200, 120, 20}},
      {"cct-only", {120, 120, 120}},   {"event-mono", {40, 160, 40}},
      {"gajo-no-cct", {180, 180, 60}}, {"event-stereo", {120, 200, 120}},
      {"radar-only", {20, 20, 20}},    {"truth", {0, 170, 0}}};
  const auto it = colours.find(method);
  return it != colours.end() ? it->second : cv::Scalar(90, 90, 90);
}

// 8-bit RGB PNG, maximum compression (line art on white compresses to a few tens of kB).
void write_png(const cv::Mat& bgr, const std::string& file) {
  FILE* fp = std::fopen(file.c_str(), "wb");
  if (fp == nullptr) throw std::runtime_error("cannot write " + file);
  std::unique_ptr<FILE, int (*)(FILE*)> guard(fp, &std::fclose);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  if (png == nullptr || info == nullptr) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("libpng: cannot create a writer for " + file);
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("libpng: error writing " + file);
  }
  png_init_io(png, fp);
  png_set_compression_level(png, 9);
  png_set_IHDR(png, info, static_cast<png_uint_32>(bgr.cols), static_cast<png_uint_32>(bgr.rows), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  std::vector<unsigned char> row(static_cast<std::size_t>(bgr.cols) * 3);
  for (int y = 0; y < bgr.rows; ++y) {
    const auto* src = bgr.ptr<cv::Vec3b>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      row[3 * static_cast<std::size_t>(x) + 0] = src[x][2];
      row[3 * static_cast<std::size_t>(x) + 1] = src[x][1];
      row[3 * static_cast<std::size_t>(x) + 2] = src[x][0];
    }
    png_write_row(png, row.data());
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
}

struct Series {
  std::string name;
  std::vector<cv::Point2d> points;
  bool markers = false;  // dots instead of a polyline
};

// A tick step of 1, 2 or 5 x 10^k giving about `n` intervals over `span`.
double nice_step(double span, int n) {
  const double raw = span / std::max(n, 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * mag >= raw) return m * mag;
  }
  return 10.0 * mag;
}

struct Range {
  double lo = 0.0, hi = 1.0;
};

Range range_of(const std::vector<Series>& series, bool x, double pad_fraction) {
  double lo = 1e300, hi = -1e300;
  for (const auto& s : series) {
    for (const auto& p : s.points) {
      const double v = x ? p.x : p.y;
      if (!std::isfinite(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (lo > hi) return {0.0, 1.0};
  if (hi - lo < 1e-9) {
    lo -= 0.5;
    hi += 0.5;
  }
  const double pad = (hi - lo) * pad_fraction;
  return {lo - pad, hi + pad};
}

// One chart inside `area` of `img`: frame, ticks with labels, series, legend, title.
void draw_chart(cv::Mat& img, const cv::Rect& area, const std::vector<Series>& series, Range xr,
                Range yr, const std::string& title, const std::string& xlabel,
                const std::string& ylabel, bool equal_aspect, bool legend) {
  const int left = 58, right = 10, top = 26, bottom = 40;
  cv::Rect plot(area.x + left, area.y + top, area.width - left - right, area.height - top - bottom);
  if (equal_aspect) {
    // Same metres per pixel on both axes: widen the shorter range.
    const double sx = (xr.hi - xr.lo) / plot.width, sy = (yr.hi - yr.lo) / plot.height;
    if (sx > sy) {
      const double c = 0.5 * (yr.lo + yr.hi), h = 0.5 * sx * plot.height;
      yr = {c - h, c + h};
    } else {
      const double c = 0.5 * (xr.lo + xr.hi), h = 0.5 * sy * plot.width;
      xr = {c - h, c + h};
    }
  }
  auto to_px = [&](const cv::Point2d& p) {
    return cv::Point(
        static_cast<int>(std::lround(plot.x + (p.x - xr.lo) / (xr.hi - xr.lo) * plot.width)),
        static_cast<int>(
            std::lround(plot.y + plot.height - (p.y - yr.lo) / (yr.hi - yr.lo) * plot.height)));
  };
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  const cv::Scalar black(0, 0, 0), grid(225, 225, 225);
  // Grid and ticks.
  const double xs = nice_step(xr.hi - xr.lo, 6), ys = nice_step(yr.hi - yr.lo, 5);
  for (double v = std::ceil(xr.lo / xs) * xs; v <= xr.hi + 1e-12; v += xs) {
    const int px = to_px({v, yr.lo}).x;
    cv::line(img, {px, plot.y}, {px, plot.y + plot.height}, grid, 1);
    cv::putText(img, fmt::format("{:g}", std::abs(v) < 1e-12 ? 0.0 : v),
                {px - 12, plot.y + plot.height + 15}, font, 0.38, black, 1, cv::LINE_AA);
  }
  for (double v = std::ceil(yr.lo / ys) * ys; v <= yr.hi + 1e-12; v += ys) {
    const int py = to_px({xr.lo, v}).y;
    cv::line(img, {plot.x, py}, {plot.x + plot.width, py}, grid, 1);
    cv::putText(img, fmt::format("{:g}", std::abs(v) < 1e-12 ? 0.0 : v), {area.x + 6, py + 4}, font,
                0.38, black, 1, cv::LINE_AA);
  }
  cv::rectangle(img, plot, black, 1);
  cv::putText(img, title, {area.x + left, area.y + 17}, font, 0.48, black, 1, cv::LINE_AA);
  cv::putText(img, xlabel, {plot.x + plot.width / 2 - 40, area.y + area.height - 8}, font, 0.42,
              black, 1, cv::LINE_AA);
  cv::putText(img, ylabel, {plot.x + 4, plot.y + 13}, font, 0.38, black, 1, cv::LINE_AA);
  // Series, clipped to the plot.
  cv::Mat roi = img(plot);
  for (const auto& s : series) {
    const cv::Scalar c = colour_of(s.name);
    std::vector<cv::Point> px;
    px.reserve(s.points.size());
    for (const auto& p : s.points) {
      if (std::isfinite(p.x) && std::isfinite(p.y)) px.push_back(to_px(p) - plot.tl());
    }
    if (s.markers) {
      for (const auto& q : px) cv::circle(roi, q, 1, c, cv::FILLED, cv::LINE_8);
    } else if (px.size() >= 2) {
      cv::polylines(roi, px, false, c, s.name == "truth" ? 2 : 1, cv::LINE_AA);
    }
  }
  if (legend) {
    int y = plot.y + 14;
    for (const auto& s : series) {
      const cv::Scalar c = colour_of(s.name);
      cv::line(img, {plot.x + plot.width - 120, y - 4}, {plot.x + plot.width - 100, y - 4}, c, 2);
      cv::putText(img, s.name, {plot.x + plot.width - 95, y}, font, 0.38, black, 1, cv::LINE_AA);
      y += 14;
    }
  }
}

// Downsampled to at most `n` points (every k-th), keeping the last.
std::vector<cv::Point2d> thin(const std::vector<cv::Point2d>& p, std::size_t n) {
  if (p.size() <= n) return p;
  std::vector<cv::Point2d> out;
  const std::size_t k = (p.size() + n - 1) / n;
  for (std::size_t i = 0; i < p.size(); i += k) out.push_back(p[i]);
  out.push_back(p.back());
  return out;
}

std::vector<cv::Point2d> cdf_points(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  std::vector<cv::Point2d> pts;
  for (std::size_t i = 0; i < v.size(); ++i) {
    pts.emplace_back(v[i], static_cast<double>(i + 1) / static_cast<double>(v.size()));
  }
  return thin(pts, 400);
}

}  // namespace

void plot_error_cdf(const RunResult& run, const std::string& png_file) {
  constexpr double kCdfMaxErrorM = 1.0;  // [m] wider errors run off the right edge
  std::vector<Series> series;
  double xmax = 0.0;
  for (const auto& m : run.methods) {
    std::vector<double> e;
    for (const auto& o : m.track) e.push_back((o.p_W - o.truth_W).norm());
    if (e.empty()) continue;
    xmax = std::max(xmax, std::min(evaluation::percentile(e, 0.98), kCdfMaxErrorM));
    series.push_back({m.method, cdf_points(std::move(e)), false});
  }
  cv::Mat img(360, 560, CV_8UC3, cv::Scalar(255, 255, 255));
  draw_chart(img, {0, 0, img.cols, img.rows}, series, {0.0, std::max(xmax, 0.05)}, {0.0, 1.0},
             fmt::format("3D error CDF, {} ({:.0f} s, simulator)", run.scenario, run.seconds),
             "3D error [m]", "CDF", false, true);
  write_png(img, png_file);
}

void plot_trajectory(const RunResult& run, const std::string& method, const std::string& png_file) {
  const MethodResult* m = run.find(method);
  if (m == nullptr) throw std::invalid_argument("plot_trajectory: no method " + method);
  Series truth_xy{"truth", {}, false}, truth_xz{"truth", {}, false};
  for (const auto& t : run.truth) {
    truth_xy.points.emplace_back(t.p.x(), t.p.y());
    truth_xz.points.emplace_back(t.p.x(), t.p.z());
  }
  Series est_xy{method, {}, true}, est_xz{method, {}, true};
  for (const auto& o : m->track) {
    est_xy.points.emplace_back(o.p_W.x(), o.p_W.y());
    est_xz.points.emplace_back(o.p_W.x(), o.p_W.z());
  }
  est_xy.points = thin(est_xy.points, 1500);
  est_xz.points = thin(est_xz.points, 1500);
  const std::vector<Series> top{truth_xy, est_xy}, side{truth_xz, est_xz};
  cv::Mat img(380, 900, CV_8UC3, cv::Scalar(255, 255, 255));
  draw_chart(img, {0, 0, 450, 380}, top, range_of(top, true, 0.08), range_of(top, false, 0.08),
             fmt::format("{} top view (x-y), {}", method, run.scenario), "x_W [m]", "y_W [m]", true,
             true);
  draw_chart(img, {450, 0, 450, 380}, side, range_of(side, true, 0.08), range_of(side, false, 0.3),
             "side view (x-z)", "x_W [m]", "z_W [m]", false, false);
  write_png(img, png_file);
}

namespace {
// Mean 3D error of every method's scored outputs, binned by `key` of the output (bin width
// `bin`), pooled over the runs; bins with fewer than 20 outputs are left out.
void plot_error_binned(const std::vector<RunResult>& runs, const std::string& png_file, double bin,
                       double (*key)(const ScoredOutput&), const std::string& title,
                       const std::string& x_label) {
  std::map<std::string, std::map<int, std::pair<double, int>>> bins;  // method -> bin -> (sum, n)
  std::vector<std::string> order;
  for (const auto& r : runs) {
    for (const auto& m : r.methods) {
      if (std::find(order.begin(), order.end(), m.method) == order.end()) order.push_back(m.method);
      for (const auto& o : m.track) {
        auto& b = bins[m.method][static_cast<int>(std::floor(key(o) / bin))];
        b.first += (o.p_W - o.truth_W).norm();
        ++b.second;
      }
    }
  }
  std::vector<Series> series;
  for (const auto& name : order) {
    Series s{name, {}, false};
    for (const auto& [b, sn] : bins[name]) {
      if (sn.second < 20) continue;  // too few outputs for a mean
      s.points.emplace_back((b + 0.5) * bin, sn.first / sn.second);
    }
    if (!s.points.empty()) series.push_back(std::move(s));
  }
  Range yr = range_of(series, false, 0.05);
  yr.lo = 0.0;
  cv::Mat img(360, 560, CV_8UC3, cv::Scalar(255, 255, 255));
  draw_chart(img, {0, 0, img.cols, img.rows}, series, range_of(series, true, 0.05), yr, title,
             x_label, "mean error [m]", false, true);
  write_png(img, png_file);
}
}  // namespace

void plot_error_vs_distance(const std::vector<RunResult>& runs, const std::string& png_file) {
  plot_error_binned(
      runs, png_file, 0.5, [](const ScoredOutput& o) { return o.range_m; },
      "mean 3D error vs distance (all scenarios, simulator)", "distance from camera [m]");
}

void plot_error_vs_speed(const std::vector<RunResult>& runs, const std::string& png_file) {
  plot_error_binned(
      runs, png_file, 0.25, [](const ScoredOutput& o) { return o.speed_mps; },
      "mean 3D error vs speed (all scenarios, simulator)", "drone speed [m/s]");
}

void plot_latency_cdf(const RunResult& run, const std::string& png_file) {
  std::vector<Series> series;
  double xmax = 0.0;
  for (const auto& m : run.methods) {
    if (m.latencies_ms.empty()) continue;
    xmax = std::max(xmax, evaluation::percentile(m.latencies_ms, 0.99));
    series.push_back({m.method, cdf_points(m.latencies_ms), false});
  }
  cv::Mat img(360, 560, CV_8UC3, cv::Scalar(255, 255, 255));
  draw_chart(img, {0, 0, img.cols, img.rows}, series, {0.0, std::max(xmax, 0.01)}, {0.0, 1.0},
             fmt::format("processing latency CDF, {} (in-process)", run.scenario),
             "latency per output [ms]", "CDF", false, true);
  write_png(img, png_file);
}

}  // namespace mmeloc::evaluate
