// ScanReorderBuffer: scans wait for the slices of their time, and no longer than the hold.
#include <gtest/gtest.h>

#include <vector>

#include "mmeloc/tracker/scan_reorder.hpp"

namespace mmeloc::tracker {
namespace {

constexpr std::int64_t kMs = 1'000'000;

struct Taken {
  std::vector<int> ids;
  void operator()(int id) { ids.push_back(id); }
};

TEST(ScanReorder, GivenScansAheadOfTheEventsThenEachWaitsForTheSliceOfItsTime) {
  ScanReorderBuffer<int> buffer(150 * kMs);
  Taken taken;
  // Scans at 100, 105, 110 ms arrive while the newest slice taken ended at 60 ms.
  buffer.push(100 * kMs, 0, 1);
  buffer.push(105 * kMs, 5 * kMs, 2);
  buffer.push(110 * kMs, 10 * kMs, 3);
  buffer.release(60 * kMs, false, 10 * kMs, std::ref(taken));
  EXPECT_TRUE(taken.ids.empty());
  EXPECT_EQ(buffer.held(), 3u);
  // The slice ending at 105 ms releases the first two, in order; 110 ms keeps waiting.
  buffer.release(105 * kMs, false, 40 * kMs, std::ref(taken));
  EXPECT_EQ(taken.ids, (std::vector<int>{1, 2}));
  EXPECT_EQ(buffer.held(), 1u);
  buffer.release(111 * kMs, false, 41 * kMs, std::ref(taken));
  EXPECT_EQ(taken.ids, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(buffer.released_by_timeout(), 0u);
}

TEST(ScanReorder, GivenEventsFarBehindThenAScanGoesOnlyAfterTheHold) {
  ScanReorderBuffer<int> buffer(150 * kMs);
  Taken taken;
  buffer.push(100 * kMs, 0, 1);
  buffer.push(105 * kMs, 5 * kMs, 2);
  buffer.release(10 * kMs, false, 149 * kMs, std::ref(taken));  // slices still at 10 ms
  EXPECT_TRUE(taken.ids.empty());
  buffer.release(10 * kMs, false, 150 * kMs, std::ref(taken));  // the first has waited 150 ms
  EXPECT_EQ(taken.ids, (std::vector<int>{1}));
  buffer.release(10 * kMs, false, 155 * kMs, std::ref(taken));
  EXPECT_EQ(taken.ids, (std::vector<int>{1, 2}));
  EXPECT_EQ(buffer.released_by_timeout(), 2u);
}

TEST(ScanReorder, GivenEventsStalledThenEveryScanGoesAtOnce) {
  ScanReorderBuffer<int> buffer(2000 * kMs);
  Taken taken;
  buffer.push(100 * kMs, 0, 1);
  buffer.push(105 * kMs, 5 * kMs, 2);
  buffer.release(std::nullopt, false, 6 * kMs, std::ref(taken));  // no slice yet, not stalled
  EXPECT_TRUE(taken.ids.empty());
  buffer.release(std::nullopt, true, 6 * kMs, std::ref(taken));  // the camera stopped
  EXPECT_EQ(taken.ids, (std::vector<int>{1, 2}));
  EXPECT_EQ(buffer.released_by_timeout(), 0u);
}

TEST(ScanReorder, GivenEventsAheadThenAScanIsTakenAtOnce) {
  ScanReorderBuffer<int> buffer(150 * kMs);
  Taken taken;
  buffer.push(100 * kMs, 0, 1);  // the slices already reached 120 ms: the scan is late
  buffer.release(120 * kMs, false, 0, std::ref(taken));
  EXPECT_EQ(taken.ids, (std::vector<int>{1}));
  EXPECT_EQ(buffer.held(), 0u);
}

TEST(ScanReorder, GivenZeroHoldThenNothingWaits) {
  ScanReorderBuffer<int> buffer(0);
  Taken taken;
  buffer.push(100 * kMs, 7, 1);
  buffer.release(std::nullopt, false, 7, std::ref(taken));
  EXPECT_EQ(taken.ids, (std::vector<int>{1}));
}

}  // namespace
}  // namespace mmeloc::tracker
