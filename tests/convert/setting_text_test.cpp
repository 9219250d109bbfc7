// SPDX-License-Identifier: MIT
#include "wardtone/setting_text.hpp"

#include <gtest/gtest.h>

#include "wardtone/core/errors.hpp"

namespace wardtone {
namespace {

TEST(SettingText, ParsesTheCommandLinesOptionsUnderTheirNames) {
  const ToneMapSettings settings = option_text::settings(
      {{"ldmax", "250"}, {"adapt", "logmean"}, {"region", "1,2,30,40"}, {"exclude-above", "17900"},
       {"scale", "1.5"}, {"encode", "gamma=2.2"}, {"bits", "16"}, {"clip", "hue"}, {"method", "mean"}});
  EXPECT_EQ(settings.ldmax, 250.0);
  EXPECT_EQ(settings.adaptation.kind, AdaptationKind::logmean);
  ASSERT_TRUE(settings.adaptation.region);
  EXPECT_EQ(settings.adaptation.region->width, 30);
  EXPECT_EQ(settings.adaptation.exclude_above, 17900.0);
  EXPECT_EQ(settings.scale, 1.5);
  EXPECT_EQ(settings.encoding.transfer.name(), "gamma=2.2");
  EXPECT_EQ(settings.encoding.bits, 16);
  EXPECT_EQ(settings.encoding.clip, ClipMode::hue);
  EXPECT_EQ(settings.method, "mean");
  EXPECT_FALSE(option_text::settings({}).lda);
}

TEST(SettingText, RefusesAsTheCommandLineDoes) {
  try {
    option_text::settings({{"ldmax", "-1"}});
    FAIL() << "no error";
  } catch (const UsageError& error) {
    EXPECT_STREQ(error.what(), "--ldmax: must be positive, not -1");
  }
  EXPECT_THROW(option_text::settings({{"region", "0,0,2,2"}, {"fixation", "1,1"}}), UsageError);
  EXPECT_THROW(option_text::settings({{"scale", "2"}, {"calibrate", "0,0,2,2=100"}}), UsageError);
  EXPECT_THROW(option_text::settings({{"bits", "14"}}), UsageError);
  EXPECT_THROW(option_text::settings({{"method", "nope"}}), UsageError);
  EXPECT_THROW(option_text::settings({{"ldmx", "100"}}), UsageError);
}

}  // namespace
}  // namespace wardtone
