#include "monitor_amcl/kld.h"

#include <gtest/gtest.h>

#include <cmath>

namespace monitor_amcl {
namespace {

TEST(KldTest, BoundsAndGrowth) {
  EXPECT_EQ(KldSampleCount(0, 0.01, 0.99, 100, 5000), 5000);
  EXPECT_EQ(KldSampleCount(1, 0.01, 0.99, 100, 5000), 5000);
  EXPECT_EQ(KldSampleCount(2, 0.01, 0.99, 100, 5000), 100);  // clamped to min
  EXPECT_EQ(KldSampleCount(100000, 0.01, 0.99, 100, 5000), 5000);
  int previous = 0;
  for (int k = 2; k < 400; ++k) {
    const int n = KldSampleCount(k, 0.05, 2.33, 1, 1000000);
    EXPECT_GE(n, previous);
    previous = n;
  }
  // Fox's formula for k = 50, err = 0.05, z = 2.33 (99 %).
  const double b = 2.0 / (9.0 * 49);
  const double expected = std::ceil(49 / 0.1 * std::pow(1 - b + std::sqrt(b) * 2.33, 3));
  EXPECT_EQ(KldSampleCount(50, 0.05, 2.33, 1, 1000000), static_cast<int>(expected));
  // For large k the count approaches the chi-square quantile / (2 err) ~ (k - 1) / (2 err).
  EXPECT_NEAR(KldSampleCount(10000, 0.01, 0.0, 1, 100000000) / (9999 / 0.02), 1.0, 0.01);
}

TEST(KldTest, PoseBins) {
  EXPECT_EQ(PoseBin(0.1, 0.1, 0.01, 0.5, 0.1745), PoseBin(0.4, 0.2, 0.1, 0.5, 0.1745));
  EXPECT_NE(PoseBin(0.1, 0.1, 0.01, 0.5, 0.1745), PoseBin(0.6, 0.1, 0.01, 0.5, 0.1745));
  EXPECT_NE(PoseBin(-0.1, 0.1, 0.01, 0.5, 0.1745), PoseBin(0.1, 0.1, 0.01, 0.5, 0.1745));
  EXPECT_NE(PoseBin(0.1, 0.1, 0.01, 0.5, 0.1745), PoseBin(0.1, 0.1, 0.2, 0.5, 0.1745));
}

}  // namespace
}  // namespace monitor_amcl
