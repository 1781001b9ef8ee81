#include "mmeloc/event_driver/raw_header.hpp"

#include <charconv>
#include <string_view>

namespace mmeloc::event_driver {
namespace {

RawHeaderResult fail(std::string message, std::size_t offset) {
  RawHeaderResult r;
  r.error = std::move(message) + " (at byte " + std::to_string(offset) + ")";
  r.error_offset = offset;
  return r;
}

// A readable header naming an encoding, version or event type that is not supported.
RawHeaderResult unsupported(std::string message, std::size_t offset) {
  RawHeaderResult r = fail(std::move(message), offset);
  r.unsupported = true;
  return r;
}

// Parses all of @p text as a decimal number in [1, max]; nullopt otherwise.
std::optional<std::uint32_t> parse_count(std::string_view text, std::uint32_t max) {
  std::uint32_t value = 0;
  const auto* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc{} || ptr != end || value == 0 || value > max) return std::nullopt;
  return value;
}

std::optional<Geometry> parse_wxh(std::string_view text) {
  const auto x = text.find('x');
  if (x == std::string_view::npos) return std::nullopt;
  const auto w = parse_count(text.substr(0, x), 1U << 20);
  const auto h = parse_count(text.substr(x + 1), 1U << 20);
  if (!w || !h) return std::nullopt;
  return Geometry{*w, *h};
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// Geometry and encoding implied by a Prophesee system id (openeb's device_system_id table).
std::optional<std::pair<RawEncoding, Geometry>> from_system_id(int id) {
  switch (id) {
    case 48:  // EVK3 Gen4.1
    case 49:  // EVK3 / EVK4 IMX636
      return std::pair{RawEncoding::kEvt3, Geometry{1280, 720}};
    case 21:  // CCAM3 Gen3
      return std::pair{RawEncoding::kEvt2, Geometry{640, 480}};
    default:
      return std::nullopt;
  }
}

}  // namespace

RawHeaderResult parse_raw_header(std::span<const std::uint8_t> bytes) {
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  if (text.size() < 2 || text[0] != '%' || text[1] != ' ') {
    return fail("no RAW header: the file does not start with \"% \"", 0);
  }
  RawHeader header;
  std::optional<RawEncoding> by_format;
  std::optional<RawEncoding> by_evt;
  std::optional<Geometry> geometry_by_format;
  std::optional<Geometry> geometry_by_geometry;
  std::size_t evt_line = 0;

  std::size_t pos = 0;
  while (pos + 1 < text.size() && text[pos] == '%' && text[pos + 1] == ' ') {
    if (pos >= kMaxRawHeaderBytes) {
      return fail("RAW header longer than " + std::to_string(kMaxRawHeaderBytes) + " bytes", pos);
    }
    const std::size_t line_start = pos;
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) {
      return fail("RAW header line without a line end (truncated header?)", line_start);
    }
    std::string_view line = text.substr(pos + 2, nl - pos - 2);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    for (std::size_t i = 0; i < line.size(); ++i) {
      const auto c = static_cast<unsigned char>(line[i]);
      if ((c < 0x20 || c > 0x7E) && c != '\t') {
        return fail("garbage in RAW header: non-text byte " + std::to_string(c), pos + 2 + i);
      }
    }
    pos = nl + 1;
    line = trim(line);
    const auto space = line.find(' ');
    const std::string_view key = line.substr(0, space);
    const std::string_view value =
        space == std::string_view::npos ? std::string_view{} : trim(line.substr(space + 1));
    if (key == "end" && value.empty()) {
      header.has_end_marker = true;
      break;
    }
    header.fields.emplace_back(std::string(key), std::string(value));

    if (key == "format") {
      const auto semi = value.find(';');
      const std::string_view name = value.substr(0, semi);
      if (name == "EVT3") {
        by_format = RawEncoding::kEvt3;
      } else if (name == "EVT2") {
        by_format = RawEncoding::kEvt2;
      } else {
        return unsupported(
            "unsupported RAW format \"" + std::string(name) + "\" (EVT3 and EVT2 are)", line_start);
      }
      std::optional<std::uint32_t> width;
      std::optional<std::uint32_t> height;
      std::string_view rest =
          semi == std::string_view::npos ? std::string_view{} : value.substr(semi + 1);
      while (!rest.empty()) {
        const auto next = rest.find(';');
        const std::string_view item = rest.substr(0, next);
        rest = next == std::string_view::npos ? std::string_view{} : rest.substr(next + 1);
        const auto eq = item.find('=');
        if (eq == std::string_view::npos) continue;
        const std::string_view k = item.substr(0, eq);
        if (k != "width" && k != "height") continue;
        const auto v = parse_count(item.substr(eq + 1), 1U << 20);
        if (!v) {
          return fail("bad " + std::string(k) + " in \"% format " + std::string(value) + "\"",
                      line_start);
        }
        (k == "width" ? width : height) = v;
      }
      if (width && height) geometry_by_format = Geometry{*width, *height};
    } else if (key == "evt") {
      evt_line = line_start;
      if (value == "3.0") {
        by_evt = RawEncoding::kEvt3;
      } else if (value == "2.0") {
        by_evt = RawEncoding::kEvt2;
      } else {
        return unsupported(
            "unsupported RAW encoding \"% evt " + std::string(value) + "\" (3.0 and 2.0 are)",
            line_start);
      }
    } else if (key == "geometry") {
      geometry_by_geometry = parse_wxh(value);
      if (!geometry_by_geometry) {
        return fail("bad \"% geometry " + std::string(value) + "\" (expected WxH)", line_start);
      }
    } else if (key == "system_ID") {
      int id = 0;
      const auto* end = value.data() + value.size();
      const auto [ptr, ec] = std::from_chars(value.data(), end, id);
      if (ec != std::errc{} || ptr != end) {
        return fail("bad \"% system_ID " + std::string(value) + "\"", line_start);
      }
      header.system_id = id;
    }
  }
  header.data_offset = pos;

  const auto by_system = header.system_id ? from_system_id(*header.system_id) : std::nullopt;
  if (by_format && by_evt && *by_format != *by_evt) {
    return fail("\"% evt\" contradicts \"% format\"", evt_line);
  }
  if (by_format) {
    header.encoding = *by_format;
  } else if (by_evt) {
    header.encoding = *by_evt;
  } else if (by_system) {
    header.encoding = by_system->first;
  } else {
    return fail(
        "RAW header names no encoding (no \"% evt\", \"% format\" or known \"% system_ID\")", 0);
  }
  if (geometry_by_format) {
    header.geometry = *geometry_by_format;
  } else if (geometry_by_geometry) {
    header.geometry = *geometry_by_geometry;
  } else if (by_system) {
    header.geometry = by_system->second;
  }
  if (header.geometry.width > 2048 || header.geometry.height > 2048) {
    return fail("geometry " + std::to_string(header.geometry.width) + "x" +
                    std::to_string(header.geometry.height) +
                    " exceeds the 11-bit coordinates of EVT 2.0/3.0",
                0);
  }
  RawHeaderResult result;
  result.header = std::move(header);
  return result;
}

std::string make_raw_header(RawEncoding encoding, Geometry geometry,
                            const std::vector<std::pair<std::string, std::string>>& extra) {
  const bool evt3 = encoding == RawEncoding::kEvt3;
  const std::string w = std::to_string(geometry.width);
  const std::string h = std::to_string(geometry.height);
  std::string out;
  out += evt3 ? "% evt 3.0\n" : "% evt 2.0\n";
  out +=
      std::string("% format ") + (evt3 ? "EVT3" : "EVT2") + ";height=" + h + ";width=" + w + "\n";
  out += "% geometry " + w + "x" + h + "\n";
  for (const auto& [key, value] : extra) out += "% " + key + " " + value + "\n";
  out += "% end\n";
  return out;
}

}  // namespace mmeloc::event_driver
