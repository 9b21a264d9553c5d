#include "system/msgs/time.hpp"

#include <gtest/gtest.h>

namespace sylva::msgs {
namespace {

TEST(Time, SecondsRoundTripToTheNanosecond) {
  EXPECT_EQ(SecondsToNs(1.5), 1'500'000'000);
  EXPECT_EQ(SecondsToNs(-0.25), -250'000'000);
  EXPECT_EQ(SecondsToNs(1e-9 * 0.6), 1);  // rounds to nearest, not truncates
  EXPECT_DOUBLE_EQ(NsToSeconds(2'500'000'000), 2.5);
}

}  // namespace
}  // namespace sylva::msgs
