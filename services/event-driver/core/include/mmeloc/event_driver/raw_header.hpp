/// @file
/// Parser of the ASCII header of Prophesee RAW files (`% key value` lines).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "mmeloc/event_driver/event.hpp"

namespace mmeloc::event_driver {

/// Encodings of the binary part of a RAW file.
enum class RawEncoding : std::uint8_t { kEvt3, kEvt2 };

/// What a RAW header says about the stream that follows it.
struct RawHeader {
  RawEncoding encoding = RawEncoding::kEvt3;
  /// Sensor size; unknown (0x0) when neither `% format`, `% geometry` nor a known `% system_ID`
  /// gives it (the caller must then supply one).
  Geometry geometry{};
  std::size_t data_offset = 0;   ///< [byte] first byte of the event stream
  bool has_end_marker = false;   ///< a `% end` line closed the header
  std::optional<int> system_id;  ///< value of `% system_ID`, if present
  /// Every `% key value` line in file order (value without the line end), for display.
  std::vector<std::pair<std::string, std::string>> fields;
};

/// Outcome of parse_raw_header(): the header, or a message and the byte offset it refers to.
struct RawHeaderResult {
  std::optional<RawHeader> header;  ///< set on success
  std::string error;                ///< set on failure: what is wrong and where
  std::size_t error_offset = 0;     ///< [byte] offset of the offending line
  bool unsupported = false;         ///< the header is readable but names an unsupported encoding
  [[nodiscard]] bool ok() const { return header.has_value(); }
};

/// [byte] Headers longer than this are rejected: a real one is a few hundred bytes, and the bound
/// keeps a file without line breaks from being read into memory whole.
inline constexpr std::size_t kMaxRawHeaderBytes = 64 * 1024;

/// Parses the header at the start of @p bytes (the first bytes of the file, at least
/// kMaxRawHeaderBytes of them or the whole file if shorter). Lines of the form `% key value\n`
/// (an optional '\r' before '\n' is dropped) make up the header; it ends after a `% end` line or
/// before the first line not starting with "% ". The encoding comes from `% format` (EVT3 / EVT2
/// with optional `;height=H;width=W`) or `% evt` (3.0 / 2.0), the geometry from `% format`, then
/// `% geometry WxH`, then `% system_ID` (48, 49 -> 1280x720 EVT 3.0; 21 -> 640x480 EVT 2.0).
/// Never throws; a missing or garbled header, an unknown or contradictory encoding, or a malformed
/// geometry give an error naming the offset.
[[nodiscard]] RawHeaderResult parse_raw_header(std::span<const std::uint8_t> bytes);

/// Text of a header that parse_raw_header() reads back: `% evt 3.0`,
/// `% format EVT3;height=H;width=W`, `% geometry WxH`, any @p extra lines (`key value`), `% end`.
[[nodiscard]] std::string make_raw_header(
    RawEncoding encoding, Geometry geometry,
    const std::vector<std::pair<std::string, std::string>>& extra = {});

}  // namespace mmeloc::event_driver
