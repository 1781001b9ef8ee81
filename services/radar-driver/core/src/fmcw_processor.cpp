#include "mmeloc/radar_driver/fmcw_processor.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstring>
#include <map>
#include <mutex>
#include <new>
#include <numbers>
#include <stdexcept>

#include "mmeloc/geometry/direction.hpp"

namespace mmeloc::radar_driver {

namespace {

using cf = std::complex<float>;

// FFTW's planner is not thread-safe (execution is): every plan is made and destroyed under this.
std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

int next_pow2(int n) {
  int p = 1;
  while (p < n) p *= 2;
  return p;
}

struct FftwFree {
  void operator()(fftwf_complex* p) const { fftwf_free(p); }
};
using FftwBuffer = std::unique_ptr<fftwf_complex[], FftwFree>;

FftwBuffer alloc_buffer(std::size_t n) {
  auto* p = fftwf_alloc_complex(n);
  if (p == nullptr) throw std::bad_alloc();
  std::memset(static_cast<void*>(p), 0, n * sizeof(fftwf_complex));
  return FftwBuffer(p);
}

cf* as_cf(const FftwBuffer& b) { return reinterpret_cast<cf*>(b.get()); }

struct Plan {
  fftwf_plan p = nullptr;
  Plan() = default;
  explicit Plan(fftwf_plan q) : p(q) {}
  Plan(const Plan&) = delete;
  Plan& operator=(const Plan&) = delete;
  ~Plan() {
    if (p != nullptr) {
      std::lock_guard lock(fftw_planner_mutex());
      fftwf_destroy_plan(p);
    }
  }
};

// Offset of a peak's true position from sample 0 from three log-power samples (a parabola
// through them; exact for a Gaussian main lobe, close for Hann and for sinc near its top).
double peak_offset(double p_minus, double p_0, double p_plus) {
  constexpr double kFloor = 1e-30;
  const double ym = std::log(std::max(p_minus, kFloor));
  const double y0 = std::log(std::max(p_0, kFloor));
  const double yp = std::log(std::max(p_plus, kFloor));
  const double den = ym - 2.0 * y0 + yp;
  if (!(den < 0.0)) return 0.0;
  return std::clamp(0.5 * (ym - yp) / den, -0.5, 0.5);
}

double to_db(double power) { return 10.0 * std::log10(std::max(power, 1e-30)); }

struct Candidate {
  int bin = 0;
  int doppler = 0;
  float power = 0.0f;
  float noise = 0.0f;
  bool moving = false;  // found on the cube less the static scene (power_mt, dop_mt)
};

// Noise estimate from the two training windows' sums and cell counts (a window may be empty or
// short at the data's edge: then the other one, or what there is, is used).
double cfar_noise(CfarMode mode, double sum_a, int n_a, double sum_b, int n_b) {
  if (n_a == 0 || n_b == 0 || mode == CfarMode::kCa) {
    return n_a + n_b == 0 ? 0.0 : (sum_a + sum_b) / (n_a + n_b);
  }
  const double a = sum_a / n_a, b = sum_b / n_b;
  return mode == CfarMode::kCaso ? std::min(a, b) : std::max(a, b);
}

}  // namespace

const char* to_string(PeakGrouping grouping) {
  switch (grouping) {
    case PeakGrouping::kNone:
      return "none";
    case PeakGrouping::kDoppler:
      return "doppler";
    case PeakGrouping::kRange:
      return "range";
    case PeakGrouping::kRangeDoppler:
      return "range_doppler";
  }
  return "?";
}

std::vector<float> make_window(WindowType type, int n) {
  std::vector<float> w(static_cast<std::size_t>(std::max(n, 0)), 1.0f);
  if (n < 2 || type == WindowType::kRectangular) return w;
  const double k = 2.0 * std::numbers::pi / (n - 1);
  for (int i = 0; i < n; ++i) {
    const double c = std::cos(k * i);
    w[static_cast<std::size_t>(i)] = static_cast<float>(
        type == WindowType::kHann ? 0.5 - 0.5 * c : 0.42 - 0.5 * c + 0.08 * std::cos(2.0 * k * i));
  }
  return w;
}

struct FmcwProcessor::Impl {
  ProcessingParams params;
  ChainFigures fig;
  ProcessingStats stats;

  int L = 0;      // loops
  int V = 0;      // virtual antennas
  int N = 0;      // ADC samples
  int Nr = 0;     // range FFT size
  int Nd = 0;     // Doppler FFT size
  int Na = 0;     // azimuth FFT size
  int nbins = 0;  // usable range bins
  int n_rx = 0;
  int n_slots = 0;
  double sample_rate_hz = 0, slope_hz_per_s = 0, range_bias_m = 0;
  double lambda_m = 0, loop_period_s = 0;
  double g = 1;  // carrier / design frequency: element spacing in half wavelengths at the carrier

  std::vector<float> w_range, w_doppler;
  FftwBuffer win_in;  // [loop][virt][Nr]   windowed, zero-padded samples
  FftwBuffer rng;     // [Nd][Nr][virt]     range spectra, rows >= L stay zero (Doppler padding)
  FftwBuffer dop;     // [nbins][Nd][virt]  range-Doppler spectra
  FftwBuffer az_in, az_out;  // [Na]
  Plan range_plan, doppler_plan, azimuth_plan;

  std::vector<cf> mean;            // [Nr][virt] clutter estimate
  // Moving-target pass: the static scene (mean range spectrum per bin and antenna, averaged over
  // frames) and the cube less it.
  double scene_alpha = 0.0;  // per-frame weight of the exponential average; 0: pass off
  int scene_frames = 0;      // frames averaged into `scene` so far
  std::vector<cf> scene;     // [nbins][virt]
  FftwBuffer rng_mt;         // like rng, less the scene
  FftwBuffer dop_mt;         // like dop
  std::vector<float> power_mt;     // [nbins][Nd]
  std::vector<Candidate> cands_mt;
  std::vector<char> mt_cell;       // [nbins][Nd] a moving-pass detection is there
  std::vector<float> profile_pow;  // [nbins]
  std::vector<float> power;        // [nbins][Nd]
  std::vector<double> prefix;      // [nbins + 1] prefix sums of one Doppler column
  mutable std::vector<float> profile_db, rd_db;
  mutable bool profile_db_valid = false, rd_db_valid = false;

  std::vector<int> az_index;  // [virt] position in the azimuth FFT, -1 off the row
  std::vector<std::pair<int, int>> elev_pairs;  // (elevated v, azimuth v at the same x)
  double elev_dy = 1.0;                         // [lambda/2] elevation offset of the pairs
  std::vector<int> slot_of;                     // [virt] TX slot
  std::vector<cf> rx_comp;                      // [virt] per-antenna calibration factor
  std::vector<cf> z;                            // [virt] one detection's antenna values
  std::vector<Candidate> cands;                 // capacity nbins * Nd
  std::vector<cf> doppler_dft;                  // [Nd][L] exp(-j 2 pi k m / Nd)
  std::vector<RadarPoint> points;               // capacity max_points

  void setup_antennas(const ChirpConfig& chirp, const geometry::RadarAntennaGeometry& ant);
  void run(const RadarCube& cube);
  void cfar(const std::vector<float>& pw, bool moving, std::vector<Candidate>& out);
  void merge_moving();
  void estimate(const Candidate& c, RadarPoint& out);
  void doppler_model(double k_true, int k, bool mean_removed, double out[3]) const;
  double fit_doppler(const std::vector<float>& pw, int b, int k, bool mean_removed) const;
};

// |Doppler spectrum| at bins k - 1, k, k + 1 of a unit tone at k_true bins (signed, fractional)
// as the chain computes it: the mean over the loops subtracted if `mean_removed` (clutter
// removal), windowed, transformed.
void FmcwProcessor::Impl::doppler_model(double k_true, int k, bool mean_removed,
                                        double out[3]) const {
  const double omega = 2.0 * std::numbers::pi * k_true / Nd;  // [rad] per loop
  const std::complex<double> step = std::polar(1.0, omega);
  std::complex<double> mean_z{};
  if (mean_removed) {
    // sum of exp(j omega m), m < L, in closed form (L at omega = 0)
    mean_z = std::abs(omega) < 1e-12
                 ? std::complex<double>(1.0)
                 : (1.0 - std::polar(1.0, omega * L)) / (1.0 - step) / static_cast<double>(L);
  }
  std::complex<double> acc[3] = {};
  const cf* e[3];
  for (int i = 0; i < 3; ++i) {
    e[i] = doppler_dft.data() + static_cast<std::size_t>(((k + i - 1) % Nd + Nd) % Nd) * L;
  }
  std::complex<double> tone = 1.0;  // exp(j omega m)
  for (int m = 0; m < L; ++m, tone *= step) {
    const std::complex<double> x =
        static_cast<double>(w_doppler[static_cast<std::size_t>(m)]) * (tone - mean_z);
    for (int i = 0; i < 3; ++i) acc[i] += x * std::complex<double>(e[i][m]);
  }
  for (int i = 0; i < 3; ++i) out[i] = std::abs(acc[i]);
}

// The target's Doppler in signed, fractional bins from the integrated spectrum's three bins
// around the peak: the tone position whose model (doppler_model) best matches them in shape
// (least squares with a free amplitude). Unlike interpolating the peak, this stays unbiased next
// to zero Doppler, where clutter removal reshapes a slow target's spectrum; the TDM-MIMO
// compensation needs the true Doppler there.
double FmcwProcessor::Impl::fit_doppler(const std::vector<float>& pw, int b, int k,
                                        bool mean_removed) const {
  const double y[3] = {std::sqrt(pw[static_cast<std::size_t>(b) * Nd + (k + Nd - 1) % Nd]),
                       std::sqrt(pw[static_cast<std::size_t>(b) * Nd + k]),
                       std::sqrt(pw[static_cast<std::size_t>(b) * Nd + (k + 1) % Nd])};
  const int k_signed = k < Nd / 2 ? k : k - Nd;
  // Normalised correlation of the observation with the model: (y . m)^2 / (m . m).
  auto score = [&](double kt) {
    double m[3];
    doppler_model(kt, k_signed, mean_removed, m);
    double ym = 0.0, mm = 0.0;
    for (int i = 0; i < 3; ++i) {
      ym += y[i] * m[i];
      mm += m[i] * m[i];
    }
    return mm > 0.0 ? ym * ym / mm : 0.0;
  };
  // Coarse grid over +-1.5 bins, then golden-section search around the best grid point.
  double best = static_cast<double>(k_signed), best_score = -1.0;
  for (int i = -6; i <= 6; ++i) {
    const double kt = k_signed + 0.25 * i;
    const double sc = score(kt);
    if (sc > best_score) {
      best_score = sc;
      best = kt;
    }
  }
  constexpr double kGolden = 0.6180339887498949;
  double lo = best - 0.25, hi = best + 0.25;
  double x1 = hi - kGolden * (hi - lo), x2 = lo + kGolden * (hi - lo);
  double s1 = score(x1), s2 = score(x2);
  for (int it = 0; it < 14; ++it) {
    if (s1 > s2) {
      hi = x2;
      x2 = x1;
      s2 = s1;
      x1 = hi - kGolden * (hi - lo);
      s1 = score(x1);
    } else {
      lo = x1;
      x1 = x2;
      s1 = s2;
      x2 = lo + kGolden * (hi - lo);
      s2 = score(x2);
    }
  }
  // Back into [-Nd/2, Nd/2]: an alias one period away gives the same spectrum but a different
  // TDM-MIMO phase, and the unambiguous interval is the one the compensation assumes.
  const double k_fit = 0.5 * (lo + hi);
  return k_fit - Nd * std::round(k_fit / Nd);
}

void FmcwProcessor::Impl::setup_antennas(const ChirpConfig& chirp,
                                         const geometry::RadarAntennaGeometry& ant) {
  const std::vector<int> rx = chirp.rx_channels();
  struct Pos {
    double x, y;
  };
  std::vector<Pos> pos(static_cast<std::size_t>(V));
  slot_of.assign(static_cast<std::size_t>(V), 0);
  for (int s = 0; s < n_slots; ++s) {
    const int t = chirp.tx_order[static_cast<std::size_t>(s)];
    if (t < 0 || t >= static_cast<int>(ant.tx.size())) {
      throw std::invalid_argument("chirp slot " + std::to_string(s) + " uses TX" +
                                  std::to_string(t + 1) + ", but the antenna geometry has " +
                                  std::to_string(ant.tx.size()) + " transmitters");
    }
    for (int r = 0; r < n_rx; ++r) {
      const int k = rx[static_cast<std::size_t>(r)];
      if (k >= static_cast<int>(ant.rx.size())) {
        throw std::invalid_argument("RX" + std::to_string(k + 1) +
                                    " is enabled, but the antenna geometry has " +
                                    std::to_string(ant.rx.size()) + " receivers");
      }
      const int v = s * n_rx + r;
      pos[static_cast<std::size_t>(v)] = {ant.tx[static_cast<std::size_t>(t)].x_half_lambda +
                                              ant.rx[static_cast<std::size_t>(k)].x_half_lambda,
                                          ant.tx[static_cast<std::size_t>(t)].y_half_lambda +
                                              ant.rx[static_cast<std::size_t>(k)].y_half_lambda};
      slot_of[static_cast<std::size_t>(v)] = s;
    }
  }
  // The azimuth row is the row (equal y) holding most elements; it must sit on a lambda/2 grid.
  std::map<long, int> rows;  // y in micro half-wavelengths -> count
  auto key = [](double y) { return std::lround(y * 1e6); };
  for (const Pos& p : pos) ++rows[key(p.y)];
  const auto row = std::max_element(rows.begin(), rows.end(), [](const auto& a, const auto& b) {
                     return a.second < b.second;
                   })->first;
  if (rows.at(row) < 2) throw std::invalid_argument("antenna geometry has no azimuth row");
  double x_min = 1e300, x_max = -1e300;
  for (const Pos& p : pos) {
    if (key(p.y) != row) continue;
    if (std::abs(p.x - std::round(p.x)) > 1e-6) {
      throw std::invalid_argument("azimuth row element at x = " + std::to_string(p.x) +
                                  " half-wavelengths is off the lambda/2 grid");
    }
    x_min = std::min(x_min, p.x);
    x_max = std::max(x_max, p.x);
  }
  const int span = static_cast<int>(std::lround(x_max - x_min)) + 1;
  if (span > Na) {
    throw std::invalid_argument("azimuth_fft_size " + std::to_string(Na) +
                                " is shorter than the azimuth row's span of " +
                                std::to_string(span) + " elements");
  }
  az_index.assign(static_cast<std::size_t>(V), -1);
  std::vector<int> at_x(static_cast<std::size_t>(span), -1);
  for (int v = 0; v < V; ++v) {
    const Pos& p = pos[static_cast<std::size_t>(v)];
    if (key(p.y) != row) continue;
    const int i = static_cast<int>(std::lround(p.x - x_min));
    if (at_x[static_cast<std::size_t>(i)] >= 0) {
      throw std::invalid_argument("two virtual elements at the same azimuth position x = " +
                                  std::to_string(p.x));
    }
    at_x[static_cast<std::size_t>(i)] = v;
    az_index[static_cast<std::size_t>(v)] = i;
  }
  fig.azimuth_elements = rows.at(row);
  // Elevated elements: paired with the azimuth element at the same x, all at one offset.
  bool have_dy = false;
  for (int v = 0; v < V; ++v) {
    const Pos& p = pos[static_cast<std::size_t>(v)];
    if (key(p.y) == row) continue;
    const double xi = p.x - x_min;
    if (std::abs(xi - std::round(xi)) > 1e-6) continue;
    const long i = std::lround(xi);
    if (i < 0 || i >= span || at_x[static_cast<std::size_t>(i)] < 0) continue;
    const double dy = p.y - static_cast<double>(row) * 1e-6;
    if (have_dy && std::abs(dy - elev_dy) > 1e-6) {
      throw std::invalid_argument("elevated elements at different offsets from the azimuth row");
    }
    if (std::abs(dy) > 1.0 + 1e-6) {
      throw std::invalid_argument("elevation offset above lambda/2 is ambiguous");
    }
    have_dy = true;
    elev_dy = dy;
    elev_pairs.emplace_back(v, at_x[static_cast<std::size_t>(i)]);
  }
  fig.elevation_pairs = static_cast<int>(elev_pairs.size());
}

FmcwProcessor::FmcwProcessor(const ChirpConfig& chirp,
                             const geometry::RadarAntennaGeometry& antennas,
                             const ProcessingParams& params)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.params = params;
  m.n_slots = chirp.chirps_per_loop();
  m.n_rx = chirp.num_rx();
  m.L = chirp.num_loops;
  m.V = m.n_slots * m.n_rx;
  m.N = chirp.num_adc_samples;
  if (m.n_slots < 1 || m.n_rx < 1 || m.L < 1 || m.N < 2) {
    throw std::invalid_argument("chirp configuration has no chirps, receivers or samples");
  }
  if (!(chirp.sample_rate_hz > 0) || !(chirp.slope_hz_per_s > 0)) {
    throw std::invalid_argument("chirp configuration needs a positive sample rate and slope");
  }
  m.Nr = params.range_fft_size > 0 ? params.range_fft_size : next_pow2(m.N);
  m.Nd = params.doppler_fft_size > 0 ? params.doppler_fft_size : next_pow2(m.L);
  m.Na = params.azimuth_fft_size;
  if (m.Nr < m.N) throw std::invalid_argument("range_fft_size below the ADC sample count");
  if (m.Nd < m.L) throw std::invalid_argument("doppler_fft_size below the loop count");
  if (m.Na < 2) throw std::invalid_argument("azimuth_fft_size below 2");
  if (params.max_points < 1) throw std::invalid_argument("max_points below 1");
  m.nbins = chirp.complex_adc ? m.Nr : m.Nr / 2;
  m.sample_rate_hz = chirp.sample_rate_hz;
  m.slope_hz_per_s = chirp.slope_hz_per_s;
  m.range_bias_m = chirp.range_bias_m;
  m.lambda_m = chirp.wavelength_m();
  m.loop_period_s = chirp.loop_period_s();
  m.g = chirp.centre_frequency_hz() / antennas.design_frequency_hz;

  ChainFigures& f = m.fig;
  f.range_fft_size = m.Nr;
  f.num_range_bins = m.nbins;
  f.doppler_fft_size = m.Nd;
  f.azimuth_fft_size = m.Na;
  f.range_bin_m = kSpeedOfLight * m.sample_rate_hz / (2.0 * m.slope_hz_per_s * m.Nr);
  f.range_resolution_m = chirp.range_resolution_m();
  f.max_range_m = chirp.max_range_m();
  f.velocity_bin_mps = m.lambda_m / (2.0 * m.Nd * m.loop_period_s);
  f.max_velocity_mps = chirp.max_velocity_mps();
  f.min_search_bin = std::max(1, static_cast<int>(std::ceil(params.min_range_m / f.range_bin_m)));
  f.max_search_bin = m.nbins - 1;
  if (params.max_range_m > 0) {
    f.max_search_bin = std::min(f.max_search_bin,
                                static_cast<int>(std::floor(params.max_range_m / f.range_bin_m)));
  }
  if (f.min_search_bin > f.max_search_bin) {
    throw std::invalid_argument("min_range_m / max_range_m leave no range bin to search");
  }
  const CfarParams& rc = params.range_cfar;
  const CfarParams& dc = params.doppler_cfar;
  if (rc.guard_cells < 0 || rc.training_cells < 1 || dc.guard_cells < 0 || dc.training_cells < 1) {
    throw std::invalid_argument("CFAR needs guard cells >= 0 and training cells >= 1");
  }
  if (2 * (rc.guard_cells + rc.training_cells) + 1 > m.nbins) {
    throw std::invalid_argument("range CFAR window longer than the range bins");
  }
  if (2 * (dc.guard_cells + dc.training_cells) + 1 > m.Nd) {
    throw std::invalid_argument(
        "Doppler CFAR window (" + std::to_string(2 * (dc.guard_cells + dc.training_cells) + 1) +
        " cells) longer than the " + std::to_string(m.Nd) + " Doppler bins");
  }

  m.setup_antennas(chirp, antennas);
  m.rx_comp.assign(static_cast<std::size_t>(m.V), cf(1.0f, 0.0f));
  const auto& comp = chirp.demo.rx_phase_comp_re_im;
  if (comp.size() >= 2 * static_cast<std::size_t>(m.V)) {
    for (int v = 0; v < m.V; ++v) {
      m.rx_comp[static_cast<std::size_t>(v)] =
          cf(static_cast<float>(comp[2 * v]), static_cast<float>(comp[2 * v + 1]));
    }
  }

  m.w_range = make_window(params.range_window, m.N);
  m.w_doppler = make_window(params.doppler_window, m.L);
  const std::size_t Lz = static_cast<std::size_t>(m.L), Vz = static_cast<std::size_t>(m.V);
  const std::size_t Nrz = static_cast<std::size_t>(m.Nr), Ndz = static_cast<std::size_t>(m.Nd);
  const std::size_t nbz = static_cast<std::size_t>(m.nbins);
  m.win_in = alloc_buffer(Lz * Vz * Nrz);
  m.rng = alloc_buffer(Ndz * Nrz * Vz);
  m.dop = alloc_buffer(nbz * Ndz * Vz);
  m.az_in = alloc_buffer(static_cast<std::size_t>(m.Na));
  m.az_out = alloc_buffer(static_cast<std::size_t>(m.Na));
  {
    std::lock_guard lock(fftw_planner_mutex());
    const unsigned flags =
        params.fft_planning == FftPlanning::kMeasure ? FFTW_MEASURE : FFTW_ESTIMATE;
    // Range: along samples of each (loop, antenna), written transposed to [loop][bin][antenna]
    // so that the Doppler stage and the antenna sums below read contiguous memory.
    fftw_iodim r_dim{m.Nr, 1, m.V};
    fftw_iodim r_many[2] = {{m.L, m.V * m.Nr, m.Nr * m.V}, {m.V, m.Nr, 1}};
    m.range_plan.p =
        fftwf_plan_guru_dft(1, &r_dim, 2, r_many, m.win_in.get(), m.rng.get(), FFTW_FORWARD, flags);
    // Doppler: along loops of each (bin, antenna), into [bin][Doppler][antenna].
    fftw_iodim d_dim{m.Nd, m.Nr * m.V, m.V};
    fftw_iodim d_many[2] = {{m.nbins, m.V, m.Nd * m.V}, {m.V, 1, 1}};
    m.doppler_plan.p =
        fftwf_plan_guru_dft(1, &d_dim, 2, d_many, m.rng.get(), m.dop.get(), FFTW_FORWARD, flags);
    m.azimuth_plan.p = fftwf_plan_dft_1d(m.Na, m.az_in.get(), m.az_out.get(), FFTW_FORWARD, flags);
  }
  if (m.range_plan.p == nullptr || m.doppler_plan.p == nullptr || m.azimuth_plan.p == nullptr) {
    throw std::runtime_error("FFTW could not plan the radar FFTs");
  }
  // Measuring plans scribbles on the buffers: the zero padding must be zero again.
  std::memset(static_cast<void*>(m.win_in.get()), 0, Lz * Vz * Nrz * sizeof(fftwf_complex));
  std::memset(static_cast<void*>(m.rng.get()), 0, Ndz * Nrz * Vz * sizeof(fftwf_complex));

  m.mean.assign(Nrz * Vz, cf{});
  m.profile_pow.assign(nbz, 0.0f);
  m.power.assign(nbz * Ndz, 0.0f);
  m.prefix.assign(nbz + 1, 0.0);
  m.profile_db.assign(nbz, 0.0f);
  m.rd_db.assign(nbz * Ndz, 0.0f);
  m.z.assign(Vz, cf{});
  m.cands.reserve(nbz * Ndz);
  m.doppler_dft.resize(Ndz * Lz);
  for (int k = 0; k < m.Nd; ++k) {
    for (int l = 0; l < m.L; ++l) {
      const double phi = -2.0 * std::numbers::pi * k * l / m.Nd;
      m.doppler_dft[static_cast<std::size_t>(k) * Lz + static_cast<std::size_t>(l)] =
          cf(static_cast<float>(std::cos(phi)), static_cast<float>(std::sin(phi)));
    }
  }
  m.points.reserve(static_cast<std::size_t>(params.max_points));

  if (params.static_scene_time_constant_s > 0.0) {
    if (!(chirp.frame_period_s > 0.0)) {
      throw std::invalid_argument("the moving-target pass needs a positive frame period");
    }
    m.scene_alpha = 1.0 - std::exp(-chirp.frame_period_s / params.static_scene_time_constant_s);
    m.scene.assign(nbz * Vz, cf{});
    m.rng_mt = alloc_buffer(Ndz * Nrz * Vz);
    m.dop_mt = alloc_buffer(nbz * Ndz * Vz);
    m.power_mt.assign(nbz * Ndz, 0.0f);
    m.cands_mt.reserve(nbz * Ndz);
    m.mt_cell.assign(nbz * Ndz, 0);
  }
}

FmcwProcessor::~FmcwProcessor() = default;
FmcwProcessor::FmcwProcessor(FmcwProcessor&&) noexcept = default;
FmcwProcessor& FmcwProcessor::operator=(FmcwProcessor&&) noexcept = default;

RadarCubeShape FmcwProcessor::input_shape() const { return {impl_->L, impl_->V, impl_->N}; }

const ChainFigures& FmcwProcessor::figures() const { return impl_->fig; }
const ProcessingStats& FmcwProcessor::last_stats() const { return impl_->stats; }
const ProcessingParams& FmcwProcessor::params() const { return impl_->params; }

std::span<const float> FmcwProcessor::range_profile_db() const {
  Impl& m = *impl_;
  if (!m.profile_db_valid) {
    for (std::size_t b = 0; b < m.profile_pow.size(); ++b) {
      m.profile_db[b] = static_cast<float>(to_db(m.profile_pow[b]));
    }
    m.profile_db_valid = true;
  }
  return m.profile_db;
}

std::span<const float> FmcwProcessor::range_doppler_db() const {
  Impl& m = *impl_;
  if (!m.rd_db_valid) {
    for (std::size_t i = 0; i < m.power.size(); ++i) {
      m.rd_db[i] = static_cast<float>(to_db(m.power[i]));
    }
    m.rd_db_valid = true;
  }
  return m.rd_db;
}

std::span<const RadarPoint> FmcwProcessor::process(const RadarCube& cube) {
  Impl& m = *impl_;
  if (!(cube.shape == input_shape()) || cube.samples.size() != cube.shape.size()) {
    throw std::invalid_argument("radar cube shape does not match the chirp configuration");
  }
  m.run(cube);
  return m.points;
}

void FmcwProcessor::process(const RadarCube& cube, RadarFrame& frame) {
  const std::span<const RadarPoint> pts = process(cube);
  frame.clear();
  frame.frame_number = cube.frame_number;
  frame.stamp_ns = cube.stamp_ns;
  frame.num_detected_obj = static_cast<std::uint32_t>(pts.size());
  frame.points.assign(pts.begin(), pts.end());
}

void FmcwProcessor::Impl::run(const RadarCube& cube) {
  stats = {};
  profile_db_valid = rd_db_valid = false;
  const int S = N;
  cf* in = as_cf(win_in);
  cf* r = as_cf(rng);
  cf* d = as_cf(dop);

  // 1. Windowed samples, then the range FFTs.
  const cf* src = cube.samples.data();
  for (int lv = 0; lv < L * V; ++lv) {
    cf* row = in + static_cast<std::size_t>(lv) * Nr;
    const cf* s = src + static_cast<std::size_t>(lv) * S;
    for (int n = 0; n < S; ++n) row[n] = s[n] * w_range[static_cast<std::size_t>(n)];
  }
  fftwf_execute(range_plan.p);

  // Range profile before clutter removal, and the clutter estimate (mean over loops).
  const std::size_t row_len = static_cast<std::size_t>(Nr) * V;  // one loop of rng
  const std::size_t used = static_cast<std::size_t>(nbins) * V;  // usable part of a loop
  std::fill(profile_pow.begin(), profile_pow.end(), 0.0f);
  std::fill(mean.begin(), mean.end(), cf{});
  for (int l = 0; l < L; ++l) {
    const cf* x = r + l * row_len;
    for (int b = 0; b < nbins; ++b) {
      float acc = 0.0f;
      for (int v = 0; v < V; ++v) acc += std::norm(x[b * V + v]);
      profile_pow[static_cast<std::size_t>(b)] += acc;
    }
    for (std::size_t i = 0; i < used; ++i) mean[i] += x[i];
  }

  const float inv_l = 1.0f / static_cast<float>(L);
  // Moving-target pass: the spectra less the static scene of the frames before this one,
  // windowed; then this frame's mean enters the scene. The pass waits for a scene of
  // kMinSceneFrames: subtracting a mean of n noisy frames adds 1/n of the thermal noise (0.4 dB
  // at 10), and a mover's own phasors, turning from frame to frame, average out of it.
  constexpr int kMinSceneFrames = 10;
  const bool moving_pass = scene_alpha > 0.0 && scene_frames >= kMinSceneFrames;
  if (moving_pass) {
    cf* y = as_cf(rng_mt);
    for (int l = 0; l < L; ++l) {
      const cf* x = r + l * row_len;
      cf* yl = y + l * row_len;
      const float w = w_doppler[static_cast<std::size_t>(l)];
      for (std::size_t i = 0; i < used; ++i) yl[i] = (x[i] - scene[i]) * w;
    }
  }
  if (scene_alpha > 0.0) {
    // Running mean until the exponential average's weight is reached: the scene is right from
    // the second frame on instead of converging over a few time constants.
    const float a = static_cast<float>(std::max(scene_alpha, 1.0 / (scene_frames + 1)));
    for (std::size_t i = 0; i < used; ++i) scene[i] += a * (mean[i] * inv_l - scene[i]);
    ++scene_frames;
  }

  // 2./3. Clutter removal and the Doppler window, in place; then the Doppler FFTs.
  for (std::size_t i = 0; i < used; ++i) mean[i] *= params.static_clutter_removal ? inv_l : 0.0f;
  for (int l = 0; l < L; ++l) {
    cf* x = r + l * row_len;
    const float w = w_doppler[static_cast<std::size_t>(l)];
    for (std::size_t i = 0; i < used; ++i) x[i] = (x[i] - mean[i]) * w;
  }
  fftwf_execute(doppler_plan.p);
  if (moving_pass) fftwf_execute_dft(doppler_plan.p, rng_mt.get(), dop_mt.get());

  // 4. Non-coherent integration over the virtual antennas.
  const std::size_t cells = static_cast<std::size_t>(nbins) * Nd;
  auto integrate = [&](const cf* spectra, std::vector<float>& out) {
    for (std::size_t c = 0; c < cells; ++c) {
      const cf* x = spectra + c * V;
      float acc = 0.0f;
      for (int v = 0; v < V; ++v) acc += std::norm(x[v]);
      out[c] = acc;
    }
  };
  integrate(d, power);
  if (moving_pass) integrate(as_cf(dop_mt), power_mt);

  // 5. Detection, then 6.-8. per detection.
  cfar(power, false, cands);
  if (moving_pass) {
    cfar(power_mt, true, cands_mt);
    merge_moving();
  }
  const int kept = static_cast<int>(cands.size());
  if (kept > params.max_points) {
    std::nth_element(cands.begin(), cands.begin() + params.max_points, cands.end(),
                     [](const Candidate& a, const Candidate& b) { return a.power > b.power; });
    cands.resize(static_cast<std::size_t>(params.max_points));
    stats.dropped = kept - params.max_points;
    std::sort(cands.begin(), cands.end(), [](const Candidate& a, const Candidate& b) {
      return a.bin != b.bin ? a.bin < b.bin : a.doppler < b.doppler;
    });
  }
  points.clear();
  for (const Candidate& c : cands) estimate(c, points.emplace_back());
  stats.points = static_cast<int>(points.size());
}

// A cell found by both passes is reported once, from the moving pass: there its antenna values
// carry the mover alone, not the mover plus the static reflectors sharing its range bin.
void FmcwProcessor::Impl::merge_moving() {
  for (const Candidate& c : cands_mt) mt_cell[static_cast<std::size_t>(c.bin) * Nd + c.doppler] = 1;
  std::erase_if(cands, [&](const Candidate& c) {
    return mt_cell[static_cast<std::size_t>(c.bin) * Nd + c.doppler] != 0;
  });
  for (const Candidate& c : cands_mt) {
    mt_cell[static_cast<std::size_t>(c.bin) * Nd + c.doppler] = 0;
    cands.push_back(c);
  }
  stats.moving_detections = static_cast<int>(cands_mt.size());
  stats.detections = static_cast<int>(cands.size());
}

void FmcwProcessor::Impl::cfar(const std::vector<float>& pw, bool moving,
                               std::vector<Candidate>& out) {
  out.clear();
  const CfarParams& rc = params.range_cfar;
  const CfarParams& dc = params.doppler_cfar;
  const float r_scale = static_cast<float>(std::pow(10.0, rc.threshold_db / 10.0));
  const float d_scale = static_cast<float>(std::pow(10.0, dc.threshold_db / 10.0));
  auto P = [&](int b, int k) { return pw[static_cast<std::size_t>(b) * Nd + k]; };
  auto wrap = [&](int k) { return ((k % Nd) + Nd) % Nd; };

  for (int k = 0; k < Nd; ++k) {
    prefix[0] = 0.0;
    for (int b = 0; b < nbins; ++b) prefix[static_cast<std::size_t>(b) + 1] = prefix[b] + P(b, k);
    auto sum = [&](int lo, int hi) {  // bins [lo, hi] clipped to the data
      lo = std::max(lo, 0);
      hi = std::min(hi, nbins - 1);
      return hi < lo ? std::pair{0.0, 0} : std::pair{prefix[hi + 1] - prefix[lo], hi - lo + 1};
    };
    for (int b = fig.min_search_bin; b <= fig.max_search_bin; ++b) {
      const float cut = P(b, k);
      if (!(cut > 0.0f)) continue;
      // Range CFAR: cells beyond the data edge are simply not averaged (one-sided near edges).
      const auto [sl, nl] = sum(b - rc.guard_cells - rc.training_cells, b - rc.guard_cells - 1);
      const auto [sr, nr] = sum(b + rc.guard_cells + 1, b + rc.guard_cells + rc.training_cells);
      if (nl + nr == 0) continue;
      const float noise = static_cast<float>(cfar_noise(rc.mode, sl, nl, sr, nr));
      // A zero noise estimate (cells the input never filled) leaves the test undefined.
      if (!(noise > 0.0f) || !(cut > r_scale * noise)) continue;
      ++stats.range_cfar_hits;
      // Doppler CFAR at the same range bin, cyclic (Doppler wraps).
      double sd_lo = 0.0, sd_hi = 0.0;
      for (int j = dc.guard_cells + 1; j <= dc.guard_cells + dc.training_cells; ++j) {
        sd_lo += P(b, wrap(k - j));
        sd_hi += P(b, wrap(k + j));
      }
      const float noise_d = static_cast<float>(
          cfar_noise(dc.mode, sd_lo, dc.training_cells, sd_hi, dc.training_cells));
      if (!(cut > d_scale * noise_d)) continue;
      if (params.peak_grouping != PeakGrouping::kNone) {
        const bool along_range = params.peak_grouping != PeakGrouping::kDoppler;
        const bool along_doppler = params.peak_grouping != PeakGrouping::kRange;
        bool peak = true;
        for (int db = -1; db <= 1 && peak; ++db) {
          const int bb = b + db;
          if (bb < 0 || bb >= nbins || (db != 0 && !along_range)) continue;
          for (int dk = -1; dk <= 1; ++dk) {
            if (dk != 0 && !along_doppler) continue;
            if ((db != 0 || dk != 0) && P(bb, wrap(k + dk)) > cut) {
              peak = false;
              break;
            }
          }
        }
        if (!peak) continue;
      }
      out.push_back({b, k, cut, noise, moving});
    }
  }
  stats.detections = static_cast<int>(out.size());
}

void FmcwProcessor::Impl::estimate(const Candidate& c, RadarPoint& out) {
  const int b = c.bin, k = c.doppler;
  const std::vector<float>& pw = c.moving ? power_mt : power;
  auto P = [&](int bb, int kk) { return pw[static_cast<std::size_t>(bb) * Nd + ((kk + Nd) % Nd)]; };

  // Radial velocity from the Doppler bin refined by fitting the spectrum model (the moving pass
  // subtracts the scene, not the frame's own mean).
  const double k_signed = fit_doppler(pw, b, k, !c.moving && params.static_clutter_removal);
  const double v_mps = k_signed * lambda_m / (2.0 * Nd * loop_period_s);
  out.doppler = static_cast<float>(v_mps);

  // Range: D = c f_IF / (2 K) (equation (3)) with f_IF the beat frequency at the interpolated peak
  // bin less the Doppler shift 2 v / lambda the target's motion adds to it within a chirp.
  const double db = (b > 0 && b < nbins - 1) ? peak_offset(P(b - 1, k), P(b, k), P(b + 1, k)) : 0.0;
  const double f_beat = (b + db) * sample_rate_hz / Nr;
  const double f_if = f_beat - 2.0 * v_mps / lambda_m;
  out.range = static_cast<float>(kSpeedOfLight * f_if / (2.0 * slope_hz_per_s) - range_bias_m);

  // TDM-MIMO: slot s transmits s chirp periods after slot 0, i.e. s / n_slots of a loop, during
  // which the target's Doppler phase advances 2 pi k / Nd per loop: rotate it back.
  const cf* x = as_cf(c.moving ? dop_mt : dop) + (static_cast<std::size_t>(b) * Nd + k) * V;
  const double dphi = -2.0 * std::numbers::pi * k_signed / (static_cast<double>(Nd) * n_slots);
  for (int v = 0; v < V; ++v) {
    const double phi = dphi * slot_of[static_cast<std::size_t>(v)];
    z[static_cast<std::size_t>(v)] =
        x[v] * rx_comp[static_cast<std::size_t>(v)] *
        cf(static_cast<float>(std::cos(phi)), static_cast<float>(std::sin(phi)));
  }

  // Azimuth: element phase -pi g n u_x along the row (n in half wavelengths), so the FFT peaks at
  // omega = 2 pi k_a / Na = -pi g u_x.
  cf* a_in = as_cf(az_in);
  const cf* a_out = as_cf(az_out);
  std::fill(a_in, a_in + Na, cf{});
  for (int v = 0; v < V; ++v) {
    const int i = az_index[static_cast<std::size_t>(v)];
    if (i >= 0) a_in[i] = z[static_cast<std::size_t>(v)];
  }
  fftwf_execute(azimuth_plan.p);
  int ka = 0;
  float best = -1.0f;
  for (int i = 0; i < Na; ++i) {
    const float p = std::norm(a_out[i]);
    if (p > best) {
      best = p;
      ka = i;
    }
  }
  const double da =
      peak_offset(std::norm(a_out[(ka + Na - 1) % Na]), best, std::norm(a_out[(ka + 1) % Na]));
  const double ka_signed = (ka < Na / 2 ? ka : ka - Na) + da;
  const double omega_x = 2.0 * std::numbers::pi * ka_signed / Na;
  const double cos_x = -omega_x / (std::numbers::pi * g);

  // Elevation: an elevated element and the azimuth element at the same x differ only by
  // -pi g dy u_y; summing the products over the pairs averages the noise.
  double cos_y = 0.0;
  if (!elev_pairs.empty()) {
    std::complex<double> acc{};
    for (const auto& [e, a] : elev_pairs) {
      acc += std::complex<double>(z[static_cast<std::size_t>(e)]) *
             std::conj(std::complex<double>(z[static_cast<std::size_t>(a)]));
    }
    cos_y = -std::arg(acc) / (std::numbers::pi * g * elev_dy);
  }

  const Eigen::Vector3d v_R = geometry::direction_from_cosines(cos_x, cos_y);
  out.x = static_cast<float>(out.range * v_R.x());
  out.y = static_cast<float>(out.range * v_R.y());
  out.z = static_cast<float>(out.range * v_R.z());
  out.noise_db = static_cast<float>(to_db(c.noise));
  out.snr_db = static_cast<float>(to_db(static_cast<double>(c.power) / c.noise));
}

}  // namespace mmeloc::radar_driver
