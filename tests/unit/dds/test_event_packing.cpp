#include <gtest/gtest.h>

#include <cstdint>
#include <mmeloc/msg/event_packing.hpp>
#include <vector>

namespace mmeloc::msg {
namespace {

TEST(EventPacking, LayoutMatchesTheIdl) {
  // GIVEN the layout documented in EventPacket.idl
  // THEN the fields tile the word: x 11 bit, y 11 bit, p 1 bit, dt 41 bit
  EXPECT_EQ(kEventDtShift + kEventDtBits, 64);
  EXPECT_EQ(pack_event(1, 0, false, 0), std::uint64_t{1});
  EXPECT_EQ(pack_event(0, 1, false, 0), std::uint64_t{1} << 11);
  EXPECT_EQ(pack_event(0, 0, true, 0), std::uint64_t{1} << 22);
  EXPECT_EQ(pack_event(0, 0, false, 1), std::uint64_t{1} << 23);
}

TEST(EventPacking, RoundTripsEdgeValues) {
  // GIVEN events at the sensor corners, both polarities, and the largest time offset
  const std::vector<UnpackedEvent> events = {
      {0, 0, false, 0},
      {1279, 719, true, 0},
      {1279, 719, false, kEventDtMax},
      {0, 719, true, kEventDtMax},
      {1279, 0, true, 1},
      {static_cast<std::uint16_t>(kEventXMax), static_cast<std::uint16_t>(kEventYMax), true,
       kEventDtMax},
      {640, 360, false, 999'999},  // 1 ms slice, last nanosecond
  };
  for (const UnpackedEvent& e : events) {
    // WHEN packed and unpacked
    const std::uint64_t word = pack_event(e);
    // THEN every field comes back unchanged
    EXPECT_TRUE(event_fits(e.x, e.y, e.dt_ns));
    EXPECT_EQ(unpack_event(word), e)
        << "x=" << e.x << " y=" << e.y << " p=" << e.polarity << " dt=" << e.dt_ns;
    EXPECT_EQ(event_x(word), e.x);
    EXPECT_EQ(event_y(word), e.y);
    EXPECT_EQ(event_polarity(word), e.polarity);
    EXPECT_EQ(event_dt_ns(word), e.dt_ns);
  }
}

TEST(EventPacking, WordsOfATimeOrderedSliceAreNonDecreasing) {
  // GIVEN two events where the later one has smaller x, y and polarity
  const std::uint64_t earlier = pack_event(1279, 719, true, 10);
  const std::uint64_t later = pack_event(0, 0, false, 11);
  // THEN the words still sort by time
  EXPECT_LT(earlier, later);
}

TEST(EventPacking, OutOfRangeFieldsAreReportedAndDoNotSpill) {
  // GIVEN fields one past their bit width
  EXPECT_FALSE(event_fits(2048, 0, 0));
  EXPECT_FALSE(event_fits(0, 2048, 0));
  EXPECT_FALSE(event_fits(0, 0, kEventDtMax + 1));
  // WHEN packed anyway THEN they truncate without touching the neighbouring fields
  const std::uint64_t word = pack_event(2048 + 5, 0, false, 0);
  EXPECT_EQ(event_x(word), 5);
  EXPECT_EQ(event_y(word), 0);
  EXPECT_EQ(event_dt_ns(word), 0U);
}

static_assert(unpack_event(pack_event(1279, 719, true, kEventDtMax)) ==
              UnpackedEvent{1279, 719, true, kEventDtMax});

}  // namespace
}  // namespace mmeloc::msg
