// EVT 2.0 decoding of hand-built 32-bit words (type in bits 31..28); expectations by hand.
#include <gtest/gtest.h>

#include "codec_test_util.hpp"
#include "mmeloc/event_driver/evt2_decoder.hpp"

namespace {

using namespace codec_test;
using ed::DecodeIssue;
using ed::Event;
using ed::TriggerEvent;

ed::DecoderOptions opts(std::uint32_t w = 640, std::uint32_t h = 480) {
  ed::DecoderOptions o;
  o.geometry = {w, h};
  return o;
}

constexpr std::uint32_t cd(std::uint32_t p, std::uint32_t t6, std::uint32_t x, std::uint32_t y) {
  return (p << 28) | (t6 << 22) | (x << 11) | y;
}
constexpr std::uint32_t th(std::uint32_t v) { return 0x80000000U | v; }

Decoded run(const std::vector<std::uint8_t>& bytes, const ed::DecoderOptions& o = opts()) {
  return decode_chunked<ed::Evt2Decoder>(bytes, o);
}

TEST(Evt2Decoder, GivenTimeHighAndCdOnOffWhenDecodedThenTimesAreHighShiftedSixPlusLowBits) {
  // TIME_HIGH 16 -> 1024 us. CD_ON t6=5 x=300 y=200 -> t 1029. CD_OFF t6=63 x=0 y=479 -> 1087.
  // Word values by hand: CD_ON = 0x1000_0000 | 5<<22 (0x0140_0000) | 300<<11 (0x0009_6000) | 200.
  EXPECT_EQ(cd(1, 5, 300, 200), 0x114960C8U);
  const auto d = run(words32({th(16), 0x114960C8U, cd(0, 63, 0, 479)}));
  const std::vector<Event> expected = {{1029, 300, 200, 1}, {1087, 0, 479, 0}};
  EXPECT_EQ(d.events, expected);
  EXPECT_EQ(d.counters.on_events, 1u);
  EXPECT_EQ(d.counters.off_events(), 1u);
  EXPECT_EQ(d.counters.total_issues(), 0u);
}

TEST(Evt2Decoder, GivenExtTriggerWhenDecodedThenIdFiveBitsValueBitZeroTimeFromLowBits) {
  // EXT_TRIGGER: 0xA<<28 | t6=3 <<22 | id 17 <<8 | value 1, after TIME_HIGH 2 (128 us).
  const std::uint32_t trig = 0xA0000000U | (3U << 22) | (17U << 8) | 1U;
  const auto d = run(words32({th(2), cd(1, 0, 1, 1), trig, cd(0, 4, 2, 2)}));
  ASSERT_EQ(d.triggers.size(), 1u);
  EXPECT_EQ(d.triggers[0], (TriggerEvent{131, 17, 1}));
  EXPECT_EQ(d.order, (std::vector<char>{'e', 't', 'e'}));
}

TEST(Evt2Decoder, GivenTimeHighWrapOf28BitsWhenDecodedThenEpochAdvancesBy2To34) {
  // TH 0x0FFFFFFF -> (2^28 - 1) * 64 = 17179869120 us; TH 0 -> wrap, t = 2^34 + t6.
  const auto d = run(words32({th(0x0FFFFFFF), cd(0, 1, 0, 0), th(0), cd(1, 2, 0, 0)}));
  ASSERT_EQ(d.events.size(), 2u);
  EXPECT_EQ(d.events[0].t_us, 17179869120LL + 1);
  EXPECT_EQ(d.events[1].t_us, 17179869184LL + 2);
  EXPECT_EQ(d.counters.total_issues(), 0u);
}

TEST(Evt2Decoder, GivenTimeHighMovingBackWhenDecodedThenBackwardsCountedBeyondTolerance) {
  // TH 100 -> TH 90: 640 us back, within the 1000 us default. TH 90 -> TH 10: 5120 us, counted.
  const auto d = run(words32({th(100), th(90), th(10), cd(0, 0, 5, 5)}));
  EXPECT_EQ(d.counters.count(DecodeIssue::kTimeBackwards), 1u);
  EXPECT_EQ(d.counters.issue(DecodeIssue::kTimeBackwards).offsets[0], 8u);
  ASSERT_EQ(d.events.size(), 1u);
  EXPECT_EQ(d.events[0].t_us, 640);
}

TEST(Evt2Decoder, GivenUndefinedTypesAndVendorWordsWhenDecodedThenUndefinedCountedVendorSkipped) {
  // 0x2..0x7, 0x9, 0xB, 0xC, 0xD undefined (10 words); 0xE OTHERS and 0xF CONTINUED skipped.
  const auto d = run(words32({th(0), 0x20000000U, 0x30000000U, 0x40000000U, 0x50000000U,
                              0x60000000U, 0x70000000U, 0x90000000U, 0xB0000000U, 0xC0000000U,
                              0xD0000000U, 0xE0001234U, 0xFFFFFFFFU, cd(1, 0, 1, 1)}));
  EXPECT_EQ(d.counters.count(DecodeIssue::kUnknownWord), 10u);
  EXPECT_EQ(d.counters.issue(DecodeIssue::kUnknownWord).offsets[0], 4u);
  EXPECT_EQ(d.events.size(), 1u);
}

TEST(Evt2Decoder, GivenEventsBeforeFirstTimeHighWhenDecodedThenDroppedAsNoTimeBase) {
  const auto d = run(words32({cd(1, 0, 1, 1), 0xA0000001U, th(1), cd(1, 0, 2, 2)}));
  EXPECT_EQ(d.counters.count(DecodeIssue::kNoTimeBase), 2u);
  ASSERT_EQ(d.events.size(), 1u);
  EXPECT_EQ(d.events[0], (Event{64, 2, 2, 1}));
}

TEST(Evt2Decoder, GivenCoordinatesOutsideSensorWhenDecodedThenDroppedAndCountedWithOffsets) {
  const auto d = run(words32({th(0), cd(0, 0, 640, 0), cd(0, 0, 0, 480), cd(0, 0, 639, 479)}));
  ASSERT_EQ(d.events.size(), 1u);
  const auto& rec = d.counters.issue(DecodeIssue::kOutOfBounds);
  EXPECT_EQ(rec.count, 2u);
  EXPECT_EQ(rec.offsets[0], 4u);
  EXPECT_EQ(rec.offsets[1], 8u);
}

TEST(Evt2Decoder, GivenOneToThreeTrailingBytesWhenFinishedThenOneTruncatedWord) {
  for (std::size_t extra = 1; extra <= 3; ++extra) {
    auto bytes = words32({th(0), cd(0, 0, 1, 1)});
    bytes.insert(bytes.end(), extra, 0xAB);
    const auto d = run(bytes);
    EXPECT_EQ(d.events.size(), 1u);
    EXPECT_EQ(d.counters.count(DecodeIssue::kTruncatedWord), 1u);
    EXPECT_EQ(d.counters.issue(DecodeIssue::kTruncatedWord).offsets[0], 8u);
  }
}

TEST(Evt2Decoder, GivenAnyChunkingWhenDecodedThenSameAsWhole) {
  const auto bytes = words32({th(7), cd(1, 1, 10, 10), 0xA0000101U, cd(0, 2, 11, 10), 0x20000000U,
                              th(8), cd(0, 3, 12, 10), 0x01});
  const auto whole = run(bytes);
  for (std::size_t chunk : {1u, 2u, 3u, 5u, 7u}) {
    const auto split = decode_chunked<ed::Evt2Decoder>(bytes, opts(), chunk);
    EXPECT_EQ(split.events, whole.events);
    EXPECT_EQ(split.triggers, whole.triggers);
    EXPECT_TRUE(same_counters(split.counters, whole.counters)) << chunk;
  }
}

}  // namespace
