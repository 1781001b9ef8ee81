// Encoder -> decoder round trips on generated event sets (exact equality, including recordings
// past the 24-bit and 34-bit clock wraps), and chunk-boundary invariance of every decoder.
#include <gtest/gtest.h>

#include <array>

#include "codec_test_util.hpp"
#include "event_generator.hpp"
#include "mmeloc/event_driver/dat_decoder.hpp"
#include "mmeloc/event_driver/evt2_decoder.hpp"
#include "mmeloc/event_driver/evt3_decoder.hpp"
#include "mmeloc/event_driver/evt_encoders.hpp"
#include "mmeloc/event_driver/file_source.hpp"
#include "mmeloc/event_driver/text_decoder.hpp"

namespace {

using namespace codec_test;
using ed::Event;
using ed::TriggerEvent;

ed::DecoderOptions opts(ed::Geometry g) {
  ed::DecoderOptions o;
  o.geometry = g;
  return o;
}

std::array<std::size_t, 16> evt3_word_histogram(const std::vector<std::uint8_t>& bytes) {
  std::array<std::size_t, 16> h{};
  for (std::size_t i = 0; i + 1 < bytes.size(); i += 2) ++h[bytes[i + 1] >> 4];
  return h;
}

TEST(Evt3Encoder, GivenHandPickedEventsWhenEncodedThenExpectedWords) {
  // Two events at t=5000 (TIME_HIGH 1, TIME_LOW 904) in row 3, x 10 and 11, p 1: one vector;
  // then a lone event at x 500: ADDR_X.
  ed::Evt3Encoder enc({1280, 720});
  std::vector<std::uint8_t> out;
  const std::vector<Event> ev = {{5000, 10, 3, 1}, {5000, 11, 3, 1}, {5000, 500, 3, 0}};
  enc.encode(ev, out);
  EXPECT_EQ(out,
            words16({0x8000, 0x8001, 0x6000 | 904, 0x0003, 0x3800 | 10, 0x5003, 0x2000 | 500}));
}

TEST(Evt3Encoder, GivenRandomSensorLikeEventsWhenRoundTrippedThenDecodedExactlyEqual) {
  GeneratorParams g;
  g.events = 200000;
  g.triggers_per_step = 0.01;
  std::vector<Event> events;
  std::vector<TriggerEvent> triggers;
  generate(1, g, events, &triggers);
  ed::Evt3Encoder enc({g.width, g.height});
  std::vector<std::uint8_t> bytes;
  enc.encode(events, triggers, bytes);
  const auto h = evt3_word_histogram(bytes);
  EXPECT_GT(h[0x4] + h[0x5], 1000u);  // vectors were used
  EXPECT_GT(h[0x2], 1000u);           // and single events
  const auto d = decode_chunked<ed::Evt3Decoder>(bytes, opts({g.width, g.height}));
  EXPECT_EQ(d.events, events);
  EXPECT_EQ(d.triggers, triggers);
  EXPECT_EQ(d.counters.total_issues(), 0u);
  // Fewer bytes than one word per event: the vectors pay off.
  EXPECT_LT(bytes.size(), 2 * events.size());
}

TEST(Evt3Encoder, GivenLongRecordingPastSeveral24BitWrapsWhenRoundTrippedThenTimesExact) {
  GeneratorParams g;
  g.events = 100000;
  g.start_us = 3 * (std::int64_t{1} << 24) + 12345;  // starts beyond the first wraps
  g.long_gap_probability = 0.005;
  g.long_gap_us = 20'000'000;  // 20 s: more than one 16.8 s period of silence
  g.triggers_per_step = 0.001;
  std::vector<Event> events;
  std::vector<TriggerEvent> triggers;
  generate(2, g, events, &triggers);
  ASSERT_GT(events.back().t_us - events.front().t_us, 10 * (std::int64_t{1} << 24));
  ed::Evt3Encoder enc({g.width, g.height});
  std::vector<std::uint8_t> bytes;
  // Encoded in pieces, as a recorder would: the stream is the same as in one go.
  for (std::size_t i = 0; i < events.size(); i += 777) {
    const auto piece =
        std::span<const Event>(events).subspan(i, std::min<std::size_t>(777, events.size() - i));
    std::vector<TriggerEvent> trig;
    for (const auto& tr : triggers) {
      if (tr.t_us <= piece.back().t_us && (i == 0 || tr.t_us > events[i - 1].t_us))
        trig.push_back(tr);
    }
    enc.encode(piece, trig, bytes);
  }
  const auto d = decode_chunked<ed::Evt3Decoder>(bytes, opts({g.width, g.height}), 4096);
  EXPECT_EQ(d.events, events);
  EXPECT_EQ(d.triggers, triggers);
  EXPECT_EQ(d.counters.total_issues(), 0u);
}

TEST(Evt3Encoder, GivenInvalidInputWhenEncodedThenInvalidArgument) {
  ed::Evt3Encoder enc({640, 480});
  std::vector<std::uint8_t> out;
  const std::vector<Event> backwards = {{10, 0, 0, 0}, {9, 0, 0, 0}};
  EXPECT_THROW(enc.encode(backwards, out), std::invalid_argument);
  ed::Evt3Encoder enc2({640, 480});
  const std::vector<Event> outside = {{10, 640, 0, 0}};
  EXPECT_THROW(enc2.encode(outside, out), std::invalid_argument);
  const std::vector<Event> negative = {{-1, 0, 0, 0}};
  EXPECT_THROW(enc2.encode(negative, out), std::invalid_argument);
  const std::vector<Event> polarity = {{1, 0, 0, 2}};
  EXPECT_THROW(enc2.encode(polarity, out), std::invalid_argument);
  const std::vector<TriggerEvent> bad_trigger = {{1, 16, 0}};
  EXPECT_THROW(enc2.encode({}, bad_trigger, out), std::invalid_argument);
  EXPECT_THROW(ed::Evt3Encoder({0, 480}), std::invalid_argument);
  EXPECT_THROW(ed::Evt3Encoder({4096, 480}), std::invalid_argument);
}

TEST(Evt3FileWriter, GivenSimulatedRunWhenSavedThenFileSourceReplaysItExactly) {
  TempDir tmp;
  GeneratorParams g;
  g.events = 300000;  // several write pieces
  g.triggers_per_step = 0.002;
  std::vector<Event> events;
  std::vector<TriggerEvent> triggers;
  generate(3, g, events, &triggers);
  const auto path = tmp.path("run.raw").string();
  ed::write_evt3_file(path, {1280, 720}, events, triggers);
  auto opened = ed::FileSource::open(path);
  ASSERT_TRUE(opened.source) << opened.error;
  EXPECT_EQ(opened.source->info().format, ed::FileFormat::kEvt3);
  EXPECT_TRUE(opened.source->info().has_raw_header);
  EXPECT_EQ(opened.source->info().geometry, (ed::Geometry{1280, 720}));
  VectorSink sink;
  opened.source->read_all(sink);
  EXPECT_EQ(sink.events, events);
  EXPECT_EQ(sink.triggers, triggers);
  EXPECT_EQ(opened.source->counters().total_issues(), 0u);
}

TEST(Evt2Encoder, GivenRandomEventsIncludingA34BitWrapWhenRoundTrippedThenExact) {
  GeneratorParams g;
  g.width = 640;
  g.height = 480;
  g.events = 50000;
  g.start_us = (std::int64_t{1} << 34) - 2'000'000;  // crosses the 4.8 h wrap after 2 s
  g.triggers_per_step = 0.01;
  std::vector<Event> events;
  std::vector<TriggerEvent> triggers;
  generate(4, g, events, &triggers);
  const std::int64_t last = events.back().t_us;
  events.push_back({last + 3'000'000, 1, 1, 1});
  events.push_back({last + 3 * (std::int64_t{1} << 34), 2, 2, 0});  // hours of silence, 3 wraps
  ASSERT_GT(events.back().t_us, std::int64_t{1} << 34);
  ed::Evt2Encoder enc({640, 480});
  std::vector<std::uint8_t> bytes;
  enc.encode(events, triggers, bytes);
  const auto d = decode_chunked<ed::Evt2Decoder>(bytes, opts({640, 480}));
  EXPECT_EQ(d.events, events);
  EXPECT_EQ(d.triggers, triggers);
  EXPECT_EQ(d.counters.total_issues(), 0u);
}

// Every decoder must give identical results whatever the chunking, defects included.
class ChunkInvariance : public ::testing::TestWithParam<std::size_t> {};

template <class Decoder>
void expect_chunk_invariant(const std::vector<std::uint8_t>& bytes, const ed::DecoderOptions& o,
                            std::size_t chunk) {
  const auto whole = decode_chunked<Decoder>(bytes, o, 0);
  const auto split = decode_chunked<Decoder>(bytes, o, chunk);
  EXPECT_EQ(split.events, whole.events);
  EXPECT_EQ(split.triggers, whole.triggers);
  EXPECT_EQ(split.order, whole.order);
  EXPECT_TRUE(same_counters(split.counters, whole.counters));
  EXPECT_GT(whole.events.size(), 0u);
}

TEST_P(ChunkInvariance, GivenEvt3StreamWithDefectsWhenDecodedInChunksThenIdenticalToWhole) {
  GeneratorParams g;
  g.events = 30000;
  g.triggers_per_step = 0.01;
  std::vector<Event> events;
  std::vector<TriggerEvent> triggers;
  generate(5, g, events, &triggers);
  ed::Evt3Encoder enc({1280, 720});
  std::vector<std::uint8_t> bytes;
  enc.encode(events, triggers, bytes);
  // Defects: undefined words, a row outside a smaller sensor, a trailing half word.
  bytes.insert(bytes.begin() + 1000, {0x00, 0x90, 0x00, 0xD0});
  bytes.push_back(0x55);
  expect_chunk_invariant<ed::Evt3Decoder>(bytes, opts({1000, 600}), GetParam());
}

TEST_P(ChunkInvariance, GivenEvt2StreamWithDefectsWhenDecodedInChunksThenIdenticalToWhole) {
  GeneratorParams g;
  g.width = 640;
  g.height = 480;
  g.events = 20000;
  std::vector<Event> events;
  generate(6, g, events);
  ed::Evt2Encoder enc({640, 480});
  std::vector<std::uint8_t> bytes;
  enc.encode(events, bytes);
  bytes.insert(bytes.begin() + 400, {0, 0, 0, 0x30});
  bytes.insert(bytes.end(), {1, 2, 3});
  expect_chunk_invariant<ed::Evt2Decoder>(bytes, opts({600, 400}), GetParam());
}

TEST_P(ChunkInvariance, GivenDatRecordsWhenDecodedInChunksThenIdenticalToWhole) {
  std::vector<std::uint8_t> bytes;
  for (std::uint32_t i = 0; i < 3000; ++i) {
    const std::uint32_t t = i * 7;
    const std::uint32_t w = (i % 300) | ((i % 200) << 14) | ((i % 2) << 28);
    for (int b = 0; b < 4; ++b) bytes.push_back(static_cast<std::uint8_t>(t >> (8 * b)));
    for (int b = 0; b < 4; ++b) bytes.push_back(static_cast<std::uint8_t>(w >> (8 * b)));
  }
  bytes.insert(bytes.end(), {9, 9, 9});
  expect_chunk_invariant<ed::DatDecoder>(bytes, opts({250, 180}), GetParam());
}

TEST_P(ChunkInvariance, GivenTextLinesWhenDecodedInChunksThenIdenticalToWhole) {
  std::string text = "# t x y p\n";
  for (int i = 0; i < 2000; ++i) {
    text += std::to_string(i * 3) + " " + std::to_string(i % 700) + " " + std::to_string(i % 500) +
            " " + std::to_string(i % 2) + (i % 97 == 0 ? "\r\n" : "\n");
    if (i % 333 == 0) text += "not an event\n";
  }
  text += "5999 1 1 1";  // last line without a line end
  expect_chunk_invariant<ed::TextDecoder>(bytes_of(text), opts({640, 480}), GetParam());
}

INSTANTIATE_TEST_SUITE_P(Chunks, ChunkInvariance, ::testing::Values(1, 7, 4096));

}  // namespace
