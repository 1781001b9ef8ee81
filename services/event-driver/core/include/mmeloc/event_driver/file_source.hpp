/// @file
/// Opens any supported event file (EVT 3.0 / EVT 2.0 RAW, bare EVT streams, legacy DAT, text),
/// recognised by its content, and decodes it chunk by chunk into a caller's sink.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "mmeloc/event_driver/dat_decoder.hpp"
#include "mmeloc/event_driver/decode_counters.hpp"
#include "mmeloc/event_driver/decoder_options.hpp"
#include "mmeloc/event_driver/event.hpp"
#include "mmeloc/event_driver/evt2_decoder.hpp"
#include "mmeloc/event_driver/evt3_decoder.hpp"
#include "mmeloc/event_driver/raw_header.hpp"
#include "mmeloc/event_driver/text_decoder.hpp"

namespace mmeloc::event_driver {

/// Encodings a FileSource reads.
enum class FileFormat : std::uint8_t { kEvt3, kEvt2, kDat, kText };

/// "evt3", "evt2", "dat", "text".
[[nodiscard]] std::string_view to_string(FileFormat format);
/// Inverse of to_string(); nullopt for anything else.
[[nodiscard]] std::optional<FileFormat> parse_file_format(std::string_view name);
/// Parses "WxH" (e.g. "1280x720"); nullopt unless both are positive integers.
[[nodiscard]] std::optional<Geometry> parse_geometry(std::string_view text);

/// Why a file could not be opened (FileSource::OpenResult::kind).
enum class FileOpenError : std::uint8_t {
  kNone,
  kBadOptions,      ///< chunk or batch size of zero
  kUnreadable,      ///< missing, a directory, unreadable, or a read error in the header
  kEmpty,           ///< no bytes at all
  kUnknownFormat,   ///< neither RAW, DAT nor text, or a header naming an unsupported encoding
  kBadHeader,       ///< a RAW or DAT header that is garbled, truncated or contradictory
  kNoGeometry,      ///< EVT data without a usable sensor size
};
/// Stable snake_case name: "bad_options", "unreadable", "empty", "unknown_format", "bad_header",
/// "no_geometry" ("none" for kNone).
[[nodiscard]] std::string_view to_string(FileOpenError error);
inline constexpr std::array kFileOpenErrors{
    FileOpenError::kBadOptions,    FileOpenError::kUnreadable, FileOpenError::kEmpty,
    FileOpenError::kUnknownFormat, FileOpenError::kBadHeader,  FileOpenError::kNoGeometry};

/// How to open a file.
struct FileSourceOptions {
  /// Forces the encoding. Needed only for bare EVT streams (no RAW header); a RAW header, if
  /// present, is still read and must agree.
  std::optional<FileFormat> format;
  /// Overrides the file's geometry (or supplies it for bare streams and DAT/text files).
  std::optional<Geometry> geometry;
  std::size_t chunk_bytes = std::size_t{1} << 20;  ///< [byte] read and decoded per read_chunk()
  std::int64_t backwards_tolerance_us = kDefaultBackwardsToleranceUs;  ///< [us]
  std::size_t batch_events = 8192;                                     ///< events per sink call
  /// Told of every decode defect as it is counted, with its file offset (may be empty).
  IssueObserver on_issue;
};

/// What was found when the file was opened.
struct FileSourceInfo {
  std::string path;
  FileFormat format = FileFormat::kEvt3;
  Geometry geometry{};          ///< in force for the bounds check (unknown: none)
  bool has_raw_header = false;  ///< EVT formats: a `% ` header preceded the stream
  std::size_t data_offset = 0;  ///< [byte] first byte of the event data
  std::uint64_t file_size = 0;  ///< [byte]
  std::optional<RawHeader> raw_header;
  std::optional<DatHeader> dat_header;
};

/// Chunked reader of one event file. Memory is bounded by one chunk plus one event batch.
class FileSource {
 public:
  struct OpenResult {
    std::unique_ptr<FileSource> source;  ///< null on failure
    std::string error;                   ///< why it could not be opened (with a byte offset)
    FileOpenError kind = FileOpenError::kNone;  ///< set on failure
    std::uint64_t error_offset = 0;             ///< [byte] where the defect is, if in the file
  };

  /// Opens @p path, identifies the format (RAW `% evt`/`% format` header, DAT header, text, or
  /// the forced format) and prepares its decoder. Never throws on file contents.
  [[nodiscard]] static OpenResult open(const std::string& path,
                                       const FileSourceOptions& options = {});

  /// Reads and decodes the next chunk into @p sink. Returns false once the file is exhausted;
  /// that last call has flushed every event and counted a truncated trailing word.
  template <EventSink S>
  bool read_chunk(S& sink);
  /// Decodes the rest of the file.
  template <EventSink S>
  void read_all(S& sink) {
    while (read_chunk(sink)) {
    }
  }

  [[nodiscard]] const FileSourceInfo& info() const { return info_; }
  [[nodiscard]] const DecodeCounters& counters() const;
  /// Geometry in force: info().geometry, or for text files one named by a `# geometry` comment.
  [[nodiscard]] Geometry geometry() const;
  /// Non-empty if reading failed before the end of the file (decoding stops there).
  [[nodiscard]] const std::string& io_error() const { return io_error_; }
  /// [byte] Data bytes decoded so far (the header excluded).
  [[nodiscard]] std::uint64_t bytes_read() const { return bytes_read_; }

 private:
  FileSource() = default;
  // Reads up to one chunk into buffer_; returns the byte count (0 at the end or on error).
  std::size_t fill();

  FileSourceInfo info_;
  std::ifstream file_;
  std::vector<std::uint8_t> buffer_;
  std::variant<std::monostate, Evt3Decoder, Evt2Decoder, DatDecoder, TextDecoder> decoder_;
  std::string io_error_;
  std::uint64_t bytes_read_ = 0;
  bool done_ = false;
};

template <EventSink S>
bool FileSource::read_chunk(S& sink) {
  if (done_) return false;
  const std::size_t n = fill();
  std::visit(
      [&](auto& decoder) {
        if constexpr (!std::is_same_v<std::decay_t<decltype(decoder)>, std::monostate>) {
          if (n > 0) decoder.decode(buffer_.data(), n, sink);
          if (n == 0) decoder.finish(sink);
        }
      },
      decoder_);
  if (n == 0) done_ = true;
  return !done_;
}

}  // namespace mmeloc::event_driver
