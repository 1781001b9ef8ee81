// EVT 3.0 decoding of hand-built word sequences; every expected event is worked out by hand from
// the word layout (type in bits 15..12) in docs/sensor-formats.md.
#include <gtest/gtest.h>

#include "codec_test_util.hpp"
#include "mmeloc/event_driver/evt3_decoder.hpp"

namespace {

using namespace codec_test;
using ed::DecodeIssue;
using ed::Event;
using ed::TriggerEvent;

ed::DecoderOptions opts(std::uint32_t w = 1280, std::uint32_t h = 720) {
  ed::DecoderOptions o;
  o.geometry = {w, h};
  return o;
}

Decoded run(const std::vector<std::uint8_t>& bytes, const ed::DecoderOptions& o = opts()) {
  return decode_chunked<ed::Evt3Decoder>(bytes, o);
}

TEST(Evt3Decoder, GivenTimeHighTimeLowAddrYAddrXWhenDecodedThenOneEventAtCombinedTime) {
  // TIME_HIGH 0x123, TIME_LOW 0x456 -> t = 0x123456 us = 1193046; ADDR_Y 5; ADDR_X p=1 x=10.
  const auto d = run(words16({0x8123, 0x6456, 0x0005, 0x2800 | 10}));
  ASSERT_EQ(d.events.size(), 1u);
  EXPECT_EQ(d.events[0], (Event{1193046, 10, 5, 1}));
  EXPECT_EQ(d.counters.events, 1u);
  EXPECT_EQ(d.counters.on_events, 1u);
  EXPECT_EQ(d.counters.total_issues(), 0u);
}

TEST(Evt3Decoder, GivenAddrYSlaveBitWhenDecodedThenBit11IsNotPartOfY) {
  // 0x0805: bit 11 = slave origin, y = 5. ADDR_X 0x0007: p=0, x=7.
  const auto d = run(words16({0x8000, 0x6000, 0x0805, 0x2007}));
  ASSERT_EQ(d.events.size(), 1u);
  EXPECT_EQ(d.events[0], (Event{0, 7, 5, 0}));
}

TEST(Evt3Decoder, GivenVect12AndVect8MasksWhenDecodedThenEventsAtBasePlusSetBitsAndBaseAdvances) {
  // TH 1, TL 2 -> t = 4098. ADDR_Y 300. VECT_BASE_X p=0 x=100 (0x3064).
  // VECT_12 0x805 = bits 0, 2, 11 -> x 100, 102, 111; base -> 112.
  // VECT_8 0x81 = bits 0, 7 -> x 112, 119; base -> 120.
  // VECT_12 0x001 -> x 120.
  const auto d = run(words16({0x8001, 0x6002, 0x012C, 0x3064, 0x4805, 0x5081, 0x4001}));
  const std::vector<Event> expected = {{4098, 100, 300, 0}, {4098, 102, 300, 0},
                                       {4098, 111, 300, 0}, {4098, 112, 300, 0},
                                       {4098, 119, 300, 0}, {4098, 120, 300, 0}};
  EXPECT_EQ(d.events, expected);
  EXPECT_EQ(d.counters.on_events, 0u);
  EXPECT_EQ(d.counters.total_issues(), 0u);
}

TEST(Evt3Decoder, GivenVectBaseWithPolarityOneWhenFullMaskThenTwelveOnEvents) {
  // VECT_BASE_X 0x3800 | 1000: p=1, base 1000; VECT_12 0xFFF -> x 1000..1011.
  const auto d = run(words16({0x8000, 0x6009, 0x0001, 0x3800 | 1000, 0x4FFF}));
  ASSERT_EQ(d.events.size(), 12u);
  for (std::uint16_t i = 0; i < 12; ++i)
    EXPECT_EQ(d.events[i], (Event{9, static_cast<std::uint16_t>(1000 + i), 1, 1}));
  EXPECT_EQ(d.counters.on_events, 12u);
}

TEST(Evt3Decoder, GivenVect8WhenMaskHasHighBitsThenOnlyLowEightBitsAreUsed) {
  // VECT_8 keeps bits 7..0 only: 0x5F01 -> mask 0x01 (bits 11..8 are not part of it).
  const auto d = run(words16({0x8000, 0x6000, 0x0002, 0x3010, 0x5F01}));
  ASSERT_EQ(d.events.size(), 1u);
  EXPECT_EQ(d.events[0], (Event{0, 16, 2, 0}));
}

TEST(Evt3Decoder, GivenTimeLowGoingBackSlightlyWithoutTimeHighWhenDecodedThenNotAWrapAndNoIssue) {
  // TH 1; TL 811 -> t 4907; TL 800 -> t 4896 (11 us back, as real recordings do).
  const auto d = run(words16({0x8001, 0x6000 | 811, 0x0001, 0x2001, 0x6000 | 800, 0x2002}));
  ASSERT_EQ(d.events.size(), 2u);
  EXPECT_EQ(d.events[0].t_us, 4907);
  EXPECT_EQ(d.events[1].t_us, 4896);
  EXPECT_EQ(d.counters.total_issues(), 0u);
}

TEST(Evt3Decoder, GivenTimeLowBackBeyondToleranceWhenDecodedThenCountedAtItsOffsetAndEventsKept) {
  auto o = opts();
  o.backwards_tolerance_us = 5;
  // Word 4 (byte 8) moves the time back by 11 us > 5.
  const auto d = run(words16({0x8001, 0x6000 | 811, 0x0001, 0x2001, 0x6000 | 800, 0x2002}), o);
  EXPECT_EQ(d.events.size(), 2u);
  const auto& rec = d.counters.issue(DecodeIssue::kTimeBackwards);
  EXPECT_EQ(rec.count, 1u);
  ASSERT_EQ(rec.locations, 1u);
  EXPECT_EQ(rec.offsets[0], 8u);
}

TEST(Evt3Decoder, GivenTimeHighWrappingFrom4095To0WhenDecodedThenEpochAdvancesBy2To24) {
  // TH 4095, TL 4095 -> 16777215. TH 0, TL 1 -> 2^24 + 1 = 16777217.
  // TH 2000 -> 2^24 + 8192000, TH 4090, TH 3 (drop 4087 >= 4085: wrap) TL 0 -> 2*2^24 + 12288.
  const auto d = run(words16({0x8FFF, 0x6FFF, 0x0000, 0x2000, 0x8000, 0x6001, 0x2001, 0x8000 | 2000,
                              0x2002, 0x8000 | 4090, 0x8003, 0x6000, 0x2003}));
  ASSERT_EQ(d.events.size(), 4u);
  EXPECT_EQ(d.events[0].t_us, 16777215);
  EXPECT_EQ(d.events[1].t_us, 16777217);
  EXPECT_EQ(d.events[2].t_us, 16777216 + 2000 * 4096);  // new TIME_HIGH clears TIME_LOW
  EXPECT_EQ(d.events[3].t_us, 33554432 + 12288);
  EXPECT_EQ(d.counters.total_issues(), 0u);
}

TEST(Evt3Decoder, GivenTimeHighDropJustBelowWrapThresholdWhenDecodedThenBackwardsNotWrap) {
  // TH 4084 -> TH 0: a drop of 4084 steps < 4085 is a jump back, not a wrap.
  const auto d = run(words16({0x8000 | 4084, 0x6000, 0x8000, 0x6005, 0x0000, 0x2000}));
  ASSERT_EQ(d.events.size(), 1u);
  EXPECT_EQ(d.events[0].t_us, 5);
  EXPECT_EQ(d.counters.count(DecodeIssue::kTimeBackwards), 1u);
  EXPECT_EQ(d.counters.issue(DecodeIssue::kTimeBackwards).offsets[0], 4u);
  // TH 4085 -> TH 0: exactly the threshold, a wrap.
  const auto w = run(words16({0x8000 | 4085, 0x6000, 0x8000, 0x6005, 0x0000, 0x2000}));
  ASSERT_EQ(w.events.size(), 1u);
  EXPECT_EQ(w.events[0].t_us, 16777216 + 5);
  EXPECT_EQ(w.counters.total_issues(), 0u);
}

TEST(Evt3Decoder, GivenTimeHighMovingBackModeratelyWhenDecodedThenCountedAndTimeFollowsStream) {
  // TH 100 -> TH 50: 50 * 4096 us back, no epoch change.
  const auto d = run(words16({0x8064, 0x6000, 0x8032, 0x6003, 0x0004, 0x2004}));
  ASSERT_EQ(d.events.size(), 1u);
  EXPECT_EQ(d.events[0].t_us, 50 * 4096 + 3);
  EXPECT_EQ(d.counters.count(DecodeIssue::kTimeBackwards), 1u);
}

TEST(Evt3Decoder, GivenExtTriggersBetweenEventsWhenDecodedThenTriggersTimedAndInStreamOrder) {
  // TH 2, TL 7 -> t 8199. Event, EXT_TRIGGER id 6 value 1 (0xA601), event,
  // TL 9, EXT_TRIGGER id 0 value 0 (0xA000).
  const auto d = run(words16({0x8002, 0x6007, 0x0001, 0x2001, 0xA601, 0x2002, 0x6009, 0xA000}));
  ASSERT_EQ(d.triggers.size(), 2u);
  EXPECT_EQ(d.triggers[0], (TriggerEvent{8199, 6, 1}));
  EXPECT_EQ(d.triggers[1], (TriggerEvent{8201, 0, 0}));
  EXPECT_EQ(d.order, (std::vector<char>{'e', 't', 'e', 't'}));
  EXPECT_EQ(d.counters.triggers, 2u);
}

TEST(Evt3Decoder, GivenOthersContinuedWordsWhenDecodedThenSkippedWithoutTouchingState) {
  // OTHERS 0xE123 + CONTINUED_12 0xFABC, CONTINUED_4 0x7005 sit between state words and events.
  const auto d = run(words16({0x8001, 0xE123, 0xFABC, 0x6002, 0x7005, 0x0003, 0xFFFF, 0x2004}));
  ASSERT_EQ(d.events.size(), 1u);
  EXPECT_EQ(d.events[0], (Event{4098, 4, 3, 0}));
  EXPECT_EQ(d.counters.total_issues(), 0u);
}

TEST(Evt3Decoder, GivenUndefinedWordTypesWhenDecodedThenEachCountedWithItsOffset) {
  // Types 0x1, 0x9, 0xB, 0xC, 0xD are not EVT 3.0 words; they sit at bytes 2, 4, 6, 8, 10.
  const auto d = run(words16({0x8000, 0x1000, 0x9000, 0xB000, 0xC000, 0xD000}));
  const auto& rec = d.counters.issue(DecodeIssue::kUnknownWord);
  EXPECT_EQ(rec.count, 5u);
  ASSERT_EQ(rec.locations, 4u);  // only the first few locations are kept
  EXPECT_EQ(rec.offsets[0], 2u);
  EXPECT_EQ(rec.offsets[3], 8u);
}

TEST(Evt3Decoder, GivenYOutsideSensorWhenDecodedThenEventsDroppedAndCounted) {
  // 640x480: ADDR_Y 480 (out), ADDR_X 10 at byte 6 and a VECT_12 of 3 bits at byte 10: dropped.
  const auto d =
      run(words16({0x8000, 0x6000, 0x0000 | 480, 0x200A, 0x3000, 0x4007, 0x0010, 0x200B}),
          opts(640, 480));
  ASSERT_EQ(d.events.size(), 1u);
  EXPECT_EQ(d.events[0], (Event{0, 11, 16, 0}));
  const auto& rec = d.counters.issue(DecodeIssue::kOutOfBounds);
  EXPECT_EQ(rec.count, 4u);
  ASSERT_EQ(rec.locations, 2u);
  EXPECT_EQ(rec.offsets[0], 6u);
  EXPECT_EQ(rec.offsets[1], 10u);
}

TEST(Evt3Decoder, GivenXOutsideSensorWhenDecodedThenSingleAndVectorEventsBeyondWidthDropped) {
  // 640x480: ADDR_X 640 dropped; VECT_BASE_X 636 + VECT_12 0xFFF -> x 636..639 kept, 8 dropped.
  const auto d =
      run(words16({0x8000, 0x6000, 0x0001, 0x2000 | 640, 0x3000 | 636, 0x4FFF}), opts(640, 480));
  ASSERT_EQ(d.events.size(), 4u);
  EXPECT_EQ(d.events.front().x, 636);
  EXPECT_EQ(d.events.back().x, 639);
  EXPECT_EQ(d.counters.count(DecodeIssue::kOutOfBounds), 9u);
}

TEST(Evt3Decoder, GivenEventsBeforeFirstTimeHighWhenDecodedThenDroppedAndCountedAsNoTimeBase) {
  // ADDR_X (byte 2) and a VECT_12 of 2 bits (byte 8) and a trigger (byte 10) before TIME_HIGH.
  // The TIME_LOW 5 before the first TIME_HIGH does not survive it: the later event is at t = 0.
  const auto d = run(words16({0x0001, 0x2001, 0x6005, 0x3000, 0x4003, 0xA101, 0x8000, 0x2003}));
  ASSERT_EQ(d.events.size(), 1u);
  EXPECT_EQ(d.events[0], (Event{0, 3, 1, 0}));
  EXPECT_TRUE(d.triggers.empty());
  const auto& rec = d.counters.issue(DecodeIssue::kNoTimeBase);
  EXPECT_EQ(rec.count, 4u);
  EXPECT_EQ(rec.offsets[0], 2u);
  EXPECT_EQ(rec.offsets[1], 8u);
  EXPECT_EQ(rec.offsets[2], 10u);
}

TEST(Evt3Decoder, GivenNewTimeHighBeforeTimeLowWhenEventThenLowBitsClearedButKeptOnRepeat) {
  // TH 1, TL 100 -> 4196. TH 1 again (repeat): still 4196. TH 2 (new): 8192 until a TIME_LOW.
  const auto d = run(words16({0x8001, 0x6064, 0x0001, 0x2001, 0x8001, 0x2002, 0x8002, 0x2003}));
  ASSERT_EQ(d.events.size(), 3u);
  EXPECT_EQ(d.events[0].t_us, 4196);
  EXPECT_EQ(d.events[1].t_us, 4196);
  EXPECT_EQ(d.events[2].t_us, 8192);
}

TEST(Evt3Decoder, GivenEventBeforeAnyAddrYWhenDecodedThenDroppedAsOutOfBounds) {
  const auto d = run(words16({0x8000, 0x6000, 0x2001}));
  EXPECT_TRUE(d.events.empty());
  EXPECT_EQ(d.counters.count(DecodeIssue::kOutOfBounds), 1u);
}

TEST(Evt3Decoder, GivenOddByteCountWhenFinishedThenTruncatedWordCountedAtItsFileOffset) {
  auto o = opts();
  o.base_offset = 100;  // a 100-byte header precedes the stream
  auto bytes = words16({0x8000, 0x6000, 0x0001, 0x2001});
  bytes.push_back(0x42);
  const auto d = run(bytes, o);
  EXPECT_EQ(d.events.size(), 1u);
  const auto& rec = d.counters.issue(DecodeIssue::kTruncatedWord);
  EXPECT_EQ(rec.count, 1u);
  EXPECT_EQ(rec.offsets[0], 108u);
}

TEST(Evt3Decoder, GivenSmallBatchWhenManyEventsThenSeveralSinkCallsNoneLargerThanBatch) {
  auto o = opts();
  o.batch_events = 4;
  ed::Evt3Decoder dec(o);
  OrderedSink sink;
  const auto bytes = words16({0x8000, 0x6000, 0x0001, 0x3000, 0x4FFF, 0x4FFF, 0x2100});
  dec.decode(bytes.data(), bytes.size(), sink);
  dec.finish(sink);
  EXPECT_EQ(sink.events.size(), 25u);
  for (auto b : sink.batches) EXPECT_LE(b, 4u + 12u);  // at most one vector word past the batch
  EXPECT_GE(sink.batches.size(), 3u);
}

TEST(Evt3Decoder, GivenWordSplitAcrossCallsWhenDecodedThenSameAsWhole) {
  const auto bytes = words16({0x8123, 0x6456, 0x0005, 0x2800 | 10, 0x3005, 0x4A5A, 0xA201});
  const auto whole = run(bytes);
  for (std::size_t chunk : {1u, 3u, 5u}) {
    const auto split = decode_chunked<ed::Evt3Decoder>(bytes, opts(), chunk);
    EXPECT_EQ(split.events, whole.events) << chunk;
    EXPECT_EQ(split.triggers, whole.triggers) << chunk;
    EXPECT_TRUE(same_counters(split.counters, whole.counters)) << chunk;
  }
}

TEST(Evt3Decoder, GivenGeometryBeyondElevenBitsWhenConstructedThenInvalidArgument) {
  EXPECT_THROW(ed::Evt3Decoder(opts(4096, 720)), std::invalid_argument);
  auto o = opts();
  o.batch_events = 0;
  EXPECT_THROW(ed::Evt3Decoder{o}, std::invalid_argument);
}

TEST(Evt3Decoder, GivenUnknownGeometryWhenDecodedThenElevenBitCoordinatesAllAccepted) {
  const auto d = run(words16({0x8000, 0x6000, 0x07FF, 0x27FF}), ed::DecoderOptions{});
  ASSERT_EQ(d.events.size(), 1u);
  EXPECT_EQ(d.events[0], (Event{0, 2047, 2047, 0}));
}

}  // namespace
