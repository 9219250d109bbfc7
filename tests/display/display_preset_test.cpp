// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include "wardtone/core/display_preset.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/option_text.hpp"

namespace wardtone {
namespace {

TEST(DisplayPreset, SrgbIsTheLibrarysDefault) {
  // The first preset must describe exactly what ToneMapSettings{} maps to.
  const DisplayPreset& first = display_presets().front();
  const ToneMapSettings defaults;
  EXPECT_EQ(first.name, defaults.encoding.display);
  EXPECT_EQ(first.ldmax, defaults.ldmax);
  EXPECT_FALSE(first.lda);  // Ldmax / 2, as ToneMapSettings leaves it
  EXPECT_FALSE(defaults.lda);
  EXPECT_EQ(first.transfer, defaults.encoding.transfer.kind);
  EXPECT_EQ(first.bits, defaults.encoding.bits);
  EXPECT_EQ(first.primaries.green.x, defaults.encoding.primaries.green.x);
}

TEST(DisplayPreset, Bt2100PqSetsEveryPartAndOptionsAfterItOverrule) {
  ToneMapSettings settings;
  option_text::display("bt2100-pq", settings);
  EXPECT_EQ(settings.encoding.display, "bt2100-pq");
  EXPECT_EQ(settings.encoding.transfer.kind, TransferFunction::Kind::pq);
  EXPECT_EQ(settings.encoding.primaries.red.x, 0.708);
  EXPECT_EQ(settings.encoding.primaries.blue.y, 0.046);
  EXPECT_EQ(settings.ldmax, 1000.0);
  EXPECT_EQ(settings.lda, 101.5);
  EXPECT_EQ(settings.encoding.bits, 16);
}

TEST(DisplayPreset, SdrPresetsKeepLdaAtHalfOfAnyLdmax) {
  ToneMapSettings settings;
  option_text::display("display-p3", settings);
  EXPECT_FALSE(settings.lda);  // --ldmax 300 after it gives Lda 150
  option_text::display("bt2100-hlg", settings);
  EXPECT_EQ(settings.lda, 101.5);
}

TEST(DisplayPreset, UnknownNamesAreAUsageError) {
  ToneMapSettings settings;
  EXPECT_THROW(option_text::display("bt2100", settings), UsageError);
  EXPECT_EQ(find_display_preset("BT2100-PQ"), nullptr);
  EXPECT_EQ(display_preset_names(), "srgb, display-p3, bt2100-pq, bt2100-hlg or bt2020-linear");
}

TEST(DisplayPreset, EncodeTakesPqAndHlg) {
  EXPECT_EQ(option_text::transfer("pq").kind, TransferFunction::Kind::pq);
  EXPECT_EQ(option_text::transfer("hlg").kind, TransferFunction::Kind::hlg);
  EXPECT_EQ(option_text::transfer("pq").name(), "pq");
}

}  // namespace
}  // namespace wardtone
