/// @file
/// Encoders that turn events back into EVT 3.0 (the EVK4's format, for saving simulated runs so
/// they replay through the same decoder as real recordings) and EVT 2.0 (for tests and benchmarks).
#pragma once

#include <cstdint>
#include <fstream>
#include <span>
#include <string>
#include <vector>

#include "mmeloc/event_driver/event.hpp"

namespace mmeloc::event_driver {

/// Streaming EVT 3.0 encoder. Events must come in non-decreasing time; the encoder emits
/// TIME_HIGH / TIME_LOW when the time changes, ADDR_Y when the row changes, and for a run of
/// consecutive events with the same time, row and polarity and increasing x a VECT_BASE_X followed
/// by VECT_12 / VECT_8 masks (a lone event is an ADDR_X). Input order is kept exactly, so
/// Evt3Decoder returns the very sequence that was encoded.
///
/// Time: the stream starts at TIME_HIGH 0 and every 24-bit wrap is written as a TIME_HIGH 4095
/// followed by TIME_HIGH 0, the drop the decoder recognises as a wrap; times of any size
/// (>= 0) therefore decode to the same value, at a cost of two words per 16.8 s of silence.
class Evt3Encoder {
 public:
  /// @throws std::invalid_argument unless 0 < width, height <= 2048.
  explicit Evt3Encoder(Geometry geometry);

  /// Appends the words for @p events and @p triggers (each sorted by time), merged by time; a
  /// trigger goes before events of the same time.
  /// @throws std::invalid_argument on a negative or decreasing time, a coordinate outside the
  /// geometry, a polarity other than 0/1, a trigger id above 15 or value other than 0/1.
  void encode(std::span<const Event> events, std::span<const TriggerEvent> triggers,
              std::vector<std::uint8_t>& out);
  void encode(std::span<const Event> events, std::vector<std::uint8_t>& out) {
    encode(events, {}, out);
  }
  [[nodiscard]] Geometry geometry() const { return geometry_; }

 private:
  void put(std::uint16_t word, std::vector<std::uint8_t>& out);
  void advance_time(std::int64_t t_us, std::vector<std::uint8_t>& out);
  void check_time(std::int64_t t_us);
  void encode_run(std::span<const Event> run, std::vector<std::uint8_t>& out);

  Geometry geometry_;
  std::int64_t last_t_us_ = 0;
  std::int64_t time_high_ = -1;  // absolute TIME_HIGH count (t >> 12) last written; -1 = none
  std::int32_t time_low_ = -1;   // TIME_LOW last written since that TIME_HIGH; -1 = none
  std::int32_t y_ = -1;          // ADDR_Y last written; -1 = none
};

/// Streaming EVT 2.0 encoder: one CD word per event, a TIME_HIGH when t >> 6 changes, wraps of the
/// 34-bit clock written as TIME_HIGH 0x0FFFFFFF then 0. Same preconditions as Evt3Encoder
/// (trigger ids up to 31).
class Evt2Encoder {
 public:
  explicit Evt2Encoder(Geometry geometry);
  void encode(std::span<const Event> events, std::span<const TriggerEvent> triggers,
              std::vector<std::uint8_t>& out);
  void encode(std::span<const Event> events, std::vector<std::uint8_t>& out) {
    encode(events, {}, out);
  }

 private:
  void put(std::uint32_t word, std::vector<std::uint8_t>& out);
  void advance_time(std::int64_t t_us, std::vector<std::uint8_t>& out);
  void check_time(std::int64_t t_us);

  Geometry geometry_;
  std::int64_t last_t_us_ = 0;
  std::int64_t time_high_ = -1;  // absolute t >> 6 last written
};

/// Writes an EVT 3.0 RAW file (header from make_raw_header() + stream) incrementally, so a run of
/// any length can be saved with bounded memory.
class Evt3FileWriter {
 public:
  /// @throws std::runtime_error if @p path cannot be created; std::invalid_argument on geometry.
  Evt3FileWriter(const std::string& path, Geometry geometry);
  /// Same preconditions as Evt3Encoder::encode. @throws std::runtime_error on a write failure.
  void write(std::span<const Event> events, std::span<const TriggerEvent> triggers = {});
  /// Flushes and closes; @throws std::runtime_error on failure. Also called by the destructor
  /// (which swallows errors: call close() to see them).
  void close();
  ~Evt3FileWriter();
  Evt3FileWriter(const Evt3FileWriter&) = delete;
  Evt3FileWriter& operator=(const Evt3FileWriter&) = delete;

 private:
  std::string path_;
  std::ofstream file_;
  Evt3Encoder encoder_;
  std::vector<std::uint8_t> buffer_;
};

/// One-shot helper: the whole recording into an EVT 3.0 RAW file.
void write_evt3_file(const std::string& path, Geometry geometry, std::span<const Event> events,
                     std::span<const TriggerEvent> triggers = {});

}  // namespace mmeloc::event_driver
