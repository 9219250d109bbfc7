// SPDX-License-Identifier: MIT
// The visibility-matching operator's math (METHOD.md §10) against values
// worked by hand: the ceiling iteration, the linear fallback, the human
// threshold and the veil of a point source.
#include "wardtone/core/histogram.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>
#include <vector>

namespace wardtone {
namespace {

// Samples at chosen bins of a histogram over [1, 1e4] cd/m², 100 bins:
// the darkest at exactly 1 and the brightest at exactly 1e4 fix the range,
// the others sit at bin centres.
std::vector<double> samples_with_bins(const std::vector<int>& per_bin) {
  const double step = std::log(1e4) / 100.0;
  std::vector<double> samples;
  for (int bin = 0; bin < 100; ++bin)
    for (int i = 0; i < per_bin[static_cast<std::size_t>(bin)]; ++i) samples.push_back(std::exp((bin + 0.5) * step));
  samples.front() = 1.0;
  samples.back() = 1e4;
  return samples;
}

// 505 samples in bin 0 and 5 in each other bin: 1000 in all. The world spans
// ln 1e4, twice the display's ln(100 / 1), so the linear ceiling of a bin is
// T * (ln 1e4 / 100) / ln 100 = T / 50.
//   pass 1: T = 1000, ceiling 20: bin 0 loses 485 (more than 25, go on);
//   pass 2: T = 515, ceiling 10.3: bin 0 loses 9.7 (less than 25, stop).
// The curve then takes the cumulative shares of 10.3 + 99 * 5 = 505.3.
TEST(HistogramCurve, LinearCeilingIterationWorkedByHand) {
  std::vector<int> bins(100, 5);
  bins[0] = 505;
  const ToneCurve curve = histogram_tone_curve(samples_with_bins(bins), {}, {1.0, 100.0, Ceiling::linear});
  ASSERT_TRUE(curve.compressed);
  EXPECT_EQ(curve.passes, 2);
  EXPECT_NEAR(curve.adjusted[0], 10.3, 1e-9);
  EXPECT_DOUBLE_EQ(curve.adjusted[1], 5.0);
  EXPECT_DOUBLE_EQ(curve.counts[0], 505.0);
  ASSERT_EQ(curve.log_display.size(), 101u);
  const double total = 505.3;
  EXPECT_NEAR(std::exp(curve.log_display[0]), 1.0, 1e-12);
  EXPECT_NEAR(std::exp(curve.log_display[1]), std::pow(100.0, 10.3 / total), 1e-9);
  EXPECT_NEAR(std::exp(curve.log_display[50]), std::pow(100.0, (10.3 + 49 * 5) / total), 1e-9);
  EXPECT_NEAR(std::exp(curve.log_display[100]), 100.0, 1e-9);
  // Knots at the bin edges of the world range.
  EXPECT_NEAR(curve.world_luminance(0), 1.0, 1e-12);
  EXPECT_NEAR(curve.world_luminance(50), 100.0, 1e-9);
  EXPECT_NEAR(curve.display_luminance(1e4), 100.0, 1e-9);
  // Between knots ln Ld is linear in ln Lw: halfway through bin 50 (in logs).
  const double mid = std::exp(std::log(1e4) * 50.5 / 100.0);
  EXPECT_NEAR(std::log(curve.display_luminance(mid)), (curve.log_display[50] + curve.log_display[51]) / 2.0, 1e-12);
  // Below the samples it goes on proportionally; above, it stays at Ldmax.
  EXPECT_NEAR(curve.display_luminance(0.5), 0.5, 1e-12);
  EXPECT_NEAR(curve.display_luminance(2e4), 100.0, 1e-9);
  EXPECT_EQ(curve.display_luminance(0.0), 0.0);
}

// Where world and display are both on the cones' Weber line (above
// 10^1.9 cd/m²), dLt(L) = L * 10^-1.255, so the human ceiling's factor
// dLt(Ld) / dLt(Lw) * Lw / Ld is 1: the same trims as the linear ceiling.
TEST(HistogramCurve, HumanCeilingOnTheWeberLineIsTheLinearOne) {
  std::vector<int> bins(100, 5);
  bins[0] = 505;
  std::vector<double> samples = samples_with_bins(bins);
  for (double& sample : samples) sample *= 100.0;  // 100 .. 1e6 cd/m²
  const ToneCurve human = histogram_tone_curve(samples, {}, {100.0, 10000.0, Ceiling::human});
  ASSERT_TRUE(human.compressed);
  EXPECT_EQ(human.passes, 2);
  EXPECT_NEAR(human.adjusted[0], 10.3, 1e-6);
  EXPECT_NEAR(std::exp(human.log_display[1]), 100.0 * std::pow(100.0, 10.3 / 505.3), 1e-4);
}

// Below the Weber line the eye's thresholds grow more slowly than the
// luminance, so the human ceiling lets a dark world spread further than
// the linear one does.
TEST(HistogramCurve, HumanCeilingDiffersFromLinearInDimLight) {
  std::vector<int> bins(100, 5);
  bins[0] = 505;
  std::vector<double> samples = samples_with_bins(bins);
  for (double& sample : samples) sample *= 1e-4;  // 1e-4 .. 1 cd/m²
  const ToneCurve human = histogram_tone_curve(samples, {}, {1.0, 100.0, Ceiling::human});
  const ToneCurve linear = histogram_tone_curve(samples, {}, {1.0, 100.0, Ceiling::linear});
  ASSERT_TRUE(linear.compressed);
  EXPECT_NE(human.adjusted, linear.adjusted);
}

TEST(HistogramCurve, LowRangeFallsBackToTheLinearMapping) {
  // A world of 10:1 on a display of 100:1 fits it.
  std::vector<double> samples;
  for (int i = 0; i < 400; ++i) samples.push_back(10.0 * std::pow(10.0, i / 399.0));
  for (Ceiling ceiling : {Ceiling::linear, Ceiling::human, Ceiling::blackwell})
    EXPECT_FALSE(histogram_tone_curve(samples, {}, {1.0, 100.0, ceiling}).compressed) << to_string(ceiling);
  // Wider than the display (1 .. 200 cd/m², ln 200 = 5.30 against
  // ln 100 = 4.61) but nearly all of it at one level: 990 samples at 1 and
  // one in each tenth bin. The ceiling is T * (5.30 / 100) / 4.61 = 0.0115 T:
  // pass 1 (T = 1000) trims 990 - 11.5 = 978.5 from bin 0, leaving 21.5,
  // under 2.5 % of 1000: no compression is needed.
  std::vector<double> peaked(990, 1.0);
  for (int bin = 10; bin < 100; bin += 10) peaked.push_back(std::exp((bin + 0.5) * std::log(200.0) / 100.0));
  peaked.push_back(200.0);
  const ToneCurve fallback = histogram_tone_curve(peaked, {}, {1.0, 100.0, Ceiling::linear});
  EXPECT_FALSE(fallback.compressed);
  EXPECT_EQ(fallback.passes, 1);
  EXPECT_NEAR(fallback.adjusted[0], 1000.0 * std::log(200.0) / 100.0 / std::log(100.0), 1e-9);
  EXPECT_TRUE(fallback.log_display.empty());
  // No range at all, and no usable sample.
  EXPECT_FALSE(histogram_tone_curve(std::vector<double>(10, 5.0), {}, {1.0, 100.0, Ceiling::human}).compressed);
  EXPECT_FALSE(histogram_tone_curve(std::vector<double>{0.0, -1.0, NAN}, {}, {1.0, 100.0, Ceiling::human}).compressed);
}

TEST(HistogramCurve, WeightsCountAsSamples) {
  // Weight 505 on one sample of bin 0 is the hand-worked histogram above.
  std::vector<int> bins(100, 5);
  bins[0] = 1;
  std::vector<double> samples = samples_with_bins(bins);
  std::vector<double> weights(samples.size(), 1.0);
  weights[0] = 505.0;
  const ToneCurve curve = histogram_tone_curve(samples, weights, {1.0, 100.0, Ceiling::linear});
  EXPECT_NEAR(curve.adjusted[0], 10.3, 1e-9);
  EXPECT_THROW(histogram_tone_curve(samples, std::vector<double>(3, 1.0), {1.0, 100.0, Ceiling::linear}),
               std::invalid_argument);
  EXPECT_THROW(histogram_tone_curve(samples, {}, {100.0, 100.0, Ceiling::linear}), std::invalid_argument);
}

TEST(SamplePixels, BinsAre32ndsOfAnOctaveOverTheHistogramsRange) {
  for (int b = 0; b < SamplePixels::bins; ++b) {
    EXPECT_EQ(SamplePixels::bin(SamplePixels::lower_edge(b)), b) << b;
    EXPECT_LT(SamplePixels::lower_edge(b), SamplePixels::lower_edge(b + 1)) << b;
    // 32 bins make an octave.
    if (b + 32 <= SamplePixels::bins) {
      EXPECT_EQ(SamplePixels::lower_edge(b + 32), 2.0 * SamplePixels::lower_edge(b)) << b;
    }
  }
  EXPECT_EQ(SamplePixels::bin(1.0), SamplePixels::bin(1.0312));
  EXPECT_EQ(SamplePixels::bin(1.03125), SamplePixels::bin(1.0) + 1);
  EXPECT_EQ(SamplePixels::bin(1e-30), 0);
  EXPECT_EQ(SamplePixels::bin(1e30), SamplePixels::bins - 1);
  EXPECT_LE(SamplePixels::lower_edge(0), histogram_min_luminance);
  EXPECT_GT(SamplePixels::lower_edge(SamplePixels::bins), histogram_max_luminance);
}

// Pixels for every sample: `per_sample` at the sample's own luminance, and
// the `extra` (sample, luminance, pixels) besides.
struct ExtraPixels {
  std::size_t sample;
  double luminance;
  std::uint32_t pixels;
};
SamplePixels pixels_of(const std::vector<double>& samples, std::uint32_t per_sample,
                       const std::vector<ExtraPixels>& extra = {}) {
  SamplePixels pixels;
  pixels.first.push_back(0);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    std::map<int, std::uint32_t> counts{{SamplePixels::bin(samples[i]), per_sample}};
    for (const ExtraPixels& e : extra)
      if (e.sample == i) counts[SamplePixels::bin(e.luminance)] += e.pixels;
    for (const auto& [bin, n] : counts) pixels.counts.push_back({static_cast<std::uint16_t>(bin), n});
    pixels.first.push_back(pixels.counts.size());
  }
  return pixels;
}

// dLd/dLw across bin k of a curve.
double slope(const ToneCurve& curve, std::size_t k) {
  return (std::exp(curve.log_display[k + 1]) - std::exp(curve.log_display[k])) /
         (curve.world_luminance(k + 1) - curve.world_luminance(k));
}

// 5 samples a bin over 1 .. 1e4 cd/m² and 100 at bin 20 (2.5 cd/m²), 100
// pixels each at its own luminance: the curve is steep at bin 20.
std::vector<double> peaked_samples() {
  std::vector<int> bins(100, 5);
  bins[20] = 100;
  return samples_with_bins(bins);
}
std::size_t first_sample_of_bin(int bin) { return 5 * static_cast<std::size_t>(bin) + (bin > 20 ? 95 : 0); }
double bin_centre(int bin) { return std::exp((bin + 0.5) * std::log(1e4) / 100.0); }

// Each sample at a bin's centre: its pixels' 32nd of an octave lies inside
// its own bin, which they then bind by its own ratio alone.
TEST(HistogramCurve, PixelsAtTheirOwnSamplesLuminanceKeepPcondsCurve) {
  const std::vector<double> samples = peaked_samples();
  for (Ceiling ceiling : {Ceiling::human, Ceiling::blackwell, Ceiling::linear}) {
    const ToneCurve pcond = histogram_tone_curve(samples, {}, {1.0, 100.0, ceiling});
    const ToneCurve own = histogram_tone_curve(samples, {}, {1.0, 100.0, ceiling}, pixels_of(samples, 100));
    ASSERT_TRUE(pcond.compressed) << to_string(ceiling);
    EXPECT_EQ(own.log_display, pcond.log_display) << to_string(ceiling);
    EXPECT_EQ(own.passes, pcond.passes) << to_string(ceiling);
    EXPECT_FALSE(pcond.ceiling_at_cells);
    // The linear ceiling bounds contrast ratios, not thresholds: no cells.
    EXPECT_EQ(own.ceiling_at_cells, ceiling != Ceiling::linear) << to_string(ceiling);
  }
  EXPECT_THROW(histogram_tone_curve(samples, {}, {1.0, 100.0, Ceiling::human}, pixels_of({1.0, 2.0}, 1)),
               std::invalid_argument);
}

// A bright sample (bin 90, 4,000 cd/m²) holding 3,000 pixels at bin 20's
// luminance, 23 % of that bin's 13,000: the eye sees them adapted to the
// bright cell, so the slope across bin 20 may not exceed the threshold
// ratio there, dLt(Ld(L90)) / dLt(L90), which is far below bin 20's own.
// The iteration stops once a pass trims under 2.5 % of the samples, so the
// last curve may stand a few per cent above the ceiling it was trimmed to.
TEST(HistogramCurve, ABrightCellsDarkPixelsTakeItsThresholdRatio) {
  const std::vector<double> samples = peaked_samples();
  const SamplePixels pixels = pixels_of(samples, 100, {{first_sample_of_bin(90), bin_centre(20), 3000}});
  const ToneCurve pcond = histogram_tone_curve(samples, {}, {1.0, 100.0, Ceiling::human});
  const ToneCurve cells = histogram_tone_curve(samples, {}, {1.0, 100.0, Ceiling::human}, pixels);
  ASSERT_TRUE(cells.compressed);
  EXPECT_TRUE(cells.ceiling_at_cells);
  auto ratio_at = [](const ToneCurve& curve, int bin) {
    const double lw = bin_centre(bin);
    return human_threshold(curve.display_luminance(lw)) / human_threshold(lw);
  };
  EXPECT_GT(slope(pcond, 20), 2.0 * ratio_at(pcond, 90));
  EXPECT_LT(slope(cells, 20), 1.05 * ratio_at(cells, 90));
  EXPECT_GT(slope(cells, 20), 0.5 * ratio_at(cells, 90));
  EXPECT_LT(cells.adjusted[20], pcond.adjusted[20]);
  // The other bins keep their own ceiling: bin 60's count is the same.
  EXPECT_EQ(cells.counts, pcond.counts);
  EXPECT_NEAR(cells.adjusted[60], 5.0, 1e-12);
}

// A cell's pixels count with its weight (--fixation-weight): a bright cell
// the histogram leaves out binds nothing, and one that counts twice binds
// with twice its pixels (150 of 10,300 are then 2.9 %).
TEST(HistogramCurve, PixelsCountWithTheirSamplesWeight) {
  const std::vector<double> samples = peaked_samples();
  const ToneCurve pcond = histogram_tone_curve(samples, {}, {1.0, 100.0, Ceiling::human});
  std::vector<double> weights(samples.size(), 1.0);
  auto with_weight = [&](double weight, std::uint32_t n) {
    weights[first_sample_of_bin(90)] = weight;
    return histogram_tone_curve(samples, weights, {1.0, 100.0, Ceiling::human},
                                pixels_of(samples, 100, {{first_sample_of_bin(90), bin_centre(20), n}}));
  };
  const ToneCurve left_out = with_weight(0.0, 3000);
  EXPECT_EQ(left_out.log_display, histogram_tone_curve(samples, weights, {1.0, 100.0, Ceiling::human}).log_display);
  EXPECT_EQ(with_weight(1.0, 150).log_display, pcond.log_display);
  EXPECT_LT(with_weight(2.0, 150).adjusted[20], pcond.adjusted[20]);
}

// Up to 2.5 % of a bin's pixels may lie in stricter cells: 300 of 10,300
// (2.9 %) bind bin 20, 250 of 10,250 (2.4 %) do not.
TEST(HistogramCurve, AFewPixelsInStricterCellsAreSetAside) {
  const std::vector<double> samples = peaked_samples();
  const ToneCurve pcond = histogram_tone_curve(samples, {}, {1.0, 100.0, Ceiling::human});
  auto with_dark_pixels = [&](std::uint32_t n) {
    return histogram_tone_curve(samples, {}, {1.0, 100.0, Ceiling::human},
                                pixels_of(samples, 100, {{first_sample_of_bin(90), bin_centre(20), n}}));
  };
  EXPECT_EQ(with_dark_pixels(250).log_display, pcond.log_display);
  EXPECT_LT(with_dark_pixels(300).adjusted[20], pcond.adjusted[20]);
}

// The brightest sample holds pixels of every bin, as a lamp's cells do in a
// fisheye: no curve but the linear mapping keeps its thresholds, so the
// pixels' own ceiling (pcond's) makes the curve, which still compresses.
TEST(HistogramCurve, WhereNoCurveKeepsTheCellsCeilingPcondsIsTaken) {
  // 100 .. 1e6 cd/m², nearly all of it in the middle, bins 30 to 70.
  std::vector<int> bins(100, 0);
  bins[0] = bins[99] = 1;
  for (int bin = 30; bin <= 70; ++bin) bins[static_cast<std::size_t>(bin)] = 25;
  std::vector<double> samples = samples_with_bins(bins);
  for (double& sample : samples) sample *= 100.0;
  std::vector<ExtraPixels> lamp;
  for (int bin = 0; bin < 100; ++bin) lamp.push_back({samples.size() - 1, 100.0 * bin_centre(bin), 100000});
  const ToneCurve pcond = histogram_tone_curve(samples, {}, {1.0, 100.0, Ceiling::human});
  const ToneCurve cells = histogram_tone_curve(samples, {}, {1.0, 100.0, Ceiling::human}, pixels_of(samples, 100, lamp));
  ASSERT_TRUE(cells.compressed);
  EXPECT_FALSE(cells.ceiling_at_cells);
  EXPECT_EQ(cells.log_display, pcond.log_display);
}

TEST(HumanThreshold, IsPcondsLowerOfRodsAndCones) {
  // Rod plateau 10^-2.86 (pcond: 1.38e-3 below 1.148e-4 cd/m²).
  EXPECT_NEAR(human_threshold(1e-5), std::pow(10.0, -2.86), 1e-12);
  // Rods' Weber line at 0.1 cd/m²: 10^(-1 - 0.395).
  EXPECT_NEAR(human_threshold(0.1), std::pow(10.0, -1.395), 1e-12);
  // Cones' Weber line at 100: 10^(2 - 1.255).
  EXPECT_NEAR(human_threshold(100.0), std::pow(10.0, 0.745), 1e-9);
  // The two meet at log La = -0.0184, where pcond switches.
  const double knee = std::pow(10.0, -0.0184);
  EXPECT_NEAR(std::log10(human_threshold(knee)), -0.0184 - 0.395, 1e-4);
}

// A single bright sample S straight ahead and two dark ones A and B in the
// same plane at 60 and 90 degrees from it (A and B 30 degrees apart).
// Weights cos / (2 (1 - cos)): S-A 0.5 / 1 = 0.5, S-B 0 (at right angles),
// A-B cos 30 / (2 (1 - cos 30)) = 0.866025 / 0.267949 = 3.232051.
//   veil(A) = 0.08 * (0.5 * L + 3.232051 * 0) / (0.5 + 3.232051)
//   veil(B) = 0.08 * (0 * L + 3.232051 * 0) / 3.232051 = 0
//   veil(S) = 0 (the others are black).
TEST(GlareVeil, PointSourceWorkedByHand) {
  const double degree = std::numbers::pi / 180.0;
  const std::vector<Vec3> directions{
      {0.0, 0.0, 1.0}, {std::sin(60 * degree), 0.0, std::cos(60 * degree)}, {1.0, 0.0, 0.0}};
  const double l = 10000.0;
  const std::vector<double> veil = glare_veil(std::vector<double>{l, 0.0, 0.0}, directions);
  ASSERT_EQ(veil.size(), 3u);
  EXPECT_NEAR(veil[1], 0.08 * 0.5 * l / (0.5 + 3.232051), 1e-3);
  EXPECT_NEAR(veil[2], 0.0, 1e-9);
  EXPECT_EQ(veil[0], 0.0);
}

// With only the source lit, the veil of each other sample follows its own
// weight over the sum of its weights: two samples at 10 and 20 degrees
// from the source, each alone with it.
TEST(GlareVeil, FollowsTheCosineWeights) {
  const double degree = std::numbers::pi / 180.0;
  for (double angle : {2.0, 10.0, 20.0, 45.0}) {
    const std::vector<Vec3> directions{{0.0, 0.0, 1.0}, {std::sin(angle * degree), 0.0, std::cos(angle * degree)}};
    const std::vector<double> veil = glare_veil(std::vector<double>{500.0, 0.0}, directions);
    // One other sample: its weight cancels, the veil is 0.08 L at any angle.
    EXPECT_NEAR(veil[1], 0.08 * 500.0, 1e-9) << angle;
  }
  // Three samples: the source S, a dark sample D at 5 degrees and the
  // receiver R at 10 degrees from S (5 from D).
  const std::vector<Vec3> directions{{0.0, 0.0, 1.0},
                                     {std::sin(5 * degree), 0.0, std::cos(5 * degree)},
                                     {std::sin(10 * degree), 0.0, std::cos(10 * degree)}};
  auto w = [](double degrees) {
    const double c = std::cos(degrees * std::numbers::pi / 180.0);
    return c / (2.0 * (1.0 - c));
  };
  const std::vector<double> veil = glare_veil(std::vector<double>{500.0, 0.0, 0.0}, directions);
  EXPECT_NEAR(veil[2], 0.08 * 500.0 * w(10) / (w(10) + w(5)), 1e-9);
  EXPECT_NEAR(veil[1], 0.08 * 500.0 * w(5) / (w(5) + w(5)), 1e-9);
  // Near 1/θ²: w(5) / w(10) is close to 4.
  EXPECT_NEAR(w(5) / w(10), 4.0, 0.05);
}

TEST(ToneCurveTable, AgreesWithTheCurve) {
  std::vector<int> bins(100, 5);
  bins[0] = 505;
  bins[70] = 300;
  const ToneCurve curve = histogram_tone_curve(samples_with_bins(bins), {}, {1.0, 100.0, Ceiling::human});
  ASSERT_TRUE(curve.compressed);
  const ToneCurveTable table(curve);
  for (double lw = 0.3; lw < 3e4; lw *= 1.0137) {
    const double expected = curve.display_luminance(lw);
    EXPECT_NEAR(table.gain(lw) * lw, expected, 2e-4 * expected) << lw;
  }
  EXPECT_NEAR(table.gain(0.0), curve.display_luminance(0.5) / 0.5, 1e-9);
  EXPECT_TRUE(std::isfinite(table.gain(INFINITY)));
}

}  // namespace
}  // namespace wardtone
