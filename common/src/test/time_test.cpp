// The one definition of time (edl/time.hpp): seconds <-> nanoseconds, the
// step range, and steps covering a duration, against values worked by hand.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "edl/time.hpp"

namespace edl {
namespace {

TEST(Time, SecondsAndNanoseconds) {
  EXPECT_EQ(FromSeconds(0.01), 10'000'000);
  EXPECT_EQ(FromSeconds(1e-9), 1);
  EXPECT_EQ(FromSeconds(0.4e-9), 0);  // to the nearest nanosecond
  EXPECT_EQ(FromSeconds(-2.5), -2'500'000'000);
  EXPECT_DOUBLE_EQ(ToSeconds(285'315'000'000), 285.315);
  EXPECT_THROW(FromSeconds(std::numeric_limits<double>::infinity()), std::invalid_argument);
  EXPECT_THROW(FromSeconds(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_THROW(FromSeconds(1e10), std::invalid_argument);  // past +-292 years
}

TEST(Time, StepRange) {
  EXPECT_TRUE(StepInRange(1e-6));
  EXPECT_TRUE(StepInRange(10.0));
  EXPECT_FALSE(StepInRange(0.9e-6));
  EXPECT_FALSE(StepInRange(10.000001));
  EXPECT_FALSE(StepInRange(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(StepFromSeconds(0.005), 5'000'000);
  EXPECT_THROW(StepFromSeconds(0.0), std::invalid_argument);
  EXPECT_THROW(StepFromSeconds(11.0), std::invalid_argument);
}

TEST(Time, StepsCovering) {
  EXPECT_EQ(StepsCovering(0.1, 10'000'000), 10U);  // exactly 10 steps, not 11 for rounding
  EXPECT_EQ(StepsCovering(0.1, 5'000'000), 20U);
  EXPECT_EQ(StepsCovering(0.1001, 10'000'000), 11U);
  EXPECT_EQ(StepsCovering(0.1, 30'000'000), 4U);
  EXPECT_EQ(StepsCovering(0.0, 10'000'000), 0U);
  EXPECT_EQ(StepsCovering(-1.0, 10'000'000), 0U);
  EXPECT_EQ(StepsCovering(1.0, 0), 0U);
}

}  // namespace
}  // namespace edl
