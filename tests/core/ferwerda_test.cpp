// SPDX-License-Identifier: MIT
#include "wardtone/core/ferwerda.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace wardtone {
namespace {

// The knee pieces evaluated on their own, to measure how far the published
// fit misses itself at the knots.
double cone_knee(double log_la) { return std::pow(0.249 * log_la + 0.65, 2.7) - 0.72; }
double rod_knee(double log_la) { return std::pow(0.405 * log_la + 1.6, 2.18) - 2.86; }

// Just inside a knot, far enough for the piece to be taken, close enough for
// the slope (at most about 1.3 per log unit) to move the value by < 1e-9.
constexpr double inside = 1e-10;

TEST(FerwerdaTvi, ConeKnotsTakeTheOuterPieces) {
  EXPECT_DOUBLE_EQ(cone_log_threshold(-2.6), -0.72);
  EXPECT_DOUBLE_EQ(cone_log_threshold(1.9), 1.9 - 1.255);
  EXPECT_DOUBLE_EQ(cone_log_threshold(-5.0), -0.72);
  EXPECT_DOUBLE_EQ(cone_log_threshold(4.0), 4.0 - 1.255);
}

TEST(FerwerdaTvi, ConeKnotsBothSidesAndTheirJumps) {
  // Lower knot: the knee starts 1.05e-7 log units above the plateau.
  EXPECT_DOUBLE_EQ(cone_log_threshold(-2.6 - inside), -0.72);
  EXPECT_NEAR(cone_log_threshold(-2.6 + inside), -0.72, 2e-7);
  EXPECT_NEAR(cone_knee(-2.6) - (-0.72), 1.048e-7, 1e-10);
  // Upper knot: the published fit misses the Weber line by 0.0031 log units
  // (0.73% in threshold); nothing more than that is allowed.
  EXPECT_NEAR(cone_log_threshold(1.9 - inside), 0.648138, 1e-6);
  EXPECT_NEAR(cone_log_threshold(1.9 + inside), 0.645, 1e-9);
  const double jump = cone_knee(1.9) - (1.9 - 1.255);
  EXPECT_NEAR(jump, 0.0031375, 1e-7);
  EXPECT_LT(std::abs(cone_log_threshold(1.9 - inside) - cone_log_threshold(1.9 + inside)), 0.0032);
}

TEST(FerwerdaTvi, RodKnotsTakeTheOuterPieces) {
  EXPECT_DOUBLE_EQ(rod_log_threshold(-3.94), -2.86);
  EXPECT_DOUBLE_EQ(rod_log_threshold(-1.44), -1.44 - 0.395);
  EXPECT_DOUBLE_EQ(rod_log_threshold(-7.0), -2.86);
  EXPECT_DOUBLE_EQ(rod_log_threshold(2.0), 2.0 - 0.395);
}

TEST(FerwerdaTvi, RodKnotsBothSidesAndTheirJumps) {
  // Lower knot: 6.9e-6 log units.
  EXPECT_DOUBLE_EQ(rod_log_threshold(-3.94 - inside), -2.86);
  EXPECT_NEAR(rod_log_threshold(-3.94 + inside), -2.86, 1e-5);
  EXPECT_NEAR(rod_knee(-3.94) - (-2.86), 6.934e-6, 1e-9);
  // Upper knot: 0.0120 log units (2.8% in threshold), the fit's own gap.
  EXPECT_NEAR(rod_log_threshold(-1.44 - inside), -1.823013, 1e-6);
  EXPECT_NEAR(rod_log_threshold(-1.44 + inside), -1.835, 1e-9);
  EXPECT_NEAR(rod_knee(-1.44) - (-1.44 - 0.395), 0.0119874, 1e-7);
  EXPECT_LT(std::abs(rod_log_threshold(-1.44 - inside) - rod_log_threshold(-1.44 + inside)), 0.0121);
}

TEST(FerwerdaTvi, KnownValuesInsideTheKnees) {
  // 0.65^2.7 - 0.72 and so on, worked independently.
  EXPECT_NEAR(cone_log_threshold(0.0), -0.4074885, 1e-7);
  EXPECT_NEAR(cone_log_threshold(1.0), 0.0301553, 1e-7);
  EXPECT_NEAR(cone_log_threshold(-1.0), -0.6351817, 1e-7);
  EXPECT_NEAR(cone_log_threshold(std::log10(50.0)), 0.4896697, 1e-7);
  EXPECT_NEAR(rod_log_threshold(-2.0), -2.2618267, 1e-7);
  EXPECT_NEAR(rod_log_threshold(-3.0), -2.7351742, 1e-7);
  EXPECT_NEAR(cone_threshold(50.0), 3.0879464, 1e-6);
  EXPECT_NEAR(rod_threshold(0.01), std::pow(10.0, -2.2618267), 1e-9);
}

TEST(FerwerdaTvi, CatchesThePortThatSwapsBaseAndExponent) {
  // 2.18^(0.405 log La + 1.6) - 2.86: -1.009 at log La = -2, where the fit
  // gives -2.262, and -1.857 at the lower knot instead of -2.86.
  auto buggy = [](double log_la) { return std::pow(2.18, 0.405 * log_la + 1.6) - 2.86; };
  for (double log_la : {-3.5, -3.0, -2.0, -1.5}) {
    EXPECT_GT(std::abs(rod_log_threshold(log_la) - buggy(log_la)), 0.5) << log_la;
  }
  EXPECT_NEAR(rod_log_threshold(-2.0), -2.2618, 1e-4);
  EXPECT_NEAR(buggy(-2.0), -1.0091, 1e-4);
  // The buggy knee would also leave the plateau with a step of a log unit.
  EXPECT_NEAR(rod_log_threshold(-3.94 + inside), rod_log_threshold(-3.94), 1e-5);
  EXPECT_GT(std::abs(buggy(-3.94) - rod_log_threshold(-3.94)), 1.0);
}

TEST(FerwerdaTvi, ThresholdsRiseWithAdaptationAwayFromTheJumps) {
  // Non-decreasing over the whole range (the jumps at 1.9 and -1.44 go down
  // by their size, so steps straddling them are left out).
  double previous_cone = -1e9, previous_rod = -1e9;
  for (double log_la = -8.0; log_la <= 8.0; log_la += 0.01) {
    double cone = cone_log_threshold(log_la), rod = rod_log_threshold(log_la);
    if (std::abs(log_la - 1.9) > 0.02) {
      EXPECT_GE(cone, previous_cone) << log_la;
    }
    if (std::abs(log_la + 1.44) > 0.02) {
      EXPECT_GE(rod, previous_rod) << log_la;
    }
    previous_cone = cone;
    previous_rod = rod;
  }
}

TEST(FerwerdaTvi, ZeroAdaptationIsTheAbsoluteThreshold) {
  EXPECT_DOUBLE_EQ(cone_threshold(0.0), std::pow(10.0, -0.72));
  EXPECT_DOUBLE_EQ(rod_threshold(0.0), std::pow(10.0, -2.86));
  EXPECT_DOUBLE_EQ(cone_threshold(-1.0), std::pow(10.0, -0.72));
}

TEST(FerwerdaMultipliers, MatchThresholdsAcrossWorldAndDisplay) {
  const double lda = 50.0;
  for (double lwa : {1e-5, 1e-3, 0.1, 1.0, 10.0, 1000.0, 1e5}) {
    double mp = ferwerda_cone_multiplier(lwa, lda);
    EXPECT_NEAR(mp * cone_threshold(lwa), cone_threshold(lda), 1e-12 * cone_threshold(lda)) << lwa;
    // Rods in the world against cones on the display.
    double ms = ferwerda_rod_multiplier(lwa, lda);
    EXPECT_NEAR(ms * rod_threshold(lwa), cone_threshold(lda), 1e-12 * cone_threshold(lda)) << lwa;
  }
  EXPECT_DOUBLE_EQ(ferwerda_cone_multiplier(50.0, 50.0), 1.0);
  // At Lwa = 1000 on a 100 cd/m² display: tp(50) / 10^(3 - 1.255).
  EXPECT_NEAR(ferwerda_cone_multiplier(1000.0, 50.0), 0.05554817, 1e-8);
}

TEST(FerwerdaMultipliers, RodMultiplierUsesTheDisplaysConeThreshold) {
  // The alternative ts(Lda) / ts(Lwa) is larger by ts(50) / tp(50).
  const double lwa = 1e-3;
  double paper = ferwerda_rod_multiplier(lwa, 50.0);
  double rods_on_display = rod_threshold(50.0) / rod_threshold(lwa);
  EXPECT_NEAR(rods_on_display / paper, rod_threshold(50.0) / cone_threshold(50.0), 1e-9);
  EXPECT_NEAR(rods_on_display / paper, 6.5216, 1e-3);
}

TEST(FerwerdaMesopicWeight, RampsInLogLuminanceAcrossTheCieMesopicRange) {
  EXPECT_DOUBLE_EQ(mesopic_weight(0.0), 1.0);
  EXPECT_DOUBLE_EQ(mesopic_weight(1e-6), 1.0);
  EXPECT_DOUBLE_EQ(mesopic_weight(std::pow(10.0, -2.6)), 1.0);
  EXPECT_DOUBLE_EQ(mesopic_weight(0.005), 1.0);
  EXPECT_DOUBLE_EQ(mesopic_weight(5.0), 0.0);
  EXPECT_DOUBLE_EQ(mesopic_weight(1000.0), 0.0);
  // Geometric middle of 0.005 and 5.
  EXPECT_NEAR(mesopic_weight(std::sqrt(0.005 * 5.0)), 0.5, 1e-12);
  // One decade of the three.
  EXPECT_NEAR(mesopic_weight(0.05), 2.0 / 3.0, 1e-12);
  // Continuous at the knots and falling in between.
  EXPECT_NEAR(mesopic_weight(0.005 * (1 + 1e-9)), 1.0, 1e-9);
  EXPECT_NEAR(mesopic_weight(5.0 * (1 - 1e-9)), 0.0, 1e-9);
  double previous = 2.0;
  for (double log_l = -3.0; log_l <= 1.0; log_l += 0.05) {
    double k = mesopic_weight(std::pow(10.0, log_l));
    EXPECT_LE(k, previous);
    EXPECT_GE(k, 0.0);
    EXPECT_LE(k, 1.0);
    previous = k;
  }
}

TEST(FerwerdaFactors, CollectsTheMultipliersAndTheWeight) {
  FerwerdaFactors f = ferwerda_factors(0.1, 0.25, 50.0);
  EXPECT_DOUBLE_EQ(f.mp, ferwerda_cone_multiplier(0.1, 50.0));
  EXPECT_DOUBLE_EQ(f.ms, ferwerda_rod_multiplier(0.25, 50.0));
  EXPECT_DOUBLE_EQ(f.k, mesopic_weight(0.1));
  EXPECT_DOUBLE_EQ(f.lwa_scotopic, 0.25);
}

TEST(FerwerdaScotopicLuminance, LarsonApproximationKnownValues) {
  // Equal-energy white: 1.33 * 3 - 1.68.
  EXPECT_NEAR(scotopic_luminance(1.0, 1.0, 1.0), 2.31, 1e-12);
  // D65 and illuminant A whites (Y = 1).
  EXPECT_NEAR(scotopic_luminance(0.95047, 1.0, 1.08883), 2.572916, 1e-6);
  EXPECT_NEAR(scotopic_luminance(1.09850, 1.0, 0.35585), 1.291584, 1e-6);
}

TEST(FerwerdaScotopicLuminance, ScalesWithIntensity) {
  const double base = scotopic_luminance(0.3, 0.5, 0.9);
  for (double c : {1e-6, 0.5, 7.0, 1e6}) EXPECT_NEAR(scotopic_luminance(0.3 * c, 0.5 * c, 0.9 * c), c * base, 1e-12 * c);
}

TEST(FerwerdaScotopicLuminance, ClampsAtZero) {
  // Beyond the red end of the locus the approximation goes negative.
  EXPECT_LT(0.1 * (1.33 * (1.0 + 0.1 / 1.0) - 1.68), 0.0);
  EXPECT_EQ(scotopic_luminance(1.0, 0.1, 0.0), 0.0);
  EXPECT_EQ(scotopic_luminance(0.0, 1.0, 1.0), 0.0);
  EXPECT_EQ(scotopic_luminance(-1.0, 1.0, 1.0), 0.0);
  EXPECT_EQ(scotopic_luminance(0.0, 0.0, 0.0), 0.0);
  EXPECT_EQ(scotopic_luminance(std::numeric_limits<double>::quiet_NaN(), 1.0, 1.0), 0.0);
  EXPECT_EQ(scotopic_luminance(1.0, std::numeric_limits<double>::quiet_NaN(), 1.0), 0.0);
}

TEST(MethodMeanValueFactor, PutsTheAverageAtHalf) {
  EXPECT_DOUBLE_EQ(mean_value_scale_factor(1.0), 0.5);
  EXPECT_DOUBLE_EQ(mean_value_scale_factor(250.0) * 250.0, 0.5);
  EXPECT_DOUBLE_EQ(mean_value_scale_factor(1e-4) * 1e-4, 0.5);
  EXPECT_THROW(mean_value_scale_factor(0.0), std::invalid_argument);
  EXPECT_THROW(mean_value_scale_factor(-1.0), std::invalid_argument);
  EXPECT_THROW(mean_value_scale_factor(std::numeric_limits<double>::infinity()), std::invalid_argument);
}

}  // namespace
}  // namespace wardtone
