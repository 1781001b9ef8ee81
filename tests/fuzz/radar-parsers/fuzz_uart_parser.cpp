// libFuzzer target: the SDK 3.x UART TLV parser on arbitrary bytes fed in arbitrary chunks, with
// invariants checked on what it delivers (and a writer -> parser round trip of every frame).
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "mmeloc/radar_driver/uart_tlv_parser.hpp"
#include "mmeloc/radar_driver/uart_tlv_writer.hpp"

using namespace mmeloc::radar_driver;

namespace {

void check(bool ok) {
  if (!ok) std::abort();
}

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  // The first byte picks the chunk size and limits, the rest is the stream.
  const std::size_t chunk = 1 + data[0] % 64;
  UartParserLimits limits;
  if (data[1] & 1) limits.max_packet_bytes = 512;
  if (data[1] & 2) limits.max_points = 8;
  limits.carry_heatmaps = (data[1] & 4) != 0;
  data += 2;
  size -= 2;

  std::uint64_t frames = 0, errors = 0, last_offset = 0;
  UartTlvParser parser(
      [&](const RadarFrame& f) {
        ++frames;
        check(f.packet_bytes >= kUartHeaderBytes && f.packet_bytes <= limits.max_packet_bytes);
        check(f.points.empty() || f.points.size() == f.num_detected_obj);
        check(f.num_detected_obj <= limits.max_points);
        // What was delivered must survive a write and a second parse.
        UartParserLimits roomy;
        roomy.max_packet_bytes = 2 * 65536;  // a rewritten packet may gain a type-1 TLV
        const std::vector<std::uint8_t> bytes = write_uart_packet(f);
        const UartCapture again = parse_uart_capture(bytes, roomy);
        if (again.frames.size() != 1) {
          // The format's one ambiguity: payload bytes next to a TLV header the writer placed
          // differently from the sensor can spell the magic word. Nothing else may fail.
          bool magic_inside = false;
          for (std::size_t i = 1; i + kUartMagic.size() <= bytes.size(); ++i) {
            magic_inside |=
                std::memcmp(bytes.data() + i, kUartMagic.data(), kUartMagic.size()) == 0;
          }
          check(magic_inside);
          return;
        }
        check(again.errors.empty());
        const RadarFrame& g = again.frames[0];
        check(g.frame_number == f.frame_number && g.points.size() == f.points.size());
        for (std::size_t k = 0; k < f.points.size(); ++k) {
          check(same_bits(g.points[k].x, f.points[k].x) && same_bits(g.points[k].z, f.points[k].z));
          if (std::isfinite(f.points[k].snr_db)) check(g.points[k].snr_db == f.points[k].snr_db);
        }
        check(g.range_profile_q9 == f.range_profile_q9);
      },
      [&](const UartParseError& e) {
        ++errors;
        check(e.offset <= size && e.packet_offset <= e.offset);
        check(e.offset >= last_offset || e.kind != UartErrorKind::kGarbage);
        if (e.kind == UartErrorKind::kGarbage) last_offset = e.offset + e.length;
      },
      limits);
  for (std::size_t i = 0; i < size; i += chunk) {
    parser.feed({data + i, std::min(chunk, size - i)});
  }
  parser.finish();
  const UartParserStats& s = parser.stats();
  check(s.frames == frames && s.errors == errors && s.bytes_in == size);
  check(s.garbage_bytes <= size);
  return 0;
}
