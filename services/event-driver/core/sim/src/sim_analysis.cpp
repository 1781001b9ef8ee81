#include "mmeloc/event_driver/sim_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/core.hpp>
#include <stdexcept>

namespace mmeloc::event_driver::sim {

namespace {
// Region cells relative to a rotor centre span +-kRelativeCells cells.
constexpr int kRelativeCells = 40;
}  // namespace

double Spectrum::resolution_hz() const {
  const std::size_t n = 2 * (freq_hz.empty() ? 0 : freq_hz.size() - 1);
  return n > 0 && bin_us > 0.0 ? 1e6 / (static_cast<double>(n) * bin_us) : 0.0;
}

Spectrum count_spectrum(std::span<const double> counts, double bin_us) {
  Spectrum s;
  s.bin_us = bin_us;
  const int n = static_cast<int>(counts.size()) & ~1;  // even length: bins k = 0 .. n/2
  if (n < 4) return s;
  double mean = 0.0;
  for (int i = 0; i < n; ++i) mean += counts[i];
  mean /= n;
  // Mean removed (the DC bin would dominate) and a Hann window against leakage from the slow
  // drift of the count as the drone moves.
  cv::Mat in(1, n, CV_64F);
  for (int i = 0; i < n; ++i) {
    const double w = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * i / (n - 1));
    in.at<double>(0, i) = (counts[i] - mean) * w;
  }
  cv::Mat out;
  cv::dft(in, out, cv::DFT_COMPLEX_OUTPUT);
  const double df = 1e6 / (n * bin_us);
  for (int k = 0; k <= n / 2; ++k) {
    const cv::Vec2d z = out.at<cv::Vec2d>(0, k);
    s.freq_hz.push_back(k * df);
    s.power.push_back(z[0] * z[0] + z[1] * z[1]);
  }
  return s;
}

SpectralPeak dominant_peak(const Spectrum& s, double min_hz, double max_hz) {
  SpectralPeak p;
  p.resolution_hz = s.resolution_hz();
  std::size_t best = s.power.size();
  for (std::size_t k = 0; k < s.power.size(); ++k) {
    if (s.freq_hz[k] < min_hz || s.freq_hz[k] > max_hz) continue;
    if (best == s.power.size() || s.power[k] > s.power[best]) best = k;
  }
  if (best == s.power.size()) return p;
  p.freq_hz = s.freq_hz[best];
  p.power = s.power[best];
  // Runner-up: away from the peak, its harmonics and its sub-harmonics.
  const double f0 = p.freq_hz;
  double second = 0.0;
  for (std::size_t k = 0; k < s.power.size(); ++k) {
    const double f = s.freq_hz[k];
    if (f < min_hz || f > max_hz || f0 <= 0.0) continue;
    const double near_h = std::abs(f / f0 - std::round(f / f0)) * f0;
    const double near_sub = f > 0.0 ? std::abs(f0 / f - std::round(f0 / f)) * f : 1e9;
    if ((std::round(f / f0) >= 1.0 && near_h <= 2.0 * p.resolution_hz) ||
        (std::round(f0 / f) >= 1.0 && near_sub <= 2.0 * p.resolution_hz)) {
      continue;
    }
    second = std::max(second, s.power[k]);
  }
  p.runner_up_ratio = p.power > 0.0 ? second / p.power : 0.0;
  return p;
}

SimStats::SimStats(SimStatsOptions options) : options_(options) {
  if (options_.t_end_us <= options_.t_begin_us || options_.spectrum_bin_us <= 0.0 ||
      options_.polarity_bin_px <= 0 || options_.polarity_window_us <= 0) {
    throw std::invalid_argument("SimStats: bad options");
  }
  // Spectra are taken over segments and summed (memory stays one segment's worth).
  segment_us_ = std::min(options_.spectrum_segment_us, options_.t_end_us - options_.t_begin_us);
  segment_bins_ = static_cast<std::size_t>(
      std::ceil(static_cast<double>(segment_us_) / options_.spectrum_bin_us));
  rotor_counts_.assign(static_cast<std::size_t>(options_.max_rotors),
                       std::vector<double>(segment_bins_, 0.0));
  disc_power_.assign(static_cast<std::size_t>(options_.max_rotors), {});
  rotor_totals_.assign(static_cast<std::size_t>(options_.max_rotors), 0);
  // Cells cover the image, or +-kRelativeCells around a rotor centre, whichever is larger.
  cells_x_ = std::max(static_cast<int>((options_.width + options_.spectrum_cell_px - 1) /
                                       options_.spectrum_cell_px),
                      2 * kRelativeCells + 1);
  const int cells_y = std::max(static_cast<int>((options_.height + options_.spectrum_cell_px - 1) /
                                                options_.spectrum_cell_px),
                               2 * kRelativeCells + 1);
  cell_series_.resize(static_cast<std::size_t>(options_.max_rotors));
  cell_slot_.assign(
      static_cast<std::size_t>(options_.max_rotors),
      std::vector<std::int32_t>(2 * static_cast<std::size_t>(cells_x_) * cells_y, -1));
  region_power_.assign(static_cast<std::size_t>(options_.max_rotors), {});
  bins_x_ =
      static_cast<int>((options_.width + options_.polarity_bin_px - 1) / options_.polarity_bin_px);
  bins_y_ =
      static_cast<int>((options_.height + options_.polarity_bin_px - 1) / options_.polarity_bin_px);
  for (int c = 0; c < kPolarityClassCount; ++c) {
    on_[c].assign(static_cast<std::size_t>(bins_x_) * bins_y_, 0);
    all_[c].assign(static_cast<std::size_t>(bins_x_) * bins_y_, 0);
  }
}

void SimStats::accumulate(int c, Acc& acc) const {
  for (const std::uint32_t b : touched_[c]) {
    const std::uint32_t n = all_[c][b];
    if (n < static_cast<std::uint32_t>(options_.polarity_min_events)) continue;
    const double f = static_cast<double>(on_[c][b]) / n;
    ++acc.bins;
    acc.events += n;
    acc.on += on_[c][b];
    acc.sum_f += f;
    acc.sum_imb += std::abs(f - 0.5);
    if (f <= 0.2 || f >= 0.8) ++acc.unipolar;
  }
}

void SimStats::flush_window() {
  for (int c = 0; c < kPolarityClassCount; ++c) {
    accumulate(c, acc_[c]);
    for (const std::uint32_t b : touched_[c]) on_[c][b] = all_[c][b] = 0;
    touched_[c].clear();
  }
}

void SimStats::add_cell_spectra(int rotor, std::vector<double>& power) const {
  for (const auto& [cell, series] : cell_series_[rotor]) {
    double n = 0.0;
    for (const double c : series) n += c;
    if (n < options_.spectrum_min_events) continue;
    const Spectrum s = count_spectrum(series, options_.spectrum_bin_us);
    if (power.empty()) power.assign(s.power.size(), 0.0);
    for (std::size_t k = 0; k < std::min(power.size(), s.power.size()); ++k) power[k] += s.power[k];
  }
}

void SimStats::add_disc_spectrum(int rotor, std::vector<double>& power) const {
  const Spectrum s = count_spectrum(rotor_counts_[rotor], options_.spectrum_bin_us);
  if (power.empty()) power.assign(s.power.size(), 0.0);
  for (std::size_t k = 0; k < std::min(power.size(), s.power.size()); ++k) power[k] += s.power[k];
}

void SimStats::flush_segment() {
  for (int r = 0; r < options_.max_rotors; ++r) {
    add_disc_spectrum(r, disc_power_[r]);
    std::fill(rotor_counts_[r].begin(), rotor_counts_[r].end(), 0.0);
    add_cell_spectra(r, region_power_[r]);
    for (const auto& [cell, series] : cell_series_[r]) cell_slot_[r][cell] = -1;
    cell_series_[r].clear();
  }
}

void SimStats::add(std::span<const Event> events, std::span<const EventLabel> labels) {
  if (events.size() != labels.size()) throw std::invalid_argument("SimStats: size mismatch");
  for (std::size_t i = 0; i < events.size(); ++i) {
    const Event& e = events[i];
    if (e.t_us < options_.t_begin_us || e.t_us >= options_.t_end_us) continue;
    const EventLabel& l = labels[i];
    ++total_;
    const auto src = static_cast<std::size_t>(l.source);
    ++by_source_[src];
    on_by_source_[src] += e.p;
    if (l.source == EventSource::kPropeller && l.rotor < rotor_counts_.size()) {
      const std::int64_t seg = (e.t_us - options_.t_begin_us) / segment_us_;
      if (seg != segment_) {
        flush_segment();
        segment_ = seg;
      }
      const auto sbin = static_cast<std::size_t>(
          static_cast<double>(e.t_us - options_.t_begin_us - seg * segment_us_) /
          options_.spectrum_bin_us);
      if (sbin < segment_bins_) rotor_counts_[l.rotor][sbin] += 1.0;
      ++rotor_totals_[l.rotor];
      std::uint32_t cell = 0;
      bool in_grid = true;
      if (l.rotor < centers_.size()) {
        const int dx = static_cast<int>(
                           std::floor((e.x - centers_[l.rotor].x()) / options_.spectrum_cell_px)) +
                       kRelativeCells;
        const int dy = static_cast<int>(
                           std::floor((e.y - centers_[l.rotor].y()) / options_.spectrum_cell_px)) +
                       kRelativeCells;
        in_grid = dx >= 0 && dy >= 0 && dx <= 2 * kRelativeCells && dy <= 2 * kRelativeCells;
        cell = static_cast<std::uint32_t>(dy) * static_cast<std::uint32_t>(cells_x_) +
               static_cast<std::uint32_t>(dx);
      } else {
        cell = static_cast<std::uint32_t>(e.y / options_.spectrum_cell_px) *
                   static_cast<std::uint32_t>(cells_x_) +
               e.x / options_.spectrum_cell_px;
      }
      // One series per cell and polarity: a cell sees an OFF burst as a blade arrives and an ON
      // burst after it has passed, so the two together may beat at twice the blade-pass rate.
      cell = 2 * cell + e.p;
      auto& slots = cell_slot_[l.rotor];
      auto& series = cell_series_[l.rotor];
      if (in_grid && cell < slots.size()) {
        if (slots[cell] < 0) {
          slots[cell] = static_cast<std::int32_t>(series.size());
          series.emplace_back(cell, std::vector<double>(segment_bins_, 0.0));
        }
        if (sbin < segment_bins_) series[static_cast<std::size_t>(slots[cell])].second[sbin] += 1.0;
      }
    }
    const std::int64_t w = (e.t_us - options_.t_begin_us) / options_.polarity_window_us;
    if (w != window_) {
      flush_window();
      window_ = w;
    }
    int c = -1;
    switch (l.source) {
      case EventSource::kPropeller:
        c = static_cast<int>(PolarityClass::kPropeller);
        break;
      case EventSource::kDroneBody:
        c = static_cast<int>(PolarityClass::kDroneBody);
        break;
      case EventSource::kDistractor:
        c = static_cast<int>(PolarityClass::kDistractor);
        break;
      case EventSource::kNoise:
      case EventSource::kHotPixel:
      case EventSource::kRain:
        c = static_cast<int>(PolarityClass::kNoise);
        break;
      case EventSource::kOtherDrone:
        break;
    }
    if (c < 0 || e.x >= options_.width || e.y >= options_.height) continue;
    const std::uint32_t b = static_cast<std::uint32_t>(e.y / options_.polarity_bin_px) *
                                static_cast<std::uint32_t>(bins_x_) +
                            e.x / options_.polarity_bin_px;
    if (all_[c][b]++ == 0) touched_[c].push_back(b);
    on_[c][b] += e.p;
  }
}

void SimStats::set_rotor_centers(std::span<const Eigen::Vector2d> centers_px) {
  centers_.assign(centers_px.begin(), centers_px.end());
}

double SimStats::duration_s() const {
  return static_cast<double>(options_.t_end_us - options_.t_begin_us) * 1e-6;
}
double SimStats::rate_hz() const { return static_cast<double>(total_) / duration_s(); }
std::size_t SimStats::count(EventSource source) const {
  return by_source_[static_cast<std::size_t>(source)];
}
double SimStats::noise_share() const {
  if (total_ == 0) return 0.0;
  return static_cast<double>(count(EventSource::kNoise) + count(EventSource::kHotPixel)) /
         static_cast<double>(total_);
}
double SimStats::on_fraction(EventSource source) const {
  const std::size_t n = count(source);
  return n ? static_cast<double>(on_by_source_[static_cast<std::size_t>(source)]) / n : 0.0;
}
std::size_t SimStats::rotor_events(int rotor) const {
  return rotor >= 0 && rotor < static_cast<int>(rotor_totals_.size()) ? rotor_totals_[rotor] : 0;
}
Spectrum SimStats::rotor_spectrum(int rotor) const {
  if (rotor < 0 || rotor >= options_.max_rotors) return {};
  std::vector<double> power = region_power_[rotor];
  add_cell_spectra(rotor, power);  // the segment under way
  Spectrum s;
  s.bin_us = options_.spectrum_bin_us;
  const double df = 1e6 / (static_cast<double>(segment_bins_ & ~std::size_t{1}) * s.bin_us);
  for (std::size_t k = 0; k < power.size(); ++k) s.freq_hz.push_back(static_cast<double>(k) * df);
  s.power = std::move(power);
  return s;
}

Spectrum SimStats::rotor_disc_spectrum(int rotor) const {
  if (rotor < 0 || rotor >= options_.max_rotors) return {};
  std::vector<double> power = disc_power_[rotor];
  add_disc_spectrum(rotor, power);  // the segment under way
  Spectrum s = count_spectrum(rotor_counts_[rotor], options_.spectrum_bin_us);
  s.power = std::move(power);
  return s;
}

PolarityStats SimStats::polarity(PolarityClass cls) const {
  const int c = static_cast<int>(cls);
  Acc acc = acc_[c];
  accumulate(c, acc);  // the window under way
  PolarityStats s;
  s.bins = acc.bins;
  s.events = acc.events;
  if (acc.bins > 0) {
    s.pooled_on_fraction = static_cast<double>(acc.on) / acc.events;
    s.mean_on_fraction = acc.sum_f / acc.bins;
    s.mean_imbalance = acc.sum_imb / acc.bins;
    s.unipolar_share = static_cast<double>(acc.unipolar) / acc.bins;
  }
  return s;
}

}  // namespace mmeloc::event_driver::sim
