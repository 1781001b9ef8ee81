#include "mmeloc/evaluate/file_inputs.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <istream>
#include <ostream>
#include <sstream>

#include "mmeloc/event_driver/event_slicer.hpp"
#include "mmeloc/radar_driver/fmcw_processor.hpp"

namespace mmeloc::evaluate {
namespace {

namespace ed = mmeloc::event_driver;
namespace rd = mmeloc::radar_driver;

std::string trim(std::string_view s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string_view::npos) return {};
  const auto b = s.find_last_not_of(" \t\r");
  return std::string(s.substr(a, b - a + 1));
}

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> out;
  std::size_t from = 0;
  while (true) {
    const auto comma = line.find(',', from);
    out.push_back(trim(std::string_view(line).substr(
        from, comma == std::string::npos ? std::string::npos : comma - from)));
    if (comma == std::string::npos) break;
    from = comma + 1;
  }
  return out;
}

std::optional<double> parse_double(const std::string& s) {
  if (s.empty()) return std::nullopt;
  double v = 0.0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || p != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<std::int64_t> parse_int64(const std::string& s) {
  if (s.empty()) return std::nullopt;
  std::int64_t v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || p != s.data() + s.size()) return std::nullopt;
  return v;
}

}  // namespace

std::vector<optimizer::ImuSample> read_imu_csv(std::istream& in, const std::string& name,
                                               std::int64_t offset_ns) {
  static constexpr const char* kNames[11] = {"t_ns", "ax", "ay", "az", "gx", "gy",
                                             "gz",   "qw", "qx", "qy", "qz"};
  std::vector<optimizer::ImuSample> out;
  std::string line;
  int line_no = 0;
  bool header = false;
  auto fail = [&](const std::string& why) {
    throw InputFileError(name + ":" + std::to_string(line_no) + ": " + why);
  };
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    if (!header) {
      std::string compact;
      for (const char c : t) {
        if (c != ' ' && c != '\t') compact += c;
      }
      if (compact != kImuCsvHeader) {
        fail("expected the header line '" + std::string(kImuCsvHeader) + "', got '" + t + "'");
      }
      header = true;
      continue;
    }
    const std::vector<std::string> f = split_commas(t);
    if (f.size() != 11) {
      fail("expected 11 comma-separated fields '" + std::string(kImuCsvHeader) + "', got " +
           std::to_string(f.size()));
    }
    optimizer::ImuSample s;
    const auto stamp = parse_int64(f[0]);
    if (!stamp) fail("field 't_ns': expected an integer [ns], got '" + f[0] + "'");
    s.stamp_ns = *stamp + offset_ns;
    double v[10];
    for (int k = 1; k <= 6; ++k) {
      const auto x = parse_double(f[static_cast<std::size_t>(k)]);
      if (!x) {
        fail(std::string("field '") + kNames[k] + "': expected a finite number, got '" +
             f[static_cast<std::size_t>(k)] + "'");
      }
      v[k - 1] = *x;
    }
    s.accel = {v[0], v[1], v[2]};
    s.gyro = {v[3], v[4], v[5]};
    int empty_q = 0;
    for (int k = 7; k <= 10; ++k) empty_q += f[static_cast<std::size_t>(k)].empty() ? 1 : 0;
    if (empty_q != 4) {
      if (empty_q != 0) fail("fields 'qw,qx,qy,qz': expected all four or none, got some empty");
      for (int k = 7; k <= 10; ++k) {
        const auto x = parse_double(f[static_cast<std::size_t>(k)]);
        if (!x) {
          fail(std::string("field '") + kNames[k] + "': expected a finite number, got '" +
               f[static_cast<std::size_t>(k)] + "'");
        }
        v[k - 1] = *x;
      }
      const Eigen::Quaterniond q(v[6], v[7], v[8], v[9]);
      const double n = q.norm();
      if (std::abs(n - 1.0) > 1e-3) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.6g", n);
        fail(std::string("quaternion q_WD is not unit length (|q| = ") + buf +
             ", expected 1 within 1e-3)");
      }
      s.q_WD = q.normalized();
    }
    if (!out.empty() && s.stamp_ns <= out.back().stamp_ns) {
      fail("t_ns " + f[0] + " not after the previous sample's (stamps must increase)");
    }
    out.push_back(s);
  }
  if (!header) {
    line_no = std::max(line_no, 1);
    fail("empty: expected the header line '" + std::string(kImuCsvHeader) + "'");
  }
  return out;
}

std::vector<optimizer::ImuSample> read_imu_csv(const std::string& file, std::int64_t offset_ns) {
  std::ifstream in(file);
  if (!in) throw InputFileError(file + ": cannot open the IMU CSV file");
  return read_imu_csv(in, file, offset_ns);
}

void write_imu_csv(std::ostream& out, std::span<const optimizer::ImuSample> samples) {
  out << kImuCsvHeader << '\n';
  char buf[512];
  for (const auto& s : samples) {
    int n = std::snprintf(buf, sizeof buf, "%lld,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g",
                          static_cast<long long>(s.stamp_ns), s.accel.x(), s.accel.y(), s.accel.z(),
                          s.gyro.x(), s.gyro.y(), s.gyro.z());
    out.write(buf, n);
    if (s.q_WD) {
      n = std::snprintf(buf, sizeof buf, ",%.17g,%.17g,%.17g,%.17g\n", s.q_WD->w(), s.q_WD->x(),
                        s.q_WD->y(), s.q_WD->z());
      out.write(buf, n);
    } else {
      out << ",,,,\n";
    }
  }
}

evaluation::Trajectory read_truth_tum(const std::string& file, std::int64_t offset_ns) {
  evaluation::Trajectory t;
  try {
    t = evaluation::read_tum(file);
  } catch (const std::runtime_error& e) {
    throw InputFileError(std::string(e.what()) + " (ground truth, TUM)");
  }
  if (t.empty()) {
    throw InputFileError(file + ": no pose: expected TUM lines 'timestamp tx ty tz qx qy qz qw'");
  }
  for (auto& s : t) s.stamp_ns += offset_ns;
  return t;
}

// ---- events ----

EventFileInput::EventFileInput(const EventFileOptions& options) : options_(options) {
  if (options_.slice_us <= 0) throw std::invalid_argument("slice_us must be positive");
  ed::FileSourceOptions fo;
  fo.geometry = options_.geometry;
  fo.on_issue = [this](const ed::IssueEvent& issue) {
    if (!first_issue_) first_issue_ = issue;
  };
  auto opened = ed::FileSource::open(options_.path, fo);
  if (!opened.source) {
    throw InputFileError(options_.path + ": byte " + std::to_string(opened.error_offset) + ": " +
                         std::string(ed::to_string(opened.kind)) + ": " + opened.error +
                         " (expected an event file: EVT 3.0 / EVT 2.0 RAW, DAT or text 't x y p')");
  }
  file_ = std::move(opened.source);
}

EventFileInput::~EventFileInput() = default;

const ed::FileSourceInfo& EventFileInput::info() const { return file_->info(); }
const ed::DecodeCounters& EventFileInput::counters() const { return file_->counters(); }

void EventFileInput::play(
    const std::function<bool(std::int64_t, std::int64_t, std::span<const ed::Event>)>& on_slice) {
  bool stopped = false;
  std::vector<ed::Event> carried;
  ed::EventSlicer slicer(options_.slice_us,
                         [&](std::int64_t b, std::int64_t e, std::span<const ed::Event> ev) {
                           if (stopped) return;
                           // As the node's EventPacket carries it: an event stamped before its
                           // slice (late) is put at the slice's start (event_driver to_msg, tracker
                           // from_msg).
                           carried.assign(ev.begin(), ev.end());
                           for (auto& x : carried) {
                             if (x.t_us < b) {
                               x.t_us = b;
                               ++late_events_;
                             }
                           }
                           if (!on_slice(b, e, carried)) stopped = true;
                         });
  // The offset is applied before slicing, so slices are cut on the pad clock.
  struct OffsetSink {
    ed::EventSlicer& slicer;
    std::int64_t offset_us;
    std::vector<ed::Event> shifted;
    void on_events(std::span<const ed::Event> batch) {
      if (offset_us == 0) {
        slicer.on_events(batch);
        return;
      }
      shifted.assign(batch.begin(), batch.end());
      for (auto& e : shifted) e.t_us += offset_us;
      slicer.on_events(shifted);
    }
    void on_trigger(const ed::TriggerEvent& t) { slicer.on_trigger(t); }
  } sink{slicer, options_.offset_us, {}};
  auto check = [&] {
    if (!file_->io_error().empty()) {
      throw InputFileError(options_.path + ": " + file_->io_error());
    }
    if (first_issue_ && !options_.allow_decode_issues) {
      const auto& i = *first_issue_;
      const std::string where =
          i.line > 0 ? "line " + std::to_string(i.line) : "byte " + std::to_string(i.byte_offset);
      throw InputFileError(
          options_.path + ": " + where + ": decode defect '" + std::string(ed::to_string(i.kind)) +
          "' (expected well-formed events inside the sensor's " +
          std::to_string(file_->geometry().width) + "x" + std::to_string(file_->geometry().height) +
          " pixels; allow defects to count and skip them)");
    }
  };
  while (!stopped && file_->read_chunk(sink)) check();
  check();
  if (!stopped) slicer.flush();
}

// ---- radar ----

RadarFileInput::RadarFileInput(const RadarFileOptions& options)
    : options_(options), chirp_(rd::load_chirp_config(options.chirp_cfg)) {
  period_ns_ = static_cast<std::int64_t>(std::llround(chirp_.frame_period_s * 1e9));
  if (options_.kind == RadarFileKind::kDca1000) {
    // FFTW plans by estimate: a measured plan is chosen by timing and rounds differently from
    // run to run (1e-8 m), and the evaluation's figures are to repeat exactly.
    rd::ProcessingParams processing = rd::load_processing_params(options_.processing);
    processing.fft_planning = rd::FftPlanning::kEstimate;
    try {
      dca_ = std::make_unique<rd::Dca1000Source>(options_.path, chirp_, options_.antennas,
                                                 processing);
    } catch (const rd::Dca1000Error& e) {
      throw InputFileError(options_.path + ": " + e.what() + " (expected a DCA1000 raw capture " +
                           "of whole frames of " + rd::dca1000_layout(chirp_).describe() +
                           ", from " + options_.chirp_cfg + ")");
    }
    return;
  }
  uart_.open(options_.path, std::ios::binary);
  if (!uart_) throw InputFileError(options_.path + ": cannot open the UART capture");
  buffer_.resize(std::size_t{1} << 16);
  parser_ =
      std::make_unique<rd::UartTlvParser>([this](const rd::RadarFrame& f) { frames_.push_back(f); },
                                          [this](const rd::UartParseError& e) {
                                            ++parse_errors_;
                                            if (!first_error_) first_error_ = e;
                                          });
}

RadarFileInput::~RadarFileInput() = default;

bool RadarFileInput::fill_uart() {
  while (frames_.empty() && !uart_done_) {
    uart_.read(reinterpret_cast<char*>(buffer_.data()),
               static_cast<std::streamsize>(buffer_.size()));
    const auto n = static_cast<std::size_t>(uart_.gcount());
    if (n > 0) parser_->feed({buffer_.data(), n});
    if (!uart_) {
      if (!uart_.eof()) throw InputFileError(options_.path + ": read error");
      parser_->finish();
      uart_done_ = true;
    }
    if (first_error_ && !options_.allow_parse_errors) {
      const auto& e = *first_error_;
      throw InputFileError(options_.path + ": byte " + std::to_string(e.offset) + ": UART " +
                           rd::to_string(e.kind) + ": " + e.detail +
                           " (expected TI mmWave SDK 3.x TLV packets; allow parse errors to " +
                           "skip them)");
    }
  }
  return !frames_.empty();
}

bool RadarFileInput::next(rd::RadarFrame& frame) {
  if (dca_) {
    if (!dca_->next(frame)) return false;
    frame.stamp_ns += options_.offset_ns;
    return true;
  }
  if (!fill_uart()) return false;
  frame = std::move(frames_.front());
  frames_.pop_front();
  if (have_last_ && frame.frame_number <= last_frame_number_) {
    throw InputFileError(options_.path + ": frame number " + std::to_string(frame.frame_number) +
                         " after " + std::to_string(last_frame_number_) +
                         " (expected increasing frame numbers: the stamps come from them; a "
                         "sensor restart needs a capture of its own)");
  }
  have_last_ = true;
  last_frame_number_ = frame.frame_number;
  frame.stamp_ns = options_.offset_ns + static_cast<std::int64_t>(frame.frame_number) * period_ns_;
  return true;
}

}  // namespace mmeloc::evaluate
