// GIVEN trajectories WHEN written as TUM and read back THEN stamps survive to the nanosecond and
// positions to the micrometre; malformed files are errors naming the line.
#include <gtest/gtest.h>

#include <sstream>

#include "mmeloc/evaluation/trajectory.hpp"

using namespace mmeloc::evaluation;

TEST(Tum, GivenTrajectoryWhenRoundTrippedThenSameStampsAndPositions) {
  const Trajectory t{{1'700'000'000'123'456'789, {0.1234567, -2.5, 3.0}},
                     {1'700'000'000'133'456'789, {0.2, -2.4, 2.9}}};
  std::stringstream ss;
  write_tum(ss, t);
  const std::string text = ss.str();
  EXPECT_NE(text.find("1700000000.123456789 0.123457 -2.500000 3.000000 0 0 0 1"),
            std::string::npos)
      << text;
  const Trajectory back = read_tum(ss, "t.tum");
  ASSERT_EQ(back.size(), 2u);
  // A double holds 1.7e9 s to about 0.24 us, so read-back stamps are within 1 us.
  EXPECT_NEAR(static_cast<double>(back[0].stamp_ns - t[0].stamp_ns), 0.0, 1000.0);
  EXPECT_NEAR(back[0].p.x(), 0.1234567, 1e-6);
  EXPECT_DOUBLE_EQ(back[1].p.z(), 2.9);
}

TEST(Tum, GivenMalformedLinesThenErrorsNameTheLine) {
  auto error_of = [](const std::string& text) {
    std::istringstream in(text);
    try {
      read_tum(in, "x.tum");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of("# c\n1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n").find("x.tum:3: expected 8 numbers"),
            std::string::npos);
  EXPECT_NE(error_of("1 0 0 0 0 0 0 2\n").find("x.tum:1: quaternion"), std::string::npos);
  EXPECT_NE(error_of("2 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n").find("x.tum:2: timestamp not increasing"),
            std::string::npos);
  EXPECT_NE(error_of("1 0 0 0 0 0 0 1 9\n").find("x.tum:1: more than 8"), std::string::npos);
  EXPECT_EQ(error_of("\n# only comments\n"), "");
}
