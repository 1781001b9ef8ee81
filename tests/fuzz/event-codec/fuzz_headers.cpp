// libFuzzer target: RAW and DAT header parsers, and the whole FileSource-free path after them
// (the data offset must lie inside the input; parsing must never throw).
#include <cstdint>
#include <cstdlib>
#include <span>

#include "fuzz_common.hpp"
#include "mmeloc/event_driver/dat_decoder.hpp"
#include "mmeloc/event_driver/evt2_decoder.hpp"
#include "mmeloc/event_driver/evt3_decoder.hpp"
#include "mmeloc/event_driver/raw_header.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace ed = mmeloc::event_driver;
  const std::span<const std::uint8_t> bytes(data, size);
  const auto raw = ed::parse_raw_header(bytes);
  if (raw.ok()) {
    if (raw.header->data_offset > size) std::abort();
    if (raw.header->geometry.width > 2048 || raw.header->geometry.height > 2048) std::abort();
    ed::DecoderOptions o;
    o.geometry = raw.header->geometry;
    o.base_offset = raw.header->data_offset;
    fuzz::CheckingSink sink{o.geometry, {}, {}};
    const auto* body = data + raw.header->data_offset;
    const std::size_t n = size - raw.header->data_offset;
    if (raw.header->encoding == ed::RawEncoding::kEvt3) {
      ed::Evt3Decoder d(o);
      d.decode(body, n, sink);
      d.finish(sink);
    } else {
      ed::Evt2Decoder d(o);
      d.decode(body, n, sink);
      d.finish(sink);
    }
  } else if (raw.error.empty() || raw.error_offset > size) {
    std::abort();
  }
  const auto dat = ed::parse_dat_header(bytes);
  if (dat.ok()) {
    if (dat.header->data_offset > size) std::abort();
    ed::DecoderOptions o;
    o.geometry = dat.header->geometry;
    fuzz::differential<ed::DatDecoder>(data + dat.header->data_offset,
                                       size - dat.header->data_offset, o);
  }
  (void)ed::looks_like_dat(bytes);
  return 0;
}
