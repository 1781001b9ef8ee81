#include "mmeloc/event_driver/text_decoder.hpp"

#include <array>
#include <charconv>

namespace mmeloc::event_driver {

TextDecoder::TextDecoder(const DecoderOptions& options) : options_(options) {
  counters_.observer = options.on_issue;
  if (options.batch_events == 0) throw std::invalid_argument("TextDecoder: batch_events is 0");
  batch_.reserve(options.batch_events);
}

void TextDecoder::parse_line(std::string_view line, std::uint64_t offset,
                             std::uint64_t line_number) {
  auto is_sep = [](char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r'; };
  std::size_t i = 0;
  while (i < line.size() && is_sep(line[i])) ++i;
  if (i == line.size()) return;  // blank
  if (line[i] == '#') {
    // "# geometry WxH" before any event names the sensor, when nobody else did.
    constexpr std::string_view kKey = "geometry";
    std::string_view rest = line.substr(i + 1);
    while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
    if (!started_ && !options_.geometry.known() && rest.substr(0, kKey.size()) == kKey) {
      rest.remove_prefix(kKey.size());
      while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
      while (!rest.empty() && (rest.back() == ' ' || rest.back() == '\r')) rest.remove_suffix(1);
      const auto xpos = rest.find('x');
      std::uint32_t w = 0;
      std::uint32_t h = 0;
      if (xpos != std::string_view::npos) {
        const auto a = std::from_chars(rest.data(), rest.data() + xpos, w);
        const auto b = std::from_chars(rest.data() + xpos + 1, rest.data() + rest.size(), h);
        if (a.ec == std::errc{} && a.ptr == rest.data() + xpos && b.ec == std::errc{} &&
            b.ptr == rest.data() + rest.size() && w > 0 && h > 0 && w <= 65536 && h <= 65536) {
          options_.geometry = Geometry{w, h};
        }
      }
    }
    return;
  }
  std::array<std::int64_t, 4> v{};
  std::size_t n = 0;
  while (i < line.size()) {
    if (n == v.size()) {
      counters_.record(DecodeIssue::kMalformedLine, offset, 1, line_number);
      return;
    }
    const auto [ptr, ec] = std::from_chars(line.data() + i, line.data() + line.size(), v[n]);
    const auto used = static_cast<std::size_t>(ptr - line.data());
    if (ec != std::errc{} || (used < line.size() && !is_sep(line[used]))) {
      counters_.record(DecodeIssue::kMalformedLine, offset, 1, line_number);
      return;
    }
    ++n;
    i = used;
    while (i < line.size() && is_sep(line[i])) ++i;
  }
  const auto [t, x, y, p] = v;
  // t is capped so that t + tolerance cannot overflow.
  if (n != 4 || t < 0 || t > (std::int64_t{1} << 62) || x < 0 || y < 0 || x > 0xFFFF ||
      y > 0xFFFF || (p != 0 && p != 1)) {
    counters_.record(DecodeIssue::kMalformedLine, offset, 1, line_number);
    return;
  }
  if (started_ && t + options_.backwards_tolerance_us < last_t_us_) {
    counters_.record(DecodeIssue::kTimeBackwards, offset, 1, line_number);
  }
  started_ = true;
  last_t_us_ = t;
  const Geometry& g = options_.geometry;
  if (g.known() &&
      (static_cast<std::uint64_t>(x) >= g.width || static_cast<std::uint64_t>(y) >= g.height)) {
    counters_.record(DecodeIssue::kOutOfBounds, offset, 1, line_number);
    return;
  }
  batch_.push_back(Event{t, static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y),
                         static_cast<std::uint8_t>(p)});
  counters_.on_events += static_cast<std::uint64_t>(p);
}

}  // namespace mmeloc::event_driver
