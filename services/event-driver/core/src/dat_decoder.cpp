#include "mmeloc/event_driver/dat_decoder.hpp"

#include <charconv>
#include <string_view>

namespace mmeloc::event_driver {
namespace {

DatHeaderResult fail(std::string message, std::size_t offset) {
  DatHeaderResult r;
  r.error = std::move(message) + " (at byte " + std::to_string(offset) + ")";
  r.error_offset = offset;
  return r;
}

// A readable header naming an encoding, version or event type that is not supported.
DatHeaderResult unsupported(std::string message, std::size_t offset) {
  DatHeaderResult r = fail(std::move(message), offset);
  r.unsupported = true;
  return r;
}

std::string_view as_text(std::span<const std::uint8_t> bytes) {
  return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
}

std::optional<std::uint32_t> parse_uint(std::string_view s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\r' || s.back() == '\t'))
    s.remove_suffix(1);
  std::uint32_t v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

}  // namespace

bool looks_like_dat(std::span<const std::uint8_t> bytes) {
  const std::string_view text = as_text(bytes.first(std::min<std::size_t>(bytes.size(), 4096)));
  if (text.size() < 2 || text[0] != '%') return false;
  return text.find("% Version") != std::string_view::npos ||
         text.find("Data file containing") != std::string_view::npos;
}

DatHeaderResult parse_dat_header(std::span<const std::uint8_t> bytes) {
  const std::string_view text = as_text(bytes);
  if (text.empty() || text[0] != '%') return fail("no DAT header: no '%' line at the start", 0);
  DatHeader header;
  std::optional<std::uint32_t> width;
  std::optional<std::uint32_t> height;
  std::size_t pos = 0;
  while (pos < text.size() && text[pos] == '%') {
    if (pos >= 64 * 1024) return fail("DAT header longer than 64 KiB", pos);
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) return fail("DAT header line without a line end", pos);
    std::string_view line = text.substr(pos, nl - pos);
    for (std::size_t i = 0; i < line.size(); ++i) {
      const auto c = static_cast<unsigned char>(line[i]);
      if ((c < 0x20 || c > 0x7E) && c != '\t' && c != '\r') {
        return fail("garbage in DAT header: non-text byte " + std::to_string(c), pos + i);
      }
    }
    line.remove_prefix(1);
    while (!line.empty() && line.front() == ' ') line.remove_prefix(1);
    const auto space = line.find(' ');
    const std::string_view key = line.substr(0, space);
    const std::string_view value =
        space == std::string_view::npos ? std::string_view{} : line.substr(space + 1);
    if (key == "Version") {
      const auto v = parse_uint(value);
      if (!v) return fail("bad DAT \"% Version\" line", pos);
      header.version = static_cast<int>(*v);
    } else if (key == "Width") {
      width = parse_uint(value);
    } else if (key == "Height") {
      height = parse_uint(value);
    }
    pos = nl + 1;
  }
  if (header.version != 2) {
    return unsupported("unsupported DAT version " + std::to_string(header.version) + " (only 2 is)",
                       0);
  }
  if (pos + 2 > text.size()) return fail("DAT file ends before the event type and size", pos);
  header.event_type = bytes[pos];
  header.event_size = bytes[pos + 1];
  if (header.event_type != 0 && header.event_type != 12) {
    return unsupported("unsupported DAT event type " + std::to_string(header.event_type) +
                           " (CD types 0 and 12 are)",
                       pos);
  }
  if (header.event_size != 8) {
    return unsupported(
        "unsupported DAT event size " + std::to_string(header.event_size) + " (8 is)", pos + 1);
  }
  if (width && height && *width > 0 && *height > 0 && *width <= 16384 && *height <= 16384) {
    header.geometry = Geometry{*width, *height};
  }
  header.data_offset = pos + 2;
  DatHeaderResult r;
  r.header = header;
  return r;
}

}  // namespace mmeloc::event_driver
