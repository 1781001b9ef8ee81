// GIVEN the start number mmeloc-launch puts in the environment
// WHEN a program reads it
// THEN it is that number, and 1 when unset or not a positive integer.
#include <gtest/gtest.h>

#include <cstdlib>

#include "mmeloc/app/main.hpp"

namespace mmeloc::app {
namespace {

struct StartNumber : ::testing::Test {
  void TearDown() override { unsetenv(kStartNumberVariable); }
};

TEST_F(StartNumber, GivenNoVariableThenTheFirstStart) {
  unsetenv(kStartNumberVariable);
  EXPECT_EQ(start_number_from_environment(), 1);
}

TEST_F(StartNumber, GivenANumberThenThatStart) {
  setenv(kStartNumberVariable, "3", 1);
  EXPECT_EQ(start_number_from_environment(), 3);
}

TEST_F(StartNumber, GivenGarbageOrZeroThenTheFirstStart) {
  for (const char* bad : {"", "x", "2x", "0", "-4"}) {
    setenv(kStartNumberVariable, bad, 1);
    EXPECT_EQ(start_number_from_environment(), 1) << bad;
  }
}

}  // namespace
}  // namespace mmeloc::app
