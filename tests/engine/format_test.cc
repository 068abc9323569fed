// FormatNumber: the one formatter of numbers in error messages (engine/format.h).
#include "engine/format.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace interlock {
namespace {

TEST(FormatNumber, ShowsTheValueWrittenWithoutTrailingZeros) {
  EXPECT_EQ(FormatNumber(0.0), "0");
  EXPECT_EQ(FormatNumber(-0.0), "-0");
  EXPECT_EQ(FormatNumber(1.0), "1");
  EXPECT_EQ(FormatNumber(-2.5), "-2.5");
  EXPECT_EQ(FormatNumber(0.1), "0.1");
  EXPECT_EQ(FormatNumber(0.0001), "0.0001");
  EXPECT_EQ(FormatNumber(200000.0), "200000");
  EXPECT_EQ(FormatNumber(123456.0), "123456");
}

TEST(FormatNumber, LargeAndSmallBoundsReadInExponentForm) {
  // As printf's %g would write them: a bound of 1e12 must not read as thirteen digits.
  EXPECT_EQ(FormatNumber(1e12), "1e+12");
  EXPECT_EQ(FormatNumber(1e6), "1e+06");
  EXPECT_EQ(FormatNumber(2.5e7), "2.5e+07");
  EXPECT_EQ(FormatNumber(1e-6), "1e-06");
  EXPECT_EQ(FormatNumber(-1e-5), "-1e-05");
  EXPECT_EQ(FormatNumber(1.5e-7), "1.5e-07");
  EXPECT_EQ(FormatNumber(1e308), "1e+308");
  EXPECT_EQ(FormatNumber(5e-324), "5e-324");
}

TEST(FormatNumber, KeepsEveryDigitNeededToRoundTrip) {
  // Unlike %.6g, a value is never rounded: the message shows exactly the number found.
  EXPECT_EQ(FormatNumber(1234567.0), "1234567");
  EXPECT_EQ(FormatNumber(0.1234567), "0.1234567");
  EXPECT_EQ(FormatNumber(1.0 / 3.0), "0.3333333333333333");
  EXPECT_EQ(FormatNumber(1.2345678e-9), "1.2345678e-09");
  for (double v : {1.0 / 3.0, 2.0 / 3.0 * 1e-9, 6.02214076e23, 0.1 + 0.2}) {
    EXPECT_EQ(std::stod(FormatNumber(v)), v) << FormatNumber(v);
  }
}

TEST(FormatNumber, NonFiniteValues) {
  EXPECT_EQ(FormatNumber(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(FormatNumber(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(FormatNumber(std::nan("")), "nan");
}

}  // namespace
}  // namespace interlock
