// SPDX-License-Identifier: MIT
// The related operators end to end: analyse() then render(), as the command
// line runs them.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "support/memory_image.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/core/ferwerda.hpp"
#include "wardtone/core/ward.hpp"
#include "wardtone/pipeline/report.hpp"
#include "wardtone/pipeline/tone_map.hpp"

namespace wardtone {
namespace {

using testing::CapturingWriter;
using testing::MemoryImageReader;
using testing::radiance_like_info;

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

std::vector<float> floats(const CapturingWriter& writer, std::size_t row) {
  std::vector<float> values(writer.rows.at(row).size() / sizeof(float));
  std::memcpy(values.data(), writer.rows.at(row).data(), values.size() * sizeof(float));
  return values;
}

// render() leaves the reader at the end; tests that render twice restart it.
RenderResult render_again(MemoryImageReader& reader, const Analysis& analysis, const DisplayEncoding& encoding,
                          ImageWriter& writer, std::span<RowObserver* const> observers = {}) {
  RenderResult result = render(reader, analysis, encoding, writer, observers);
  reader.restart();
  return result;
}

ToneMapSettings with_method(Method method) {
  ToneMapSettings settings;
  settings.method = method;
  return settings;
}

// Stored bluish light: rods see it better than cones, as at night.
constexpr Vec3 bluish{0.2, 0.4, 1.0};

TEST(MethodNames, RoundTrip) {
  for (Method method : {Method::ward, Method::mean, Method::ferwerda})
    EXPECT_EQ(parse_method(to_string(method)), method);
  EXPECT_EQ(to_string(Method::ferwerda), "ferwerda");
  EXPECT_FALSE(parse_method("Ward").has_value());
  EXPECT_FALSE(parse_method("").has_value());
  EXPECT_EQ(ToneMapSettings{}.method, Method::ward);
}

TEST(MethodWard, IsTheDefaultAndUnchanged) {
  auto reader = grey_pixels({10.0, 20.0, 30.0, 40.0});
  Analysis analysis = analyse(reader, ToneMapSettings{});
  EXPECT_EQ(analysis.method, Method::ward);
  EXPECT_FALSE(analysis.ferwerda.has_value());
  EXPECT_DOUBLE_EQ(analysis.m, ward_multiplier(analysis.lwa, 50.0));
  EXPECT_FALSE(scotopic_term(analysis).has_value());
}

TEST(MethodMean, UniformPictureGoesToHalfWhateverItsLevel) {
  std::vector<std::vector<std::uint16_t>> codes;
  for (double level : {1e-3, 0.5, 50.0, 20000.0}) {
    auto reader = uniform_picture(3, {1.0, 1.0, 1.0}, level);
    ToneMapSettings settings = with_method(Method::mean);
    Analysis analysis = analyse(reader, settings);
    EXPECT_EQ(analysis.method, Method::mean);
    EXPECT_NEAR(analysis.n * analysis.lwa, 0.5, 1e-12) << level;
    EXPECT_DOUBLE_EQ(analysis.m, analysis.n * analysis.ldmax);

    CapturingWriter linear(SampleType::float32);
    render_again(reader, analysis, settings.encoding, linear);
    for (float v : floats(linear, 0)) EXPECT_NEAR(v, 0.5, 1e-6) << level;

    CapturingWriter writer(SampleType::uint8);
    render_again(reader, analysis, settings.encoding, writer);
    codes.push_back(writer.codes(0));
  }
  // Absolute brightness is gone: a thousandth of a candela and a sunlit
  // wall give the same picture (0.5 linear is sRGB code 188).
  EXPECT_EQ(codes.front(), (std::vector<std::uint16_t>(9, 188)));
  for (const auto& level_codes : codes) EXPECT_EQ(level_codes, codes.front());
}

TEST(MethodMean, DividesTheAdaptationThatAdaptChose) {
  auto reader = grey_pixels({1.0, 100.0});
  ToneMapSettings settings = with_method(Method::mean);
  settings.adaptation.kind = AdaptationKind::logmean;
  Analysis analysis = analyse(reader, settings);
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
  EXPECT_TRUE(analyse(reader, with_method(Method::mean)).warnings.empty());
  Analysis ward = analyse(reader, ToneMapSettings{});
  ASSERT_EQ(ward.warnings.size(), 1u);
  EXPECT_NE(ward.warnings[0].find("Ward's method needs absolute luminances"), std::string::npos);
  Analysis ferwerda = analyse(reader, with_method(Method::ferwerda));
  ASSERT_EQ(ferwerda.warnings.size(), 1u);
  EXPECT_NE(ferwerda.warnings[0].find("Ferwerda et al.'s method needs"), std::string::npos);
}

TEST(MethodMean, ZeroAdaptationOfAPictureWithLightIsRefused) {
  auto reader = grey_pixels({0.0, 0.0, 5.0});
  ToneMapSettings settings = with_method(Method::mean);
  settings.adaptation.kind = AdaptationKind::median;
  EXPECT_THROW(analyse(reader, settings), InvalidSetting);
  auto black = grey_pixels({0.0, 0.0});
  Analysis analysis = analyse(black, with_method(Method::mean));
  EXPECT_EQ(analysis.n, 0.0);
}

TEST(MethodFerwerda, PhotopicLevelsUseConesOnly) {
  auto reader = uniform_picture(2, {1.0, 1.0, 1.0}, 1000.0);
  ToneMapSettings settings = with_method(Method::ferwerda);
  Analysis analysis = analyse(reader, settings);
  ASSERT_TRUE(analysis.ferwerda.has_value());
  EXPECT_NEAR(analysis.lwa, 1000.0, 1e-3);
  EXPECT_EQ(analysis.ferwerda->k, 0.0);
  EXPECT_FALSE(scotopic_term(analysis).has_value());
  EXPECT_DOUBLE_EQ(analysis.m, analysis.ferwerda->mp);
  EXPECT_DOUBLE_EQ(analysis.n, analysis.ferwerda->mp / 100.0);
  EXPECT_NEAR(analysis.n, 5.554817e-4, 1e-9);
  // Close to Ward's 7.33e-4 but not equal: a different threshold curve.
  const double ward_n = ward_scale_factor(analysis.lwa, 50.0, 100.0);
  EXPECT_NE(analysis.n, ward_n);
  EXPECT_NEAR(analysis.n / ward_n, 0.758, 0.01);

  CapturingWriter linear(SampleType::float32);
  render_again(reader, analysis, settings.encoding, linear);
  for (float v : floats(linear, 0)) EXPECT_NEAR(v, 1000.0 * analysis.n, 1e-5);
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
  ToneMapSettings settings = with_method(Method::ferwerda);
  Analysis analysis = analyse(reader, settings);
  EXPECT_NEAR(analysis.lwa, level, 1e-6 * level);
  EXPECT_EQ(analysis.ferwerda->k, 1.0);
  EXPECT_TRUE(scotopic_term(analysis).has_value());
  Tint tint;
  tint.rods_over_cones =
      (analysis.ferwerda->ms * analysis.ferwerda->lwa_scotopic / analysis.ldmax) / (analysis.n * analysis.lwa);

  CapturingWriter linear(SampleType::float32);
  render_again(reader, analysis, settings.encoding, linear);
  const std::vector<float> values = floats(linear, 0);
  const auto [low, high] = std::minmax_element(values.begin(), values.begin() + 3);
  tint.linear_spread = (*high - *low) / *high;

  CapturingWriter writer(SampleType::uint8);
  render_again(reader, analysis, settings.encoding, writer);
  const auto codes = writer.codes(0);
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
  CapturingWriter ward(SampleType::uint8);
  Analysis ward_analysis = analyse(reader, ToneMapSettings{});
  render_again(reader, ward_analysis, ToneMapSettings{}.encoding, ward);
  EXPECT_LT(ward.codes(0)[0], ward.codes(0)[2]);
}

TEST(MethodFerwerda, MesopicLevelsAddBothTerms) {
  auto reader = uniform_picture(1, bluish, 0.1);
  ToneMapSettings settings = with_method(Method::ferwerda);
  settings.encoding.transfer.kind = TransferFunction::Kind::linear;
  Analysis analysis = analyse(reader, settings);
  ASSERT_TRUE(analysis.ferwerda.has_value());
  const FerwerdaFactors& f = *analysis.ferwerda;
  EXPECT_NEAR(f.k, mesopic_weight(0.1), 1e-6);
  EXPECT_GT(f.k, 0.0);
  EXPECT_LT(f.k, 1.0);

  CapturingWriter linear(SampleType::float32);
  render_again(reader, analysis, settings.encoding, linear);
  const std::vector<float> values = floats(linear, 0);
  // Cones through the ordinary display matrix, rods equally in every channel.
  std::vector<float> stored(3);
  reader.read_row(stored);
  reader.restart();
  const Vec3 cones = multiply(display_matrix(analysis.info, analysis.n), Vec3{stored[0], stored[1], stored[2]});
  const Vec3 xyz = multiply(absolute_xyz_matrix(analysis.info), Vec3{stored[0], stored[1], stored[2]});
  const double rods = f.k * f.ms * scotopic_luminance(xyz[0], xyz[1], xyz[2]) / analysis.ldmax;
  for (std::size_t c = 0; c < 3; ++c) EXPECT_NEAR(values[c], cones[c] + rods, 1e-6 * (cones[c] + rods)) << c;
}

TEST(MethodFerwerda, RodsAdaptToTheSameStatisticOfScotopicLuminance) {
  // Grey in Radiance's equal-energy white: Lscot = 2.31 L for every pixel.
  auto reader = grey_pixels({0.001, 0.004, 0.002, 0.003});
  ToneMapSettings settings = with_method(Method::ferwerda);
  for (AdaptationKind kind : {AdaptationKind::mean, AdaptationKind::logmean, AdaptationKind::median}) {
    settings.adaptation.kind = kind;
    Analysis analysis = analyse(reader, settings);
    ASSERT_TRUE(analysis.ferwerda.has_value());
    EXPECT_NEAR(analysis.ferwerda->lwa_scotopic, 2.31 * analysis.lwa, 1e-5 * analysis.lwa) << to_string(kind);
    EXPECT_DOUBLE_EQ(analysis.ferwerda->ms, ferwerda_rod_multiplier(analysis.ferwerda->lwa_scotopic, 50.0));
  }
  // A fixed Lwa takes the picture's scotopic-to-photopic ratio.
  settings.adaptation.kind = AdaptationKind::fixed;
  settings.adaptation.fixed_luminance = 0.01;
  EXPECT_NEAR(analyse(reader, settings).ferwerda->lwa_scotopic, 0.0231, 1e-7);
}

TEST(MethodFerwerda, LightSourcesLeftOutOfThePhotopicStatisticAreLeftOutForRods) {
  auto reader = grey_pixels({0.002, 0.002, 50.0});
  ToneMapSettings settings = with_method(Method::ferwerda);
  settings.adaptation.exclude_above = 10.0;
  Analysis analysis = analyse(reader, settings);
  EXPECT_NEAR(analysis.lwa, 0.002, 1e-8);
  EXPECT_NEAR(analysis.ferwerda->lwa_scotopic, 2.31 * 0.002, 1e-7);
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
  ToneMapSettings settings = with_method(Method::ferwerda);
  Analysis analysis = analyse(reader, settings);
  CapturingWriter plain(SampleType::uint8), observed(SampleType::uint8), linear(SampleType::float32);
  render_again(reader, analysis, settings.encoding, plain);
  RowObserver* observers[] = {&keep};
  render_again(reader, analysis, settings.encoding, observed, observers);
  render_again(reader, analysis, settings.encoding, linear);
  EXPECT_EQ(observed.codes(0), plain.codes(0));
  EXPECT_EQ(std::vector<std::uint16_t>(keep.codes.begin(), keep.codes.end()), plain.codes(0));
  EXPECT_EQ(keep.linear, floats(linear, 0));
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
  for (Method method : {Method::ward, Method::mean, Method::ferwerda}) {
    auto reader = uniform_picture(1, bluish, 0.1);
    RunReport report;
    report.settings = with_method(method);
    report.analysis = analyse(reader, report.settings);
    const auto json = nlohmann::json::parse(report_json(report));
    EXPECT_EQ(json.at("method"), to_string(method));
    const auto& factors = json.at("method_factors");
    const Analysis& a = report.analysis;
    switch (method) {
      case Method::ward:
        EXPECT_DOUBLE_EQ(factors.at("m").get<double>(), a.m);
        EXPECT_DOUBLE_EQ(factors.at("n").get<double>(), a.n);
        break;
      case Method::mean:
        EXPECT_DOUBLE_EQ(factors.at("Lav").get<double>(), a.lwa);
        EXPECT_DOUBLE_EQ(factors.at("n").get<double>(), a.n);
        break;
      case Method::ferwerda:
        EXPECT_DOUBLE_EQ(factors.at("mp").get<double>(), a.ferwerda->mp);
        EXPECT_DOUBLE_EQ(factors.at("ms").get<double>(), a.ferwerda->ms);
        EXPECT_DOUBLE_EQ(factors.at("k").get<double>(), a.ferwerda->k);
        EXPECT_DOUBLE_EQ(factors.at("Lwa_scotopic").get<double>(), a.ferwerda->lwa_scotopic);
        EXPECT_DOUBLE_EQ(factors.at("n_cones").get<double>(), a.ferwerda->mp / a.ldmax);
        EXPECT_DOUBLE_EQ(factors.at("n_rods").get<double>(), a.ferwerda->k * a.ferwerda->ms / a.ldmax);
        break;
    }
  }
}

}  // namespace
}  // namespace wardtone
