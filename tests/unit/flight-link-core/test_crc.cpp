#include <gtest/gtest.h>

#include <random>

#include "mmeloc/flight_link/crc.hpp"
#include "test_util.hpp"

namespace fl = mmeloc::flight_link;

TEST(FlightLinkCrc, CheckValueOfTheCatalogue) {
  // GIVEN the CRC catalogue's check input WHEN summed THEN CRC-16/MCRF4XX's check value 0x6F91.
  EXPECT_EQ(fl::crc_accumulate(std::string_view("123456789")), 0x6F91);
  EXPECT_EQ(fl::test::bitwise_crc(std::string_view("123456789")), 0x6F91);
}

TEST(FlightLinkCrc, ByteWiseEqualsBitWiseOnRandomData) {
  std::mt19937 rng(7);
  for (int n = 0; n < 200; ++n) {
    std::vector<std::uint8_t> data(static_cast<std::size_t>(n));
    for (auto& b : data) b = static_cast<std::uint8_t>(rng());
    EXPECT_EQ(fl::crc_accumulate(data), fl::test::bitwise_crc(data)) << n;
  }
}
