// Shared checks of the event-codec fuzz targets: decode the input whole and in chunks chosen by
// the input, and trap on any difference or any impossible output (libFuzzer reports the abort).
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "mmeloc/event_driver/decode_counters.hpp"
#include "mmeloc/event_driver/decoder_options.hpp"
#include "mmeloc/event_driver/event.hpp"

namespace fuzz {

namespace ed = mmeloc::event_driver;

struct CheckingSink {
  ed::Geometry bound;
  std::vector<ed::Event> events;
  std::vector<ed::TriggerEvent> triggers;
  void on_events(std::span<const ed::Event> batch) {
    for (const auto& e : batch) {
      if (bound.known() && (e.x >= bound.width || e.y >= bound.height)) std::abort();
      if (e.p > 1) std::abort();
    }
    events.insert(events.end(), batch.begin(), batch.end());
  }
  void on_trigger(const ed::TriggerEvent& t) {
    if (t.value > 1) std::abort();
    triggers.push_back(t);
  }
};

template <class Decoder>
void differential(const std::uint8_t* data, std::size_t size, const ed::DecoderOptions& options) {
  CheckingSink whole{options.geometry, {}, {}};
  Decoder a(options);
  a.decode(data, size, whole);
  a.finish(whole);
  if (a.counters().events != whole.events.size()) std::abort();

  // Chunk sizes 1..16 taken from the data itself, so the fuzzer explores the boundaries.
  CheckingSink split{options.geometry, {}, {}};
  Decoder b(options);
  std::size_t i = 0;
  std::size_t k = 0;
  while (i < size) {
    const std::size_t n = std::min<std::size_t>(size - i, 1 + (data[k++ % size] & 0x0F));
    b.decode(data + i, n, split);
    i += n;
  }
  b.finish(split);
  if (!(split.events == whole.events) || !(split.triggers == whole.triggers)) std::abort();
  const auto& ca = a.counters();
  const auto& cb = b.counters();
  for (std::size_t kind = 0; kind < ed::kDecodeIssueKinds; ++kind) {
    if (ca.issues[kind].count != cb.issues[kind].count ||
        ca.issues[kind].offsets != cb.issues[kind].offsets) {
      std::abort();
    }
  }
}

}  // namespace fuzz
