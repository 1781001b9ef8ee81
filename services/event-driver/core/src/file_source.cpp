#include "mmeloc/event_driver/file_source.hpp"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <system_error>

namespace mmeloc::event_driver {
namespace {

// Enough for any real header (RAW and DAT headers are a few hundred bytes).
constexpr std::size_t kSniffBytes = 64 * 1024;

bool starts_with(std::span<const std::uint8_t> bytes, std::string_view prefix) {
  return bytes.size() >= prefix.size() &&
         std::equal(prefix.begin(), prefix.end(), bytes.begin(),
                    [](char a, std::uint8_t b) { return static_cast<std::uint8_t>(a) == b; });
}

bool mentions_raw_keys(std::span<const std::uint8_t> bytes) {
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  return starts_with(bytes, "% evt ") || starts_with(bytes, "% format ") ||
         text.find("\n% evt ") != std::string_view::npos ||
         text.find("\n% format ") != std::string_view::npos;
}

bool looks_like_text(std::span<const std::uint8_t> bytes) {
  const auto probe = bytes.first(std::min<std::size_t>(bytes.size(), 4096));
  return std::all_of(probe.begin(), probe.end(), [](std::uint8_t c) {
    return (c >= 0x20 && c <= 0x7E) || c == '\n' || c == '\r' || c == '\t';
  });
}

}  // namespace

std::string_view to_string(FileFormat format) {
  switch (format) {
    case FileFormat::kEvt3:
      return "evt3";
    case FileFormat::kEvt2:
      return "evt2";
    case FileFormat::kDat:
      return "dat";
    case FileFormat::kText:
      return "text";
  }
  return "unknown";
}

std::string_view to_string(FileOpenError error) {
  switch (error) {
    case FileOpenError::kNone:
      return "none";
    case FileOpenError::kBadOptions:
      return "bad_options";
    case FileOpenError::kUnreadable:
      return "unreadable";
    case FileOpenError::kEmpty:
      return "empty";
    case FileOpenError::kUnknownFormat:
      return "unknown_format";
    case FileOpenError::kBadHeader:
      return "bad_header";
    case FileOpenError::kNoGeometry:
      return "no_geometry";
  }
  return "unknown";
}

std::optional<FileFormat> parse_file_format(std::string_view name) {
  for (auto f : {FileFormat::kEvt3, FileFormat::kEvt2, FileFormat::kDat, FileFormat::kText}) {
    if (name == to_string(f)) return f;
  }
  return std::nullopt;
}

std::optional<Geometry> parse_geometry(std::string_view text) {
  const auto x = text.find('x');
  if (x == std::string_view::npos) return std::nullopt;
  std::uint32_t w = 0;
  std::uint32_t h = 0;
  const auto a = std::from_chars(text.data(), text.data() + x, w);
  const auto b = std::from_chars(text.data() + x + 1, text.data() + text.size(), h);
  if (a.ec != std::errc{} || a.ptr != text.data() + x || b.ec != std::errc{} ||
      b.ptr != text.data() + text.size() || w == 0 || h == 0) {
    return std::nullopt;
  }
  return Geometry{w, h};
}

const DecodeCounters& FileSource::counters() const {
  static const DecodeCounters kNone{};
  return std::visit(
      [](const auto& decoder) -> const DecodeCounters& {
        if constexpr (std::is_same_v<std::decay_t<decltype(decoder)>, std::monostate>) {
          return kNone;
        } else {
          return decoder.counters();
        }
      },
      decoder_);
}

Geometry FileSource::geometry() const {
  if (const auto* text = std::get_if<TextDecoder>(&decoder_)) return text->geometry();
  return info_.geometry;
}

std::size_t FileSource::fill() {
  if (!io_error_.empty() || !file_.is_open()) return 0;
  file_.read(reinterpret_cast<char*>(buffer_.data()), static_cast<std::streamsize>(buffer_.size()));
  const auto n = static_cast<std::size_t>(file_.gcount());
  if (file_.bad()) {
    io_error_ = "read error in " + info_.path + " after byte " +
                std::to_string(info_.data_offset + bytes_read_);
    return 0;
  }
  bytes_read_ += n;
  return n;
}

FileSource::OpenResult FileSource::open(const std::string& path, const FileSourceOptions& options) {
  OpenResult result;
  auto fail = [&](FileOpenError kind, std::string message, std::uint64_t offset = 0) {
    result.source.reset();
    result.error = path + ": " + std::move(message);
    result.kind = kind;
    result.error_offset = offset;
    return std::move(result);
  };
  using E = FileOpenError;
  if (options.chunk_bytes == 0 || options.batch_events == 0) {
    return fail(E::kBadOptions, "chunk_bytes and batch_events must be positive");
  }
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return fail(E::kUnreadable, "is a directory");
  std::unique_ptr<FileSource> src(new FileSource());
  src->info_.path = path;
  src->file_.open(path, std::ios::binary);
  if (!src->file_) return fail(E::kUnreadable, "cannot open (missing or unreadable)");
  src->file_.seekg(0, std::ios::end);
  const auto end = src->file_.tellg();
  src->file_.seekg(0, std::ios::beg);
  if (end < 0) return fail(E::kUnreadable, "cannot determine the file size");
  src->info_.file_size = static_cast<std::uint64_t>(end);
  if (src->info_.file_size == 0) return fail(E::kEmpty, "file is empty");

  std::vector<std::uint8_t> prefix(std::min<std::uint64_t>(src->info_.file_size, kSniffBytes));
  src->file_.read(reinterpret_cast<char*>(prefix.data()),
                  static_cast<std::streamsize>(prefix.size()));
  if (static_cast<std::size_t>(src->file_.gcount()) != prefix.size()) {
    return fail(E::kUnreadable, "read error");
  }

  FileSourceInfo& info = src->info_;
  const bool percent = !prefix.empty() && prefix[0] == '%';
  std::optional<FileFormat> format = options.format;
  if (!format) {
    if (percent && mentions_raw_keys(prefix)) {
      format = FileFormat::kEvt3;  // refined from the header below
    } else if (percent && looks_like_dat(prefix)) {
      format = FileFormat::kDat;
    } else if (starts_with(prefix, "% ")) {
      format = FileFormat::kEvt3;  // an old RAW header with only a system_ID, or an error
    } else if (looks_like_text(prefix)) {
      format = FileFormat::kText;
    } else {
      return fail(
          E::kUnknownFormat,
          "unrecognised format: no RAW (\"% evt\") or DAT header and not text; for a bare EVT "
          "stream give the format (evt3/evt2) and the geometry");
    }
  }

  DecoderOptions dopt;
  dopt.backwards_tolerance_us = options.backwards_tolerance_us;
  dopt.batch_events = options.batch_events;
  dopt.on_issue = options.on_issue;
  if (*format == FileFormat::kEvt3 || *format == FileFormat::kEvt2) {
    if (starts_with(prefix, "% ")) {
      auto parsed = parse_raw_header(prefix);
      if (!parsed.ok()) {
        return fail(parsed.unsupported ? E::kUnknownFormat : E::kBadHeader, parsed.error,
                    parsed.error_offset);
      }
      const FileFormat from_header =
          parsed.header->encoding == RawEncoding::kEvt3 ? FileFormat::kEvt3 : FileFormat::kEvt2;
      if (options.format && *options.format != from_header) {
        return fail(E::kBadOptions, "the RAW header says " + std::string(to_string(from_header)) +
                                        ", not " + std::string(to_string(*options.format)));
      }
      format = from_header;
      info.has_raw_header = true;
      info.data_offset = parsed.header->data_offset;
      info.geometry = parsed.header->geometry;
      info.raw_header = std::move(parsed.header);
    }
    if (options.geometry) info.geometry = *options.geometry;
    if (!info.geometry.known()) {
      return fail(
          E::kNoGeometry,
          "sensor geometry unknown (no \"% format\", \"% geometry\" or known "
          "\"% system_ID\"); give one");
    }
    if (info.geometry.width > 2048 || info.geometry.height > 2048) {
      return fail(E::kNoGeometry, "geometry exceeds the 11-bit coordinates of EVT 2.0/3.0");
    }
    dopt.geometry = info.geometry;
    dopt.base_offset = info.data_offset;
    if (*format == FileFormat::kEvt3) {
      src->decoder_.emplace<Evt3Decoder>(dopt);
    } else {
      src->decoder_.emplace<Evt2Decoder>(dopt);
    }
  } else if (*format == FileFormat::kDat) {
    auto parsed = parse_dat_header(prefix);
    if (!parsed.ok()) {
      return fail(parsed.unsupported ? E::kUnknownFormat : E::kBadHeader, parsed.error,
                  parsed.error_offset);
    }
    info.data_offset = parsed.header->data_offset;
    info.geometry = options.geometry ? *options.geometry : parsed.header->geometry;
    info.dat_header = parsed.header;
    dopt.geometry = info.geometry;
    dopt.base_offset = info.data_offset;
    src->decoder_.emplace<DatDecoder>(dopt);
  } else {
    if (options.geometry) info.geometry = *options.geometry;
    dopt.geometry = info.geometry;
    src->decoder_.emplace<TextDecoder>(dopt);
  }
  info.format = *format;

  src->file_.clear();
  src->file_.seekg(static_cast<std::streamoff>(info.data_offset), std::ios::beg);
  if (!src->file_) return fail(E::kUnreadable, "cannot seek to the data");
  src->buffer_.resize(options.chunk_bytes);
  result.source = std::move(src);
  return result;
}

}  // namespace mmeloc::event_driver
