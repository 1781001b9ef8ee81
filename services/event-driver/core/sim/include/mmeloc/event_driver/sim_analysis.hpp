/// @file
/// Statistics of a labelled simulated stream: the figures the paper quotes for its recordings
/// (event rate, noise share) and the two cues its detector uses (section 4.1.3): the periodic
/// micro-motion of propellers (the dominant peak of a rotor's event-count spectrum, which must be
/// the blade-pass frequency) and their bipolarity (ON share per 5x5-pixel bin and time window,
/// balanced for propellers, one-sided for a moving edge such as a ball's).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "mmeloc/event_driver/event.hpp"
#include "mmeloc/event_driver/sim_labels.hpp"

namespace mmeloc::event_driver::sim {

/// Event-count power spectrum (mean removed, Hann window).
struct Spectrum {
  double bin_us = 0.0;          ///< [us] count bin
  std::vector<double> freq_hz;  ///< [Hz] k / (N bin), k = 0 .. N/2
  std::vector<double> power;    ///< [count^2] |X_k|^2
  [[nodiscard]] double resolution_hz() const;
};

/// Power spectrum of event counts `counts` binned at `bin_us` (cv::dft).
Spectrum count_spectrum(std::span<const double> counts, double bin_us);

struct SpectralPeak {
  double freq_hz = 0.0;  ///< [Hz] frequency of the highest bin in the band
  double power = 0.0;
  double resolution_hz = 0.0;  ///< [Hz] bin spacing
  /// Highest power outside +-2 bins of the peak and of its multiples and integer fractions
  /// (harmonics are part of the same periodic signal), over the peak power.
  double runner_up_ratio = 0.0;
};

/// Highest bin with min_hz <= f <= max_hz.
SpectralPeak dominant_peak(const Spectrum& s, double min_hz, double max_hz);

/// Polarity balance of one class of events in spatial bins and time windows.
struct PolarityStats {
  std::size_t bins = 0;             ///< (bin, window) cells with at least min_events events
  std::size_t events = 0;           ///< events in those cells
  double pooled_on_fraction = 0.0;  ///< ON / all over those cells
  double mean_on_fraction = 0.0;    ///< mean over cells of the cell's ON fraction
  double mean_imbalance = 0.0;      ///< mean over cells of |ON fraction - 1/2|
  double unipolar_share = 0.0;      ///< share of cells with ON fraction <= 0.2 or >= 0.8
};

/// Options of SimStats. A rotor's *region spectrum* is the sum of the count power spectra of
/// the spatial cells its events fall in, per polarity (cells of spectrum_cell_px, spectra over
/// segments of spectrum_segment_us, summed): each cell sees the blades pass at the blade-pass
/// frequency, an OFF burst as a blade arrives and an ON burst after it has left. (Counting both
/// polarities together, the two bursts can beat at twice the blade-pass frequency.)
/// The spectrum of the whole disc's count (rotor_disc_spectrum) is nearly flat instead, because
/// the blades sweep equal areas in equal times; only the disc's asymmetries (arms, fuselage, the
/// image border) modulate it, at the blade-pass frequency and its harmonics alike. Cells fixed in
/// the image see the blade phase drift as the drone moves (a Doppler-like spread of a few Hz);
/// cells that move with the rotor (set_rotor_centers, from ground truth) do not.
struct SimStatsOptions {
  std::int64_t t_begin_us = 0;                 ///< [us] window analysed
  std::int64_t t_end_us = 1'000'000;           ///< [us]
  double spectrum_bin_us = 250.0;              ///< [us] count bins of the rotor spectra
  int spectrum_cell_px = 8;                    ///< [px] square cells of the region spectra
  std::int64_t spectrum_segment_us = 500'000;  ///< [us] spectra are summed over segments this long
  int spectrum_min_events = 20;                ///< cells with fewer events in a segment are skipped
  int polarity_bin_px = 5;                     ///< [px] square bins (the paper's 5x5)
  std::int64_t polarity_window_us = 5000;      ///< [us] time window of a polarity cell
  int polarity_min_events = 4;                 ///< cells with fewer events are ignored
  std::uint32_t width = 1280;                  ///< [px]
  std::uint32_t height = 720;                  ///< [px]
  int max_rotors = 8;                          ///< target rotors tracked
};

/// Polarity classes of SimStats.
enum class PolarityClass : std::uint8_t { kPropeller, kDroneBody, kDistractor, kNoise };
inline constexpr int kPolarityClassCount = 4;

/// Streaming statistics of a labelled stream (feed slices in time order, then report()).
class SimStats {
 public:
  explicit SimStats(SimStatsOptions options);

  /// Adds events (time-ordered, and later than anything added before) with their labels;
  /// events outside [t_begin_us, t_end_us) are ignored.
  void add(std::span<const Event> events, std::span<const EventLabel> labels);

  [[nodiscard]] std::size_t total() const { return total_; }
  [[nodiscard]] double duration_s() const;
  [[nodiscard]] double rate_hz() const;  ///< [ev/s]
  [[nodiscard]] std::size_t count(EventSource source) const;
  /// (noise + hot pixel) / all.
  [[nodiscard]] double noise_share() const;
  /// ON share of one source's events.
  [[nodiscard]] double on_fraction(EventSource source) const;
  /// Makes the region cells of rotor r relative to centers_px[r] (its hub in the image [px]) for
  /// the events added from now on; call once per slice. Without it, cells are fixed in the image.
  void set_rotor_centers(std::span<const Eigen::Vector2d> centers_px);

  /// Events labelled kPropeller with this rotor index.
  [[nodiscard]] std::size_t rotor_events(int rotor) const;
  /// Region spectrum of one target rotor (see SimStatsOptions), the segment under way included.
  [[nodiscard]] Spectrum rotor_spectrum(int rotor) const;
  /// Spectrum of the whole disc's event count of one target rotor (segments summed likewise).
  [[nodiscard]] Spectrum rotor_disc_spectrum(int rotor) const;
  /// Polarity cells of one class, the window under way included.
  [[nodiscard]] PolarityStats polarity(PolarityClass c) const;
  [[nodiscard]] const SimStatsOptions& options() const { return options_; }

 private:
  void flush_window();
  void flush_segment();
  // Sum of the cell spectra of one rotor's current segment into `power`.
  void add_cell_spectra(int rotor, std::vector<double>& power) const;
  void add_disc_spectrum(int rotor, std::vector<double>& power) const;

  SimStatsOptions options_;
  std::size_t total_ = 0;
  std::array<std::size_t, kEventSourceCount> by_source_{};
  std::array<std::size_t, kEventSourceCount> on_by_source_{};
  std::vector<std::vector<double>> rotor_counts_;  // per rotor: the segment's disc counts
  std::vector<std::vector<double>> disc_power_;    // per rotor: finished segments' power
  std::vector<std::size_t> rotor_totals_;
  // Region spectra: per rotor, the current segment's count series per touched cell, and the
  // power summed over finished segments.
  std::int64_t segment_us_ = 0;
  std::int64_t segment_ = 0;
  std::size_t segment_bins_ = 0;
  int cells_x_ = 0;
  std::vector<std::vector<std::pair<std::uint32_t, std::vector<double>>>> cell_series_;
  std::vector<std::vector<std::int32_t>> cell_slot_;  // per rotor: cell -> index, -1
  std::vector<Eigen::Vector2d> centers_;              // empty: cells fixed in the image
  std::vector<std::vector<double>> region_power_;
  // Polarity cells of the current window: dense per class, with the touched bins listed.
  int bins_x_ = 0, bins_y_ = 0;
  std::int64_t window_ = -1;
  std::array<std::vector<std::uint32_t>, kPolarityClassCount> on_, all_;
  std::array<std::vector<std::uint32_t>, kPolarityClassCount> touched_;
  struct Acc {
    std::size_t bins = 0, events = 0, on = 0;
    double sum_f = 0.0, sum_imb = 0.0;
    std::size_t unipolar = 0;
  };
  void accumulate(int c, Acc& acc) const;
  std::array<Acc, kPolarityClassCount> acc_{};
};

}  // namespace mmeloc::event_driver::sim
