// SPDX-License-Identifier: MIT
#include "wardtone/core/ward.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace wardtone {
namespace {

struct WorkedValue {
  double lwa, m, n, display;
};

// METHOD.md §1, Ldmax 100 and Lda 50. The table gives six significant
// digits; n is checked to 1e-6 absolute, m to half a unit of its last digit.
constexpr WorkedValue worked_values[] = {
    {0.01, 39.6091, 0.396091, 0.00396},   {0.1, 26.5258, 0.265258, 0.0265},
    {1, 12.0260, 0.120260, 0.120},        {10, 3.28085, 0.0328085, 0.328},
    {50, 1, 0.01, 0.5},                   {100, 0.567198, 0.00567198, 0.567},
    {1000, 0.0732932, 7.32932e-4, 0.733}, {10000, 0.00818031, 8.18031e-5, 0.818},
};

TEST(WardScaleFactor, MatchesTheWorkedValues) {
  for (const auto& value : worked_values) {
    SCOPED_TRACE(value.lwa);
    EXPECT_NEAR(ward_multiplier(value.lwa, 50.0), value.m, 5e-6 * value.m);
    EXPECT_NEAR(ward_scale_factor(value.lwa, 50.0, 100.0), value.n, 1e-6);
    // A pixel at the adaptation luminance; the table rounds to three digits.
    EXPECT_NEAR(ward_scale_factor(value.lwa, 50.0, 100.0) * value.lwa, value.display, 5e-4);
  }
}

TEST(WardScaleFactor, ThresholdAtAdaptationIsBlackwells) {
  EXPECT_NEAR(blackwell_threshold(0.0), 0.0594 * std::pow(1.219, 2.5), 1e-15);
  EXPECT_NEAR(blackwell_threshold(1.0), 0.0594 * std::pow(2.219, 2.5), 1e-12);
  EXPECT_NEAR(blackwell_threshold(100.0), 0.0594 * std::pow(1.219 + std::pow(100.0, 0.4), 2.5), 1e-12);
}

TEST(WardScaleFactor, JustVisibleStepsStayJustVisibleOverTenDecades) {
  for (double lda : {1.0, 50.0, 250.0}) {
    for (double exponent = -4.0; exponent <= 6.0; exponent += 0.125) {
      double lwa = std::pow(10.0, exponent);
      double m = ward_multiplier(lwa, lda);
      EXPECT_NEAR(m * blackwell_threshold(lwa) / blackwell_threshold(lda), 1.0, 1e-12) << "Lwa " << lwa;
    }
  }
}

TEST(WardScaleFactor, EqualAdaptationsGiveUnitMultiplier) {
  EXPECT_DOUBLE_EQ(ward_multiplier(50.0, 50.0), 1.0);
  EXPECT_DOUBLE_EQ(ward_scale_factor(50.0, 50.0, 100.0), 0.01);
  EXPECT_DOUBLE_EQ(ward_scale_factor(50.0, 50.0, 250.0), 0.004);
}

TEST(WardScaleFactor, DimmerWorldsGetLargerMultipliers) {
  double previous = ward_multiplier(1e-4, 50.0);
  for (double lwa = 1e-3; lwa <= 1e6; lwa *= 10.0) {
    double m = ward_multiplier(lwa, 50.0);
    EXPECT_LT(m, previous);
    previous = m;
  }
}

}  // namespace
}  // namespace wardtone
