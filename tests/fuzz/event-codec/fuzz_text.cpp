// libFuzzer target: text event reader (line reassembly across chunks, number parsing).
#include "fuzz_common.hpp"
#include "mmeloc/event_driver/text_decoder.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mmeloc::event_driver::DecoderOptions o;
  o.geometry = (size > 0 && (data[0] & 1)) ? mmeloc::event_driver::Geometry{640, 480}
                                           : mmeloc::event_driver::Geometry{};
  o.batch_events = 7;
  fuzz::differential<mmeloc::event_driver::TextDecoder>(data, size, o);
  return 0;
}
