// SPDX-License-Identifier: MIT
// The related operators end to end: analyse() then render(), as the command
// line runs them.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "support/picture_info.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/core/ferwerda.hpp"
#include "wardtone/core/ward.hpp"
#include "wardtone/formats/memory_image.hpp"
#include "wardtone/operators/tone_operator.hpp"
#include "pipeline/report.hpp"
#include "wardtone/pipeline/tone_map.hpp"

namespace wardtone {
namespace {

using testing::radiance_like_info;
using testing::row_codes;
using testing::row_floats;

// A uniform picture of `width` x 1 pixels whose stored colour is `rgb`
// (Radiance primaries, 179 lm/W) scaled to the given luminance in cd/m².
MemoryImageReader uniform_picture(std::int64_t width, Vec3 rgb, double luminance) {
  const Vec3 weights = *luminance_weights(radiance_primaries);
  const double stored_luminance = 179.0 * (weights[0] * rgb[0] + weights[1] * rgb[1] + weights[2] * rgb[2]);
  std::vector<float> pixels;
  for (std::int64_t x = 0; x < width; ++x)
    for (double channel : rgb) pixels.push_back(static_cast<float>(channel * luminance / stored_luminance));
  return MemoryImageReader(radiance_like_info(width, 1), pixels);
}

MemoryImageReader grey_pixels(const std::vector<double>& luminances) {
  std::vector<float> pixels;
  for (double luminance : luminances)
    for (int c = 0; c < 3; ++c) pixels.push_back(static_cast<float>(luminance / 179.0));
  return MemoryImageReader(radiance_like_info(static_cast<std::int64_t>(luminances.size()), 1), pixels);
}

// A writer for the whole of `reader`'s picture.
MemoryImageWriter writer_for(const MemoryImageReader& reader, SampleType samples) {
  return MemoryImageWriter(samples, reader.info().width, reader.info().height);
}

// render() leaves the reader at the end; tests that render twice restart it.
RenderResult render_again(MemoryImageReader& reader, const Mapping& analysis, ImageWriter& writer,
                          std::span<RowObserver* const> observers = {}) {
  RenderResult result = render(reader, analysis, writer, observers);
  reader.restart();
  return result;
}

ToneMapSettings with_method(const std::string& method) {
  ToneMapSettings settings;
  settings.method = method;
  return settings;
}

// Stored bluish light: rods see it better than cones, as at night.
constexpr Vec3 bluish{0.2, 0.4, 1.0};

TEST(MethodNames, RoundTrip) {
  std::vector<std::string> names;
  for (const ToneOperator* tone_operator : tone_operators()) {
    names.emplace_back(tone_operator->name());
    EXPECT_EQ(find_tone_operator(tone_operator->name()), tone_operator);
  }
  EXPECT_EQ(names, (std::vector<std::string>{"ward", "mean", "ferwerda", "histogram"}));
  ASSERT_NE(find_tone_operator("ferwerda"), nullptr);
  EXPECT_EQ(find_tone_operator("ferwerda")->name(), "ferwerda");
  EXPECT_EQ(find_tone_operator("Ward"), nullptr);
  EXPECT_EQ(find_tone_operator(""), nullptr);
  EXPECT_EQ(ToneMapSettings{}.method, "ward");
  EXPECT_EQ(ToneMapSettings{}.method, tone_operators().front()->name());  // the first is the default
}

TEST(MethodWard, IsTheDefaultAndUnchanged) {
  auto reader = grey_pixels({10.0, 20.0, 30.0, 40.0});
  Mapping analysis = analyse(reader, ToneMapSettings{});
  EXPECT_EQ(analysis.method(), "ward");
  EXPECT_FALSE(analysis.factor("k").has_value());
  EXPECT_FALSE(analysis.lwa_scotopic.has_value());
  EXPECT_DOUBLE_EQ(analysis.m, ward_multiplier(analysis.lwa, 50.0));
  EXPECT_FALSE(analysis.scotopic.has_value());
}

TEST(MethodMean, UniformPictureGoesToHalfWhateverItsLevel) {
  std::vector<std::vector<std::uint16_t>> codes;
  for (double level : {1e-3, 0.5, 50.0, 20000.0}) {
    auto reader = uniform_picture(3, {1.0, 1.0, 1.0}, level);
    ToneMapSettings settings = with_method("mean");
    Mapping analysis = analyse(reader, settings);
    EXPECT_EQ(analysis.method(), "mean");
    EXPECT_NEAR(analysis.n * analysis.lwa, 0.5, 1e-12) << level;
    EXPECT_DOUBLE_EQ(analysis.m, analysis.n * analysis.ldmax);

    MemoryImageWriter linear = writer_for(reader, SampleType::float32);
    render_again(reader, analysis, linear);
    for (float v : row_floats(linear, 0)) EXPECT_NEAR(v, 0.5, 1e-6) << level;

    MemoryImageWriter writer = writer_for(reader, SampleType::uint8);
    render_again(reader, analysis, writer);
    codes.push_back(row_codes(writer, 0));
  }
  // Absolute brightness is gone: a thousandth of a candela and a sunlit
  // wall give the same picture (0.5 linear is sRGB code 188).
  EXPECT_EQ(codes.front(), (std::vector<std::uint16_t>(9, 188)));
  for (const auto& level_codes : codes) EXPECT_EQ(level_codes, codes.front());
}

TEST(MethodMean, DividesTheAdaptationThatAdaptChose) {
  auto reader = grey_pixels({1.0, 100.0});
  ToneMapSettings settings = with_method("mean");
  settings.adaptation.kind = AdaptationKind::logmean;
  Mapping analysis = analyse(reader, settings);
  EXPECT_NEAR(analysis.lwa, 10.0, 1e-5);
  EXPECT_NEAR(analysis.n, 1.0 / 20.0, 1e-7);
  settings.adaptation.kind = AdaptationKind::fixed;
  settings.adaptation.fixed_luminance = 4.0;
  EXPECT_DOUBLE_EQ(analyse(reader, settings).n, 0.125);
}

TEST(MethodMean, RelativeUnitsNeedNoCalibration) {
  ImageInfo info = radiance_like_info(1, 1);
  info.absolute = false;
  MemoryImageReader reader(info, {1.0f, 1.0f, 1.0f});
  EXPECT_TRUE(analyse(reader, with_method("mean")).warnings.empty());
  Mapping ward = analyse(reader, ToneMapSettings{});
  ASSERT_EQ(ward.warnings.size(), 1u);
  EXPECT_NE(ward.warnings[0].find("Ward's method needs absolute luminances"), std::string::npos);
  Mapping ferwerda = analyse(reader, with_method("ferwerda"));
  ASSERT_EQ(ferwerda.warnings.size(), 1u);
  EXPECT_NE(ferwerda.warnings[0].find("Ferwerda et al.'s method needs"), std::string::npos);
}

TEST(MethodMean, ZeroAdaptationOfAPictureWithLightIsRefused) {
  auto reader = grey_pixels({0.0, 0.0, 5.0});
  ToneMapSettings settings = with_method("mean");
  settings.adaptation.kind = AdaptationKind::median;
  EXPECT_THROW(analyse(reader, settings), InvalidSetting);
  auto black = grey_pixels({0.0, 0.0});
  Mapping analysis = analyse(black, with_method("mean"));
  EXPECT_EQ(analysis.n, 0.0);
}

TEST(MethodFerwerda, PhotopicLevelsUseConesOnly) {
  auto reader = uniform_picture(2, {1.0, 1.0, 1.0}, 1000.0);
  ToneMapSettings settings = with_method("ferwerda");
  Mapping analysis = analyse(reader, settings);
  ASSERT_TRUE(analysis.factor("k").has_value());
  ASSERT_TRUE(analysis.factor("mp").has_value());
  EXPECT_NEAR(analysis.lwa, 1000.0, 1e-3);
  EXPECT_EQ(*analysis.factor("k"), 0.0);
  EXPECT_FALSE(analysis.scotopic.has_value());
  EXPECT_DOUBLE_EQ(analysis.m, *analysis.factor("mp"));
  EXPECT_DOUBLE_EQ(analysis.n, *analysis.factor("mp") / 100.0);
  EXPECT_NEAR(analysis.n, 5.554817e-4, 1e-9);
  // Close to Ward's 7.33e-4 but not equal: a different threshold curve.
  const double ward_n = ward_scale_factor(analysis.lwa, 50.0, 100.0);
  EXPECT_NE(analysis.n, ward_n);
  EXPECT_NEAR(analysis.n / ward_n, 0.758, 0.01);

  MemoryImageWriter linear = writer_for(reader, SampleType::float32);
  render_again(reader, analysis, linear);
  for (float v : row_floats(linear, 0)) EXPECT_NEAR(v, 1000.0 * analysis.n, 1e-5);
}

// What is left of the input's colour at a scotopic level: the spread of the
// linear display channels over their largest, and of the 8-bit codes.
struct Tint {
  double linear_spread = 0.0;
  int code_spread = 0;
  std::uint16_t code = 0;
  double rods_over_cones = 0.0;
};

Tint scotopic_tint(double level) {
  auto reader = uniform_picture(4, bluish, level);
  ToneMapSettings settings = with_method("ferwerda");
  Mapping analysis = analyse(reader, settings);
  EXPECT_NEAR(analysis.lwa, level, 1e-6 * level);
  EXPECT_EQ(analysis.factor("k"), 1.0);
  EXPECT_TRUE(analysis.scotopic.has_value());
  Tint tint;
  tint.rods_over_cones = (analysis.factor("ms").value() * analysis.factor("Lwa_scotopic").value() / analysis.ldmax) /
                         (analysis.n * analysis.lwa);

  MemoryImageWriter linear = writer_for(reader, SampleType::float32);
  render_again(reader, analysis, linear);
  const std::vector<float> values = row_floats(linear, 0);
  const auto [low, high] = std::minmax_element(values.begin(), values.begin() + 3);
  tint.linear_spread = (*high - *low) / *high;

  MemoryImageWriter writer = writer_for(reader, SampleType::uint8);
  render_again(reader, analysis, writer);
  const auto codes = row_codes(writer, 0);
  for (std::size_t i = 0; i < codes.size(); i += 3) {
    auto [lo, hi] = std::minmax({codes[i], codes[i + 1], codes[i + 2]});
    tint.code_spread = std::max(tint.code_spread, hi - lo);
  }
  tint.code = codes[0];
  return tint;
}

TEST(MethodFerwerda, ScotopicLevelsAreGrey) {
  // At Lwa = 1e-3 the rods carry 99.6% of the display value (240 times the
  // cones'). The model keeps the cone term mp * Lw at k = 1, a world
  // luminance far under the cones' absolute threshold mapped far under the
  // display's, which leaves a bluish input within one 8-bit code of grey
  // (55, 56, 56; a 0.9% spread in linear values).
  const Tint millicandela = scotopic_tint(1e-3);
  EXPECT_GT(millicandela.rods_over_cones, 200.0);
  EXPECT_LT(millicandela.linear_spread, 0.012);
  EXPECT_LE(millicandela.code_spread, 1);
  EXPECT_GT(millicandela.code, 40);  // seen, not black
  // A decade lower the cones' share halves and the codes are grey.
  const Tint darker = scotopic_tint(1e-4);
  EXPECT_GT(darker.rods_over_cones, 2.0 * millicandela.rods_over_cones);
  EXPECT_LT(darker.linear_spread, 0.006);
  EXPECT_EQ(darker.code_spread, 0);
  EXPECT_GT(darker.code, 10);

  // Ward's operator keeps the colour at the same level.
  auto reader = uniform_picture(1, bluish, 1e-3);
  MemoryImageWriter ward = writer_for(reader, SampleType::uint8);
  Mapping ward_analysis = analyse(reader, ToneMapSettings{});
  render_again(reader, ward_analysis, ward);
  EXPECT_LT(row_codes(ward, 0)[0], row_codes(ward, 0)[2]);
}

TEST(MethodFerwerda, MesopicLevelsAddBothTerms) {
  auto reader = uniform_picture(1, bluish, 0.1);
  ToneMapSettings settings = with_method("ferwerda");
  settings.encoding.transfer.kind = TransferFunction::Kind::linear;
  Mapping analysis = analyse(reader, settings);
  ASSERT_TRUE(analysis.factor("k").has_value());
  ASSERT_TRUE(analysis.factor("ms").has_value());
  const double k = *analysis.factor("k"), ms = *analysis.factor("ms");
  EXPECT_NEAR(k, mesopic_weight(0.1), 1e-6);
  EXPECT_GT(k, 0.0);
  EXPECT_LT(k, 1.0);

  MemoryImageWriter linear = writer_for(reader, SampleType::float32);
  render_again(reader, analysis, linear);
  const std::vector<float> values = row_floats(linear, 0);
  // Cones through the ordinary display matrix, rods equally in every channel.
  std::vector<float> stored(3);
  reader.read_row(stored);
  reader.restart();
  const Vec3 cones = multiply(display_matrix(analysis.info, analysis.n), Vec3{stored[0], stored[1], stored[2]});
  const Vec3 xyz = multiply(absolute_xyz_matrix(analysis.info), Vec3{stored[0], stored[1], stored[2]});
  const double rods = k * ms * scotopic_luminance(xyz[0], xyz[1], xyz[2]) / analysis.ldmax;
  for (std::size_t c = 0; c < 3; ++c) EXPECT_NEAR(values[c], cones[c] + rods, 1e-6 * (cones[c] + rods)) << c;
}

TEST(MethodFerwerda, RodsAdaptToTheSameStatisticOfScotopicLuminance) {
  // Grey in Radiance's equal-energy white: Lscot = 2.31 L for every pixel.
  auto reader = grey_pixels({0.001, 0.004, 0.002, 0.003});
  ToneMapSettings settings = with_method("ferwerda");
  for (AdaptationKind kind : {AdaptationKind::mean, AdaptationKind::logmean, AdaptationKind::median}) {
    settings.adaptation.kind = kind;
    Mapping analysis = analyse(reader, settings);
    ASSERT_TRUE(analysis.factor("Lwa_scotopic").has_value());
    ASSERT_TRUE(analysis.factor("ms").has_value());
    const double lwa_scotopic = *analysis.factor("Lwa_scotopic");
    EXPECT_NEAR(lwa_scotopic, 2.31 * analysis.lwa, 1e-5 * analysis.lwa) << to_string(kind);
    EXPECT_DOUBLE_EQ(*analysis.factor("ms"), ferwerda_rod_multiplier(lwa_scotopic, 50.0));
  }
  // A fixed Lwa takes the picture's scotopic-to-photopic ratio.
  settings.adaptation.kind = AdaptationKind::fixed;
  settings.adaptation.fixed_luminance = 0.01;
  EXPECT_NEAR(analyse(reader, settings).factor("Lwa_scotopic").value(), 0.0231, 1e-7);
}

TEST(MethodFerwerda, LightSourcesLeftOutOfThePhotopicStatisticAreLeftOutForRods) {
  auto reader = grey_pixels({0.002, 0.002, 50.0});
  ToneMapSettings settings = with_method("ferwerda");
  settings.adaptation.exclude_above = 10.0;
  Mapping analysis = analyse(reader, settings);
  EXPECT_NEAR(analysis.lwa, 0.002, 1e-8);
  EXPECT_NEAR(analysis.factor("Lwa_scotopic").value(), 2.31 * 0.002, 1e-7);
}

TEST(MethodFerwerda, ObserversSeeTheRodTermToo) {
  struct Keep : RowObserver {
    std::vector<float> linear;
    std::vector<std::uint16_t> codes;
    void observe(const RenderedRow& row) override {
      linear.assign(row.display_linear.begin(), row.display_linear.end());
      codes.assign(row.codes.begin(), row.codes.end());
    }
    void finish() override {}
  } keep;
  auto reader = uniform_picture(2, bluish, 1e-3);
  ToneMapSettings settings = with_method("ferwerda");
  Mapping analysis = analyse(reader, settings);
  MemoryImageWriter plain = writer_for(reader, SampleType::uint8), observed = writer_for(reader, SampleType::uint8),
                    linear = writer_for(reader, SampleType::float32);
  render_again(reader, analysis, plain);
  RowObserver* observers[] = {&keep};
  render_again(reader, analysis, observed, observers);
  render_again(reader, analysis, linear);
  EXPECT_EQ(row_codes(observed, 0), row_codes(plain, 0));
  EXPECT_EQ(std::vector<std::uint16_t>(keep.codes.begin(), keep.codes.end()), row_codes(plain, 0));
  EXPECT_EQ(keep.linear, row_floats(linear, 0));
}

TEST(DisplayMapperScotopic, AddsTheSameAmountToEveryChannel) {
  const Mat3 identity{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  const DisplayEncoding encoding{TransferFunction{TransferFunction::Kind::linear}, 16, ClipMode::channel};
  // to_xyz = identity: stored (X, Y, Z) = (1, 1, 1) has Lscot 2.31.
  const DisplayMapper plain(identity, encoding);
  const DisplayMapper rods(identity, encoding, ScotopicTerm{identity, 0.1});
  const std::vector<float> in{0.1f, 0.1f, 0.1f, 0.0f, 0.0f, 0.0f, 1.0f, 0.1f, 0.0f};
  std::vector<std::uint16_t> a(in.size()), b(in.size());
  plain.map_row(in, a);
  rods.map_row(in, b);
  // 0.1 + 0.1 * 0.231 = 0.1231 -> 0.1231 * 65535.
  EXPECT_NEAR(b[0], std::lround((0.1f + 0.1 * 2.31 * 0.1f) * 65535.0), 1);
  EXPECT_EQ(b[0], b[1]);
  EXPECT_EQ(b[1], b[2]);
  EXPECT_EQ(b[3], 0);  // no light, no rods
  // A red beyond the locus has no scotopic luminance: the plain result.
  EXPECT_EQ(b[6], a[6]);
  EXPECT_EQ(b[7], a[7]);
  EXPECT_EQ(b[8], a[8]);
  // Clipping counts the sum.
  const DisplayMapper bright(identity, encoding, ScotopicTerm{identity, 1.0});
  EXPECT_EQ(bright.map_row(std::vector<float>{0.5f, 0.5f, 0.5f}, std::span<std::uint16_t>(a.data(), 3)), 1);
}

TEST(DisplayMapperScotopic, NonFinitePixelsStayAsWithoutIt) {
  const Mat3 identity{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  const DisplayEncoding encoding{TransferFunction{}, 8, ClipMode::channel};
  const DisplayMapper plain(identity, encoding);
  const DisplayMapper rods(identity, encoding, ScotopicTerm{identity, 0.5});
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const std::vector<float> in{nan, 0.2f, 0.2f, inf, 0.0f, 0.0f, -inf, 0.0f, 0.0f};
  std::vector<std::uint8_t> a(in.size()), b(in.size());
  EXPECT_EQ(plain.map_row(in, a), rods.map_row(in, b));
  EXPECT_EQ(a, b);
}

TEST(MethodReport, NamesTheMethodAndItsFactors) {
  for (const std::string method : {"ward", "mean", "ferwerda"}) {
    SCOPED_TRACE(method);
    auto reader = uniform_picture(1, bluish, 0.1);
    RunReport report;
    report.mapping = analyse(reader, with_method(method));
    const auto json = nlohmann::json::parse(report_json(report));
    EXPECT_EQ(json.at("method"), method);
    const auto& factors = json.at("method_factors");
    const Mapping& a = report.mapping;
    if (method == "ward") {
      EXPECT_DOUBLE_EQ(factors.at("m").get<double>(), a.m);
      EXPECT_DOUBLE_EQ(factors.at("n").get<double>(), a.n);
    } else if (method == "mean") {
      EXPECT_DOUBLE_EQ(factors.at("Lav").get<double>(), a.lwa);
      EXPECT_DOUBLE_EQ(factors.at("n").get<double>(), a.n);
    } else {
      // Ferwerda et al.'s factors computed here from the mapping's
      // adaptations, so that the report cannot merely echo the mapping's list.
      ASSERT_TRUE(a.lwa_scotopic.has_value());
      const FerwerdaFactors f = ferwerda_factors(a.lwa, *a.lwa_scotopic, a.lda);
      EXPECT_DOUBLE_EQ(f.mp, a.m);
      EXPECT_DOUBLE_EQ(factors.at("mp").get<double>(), f.mp);
      EXPECT_DOUBLE_EQ(factors.at("ms").get<double>(), f.ms);
      EXPECT_DOUBLE_EQ(factors.at("k").get<double>(), f.k);
      EXPECT_DOUBLE_EQ(factors.at("Lwa_scotopic").get<double>(), f.lwa_scotopic);
      EXPECT_DOUBLE_EQ(factors.at("n_cones").get<double>(), f.mp / a.ldmax);
      EXPECT_DOUBLE_EQ(factors.at("n_rods").get<double>(), f.k * f.ms / a.ldmax);
      for (const char* name : {"mp", "ms", "k", "Lwa_scotopic", "n_cones", "n_rods"})
        EXPECT_DOUBLE_EQ(factors.at(name).get<double>(), a.factor(name).value()) << name;
    }
  }
}

}  // namespace
}  // namespace wardtone
