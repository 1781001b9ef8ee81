// libFuzzer target: EVT 3.0 decoder on arbitrary bytes (first byte picks the geometry and batch).
#include "fuzz_common.hpp"
#include "mmeloc/event_driver/evt3_decoder.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  mmeloc::event_driver::DecoderOptions o;
  const std::uint8_t sel = data[0];
  o.geometry = (sel & 1) ? mmeloc::event_driver::Geometry{1280, 720}
                         : mmeloc::event_driver::Geometry{640, 480};
  if ((sel & 6) == 6) o.geometry = {};
  o.batch_events = 1 + (sel >> 3);
  o.backwards_tolerance_us = (sel & 0x80) ? 0 : 1000;
  fuzz::differential<mmeloc::event_driver::Evt3Decoder>(data + 1, size - 1, o);
  return 0;
}
