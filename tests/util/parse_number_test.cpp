// Strict number parsing (src/penumbra/util/parse_number.h): no wrap-around, no negative
// unsigned values, no silent rounding, nothing non-finite.

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

#include "penumbra/util/parse_number.h"

namespace penumbra {
namespace {

TEST(ParseNumber, IntegersAreWholeAndInRange) {
  EXPECT_EQ(ParseInteger<int>("42"), 42);
  EXPECT_EQ(ParseInteger<int>("-7"), -7);
  EXPECT_EQ(ParseInteger<int>("+7"), 7);
  EXPECT_EQ(ParseInteger<int>("2147483647"), std::numeric_limits<int>::max());
  EXPECT_EQ(ParseInteger<uint64_t>("18446744073709551615"), std::numeric_limits<uint64_t>::max());
  for (const char* bad : {"", "+", "-", "++1", " 1", "1 ", "1.0", "1e3", "0x10", "2^64", "4294967312x16"})
    EXPECT_FALSE(ParseInteger<int>(bad)) << bad;
  EXPECT_FALSE(ParseInteger<int>("2147483648"));                 // would wrap
  EXPECT_FALSE(ParseInteger<int>("4294967312"));                 // would wrap to 16 in 32 bits
  EXPECT_FALSE(ParseInteger<uint64_t>("-1"));                    // would wrap to 2^64 - 1
  EXPECT_FALSE(ParseInteger<uint64_t>("18446744073709551616"));  // 2^64
}

TEST(ParseNumber, FiniteNumbersOnly) {
  EXPECT_EQ(ParseFiniteNumber("0.5"), 0.5);
  EXPECT_EQ(ParseFiniteNumber("-2"), -2.0);
  EXPECT_EQ(ParseFiniteNumber("+1e-3"), 1e-3);
  for (const char* bad : {"", "nan", "NaN", "inf", "-inf", "infinity", "1e400", "1x", "0.5 ", "--1"})
    EXPECT_FALSE(ParseFiniteNumber(bad)) << bad;
}

}  // namespace
}  // namespace penumbra
