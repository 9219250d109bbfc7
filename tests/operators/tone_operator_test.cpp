// SPDX-License-Identifier: MIT
// The operator slots: the table, each operator's factors against the core
// formulas, and the mapping they build.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "wardtone/core/errors.hpp"
#include "wardtone/core/ferwerda.hpp"
#include "wardtone/core/ward.hpp"
#include "wardtone/operators/tone_operator.hpp"
#include "wardtone/pipeline/mapping.hpp"

namespace wardtone {
namespace {

OperatorInput input_at(double lwa, std::optional<double> lwa_scotopic = std::nullopt) {
  static const LuminanceSummary summary = [] {
    LuminanceSummary s;
    s.pixels = 10;
    s.max = 100.0;
    return s;
  }();
  return {lwa, 100.0, 50.0, AdaptationKind::mean, &summary, lwa_scotopic};
}

TEST(ToneOperators, TheTableListsWardFirstAndEachNameOnce) {
  const auto table = tone_operators();
  ASSERT_EQ(table.size(), 4u);
  EXPECT_EQ(table[0]->name(), "ward");
  std::set<std::string_view> names;
  for (const ToneOperator* tone_operator : table) {
    EXPECT_TRUE(names.insert(tone_operator->name()).second);
    EXPECT_EQ(find_tone_operator(tone_operator->name()), tone_operator);
    EXPECT_FALSE(tone_operator->title().empty());
    EXPECT_FALSE(tone_operator->subtitle().empty());
    EXPECT_FALSE(tone_operator->help().empty());
    // Page sentences go into the HTML unescaped.
    EXPECT_EQ(tone_operator->subtitle().find_first_of("<>&\""), std::string_view::npos);
  }
  EXPECT_EQ(find_tone_operator("reinhard"), nullptr);
  EXPECT_EQ(tone_operator_names(), "ward, mean, ferwerda or histogram");
}

TEST(ToneOperators, WardIsBlackwellThresholdMatching) {
  const ToneOperator& ward = *find_tone_operator("ward");
  for (double lwa : {0.01, 1.0, 100.0, 1e4}) {
    const OperatorFactors f = ward.factors(input_at(lwa));
    EXPECT_EQ(f.m, ward_multiplier(lwa, 50.0));
    EXPECT_EQ(f.rod_m, 0.0);
    ASSERT_EQ(f.report.size(), 2u);
    EXPECT_EQ(f.report[0], (NamedFactor{"m", f.m}));
    EXPECT_EQ(f.report[1], (NamedFactor{"n", f.m / 100.0}));
    // The threshold step at Lwa becomes the threshold step at Lda.
    EXPECT_NEAR(f.m * blackwell_threshold(lwa) / blackwell_threshold(50.0), 1.0, 1e-12);
  }
  EXPECT_FALSE(ward.needs_scotopic());
  EXPECT_EQ(ward.credit(), "Ward's");
}

TEST(ToneOperators, MeanValueMapsTheAdaptationToHalfTheRange) {
  const ToneOperator& mean = *find_tone_operator("mean");
  const OperatorFactors f = mean.factors(input_at(40.0));
  EXPECT_DOUBLE_EQ(f.m / 100.0 * 40.0, 0.5);
  EXPECT_EQ(f.report[0], (NamedFactor{"Lav", 40.0}));
  EXPECT_TRUE(mean.credit().empty());  // scale-free: no warning for relative pictures
  // Lwa 0 is undefined unless the picture is black.
  EXPECT_THROW(mean.factors(input_at(0.0)), InvalidSetting);
  LuminanceSummary black;
  black.pixels = 4;
  OperatorInput dark{0.0, 100.0, 50.0, AdaptationKind::logmean, &black, std::nullopt};
  EXPECT_EQ(mean.factors(dark).m, 0.0);
}

TEST(ToneOperators, FerwerdaAddsRodsInTheMesopicRange) {
  const ToneOperator& ferwerda = *find_tone_operator("ferwerda");
  EXPECT_TRUE(ferwerda.needs_scotopic());
  EXPECT_THROW(ferwerda.factors(input_at(1.0)), std::logic_error);  // no scotopic statistic
  const OperatorFactors photopic = ferwerda.factors(input_at(100.0, 250.0));
  EXPECT_EQ(photopic.rod_m, 0.0);  // k = 0 at and above 5 cd/m²
  const OperatorFactors mesopic = ferwerda.factors(input_at(0.1, 0.25));
  const FerwerdaFactors expected = ferwerda_factors(0.1, 0.25, 50.0);
  EXPECT_EQ(mesopic.m, expected.mp);
  EXPECT_GT(expected.k, 0.0);
  EXPECT_EQ(mesopic.rod_m, expected.k * expected.ms);
  std::vector<std::string> names;
  for (const auto& [name, value] : mesopic.report) names.push_back(name);
  EXPECT_EQ(names, (std::vector<std::string>{"mp", "ms", "k", "Lwa_scotopic", "n_cones", "n_rods"}));
}

Mapping ward_mapping() {
  Mapping mapping;
  mapping.tone_operator = find_tone_operator("ward");
  mapping.info.width = 2;
  mapping.info.height = 2;
  mapping.info.to_absolute = {179.0, 179.0, 179.0};
  apply_operator(mapping, input_at(200.0));
  return mapping;
}

TEST(Mapping, IsBuiltOnceFromTheOperator) {
  const Mapping mapping = ward_mapping();
  EXPECT_EQ(mapping.method(), "ward");
  EXPECT_EQ(mapping.n, ward_scale_factor(200.0, 50.0, 100.0));
  const Mat3 expected = display_matrix(mapping.info, mapping.n);
  EXPECT_EQ(mapping.to_display, expected);
  EXPECT_FALSE(mapping.scotopic.has_value());
  EXPECT_EQ(mapping.factor("m"), mapping.m);
  EXPECT_FALSE(mapping.factor("k").has_value());
  EXPECT_DOUBLE_EQ(mapping.radiance_exposure(), 179.0 * mapping.n);
  EXPECT_EQ(mapping.description(),
            fmt::format("Ward contrast-based scale factor: Lwa=200 cd/m2 (mean), Ldmax=100 cd/m2, Lda=50 cd/m2, "
                        "m={:.6g}, n={:.6g}, scale=1, encode=srgb, bits=8, clip=channel",
                        mapping.m, mapping.n));
  const auto attributes = mapping.attributes();
  ASSERT_EQ(attributes.size(), 5u);
  EXPECT_EQ(attributes[0], (std::pair<std::string, std::string>{"wardtone_Lwa", "200"}));
}

TEST(Mapping, AnotherAdaptationKeepsTheOperator) {
  const Mapping mapping = ward_mapping();
  const Mapping other = mapping.with_adaptation(2.0);
  EXPECT_EQ(other.tone_operator, mapping.tone_operator);
  EXPECT_EQ(other.lwa, 2.0);
  EXPECT_EQ(other.n, ward_scale_factor(2.0, 50.0, 100.0));
  EXPECT_EQ(other.to_display, display_matrix(mapping.info, other.n));
  EXPECT_EQ(mapping.lwa, 200.0);  // the original is untouched
}

TEST(Mapping, FerwerdasRodsFollowTheirOwnAdaptation) {
  Mapping mapping;
  mapping.tone_operator = find_tone_operator("ferwerda");
  mapping.info.width = 1;
  mapping.info.height = 1;
  mapping.info.to_absolute = {179.0, 179.0, 179.0};
  apply_operator(mapping, input_at(0.05, 0.125));
  ASSERT_TRUE(mapping.scotopic.has_value());
  EXPECT_DOUBLE_EQ(mapping.scotopic->scale, *mapping.factor("n_rods"));
  EXPECT_EQ(mapping.scotopic->to_xyz, absolute_xyz_matrix(mapping.info));
  // Not measured at the other level: the same rods-to-cones ratio (2.5).
  const Mapping brighter = mapping.with_adaptation(0.5);
  EXPECT_DOUBLE_EQ(*brighter.lwa_scotopic, 1.25);
  EXPECT_DOUBLE_EQ(*mapping.with_adaptation(0.5, 0.2).lwa_scotopic, 0.2);
}

}  // namespace
}  // namespace wardtone
