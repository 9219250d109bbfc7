// SPDX-License-Identifier: MIT
// The histogram operator and the veil end to end: analyse() then render(),
// as the command line runs them (METHOD.md §10).
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pipeline/report.hpp"
#include "support/picture_info.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/core/ferwerda.hpp"
#include "wardtone/core/histogram.hpp"
#include "wardtone/core/ward.hpp"
#include "wardtone/formats/memory_image.hpp"
#include "wardtone/pipeline/tone_map.hpp"

namespace wardtone {
namespace {

using testing::radiance_like_info;

// A grey picture whose luminance at (x, y) is luminance(x, y) cd/m²
// (Radiance's 179 lm/W; grey stored values are the luminance / 179).
template <typename Luminance>
MemoryImageReader grey_picture(std::int64_t width, std::int64_t height, Luminance luminance) {
  std::vector<float> pixels;
  for (std::int64_t y = 0; y < height; ++y)
    for (std::int64_t x = 0; x < width; ++x)
      for (int c = 0; c < 3; ++c) pixels.push_back(static_cast<float>(luminance(x, y) / 179.0));
  return MemoryImageReader(radiance_like_info(width, height), pixels);
}

ToneMapSettings method(const std::string& name) {
  ToneMapSettings settings;
  settings.method = name;
  return settings;
}

// Sample i of a float32 rendering.
double value(const std::vector<std::byte>& bytes, std::size_t i) {
  float v;
  std::memcpy(&v, bytes.data() + 4 * i, 4);
  return static_cast<double>(v);
}

std::vector<std::byte> rendered(MemoryImageReader& reader, const Mapping& mapping, SampleType samples,
                                RenderResult* result = nullptr) {
  MemoryImageWriter writer(samples, reader.info().width, reader.info().height);
  const RenderResult r = render(reader, mapping, writer);
  reader.restart();
  if (result) *result = r;
  return {writer.bytes().begin(), writer.bytes().end()};
}

// A room at 20 to 60 cd/m² with a window at 3,000 to 9,000 on its right
// quarter: 450:1, beyond the display's 100:1.
double window_room(std::int64_t x, std::int64_t y) {
  const double texture = 1.0 + 0.5 * std::sin(0.7 * static_cast<double>(x)) * std::cos(0.45 * static_cast<double>(y));
  return (x >= 60 ? 4000.0 : 30.0) * texture * (1.0 + 0.004 * static_cast<double>(y));
}

TEST(HistogramMethod, EqualsWardWhereTheRangeFitsTheDisplay) {
  // 40 to 160 cd/m²: 4:1 fits the display's 100:1, so no bin is compressed.
  auto reader = grey_picture(80, 40, [](std::int64_t x, std::int64_t y) {
    return 40.0 * std::pow(4.0, static_cast<double>(x + 80 * y) / 3199.0);
  });
  const Mapping ward = analyse(reader, method("ward"));
  const Mapping histogram = analyse(reader, method("histogram"));
  EXPECT_FALSE(histogram.curve.has_value());
  EXPECT_EQ(histogram.m, ward.m);
  EXPECT_EQ(histogram.n, ward.n);
  EXPECT_EQ(histogram.factor("compressed"), 0.0);
  for (SampleType samples : {SampleType::uint8, SampleType::uint16, SampleType::float32})
    EXPECT_EQ(rendered(reader, histogram, samples), rendered(reader, ward, samples));
}

TEST(HistogramMethod, CompressesAWindowThatWardClips) {
  auto reader = grey_picture(80, 40, window_room);
  const Mapping ward = analyse(reader, method("ward"));
  const Mapping histogram = analyse(reader, method("histogram"));
  ASSERT_TRUE(histogram.curve.has_value());
  ASSERT_TRUE(histogram.foveal);
  // The default view, 40 degrees across (pcond's), gives 40 cells a row;
  // 2 atan(tan 20° / 2) = 20.6 degrees down, 21 rows.
  EXPECT_EQ(histogram.foveal->columns, 40);
  EXPECT_EQ(histogram.foveal->rows, 21);
  RenderResult ward_result, histogram_result;
  rendered(reader, ward, SampleType::uint8, &ward_result);
  const std::vector<std::byte> codes = rendered(reader, histogram, SampleType::uint8, &histogram_result);
  // Ward's single factor burns the window out (a quarter of the picture).
  EXPECT_GT(ward_result.clipped_pixels, 80 * 40 / 5);
  EXPECT_LT(histogram_result.clipped_pixels, 80 * 40 / 50);
  // The curve runs from Ldmin to Ldmax over the samples' range.
  const ToneCurve& curve = *histogram.curve;
  EXPECT_NEAR(std::exp(curve.log_display.front()), 1.0, 1e-9);
  EXPECT_NEAR(std::exp(curve.log_display.back()), 100.0, 1e-9);
  EXPECT_TRUE(std::is_sorted(curve.log_display.begin(), curve.log_display.end()));
  // The room and the window both keep detail: their codes differ inside each.
  auto code = [&](std::int64_t x, std::int64_t y) {
    return std::to_integer<int>(codes[static_cast<std::size_t>(3 * (x + 80 * y))]);
  };
  EXPECT_NE(code(10, 20), code(12, 20));
  EXPECT_NE(code(70, 20), code(72, 20));
  EXPECT_LT(code(10, 20), code(70, 20));
}

// The ceiling's pixels (METHOD.md §10.2): every pixel counted once, in its
// own cell, at the bin of its own luminance. 4096 x 600 pixels make bands
// of 64 rows and cell rows of about 86, so cells span two bands; one
// thread or several count the same.
TEST(HistogramMethod, CountsEveryPixelOfItsCellByItsLuminance) {
  constexpr std::int64_t width = 4096, height = 600;
  auto luminance = [](std::int64_t x, std::int64_t y) {
    return window_room(x / 50, y) * (1.0 + 0.3 * std::sin(0.01 * static_cast<double>(x * y)));
  };
  auto reader = grey_picture(width, height, luminance);
  const Mapping mapping = analyse(reader, method("histogram"));
  ASSERT_TRUE(mapping.foveal);
  const FovealImage& foveal = *mapping.foveal;
  const auto cells = static_cast<std::size_t>(foveal.columns * foveal.rows);
  ASSERT_EQ(foveal.pixels.first.size(), cells + 1);
  EXPECT_GT(static_cast<double>(height) / static_cast<double>(foveal.rows), 64.0);
  std::vector<std::map<int, std::uint32_t>> expected(cells);
  for (std::int64_t y = 0; y < height; ++y)
    for (std::int64_t x = 0; x < width; ++x) {
      // What the pipeline sees: the stored float, as luminance again.
      const double stored = static_cast<double>(static_cast<float>(luminance(x, y) / 179.0));
      ++expected[foveal.cell_of(x, y)][SamplePixels::bin(stored * 179.0)];
    }
  std::size_t differing = 0;
  for (std::size_t cell = 0; cell < cells; ++cell) {
    std::map<int, std::uint32_t> counted;
    for (std::size_t c = foveal.pixels.first[cell]; c < foveal.pixels.first[cell + 1]; ++c)
      counted[foveal.pixels.counts[c].bin] = foveal.pixels.counts[c].pixels;
    differing += counted != expected[cell] ? 1 : 0;
  }
  EXPECT_EQ(differing, 0u);
  Mapping one;
  {
    tbb::task_arena single(1);
    single.execute([&] { one = analyse(reader, method("histogram")); });
  }
  EXPECT_EQ(one.foveal->pixels.first, foveal.pixels.first);
  EXPECT_EQ(one.foveal->pixels.counts, foveal.pixels.counts);
  // Only an operator with a curve counts them.
  EXPECT_TRUE(analyse(reader, [] {
                auto settings = method("ward");
                settings.visibility.glare = true;
                return settings;
              }())
                  .foveal->pixels.empty());
}

TEST(HistogramMethod, KeepsColourRatiosAndPixelsFollowTheCurve) {
  // A coloured room beside a bright grey window.
  std::vector<float> pixels;
  const Vec3 colour{0.5, 0.3, 0.1};
  const Vec3 weights = *luminance_weights(radiance_primaries);
  const double colour_luminance = 179.0 * (weights[0] * colour[0] + weights[1] * colour[1] + weights[2] * colour[2]);
  for (std::int64_t y = 0; y < 40; ++y)
    for (std::int64_t x = 0; x < 80; ++x) {
      const double l = window_room(x, y);
      for (int c = 0; c < 3; ++c)
        pixels.push_back(
            static_cast<float>(x < 60 ? colour[static_cast<std::size_t>(c)] * l / colour_luminance : l / 179.0));
    }
  MemoryImageReader reader(radiance_like_info(80, 40), pixels);
  const Mapping histogram = analyse(reader, method("histogram"));
  const Mapping ward = analyse(reader, method("ward"));
  ASSERT_TRUE(histogram.curve.has_value());
  const auto linear = rendered(reader, histogram, SampleType::float32);
  const auto linear_ward = rendered(reader, ward, SampleType::float32);
  const Vec3 display_weights = *luminance_weights(srgb_primaries);
  for (std::int64_t x : {5, 17, 33, 59}) {
    const std::size_t at = static_cast<std::size_t>(3 * (x + 80 * 20));
    // Same ratios as Ward's linear factor, which keeps every colour.
    EXPECT_NEAR(value(linear, at) / value(linear, at + 1), value(linear_ward, at) / value(linear_ward, at + 1), 1e-5);
    EXPECT_NEAR(value(linear, at + 2) / value(linear, at + 1), value(linear_ward, at + 2) / value(linear_ward, at + 1),
                1e-5);
    // The pixel is scaled by curve(Lw) / Lw where Ward's is scaled by m.
    auto shown = [&](const std::vector<std::byte>& bytes) {
      return 100.0 * (display_weights[0] * value(bytes, at) + display_weights[1] * value(bytes, at + 1) +
                      display_weights[2] * value(bytes, at + 2));
    };
    const double lw = window_room(x, 20);
    const double expected = shown(linear_ward) / ward.m * histogram.curve->display_luminance(lw) / lw;
    EXPECT_NEAR(shown(linear), expected, 1e-4 * expected) << x;
  }
}

TEST(HistogramMethod, TheReportGivesTheCurveAndCeiling) {
  auto reader = grey_picture(80, 40, window_room);
  RunReport report;
  ToneMapSettings settings = method("histogram");
  settings.visibility.ceiling = Ceiling::linear;
  settings.visibility.ldmin = 2.0;
  report.mapping = analyse(reader, settings);
  const auto json = nlohmann::json::parse(report_json(report));
  EXPECT_EQ(json.at("method"), "histogram");
  EXPECT_EQ(json.at("ceiling"), "linear");
  EXPECT_EQ(json.at("Ldmin"), 2.0);
  const auto& curve = json.at("tone_curve");
  ASSERT_EQ(curve.size(), 101u);
  EXPECT_NEAR(curve[0][1].get<double>(), 2.0, 1e-9);
  EXPECT_NEAR(curve[100][1].get<double>(), 100.0, 1e-9);
  EXPECT_NEAR(curve[50][1].get<double>(), report.mapping.curve->display_luminance(curve[50][0].get<double>()), 1e-6);
  EXPECT_EQ(json.at("foveal_samples"), (nlohmann::json{40, 21}));
  // Other methods' reports keep their keys as they were.
  RunReport ward;
  ward.mapping = analyse(reader, method("ward"));
  const auto ward_json = nlohmann::json::parse(report_json(ward));
  EXPECT_FALSE(ward_json.contains("tone_curve"));
  EXPECT_FALSE(ward_json.contains("foveal_samples"));
  settings.visibility.ldmin = 100.0;
  EXPECT_THROW(analyse(reader, settings), InvalidSetting);
}

TEST(Glare, RaisesWardsAdaptationNearASource) {
  // A dim room at 2 cd/m² with a lamp of 4x4 pixels at 20,000 cd/m².
  auto reader = grey_picture(
      80, 40, [](std::int64_t x, std::int64_t y) { return x >= 38 && x < 42 && y >= 18 && y < 22 ? 20000.0 : 2.0; });
  const Mapping plain = analyse(reader, method("ward"));
  ToneMapSettings settings = method("ward");
  settings.visibility.glare = true;
  settings.gaze.fixations = {{45.0, 20.0}};
  settings.adaptation.exclude_above = 1000.0;
  const Mapping veiled = analyse(reader, settings);
  ASSERT_TRUE(veiled.foveal);
  ASSERT_FALSE(veiled.foveal->veil.empty());
  ToneMapSettings unveiled_settings = settings;
  unveiled_settings.visibility.glare = false;
  const Mapping unveiled = analyse(reader, unveiled_settings);
  // Beside the lamp the veil lifts the adaptation well above the room's.
  EXPECT_NEAR(unveiled.lwa, 2.0, 1e-5);
  EXPECT_GT(veiled.lwa, 1.5 * unveiled.lwa);
  (void)plain;
  // The veil falls off away from the lamp.
  const FovealImage& foveal = *veiled.foveal;
  EXPECT_GT(foveal.veil_at(44, 20), foveal.veil_at(70, 20));
  EXPECT_GT(foveal.veil_at(70, 20), 0.0);
  // The report gives it at the fixation point and its maximum.
  RunReport report;
  report.mapping = veiled;
  const auto json = nlohmann::json::parse(report_json(report));
  ASSERT_EQ(json.at("veil_fixation").size(), 1u);
  EXPECT_NEAR(json.at("veil_fixation")[0].get<double>(), foveal.veil_at(45.0, 20.0), 1e-9);
  EXPECT_GE(json.at("veil_max").get<double>(), json.at("veil_fixation")[0].get<double>());
  // Rendered, the room beside the lamp comes out brighter.
  const auto with = rendered(reader, veiled, SampleType::float32);
  const auto without = rendered(reader, unveiled, SampleType::float32);
  float a, b;
  const std::size_t at = 4 * 3 * (44 + 80 * 20);
  std::memcpy(&a, with.data() + at, 4);
  std::memcpy(&b, without.data() + at, 4);
  EXPECT_GT(a / veiled.n, b / unveiled.n);
}

TEST(Glare, WorksWithTheHistogramAndEveryMethod) {
  auto reader = grey_picture(80, 40, window_room);
  for (const char* name : {"ward", "mean", "ferwerda", "histogram"}) {
    ToneMapSettings settings = method(name);
    settings.visibility.glare = true;
    const Mapping mapping = analyse(reader, settings);
    ASSERT_TRUE(mapping.foveal) << name;
    EXPECT_FALSE(mapping.foveal->veil.empty()) << name;
    RenderResult result;
    rendered(reader, mapping, SampleType::uint8, &result);
  }
}

// Under --glare the ceiling's pixels are what the statistics and the curve
// see: 0.92 of the pixel plus the veil there.
TEST(Glare, TheCeilingsPixelsAreTheVeiledOnes) {
  auto reader = grey_picture(80, 40, window_room);
  ToneMapSettings settings = method("histogram");
  settings.visibility.glare = true;
  const Mapping mapping = analyse(reader, settings);
  const FovealImage& foveal = *mapping.foveal;
  const auto cells = static_cast<std::size_t>(foveal.columns * foveal.rows);
  ASSERT_EQ(foveal.pixels.first.size(), cells + 1);
  std::vector<std::map<int, std::uint32_t>> expected(cells);
  for (std::int64_t y = 0; y < 40; ++y)
    for (std::int64_t x = 0; x < 80; ++x) {
      const double stored = static_cast<double>(static_cast<float>(window_room(x, y) / 179.0)) * 179.0;
      const double seen = (1.0 - veil_share) * stored + foveal.veil_at(static_cast<double>(x), static_cast<double>(y));
      ++expected[foveal.cell_of(x, y)][SamplePixels::bin(seen)];
    }
  std::size_t differing = 0, moved = 0;
  const Mapping plain = analyse(reader, method("histogram"));
  for (std::size_t cell = 0; cell < cells; ++cell) {
    std::map<int, std::uint32_t> counted;
    for (std::size_t c = foveal.pixels.first[cell]; c < foveal.pixels.first[cell + 1]; ++c)
      counted[foveal.pixels.counts[c].bin] = foveal.pixels.counts[c].pixels;
    differing += counted != expected[cell] ? 1 : 0;
    const SamplePixels& unveiled = plain.foveal->pixels;
    moved += unveiled.counts[unveiled.first[cell]].bin != foveal.pixels.counts[foveal.pixels.first[cell]].bin ? 1 : 0;
  }
  EXPECT_EQ(differing, 0u);
  // The veil lifts the room beside the window out of its own bins.
  EXPECT_GT(moved, cells / 4);
}

TEST(FixationWeight, TheDiscsTakeTheirShareOfTheHistogram) {
  auto reader = grey_picture(80, 40, window_room);
  ToneMapSettings settings = method("histogram");
  settings.gaze.fixations = {{70.0, 20.0}, {10.0, 10.0}};
  settings.visibility.fixation_weight = 0.75;
  const Mapping weighted = analyse(reader, settings);
  ASSERT_TRUE(weighted.foveal);
  const FovealImage& foveal = *weighted.foveal;
  // The cells that hold a point: their weights make 3/4 of the total, which
  // stays the number of cells (40 x 21), so the tolerance means the same.
  const std::size_t a = foveal.cell_of(70, 20), b = foveal.cell_of(10, 10);
  double total = 0.0;
  for (double w : foveal.weights) total += w;
  EXPECT_NEAR(total, 40.0 * 21.0, 1e-9);
  // A 1 degree fovea is about one cell: each point's disc is its own cell
  // and the cells whose centres lie within half a degree.
  double inside = 0.0;
  std::size_t cells_inside = 0;
  for (std::size_t cell = 0; cell < foveal.weights.size(); ++cell)
    if (foveal.weights[cell] > foveal.weights[0] * 2.0 || cell == a || cell == b) {
      inside += foveal.weights[cell];
      ++cells_inside;
    }
  EXPECT_NEAR(inside / total, 0.75, 1e-9);
  EXPECT_NEAR(foveal.weights[a], 0.75 * total / static_cast<double>(cells_inside), 1e-9);
  const Mapping plain = analyse(reader, method("histogram"));
  ASSERT_TRUE(plain.curve && weighted.curve);
  EXPECT_NE(plain.curve->log_display, weighted.curve->log_display);
  for (double w : plain.foveal->weights) EXPECT_EQ(w, 1.0);
}

// Coloured light at three levels: below the mesopic range (k = 1), at
// 0.158 cd/m² (k = 0.5, halfway in log between 0.005 and 5) and above it.
TEST(MesopicColour, FadesTowardTheRodsGreyByFerwerdasWeight) {
  const Vec3 colour{0.6, 0.3, 0.1};
  const Vec3 weights = *luminance_weights(radiance_primaries);
  const double unit = 179.0 * (weights[0] * colour[0] + weights[1] * colour[1] + weights[2] * colour[2]);
  const std::vector<double> levels{0.001, std::sqrt(0.005 * 5.0), 20.0};
  std::vector<float> pixels;
  for (double level : levels)
    for (double c : colour) pixels.push_back(static_cast<float>(c * level / unit));
  MemoryImageReader reader(radiance_like_info(3, 1), pixels);
  ToneMapSettings settings = method("ward");
  settings.adaptation.kind = AdaptationKind::fixed;
  settings.adaptation.fixed_luminance = 1.0;
  const Mapping plain = analyse(reader, settings);
  settings.visibility.mesopic_colour = true;
  const Mapping faded = analyse(reader, settings);
  const auto a = rendered(reader, plain, SampleType::float32);
  const auto b = rendered(reader, faded, SampleType::float32);
  // The rods' grey: Larson's scotopic luminance of the pixel over 2.26,
  // shown as the display's white at that luminance.
  const Mat3 to_xyz = absolute_xyz_matrix(plain.info);
  for (std::size_t p = 0; p < 3; ++p) {
    const Vec3 stored{pixels[3 * p], pixels[3 * p + 1], pixels[3 * p + 2]};
    const Vec3 xyz = multiply(to_xyz, stored);
    const double grey = scotopic_luminance(xyz[0], xyz[1], xyz[2]) / 2.26;
    const double k = p == 0 ? 1.0 : p == 1 ? 0.5 : 0.0;
    for (std::size_t c = 0; c < 3; ++c) {
      const double expected = (1.0 - k) * value(a, 3 * p + c) + k * grey * plain.n;
      EXPECT_NEAR(value(b, 3 * p + c), expected, 1e-5 * std::abs(expected) + 1e-9) << p << " " << c;
    }
  }
  EXPECT_NEAR(value(b, 0), value(b, 1), 1e-6 * value(b, 0));  // all grey below the range
}

}  // namespace
}  // namespace wardtone
