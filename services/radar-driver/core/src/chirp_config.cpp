#include "mmeloc/radar_driver/chirp_config.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <utility>

namespace mmeloc::radar_driver {

namespace {

constexpr int kMaxChirpIdx = 511;  // the front end's chirp table holds 512 entries

std::string fmt_num(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

// One command line split into its words, checking arguments as they are read. Every failed check
// adds an error naming the line, the command, the argument's position and name.
class Line {
 public:
  Line(int number, std::string_view cmd, std::vector<std::string_view> args,
       std::vector<CfgError>& errors)
      : number_(number), cmd_(cmd), args_(std::move(args)), errors_(errors) {}

  int number() const { return number_; }
  bool ok() const { return ok_; }
  std::size_t size() const { return args_.size(); }

  void error(const std::string& message) {
    errors_.push_back({number_, std::string(cmd_) + ": " + message});
    ok_ = false;
  }

  /// Checks the argument count; false (with an error) if it is outside [min, max].
  bool count(std::size_t min, std::size_t max) {
    if (args_.size() >= min && args_.size() <= max) return true;
    const std::string want =
        min == max ? std::to_string(min) : std::to_string(min) + " to " + std::to_string(max);
    error("takes " + want + " argument" + (max == 1 ? "" : "s") + ", got " +
          std::to_string(args_.size()));
    return false;
  }

  long long integer(std::size_t k, const char* name, long long lo, long long hi) {
    const std::string_view a = args_[k];
    long long v = 0;
    const auto [end, ec] = std::from_chars(a.data(), a.data() + a.size(), v);
    if (ec != std::errc() || end != a.data() + a.size()) {
      arg_error(k, name, "'" + std::string(a) + "' is not an integer");
      return lo;
    }
    if (v < lo || v > hi) {
      arg_error(
          k, name,
          std::to_string(v) + " outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
      return lo;
    }
    return v;
  }

  double real(std::size_t k, const char* name, double lo, double hi) {
    const std::string_view a = args_[k];
    double v = 0.0;
    const auto [end, ec] = std::from_chars(a.data(), a.data() + a.size(), v);
    if (ec != std::errc() || end != a.data() + a.size() || !std::isfinite(v)) {
      arg_error(k, name, "'" + std::string(a) + "' is not a number");
      return lo;
    }
    if (v < lo || v > hi) {
      arg_error(k, name, fmt_num(v) + " outside [" + fmt_num(lo) + ", " + fmt_num(hi) + "]");
      return lo;
    }
    return v;
  }

  bool flag(std::size_t k, const char* name) { return integer(k, name, 0, 1) != 0; }

 private:
  void arg_error(std::size_t k, const char* name, const std::string& what) {
    error("argument " + std::to_string(k + 1) + " (" + name + ") " + what);
  }

  int number_;
  std::string_view cmd_;
  std::vector<std::string_view> args_;
  std::vector<CfgError>& errors_;
  bool ok_ = true;
};

std::vector<std::string_view> split_words(std::string_view s) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    std::size_t j = i;
    while (j < s.size() && s[j] != ' ' && s[j] != '\t') ++j;
    if (j > i) words.push_back(s.substr(i, j - i));
    i = j;
  }
  return words;
}

// Calls f(line_number, words) for every line that is not blank or a '%' comment.
template <typename F>
void for_each_command(std::string_view text, F&& f) {
  int line = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    std::string_view s = text.substr(pos, nl == std::string_view::npos ? text.npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++line;
    while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) {
      s.remove_suffix(1);
    }
    std::vector<std::string_view> words = split_words(s);
    if (words.empty() || words.front().front() == '%') continue;
    f(line, std::move(words));
  }
}

struct ChannelCfg {
  unsigned rx = 0, tx = 0;
  int line = 0;
};
struct AdcCfg {
  int bits = 2, fmt = 1;  // adcCfg: 0 real, 1 complex1x, 2 complex2x
  int line = 0;
};
struct AdcbufCfg {
  int fmt = 0;  // adcbufCfg: 0 complex, 1 real
  int line = 0;
};

// Parse state between flushCfg commands.
struct State {
  std::optional<ChannelCfg> channel;
  std::optional<AdcCfg> adc;
  std::optional<AdcbufCfg> adcbuf;
  std::optional<int> dfe_line;
  std::vector<ProfileCfg> profiles;
  std::vector<ChirpCfg> chirps;
  std::optional<FrameCfg> frame;
  DemoSettings demo;
  std::vector<std::string> warnings;
};

template <typename T>
bool once(Line& l, const std::optional<T>& slot) {
  if (slot) {
    l.error("given twice (first on line " + std::to_string(slot->line) +
            ") without flushCfg in between");
    return false;
  }
  return true;
}

void parse_profile(Line& l, State& st) {
  if (!l.count(14, 14)) return;
  ProfileCfg p;
  p.line = l.number();
  p.profile_id = static_cast<int>(l.integer(0, "profileId", 0, 3));
  p.start_frequency_ghz = l.real(1, "startFreq [GHz]", 1.0, 100.0);
  p.idle_time_us = l.real(2, "idleTime [us]", 0.0, 5242.87);
  p.adc_start_time_us = l.real(3, "adcStartTime [us]", 0.0, 4095.0);
  p.ramp_end_time_us = l.real(4, "rampEndTime [us]", 0.0, 5242.87);
  p.tx_out_power_backoff = static_cast<int>(l.integer(5, "txOutPower", 0, 255));
  p.tx_phase_shifter = static_cast<int>(l.integer(6, "txPhaseShifter", 0, 255));
  p.freq_slope_mhz_per_us = l.real(7, "freqSlopeConst [MHz/us]", -300.0, 300.0);
  p.tx_start_time_us = l.real(8, "txStartTime [us]", -40.0, 40.0);
  p.num_adc_samples = static_cast<int>(l.integer(9, "numAdcSamples", 2, 2048));
  p.dig_out_sample_rate_ksps = l.real(10, "digOutSampleRate [ksps]", 1.0, 25000.0);
  p.hpf_corner_freq1 = static_cast<int>(l.integer(11, "hpfCornerFreq1", 0, 3));
  p.hpf_corner_freq2 = static_cast<int>(l.integer(12, "hpfCornerFreq2", 0, 3));
  p.rx_gain = static_cast<int>(l.integer(13, "rxGain", 0, 255));
  if (!l.ok()) return;
  for (const ProfileCfg& q : st.profiles) {
    if (q.profile_id == p.profile_id) {
      l.error("profile " + std::to_string(p.profile_id) + " already defined on line " +
              std::to_string(q.line));
      return;
    }
  }
  if (p.freq_slope_mhz_per_us <= 0.0) {
    l.error("argument 8 (freqSlopeConst [MHz/us]) must be positive, got " +
            fmt_num(p.freq_slope_mhz_per_us));
    return;
  }
  // The two mmWave bands: 76-81 GHz (xWR18xx) and 60-64 GHz (xWR68xx). The whole ramp must stay
  // inside the band it starts in.
  const double f0 = p.start_frequency_ghz;
  const double f1 = f0 + p.freq_slope_mhz_per_us * p.ramp_end_time_us * 1e-3;
  double band_hi = 0.0;
  if (f0 >= 76.0 && f0 < 81.0) band_hi = 81.0;
  if (f0 >= 60.0 && f0 < 64.0) band_hi = 64.0;
  if (band_hi == 0.0) {
    l.error("argument 2 (startFreq [GHz]) " + fmt_num(f0) +
            " is in neither the 60-64 nor the 76-81 GHz band");
    return;
  }
  if (f1 > band_hi + 1e-9) {
    l.error("the ramp ends at " + fmt_num(f1) + " GHz (startFreq + slope x rampEndTime), past " +
            fmt_num(band_hi) + " GHz");
    return;
  }
  const double adc_end_us =
      p.adc_start_time_us + p.num_adc_samples / p.dig_out_sample_rate_ksps * 1e3;
  if (adc_end_us > p.ramp_end_time_us + 1e-9) {
    l.error("ADC sampling ends at " + fmt_num(adc_end_us) +
            " us (adcStartTime + numAdcSamples / digOutSampleRate), after rampEndTime " +
            fmt_num(p.ramp_end_time_us) + " us");
    return;
  }
  st.profiles.push_back(p);
}

void parse_chirp(Line& l, State& st) {
  if (!l.count(8, 8)) return;
  ChirpCfg c;
  c.line = l.number();
  c.start_idx = static_cast<int>(l.integer(0, "startIdx", 0, kMaxChirpIdx));
  c.end_idx = static_cast<int>(l.integer(1, "endIdx", 0, kMaxChirpIdx));
  c.profile_id = static_cast<int>(l.integer(2, "profileId", 0, 3));
  c.start_freq_var_mhz = l.real(3, "startFreqVar [MHz]", -1e4, 1e4);
  c.freq_slope_var_khz_per_us = l.real(4, "freqSlopeVar [kHz/us]", -1e4, 1e4);
  c.idle_time_var_us = l.real(5, "idleTimeVar [us]", -1e4, 1e4);
  c.adc_start_time_var_us = l.real(6, "adcStartTimeVar [us]", -1e4, 1e4);
  c.tx_mask = static_cast<unsigned>(l.integer(7, "txEnableMask", 1, 7));
  if (!l.ok()) return;
  if (c.start_idx > c.end_idx) {
    l.error("startIdx " + std::to_string(c.start_idx) + " after endIdx " +
            std::to_string(c.end_idx));
    return;
  }
  if (std::popcount(c.tx_mask) != 1) {
    l.error("txEnableMask " + std::to_string(c.tx_mask) +
            " transmits on several TX at once: only one TX per chirp (TDM-MIMO) is supported");
    return;
  }
  if (c.start_freq_var_mhz != 0.0 || c.freq_slope_var_khz_per_us != 0.0 ||
      c.idle_time_var_us != 0.0 || c.adc_start_time_var_us != 0.0) {
    st.warnings.push_back("line " + std::to_string(c.line) +
                          ": chirpCfg varies the profile; the host chain assumes identical chirps");
  }
  st.chirps.push_back(c);
}

void parse_frame(Line& l, State& st) {
  if (!once(l, st.frame) || !l.count(7, 7)) return;
  FrameCfg f;
  f.line = l.number();
  f.chirp_start_idx = static_cast<int>(l.integer(0, "chirpStartIdx", 0, kMaxChirpIdx));
  f.chirp_end_idx = static_cast<int>(l.integer(1, "chirpEndIdx", 0, kMaxChirpIdx));
  f.num_loops = static_cast<int>(l.integer(2, "numLoops", 1, 255));
  f.num_frames = static_cast<int>(l.integer(3, "numFrames", 0, 65535));
  f.frame_period_ms = l.real(4, "framePeriodicity [ms]", 0.001, 1342.0);
  f.trigger_select = static_cast<int>(l.integer(5, "triggerSelect", 1, 2));
  f.trigger_delay_ms = l.real(6, "frameTriggerDelay [ms]", 0.0, 100.0);
  if (!l.ok()) return;
  if (f.chirp_start_idx > f.chirp_end_idx) {
    l.error("chirpStartIdx " + std::to_string(f.chirp_start_idx) + " after chirpEndIdx " +
            std::to_string(f.chirp_end_idx));
    return;
  }
  st.frame = f;
}

void parse_cfar(Line& l, State& st) {
  if (!l.count(9, 9)) return;
  CfarCfg c;
  l.integer(0, "subFrameIdx", -1, 3);
  c.proc_direction = static_cast<int>(l.integer(1, "procDirection", 0, 1));
  c.average_mode = static_cast<int>(l.integer(2, "averageMode", 0, 2));
  c.window_length = static_cast<int>(l.integer(3, "winLen", 1, 64));
  c.guard_length = static_cast<int>(l.integer(4, "guardLen", 0, 64));
  c.noise_divisor_shift = static_cast<int>(l.integer(5, "noiseDiv", 0, 16));
  c.cyclic_mode = static_cast<int>(l.integer(6, "cyclicMode", 0, 1));
  c.threshold_db = l.real(7, "thresholdScale [dB]", 0.0, 100.0);
  c.peak_grouping = l.flag(8, "peakGroupingEn");
  if (l.ok()) st.demo.cfar.push_back(c);
}

}  // namespace

int ChirpConfig::num_rx() const { return std::popcount(rx_mask); }

std::vector<int> ChirpConfig::rx_channels() const {
  std::vector<int> out;
  for (int k = 0; k < 32; ++k) {
    if (rx_mask & (1u << k)) out.push_back(k);
  }
  return out;
}

double ChirpConfig::max_range_m() const {
  return kSpeedOfLight * max_if_frequency_hz() / (2.0 * slope_hz_per_s);
}

double ChirpConfig::centre_frequency_hz() const {
  return start_frequency_hz + slope_hz_per_s * (adc_start_time_s + 0.5 * adc_sampling_time_s());
}

double ChirpConfig::doppler_resolution_mps() const {
  return wavelength_m() / (2.0 * num_loops * loop_period_s());
}

std::string CfgError::to_string() const {
  return (line > 0 ? "line " + std::to_string(line) : std::string("cfg")) + ": " + message;
}

ChirpConfigError::ChirpConfigError(const std::string& file, std::vector<CfgError> errors)
    : std::runtime_error([&] {
        if (errors.empty()) return file + ": invalid chirp configuration";
        std::string s =
            file + ":" + std::to_string(errors.front().line) + ": " + errors.front().message;
        if (errors.size() > 1) {
          s += " (and " + std::to_string(errors.size() - 1) + " more error" +
               (errors.size() > 2 ? "s)" : ")");
        }
        return s;
      }()),
      errors_(std::move(errors)) {}

std::vector<CfgCommandLine> cfg_command_lines(std::string_view text) {
  std::vector<CfgCommandLine> out;
  for_each_command(text, [&](int line, std::vector<std::string_view> words) {
    std::string s;
    for (std::string_view w : words) {
      if (!s.empty()) s += ' ';
      s += w;
    }
    out.push_back({line, std::move(s)});
  });
  return out;
}

ChirpConfigParse parse_chirp_config(std::string_view text) {
  ChirpConfigParse result;
  std::vector<CfgError>& errors = result.errors;
  State st;

  for_each_command(text, [&](int number, std::vector<std::string_view> words) {
    const std::string_view cmd = words.front();
    words.erase(words.begin());
    Line l(number, cmd, std::move(words), errors);

    if (cmd == "sensorStop" || cmd == "flushCfg") {
      if (l.count(0, 0) && cmd == "flushCfg") st = State{};
    } else if (cmd == "sensorStart") {
      if (l.count(0, 1) && l.size() == 1) l.flag(0, "reconfigure");
    } else if (cmd == "dfeDataOutputMode") {
      if (!l.count(1, 1)) return;
      const auto mode = l.integer(0, "modeType", 1, 3);
      if (l.ok() && mode != 1) {
        l.error("mode " + std::to_string(mode) +
                " (continuous / advanced frame) is not supported: use 1 (frame mode)");
      }
      st.dfe_line = number;
    } else if (cmd == "channelCfg") {
      if (!once(l, st.channel) || !l.count(3, 3)) return;
      ChannelCfg c;
      c.line = number;
      c.rx = static_cast<unsigned>(l.integer(0, "rxChannelEn", 1, 15));
      c.tx = static_cast<unsigned>(l.integer(1, "txChannelEn", 1, 7));
      l.integer(2, "cascading", 0, 0);
      if (l.ok()) st.channel = c;
    } else if (cmd == "adcCfg") {
      if (!once(l, st.adc) || !l.count(2, 2)) return;
      AdcCfg a;
      a.line = number;
      a.bits = static_cast<int>(l.integer(0, "numADCBits", 0, 2));
      a.fmt = static_cast<int>(l.integer(1, "adcOutputFmt", 0, 2));
      if (l.ok()) st.adc = a;
    } else if (cmd == "adcbufCfg") {
      if (!once(l, st.adcbuf) || !l.count(5, 5)) return;
      AdcbufCfg a;
      a.line = number;
      l.integer(0, "subFrameIdx", -1, 3);
      a.fmt = static_cast<int>(l.integer(1, "adcOutputFmt", 0, 1));
      l.flag(2, "SampleSwap");
      l.flag(3, "ChanInterleave");
      l.integer(4, "ChirpThreshold", 0, 8);
      if (l.ok()) st.adcbuf = a;
    } else if (cmd == "profileCfg") {
      parse_profile(l, st);
    } else if (cmd == "chirpCfg") {
      parse_chirp(l, st);
    } else if (cmd == "frameCfg") {
      parse_frame(l, st);
    } else if (cmd == "lowPower") {
      if (!l.count(2, 2)) return;
      l.integer(0, "dontCare", 0, 0);
      st.demo.low_power = l.flag(1, "adcMode");
    } else if (cmd == "guiMonitor") {
      if (!l.count(7, 7)) return;
      l.integer(0, "subFrameIdx", -1, 3);
      st.demo.gui_detected_objects_mode = static_cast<int>(l.integer(1, "detectedObjects", 0, 2));
      st.demo.gui_detected_objects = st.demo.gui_detected_objects_mode != 0;
      st.demo.gui_range_profile = l.flag(2, "logMagRange");
      st.demo.gui_noise_profile = l.flag(3, "noiseProfile");
      st.demo.gui_azimuth_heatmap = l.flag(4, "rangeAzimuthHeatMap");
      st.demo.gui_range_doppler_heatmap = l.flag(5, "rangeDopplerHeatMap");
      st.demo.gui_stats = l.flag(6, "statsInfo");
    } else if (cmd == "cfarCfg") {
      parse_cfar(l, st);
    } else if (cmd == "multiObjBeamForming") {
      if (!l.count(3, 3)) return;
      l.integer(0, "subFrameIdx", -1, 3);
      st.demo.multi_obj_beamforming = l.flag(1, "enabled");
      st.demo.multi_obj_beamforming_threshold = l.real(2, "threshold", 0.0, 1.0);
    } else if (cmd == "clutterRemoval") {
      if (!l.count(2, 2)) return;
      l.integer(0, "subFrameIdx", -1, 3);
      st.demo.clutter_removal = l.flag(1, "enabled");
    } else if (cmd == "calibDcRangeSig") {
      if (!l.count(5, 5)) return;
      l.integer(0, "subFrameIdx", -1, 3);
      st.demo.calib_dc_range_sig = l.flag(1, "enabled");
      l.integer(2, "negativeBinIdx", -256, 0);
      l.integer(3, "positiveBinIdx", 0, 256);
      l.integer(4, "numAvg", 1, 1024);
    } else if (cmd == "extendedMaxVelocity") {
      if (!l.count(2, 2)) return;
      l.integer(0, "subFrameIdx", -1, 3);
      st.demo.extended_max_velocity = l.flag(1, "enabled");
    } else if (cmd == "compRangeBiasAndRxChanPhase") {
      // rangeBias, then (re, im) for each virtual antenna: 8 (2 TX devices) or 12 (3 TX).
      if (l.size() != 17 && l.size() != 25) {
        l.error("takes 17 or 25 arguments (rangeBias, then re im per virtual antenna), got " +
                std::to_string(l.size()));
        return;
      }
      st.demo.range_bias_m = l.real(0, "rangeBias [m]", -10.0, 10.0);
      st.demo.rx_phase_comp_re_im.clear();
      for (std::size_t k = 1; k < l.size(); ++k) {
        st.demo.rx_phase_comp_re_im.push_back(l.real(k, k % 2 ? "re" : "im", -2.0, 2.0));
      }
    } else if (cmd == "measureRangeBiasAndRxChanPhase") {
      if (!l.count(3, 3)) return;
      l.flag(0, "enabled");
      l.real(1, "targetDistance [m]", 0.0, 100.0);
      l.real(2, "searchWin [m]", 0.0, 100.0);
    } else if (cmd == "aoaFovCfg") {
      if (!l.count(5, 5)) return;
      l.integer(0, "subFrameIdx", -1, 3);
      st.demo.aoa_fov_deg[0] = l.real(1, "minAzimuthDeg", -90.0, 90.0);
      st.demo.aoa_fov_deg[1] = l.real(2, "maxAzimuthDeg", -90.0, 90.0);
      st.demo.aoa_fov_deg[2] = l.real(3, "minElevationDeg", -90.0, 90.0);
      st.demo.aoa_fov_deg[3] = l.real(4, "maxElevationDeg", -90.0, 90.0);
      if (l.ok() && (st.demo.aoa_fov_deg[0] > st.demo.aoa_fov_deg[1] ||
                     st.demo.aoa_fov_deg[2] > st.demo.aoa_fov_deg[3])) {
        l.error("minimum angle above maximum");
      }
    } else if (cmd == "cfarFovCfg") {
      if (!l.count(4, 4)) return;
      l.integer(0, "subFrameIdx", -1, 3);
      l.integer(1, "procDirection", 0, 1);
      const double lo = l.real(2, "min (m or m/s)", -1000.0, 1000.0);
      const double hi = l.real(3, "max (m or m/s)", -1000.0, 1000.0);
      if (l.ok() && lo > hi) l.error("min " + fmt_num(lo) + " above max " + fmt_num(hi));
    } else if (cmd == "CQRxSatMonitor") {
      if (!l.count(5, 5)) return;
      l.integer(0, "profile", 0, 3);
      l.integer(1, "satMonSel", 0, 3);
      l.integer(2, "priSliceDuration", 0, 65535);
      l.integer(3, "numSlices", 0, 127);
      l.integer(4, "rxChanMask", 0, 15);
    } else if (cmd == "CQSigImgMonitor") {
      if (!l.count(3, 3)) return;
      l.integer(0, "profile", 0, 3);
      l.integer(1, "numSlices", 0, 127);
      l.integer(2, "numSamplePerSlice", 0, 255);
    } else if (cmd == "analogMonitor") {
      if (!l.count(2, 2)) return;
      l.flag(0, "rxSaturation");
      l.flag(1, "sigImgBand");
    } else if (cmd == "lvdsStreamCfg") {
      if (!l.count(4, 4)) return;
      l.integer(0, "subFrameIdx", -1, 3);
      l.flag(1, "enableHeader");
      l.integer(2, "dataFmt", 0, 4);
      l.flag(3, "enableSW");
    } else if (cmd == "bpmCfg") {
      if (!l.count(4, 4)) return;
      l.integer(0, "subFrameIdx", -1, 3);
      st.demo.bpm = l.flag(1, "enabled");
      l.integer(2, "chirp0Idx", 0, kMaxChirpIdx);
      l.integer(3, "chirp1Idx", 0, kMaxChirpIdx);
      if (l.ok() && st.demo.bpm) l.error("BPM-MIMO is not supported (use TDM-MIMO)");
    } else if (cmd == "calibData") {
      if (!l.count(3, 3)) return;
      l.flag(0, "saveEnable");
      l.flag(1, "restoreEnable");
      l.integer(2, "flashOffset", 0, 0x7FFFFFFF);
    } else {
      l.error("unknown command");
    }
  });

  // --- Consistency between commands ---
  auto missing = [&](bool have, const char* cmd) {
    if (!have) errors.push_back({0, std::string("missing ") + cmd});
  };
  missing(st.channel.has_value(), "channelCfg");
  missing(st.adc.has_value(), "adcCfg");
  missing(!st.profiles.empty(), "profileCfg");
  missing(!st.chirps.empty(), "chirpCfg");
  missing(st.frame.has_value(), "frameCfg");

  if (st.adc && st.adcbuf) {
    const bool adc_real = st.adc->fmt == 0;
    const bool buf_real = st.adcbuf->fmt == 1;
    if (adc_real != buf_real) {
      errors.push_back({st.adcbuf->line,
                        std::string("adcbufCfg: adcOutputFmt ") + (buf_real ? "real" : "complex") +
                            " disagrees with adcCfg on line " + std::to_string(st.adc->line) +
                            " (" + (adc_real ? "real" : "complex") + ")"});
    }
  }
  for (const ChirpCfg& c : st.chirps) {
    const bool have_profile =
        std::any_of(st.profiles.begin(), st.profiles.end(),
                    [&](const ProfileCfg& p) { return p.profile_id == c.profile_id; });
    if (!have_profile && !st.profiles.empty()) {
      errors.push_back({c.line, "chirpCfg: profile " + std::to_string(c.profile_id) +
                                    " is not defined by any profileCfg"});
    }
    if (st.channel && (c.tx_mask & ~st.channel->tx) != 0) {
      errors.push_back({c.line, "chirpCfg: txEnableMask " + std::to_string(c.tx_mask) +
                                    " uses a TX not enabled by channelCfg on line " +
                                    std::to_string(st.channel->line) + " (txChannelEn " +
                                    std::to_string(st.channel->tx) + ")"});
    }
  }

  std::vector<int> tx_order;
  const ProfileCfg* profile = nullptr;
  if (st.frame) {
    const FrameCfg& f = *st.frame;
    for (int idx = f.chirp_start_idx; idx <= f.chirp_end_idx; ++idx) {
      const ChirpCfg* def = nullptr;
      for (const ChirpCfg& c : st.chirps) {
        if (idx < c.start_idx || idx > c.end_idx) continue;
        if (def != nullptr) {
          errors.push_back({c.line, "chirpCfg: chirp " + std::to_string(idx) +
                                        " already defined on line " + std::to_string(def->line)});
        } else {
          def = &c;
        }
      }
      if (def == nullptr) {
        errors.push_back(
            {f.line, "frameCfg: chirp " + std::to_string(idx) + " is not defined by any chirpCfg"});
        continue;
      }
      tx_order.push_back(std::countr_zero(def->tx_mask));
      for (const ProfileCfg& p : st.profiles) {
        if (p.profile_id != def->profile_id) continue;
        if (profile == nullptr) {
          profile = &p;
        } else if (profile->profile_id != p.profile_id) {
          errors.push_back({def->line, "chirpCfg: the frame mixes profiles " +
                                           std::to_string(profile->profile_id) + " and " +
                                           std::to_string(p.profile_id) +
                                           "; one profile per frame is supported"});
        }
      }
    }
  }

  if (errors.empty() && profile != nullptr && st.frame && st.channel && st.adc) {
    ChirpConfig cfg;
    const ProfileCfg& p = *profile;
    cfg.start_frequency_hz = p.start_frequency_ghz * 1e9;
    cfg.slope_hz_per_s = p.freq_slope_mhz_per_us * 1e12;
    cfg.idle_time_s = p.idle_time_us * 1e-6;
    cfg.adc_start_time_s = p.adc_start_time_us * 1e-6;
    cfg.ramp_end_time_s = p.ramp_end_time_us * 1e-6;
    cfg.num_adc_samples = p.num_adc_samples;
    cfg.sample_rate_hz = p.dig_out_sample_rate_ksps * 1e3;
    cfg.complex_adc = st.adc->fmt != 0;
    cfg.tx_order = tx_order;
    cfg.num_loops = st.frame->num_loops;
    cfg.frame_period_s = st.frame->frame_period_ms * 1e-3;
    cfg.rx_mask = st.channel->rx;
    cfg.tx_mask = st.channel->tx;
    cfg.range_bias_m = st.demo.range_bias_m;
    if (cfg.active_frame_time_s() > cfg.frame_period_s * (1.0 + 1e-9)) {
      errors.push_back({st.frame->line, "frameCfg: framePeriodicity " +
                                            fmt_num(st.frame->frame_period_ms) +
                                            " ms is shorter than the frame's chirps (" +
                                            fmt_num(cfg.active_frame_time_s() * 1e3) + " ms)"});
    }
    const std::size_t virt = static_cast<std::size_t>(cfg.num_virtual_antennas());
    if (!st.demo.rx_phase_comp_re_im.empty() && st.demo.rx_phase_comp_re_im.size() < 2 * virt) {
      errors.push_back({0, "compRangeBiasAndRxChanPhase gives " +
                               std::to_string(st.demo.rx_phase_comp_re_im.size() / 2) +
                               " antenna phases for " + std::to_string(virt) +
                               " virtual antennas"});
    }
    cfg.profiles = std::move(st.profiles);
    cfg.chirps = std::move(st.chirps);
    cfg.frame = st.frame;
    cfg.demo = std::move(st.demo);
    cfg.warnings = std::move(st.warnings);
    if (errors.empty()) result.config = std::move(cfg);
  }
  return result;
}

ChirpConfig load_chirp_config(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ChirpConfigError(file, {{0, "cannot be read"}});
  std::ostringstream ss;
  ss << in.rdbuf();
  ChirpConfigParse parsed = parse_chirp_config(ss.str());
  if (!parsed.ok()) throw ChirpConfigError(file, std::move(parsed.errors));
  return std::move(*parsed.config);
}

}  // namespace mmeloc::radar_driver
