// Pacing by the data's own timestamps: due times follow sensor time divided by the rate.
#include "mmeloc/app/pacer.hpp"
#include "mmeloc/config/reader.hpp"

#include <gtest/gtest.h>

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
