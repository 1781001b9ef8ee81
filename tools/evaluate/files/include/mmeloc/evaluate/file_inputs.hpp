#pragma once
/// @file
/// Readers of the files the file-based evaluation (run_files.hpp) takes from a pad, DDS-free:
///  - IMU CSV (read_imu_csv): header line `t_ns,ax,ay,az,gx,gy,gz,qw,qx,qy,qz`, then one sample
///    per line: t_ns [ns, pad clock, integer, strictly increasing], specific force a [m/s^2] and
///    body rate g [rad/s] in the drone body frame D, orientation q_WD (W <- D, unit length within
///    1e-3, normalised) from the flight controller, or the four q fields empty when it gives
///    none (GAJO then propagates with the gyro). Blank lines and lines starting with `#` are
///    skipped; write_imu_csv writes the same form.
///  - ground truth, TUM (read_truth_tum): `timestamp tx ty tz qx qy qz qw`, seconds on the pad
///    clock, the drone body origin in the pad frame W (evaluation::read_tum's rules).
///  - events (EventFileInput): any file event_driver::FileSource reads (EVT 3.0 / EVT 2.0 RAW,
///    DAT, text `t x y p`), cut into slices by event_driver::EventSlicer as the event-driver node
///    does, each event put into its slice as the node's EventPacket carries it.
///  - radar (RadarFileInput): a TI UART TLV capture (UartTlvParser) or a DCA1000 raw `.bin`
///    through the host FMCW chain (Dca1000Source), with the .cfg the capture was made with.
/// Every time offset is added to the file's own stamps to put them on the pad clock.
/// Bad input throws InputFileError: what was wrong, the file, its line or byte offset, and what
/// was expected.

#include <cstdint>
#include <deque>
#include <fstream>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "mmeloc/evaluation/trajectory.hpp"
#include "mmeloc/event_driver/event.hpp"
#include "mmeloc/event_driver/file_source.hpp"
#include "mmeloc/optimizer/types.hpp"
#include "mmeloc/radar_driver/chirp_config.hpp"
#include "mmeloc/radar_driver/dca1000_source.hpp"
#include "mmeloc/radar_driver/radar_frame.hpp"
#include "mmeloc/radar_driver/uart_tlv_parser.hpp"

namespace mmeloc::evaluate {

/// A file that cannot be used as given; what() is one line "<file>:<line or byte N>: ...".
class InputFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr std::string_view kImuCsvHeader = "t_ns,ax,ay,az,gx,gy,gz,qw,qx,qy,qz";

/// Reads an IMU CSV file; `offset_ns` is added to every stamp. Throws InputFileError naming the
/// file and line (a missing or different header, a field count other than 11, a field that is not
/// a number, a stamp not increasing, a quaternion partly given or not unit length).
std::vector<optimizer::ImuSample> read_imu_csv(const std::string& file, std::int64_t offset_ns = 0);
/// Same, from a stream; `name` is used in error messages.
std::vector<optimizer::ImuSample> read_imu_csv(std::istream& in, const std::string& name,
                                               std::int64_t offset_ns = 0);
/// Writes samples in the form read_imu_csv reads (header included), numbers to 17 digits.
void write_imu_csv(std::ostream& out, std::span<const optimizer::ImuSample> samples);

/// Reads a TUM trajectory as ground truth, `offset_ns` added to every stamp. Throws
/// InputFileError (file and line, from evaluation::read_tum), also for a file without a pose.
evaluation::Trajectory read_truth_tum(const std::string& file, std::int64_t offset_ns = 0);

struct EventFileOptions {
  std::string path;
  std::int64_t offset_us = 0;    ///< [us] added to every event's time
  std::int64_t slice_us = 1000;  ///< [us] the event driver's slice (event_driver.yaml slice_us)
  std::optional<event_driver::Geometry> geometry;  ///< overrides / supplies the sensor size
  /// Decode defects (corrupt words, events outside the sensor) are errors unless allowed: then
  /// they are counted (counters()) and decoding goes on, as the event-driver node does.
  bool allow_decode_issues = false;
};

/// An event file, sliced.
class EventFileInput {
 public:
  using SliceFn = std::function<void(std::int64_t begin_us, std::int64_t end_us,
                                     std::span<const event_driver::Event> events)>;
  /// Opens the file; throws InputFileError (why, with the byte offset) when it cannot be read.
  explicit EventFileInput(const EventFileOptions& options);
  ~EventFileInput();
  /// Decodes the whole file into slices (time order, empty slices included, the last one when it
  /// holds events); `on_slice` returns false to stop. Throws InputFileError on a read error or,
  /// unless allowed, the first decode defect (its kind and byte offset or line).
  void play(const std::function<bool(std::int64_t, std::int64_t,
                                     std::span<const event_driver::Event>)>& on_slice);
  const event_driver::FileSourceInfo& info() const;
  const event_driver::DecodeCounters& counters() const;
  std::uint64_t late_events() const { return late_events_; }

 private:
  EventFileOptions options_;
  std::unique_ptr<event_driver::FileSource> file_;
  std::optional<event_driver::IssueEvent> first_issue_;
  std::uint64_t late_events_ = 0;
};

enum class RadarFileKind { kUart, kDca1000 };

struct RadarFileOptions {
  RadarFileKind kind = RadarFileKind::kUart;
  std::string path;       ///< UART capture, or DCA1000 `.bin`
  std::string chirp_cfg;  ///< the TI .cfg of the capture (frame period; DCA1000: layout, chain)
  std::string processing = "config/radar/processing_default.yaml";  ///< DCA1000: host chain
  geometry::RadarAntennaGeometry antennas;  ///< DCA1000: from the calibration
  std::int64_t offset_ns = 0;               ///< [ns] added to every scan stamp
  /// UART parse errors are errors unless allowed: then the packet is skipped and counted, as the
  /// radar-driver node does.
  bool allow_parse_errors = false;
};

/// A radar capture as stamped scans. Stamps: neither format has a pad-clock time, so a frame is
/// stamped offset + frame number x the .cfg's frame period. DCA1000: as the radar-driver node
/// stamps it (Dca1000Source: frame index x period). UART: the node stamps live frames on arrival;
/// a capture file has no arrival time, so the sensor's frameNumber is used (it counts frames).
class RadarFileInput {
 public:
  /// Opens the capture and reads its .cfg; throws InputFileError (or the .cfg's error).
  explicit RadarFileInput(const RadarFileOptions& options);
  ~RadarFileInput();
  /// The next scan in stream order (stamp_ns on the pad clock); false at the end. Throws
  /// InputFileError on a parse error (unless allowed) or a frame number that goes back.
  bool next(radar_driver::RadarFrame& frame);
  std::int64_t period_ns() const { return period_ns_; }
  std::uint64_t parse_errors() const { return parse_errors_; }

 private:
  bool fill_uart();
  RadarFileOptions options_;
  radar_driver::ChirpConfig chirp_;
  std::int64_t period_ns_ = 0;
  std::unique_ptr<radar_driver::Dca1000Source> dca_;
  std::unique_ptr<radar_driver::UartTlvParser> parser_;
  std::ifstream uart_;
  std::vector<std::uint8_t> buffer_;
  std::deque<radar_driver::RadarFrame> frames_;
  std::optional<radar_driver::UartParseError> first_error_;
  std::uint64_t parse_errors_ = 0;
  bool uart_done_ = false;
  bool have_last_ = false;
  std::uint32_t last_frame_number_ = 0;
};

}  // namespace mmeloc::evaluate
