// Pacing by the data's own timestamps: due times follow sensor time divided by the rate.
#include "mmeloc/app/pacer.hpp"
#include "mmeloc/config/reader.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <string>

using mmeloc::app::Pacer;
using mmeloc::app::PacingParams;
using mmeloc::app::pacing_from_string;

TEST(Pacer, GivenFastModeThenNothingIsEverDue) {
  Pacer p(pacing_from_string("fast"));
  EXPECT_FALSE(p.due(0).has_value());
  EXPECT_FALSE(p.due(5'000'000'000).has_value());
}

TEST(Pacer, GivenRateTwoThenOneSensorSecondIsHalfAWallSecond) {
  Pacer p(pacing_from_string("2"));
  const auto t0 = p.due(10'000'000'000);  // anchors
  const auto t1 = p.due(11'000'000'000);
  ASSERT_TRUE(t0 && t1);
  EXPECT_EQ(std::chrono::duration_cast<std::chrono::milliseconds>(*t1 - *t0).count(), 500);
}

TEST(Pacer, GivenRealtimeThenOffsetsEqualSensorTime) {
  Pacer p(pacing_from_string("realtime"));
  const auto t0 = p.due(0);
  const auto t1 = p.due(250'000'000);
  ASSERT_TRUE(t0 && t1);
  EXPECT_EQ(std::chrono::duration_cast<std::chrono::milliseconds>(*t1 - *t0).count(), 250);
}

TEST(Pacer, GivenBadPacingTextThenInvalidArgument) {
  EXPECT_THROW(pacing_from_string("quick"), std::invalid_argument);
  EXPECT_THROW(pacing_from_string("0"), std::invalid_argument);
  EXPECT_THROW(pacing_from_string("2x"), std::invalid_argument);
}

TEST(Pacer, GivenPacingSectionThenModeAndRateAreRead) {
  auto doc = mmeloc::config::Document::load_string("pacing:\n  mode: rate\n  rate: 4\n", "p.yaml");
  const PacingParams p = mmeloc::app::parse_pacing(doc.root());
  EXPECT_EQ(p.mode, PacingParams::Mode::kRate);
  EXPECT_DOUBLE_EQ(p.rate, 4.0);
  auto none = mmeloc::config::Document::load_string("other: 1\n", "p.yaml");
  EXPECT_EQ(mmeloc::app::parse_pacing(none.root()).mode, PacingParams::Mode::kRealtime);
}

namespace {
std::int64_t realtime_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}
}  // namespace

// GIVEN two sources sharing an epoch 2 s ahead WHEN one is asked first for a late stamp and the
// other for an early one THEN both put a stamp at the same instant (epoch + stamp), unlike
// self-anchored pacers, whose first stamp is always due now.
TEST(Pacer, GivenASharedEpochThenEverySourceDueAtEpochPlusStamp) {
  const std::int64_t epoch = realtime_now_ns() + 2'000'000'000;
  Pacer late_starter(pacing_from_string("realtime"), epoch);
  Pacer early_starter(pacing_from_string("realtime"), epoch);
  const auto a = late_starter.due(3'000'000'000);  // first call at sensor time 3 s
  const auto b = early_starter.due(0);              // first call at sensor time 0
  const auto b3 = early_starter.due(3'000'000'000);
  ASSERT_TRUE(a && b && b3);
  EXPECT_NEAR(std::chrono::duration<double>(*a - *b3).count(), 0.0, 0.01);
  EXPECT_NEAR(std::chrono::duration<double>(*b - std::chrono::steady_clock::now()).count(), 2.0,
              0.25);  // the wall-to-steady conversion, not a speed: generous
}

TEST(Pacer, GivenTheEpochVariableThenParsedAndBadValuesNamed) {
  unsetenv(mmeloc::app::kSimEpochVariable);
  EXPECT_FALSE(mmeloc::app::sim_epoch_from_environment().has_value());
  setenv(mmeloc::app::kSimEpochVariable, "1700000000000000000", 1);
  EXPECT_EQ(mmeloc::app::sim_epoch_from_environment(), 1700000000000000000);
  for (const char* bad : {"soon", "12abc", "-5"}) {
    setenv(mmeloc::app::kSimEpochVariable, bad, 1);
    try {
      (void)mmeloc::app::sim_epoch_from_environment();
      ADD_FAILURE() << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("MMELOC_SIM_EPOCH_NS"), std::string::npos);
    }
  }
  unsetenv(mmeloc::app::kSimEpochVariable);
}
