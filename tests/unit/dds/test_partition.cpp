#include <gtest/gtest.h>

#include <mmeloc/dds/partition.hpp>
#include <stdexcept>

namespace mmeloc::dds {
namespace {

TEST(PadPartition, NamesThePadsPartition) {
  EXPECT_EQ(pad_partition("A"), "pad.A");
  EXPECT_EQ(pad_partition("pad-07_b"), "pad.pad-07_b");
  EXPECT_EQ(kAllPadsPartition, "pad.*");
}

TEST(PadPartition, RejectsIdsThatWouldBreakIsolation) {
  // Wildcards would make a pad's writer match other pads' readers.
  for (const char* bad : {"", "*", "A*", "A?", "[AB]", "A.B", "A/B", "abcdefghijklmnopq"}) {
    EXPECT_FALSE(is_valid_pad_id(bad)) << bad;
    EXPECT_THROW(pad_partition(bad), std::invalid_argument) << bad;
  }
  EXPECT_TRUE(is_valid_pad_id("abcdefghijklmnop"));  // 16 characters
}

}  // namespace
}  // namespace mmeloc::dds
