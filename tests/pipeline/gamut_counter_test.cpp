// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "pipeline/gamut_counter.hpp"
#include "wardtone/formats/memory_image.hpp"
#include "wardtone/pipeline/tone_map.hpp"

namespace wardtone {
namespace {

// BT.2020 pixels: grey, pure green (outside sRGB: its red and blue go
// negative, -0.1246 and -0.0182 of BT.2020's green by BT.2087's matrix),
// a pale green inside sRGB, and a NaN one.
const std::vector<float> pixels{50, 50, 50, 0, 80, 0, 40, 50, 40, std::numeric_limits<float>::quiet_NaN(), 1, 1};

std::int64_t outside_on(const Primaries& display) {
  ImageInfo info;
  info.width = 4;
  info.height = 1;
  info.primaries = bt2020_primaries;
  MemoryImageReader reader(info, pixels);
  ToneMapSettings settings;
  settings.encoding.primaries = display;
  const Mapping mapping = analyse(reader, settings);
  GamutCounter counter(mapping);
  EXPECT_FALSE(counter.needs_display_rows());
  counter.observe(RenderedRow{0, pixels, {}, {}, {}});
  EXPECT_EQ(counter.pixels(), 4);
  return counter.outside();
}

TEST(GamutCounter, PureBt2020GreenIsOutsideSrgbButNotOutsideBt2020) {
  EXPECT_EQ(outside_on(srgb_primaries), 1);
  EXPECT_EQ(outside_on(bt2020_primaries), 0);
}

TEST(GamutCounter, TheReportFieldsAreTheCountAndItsShare) {
  ImageInfo info;
  info.width = 4;
  info.height = 1;
  info.primaries = bt2020_primaries;
  MemoryImageReader reader(info, pixels);
  const Mapping mapping = analyse(reader, {});
  GamutCounter counter(mapping);
  counter.observe(RenderedRow{0, pixels, {}, {}, {}});
  const auto fields = counter.report_fields();
  ASSERT_EQ(fields.size(), 2u);
  EXPECT_EQ(fields[0].first, "out_of_gamut_pixels");
  EXPECT_EQ(fields[0].second, 1.0);
  EXPECT_EQ(fields[1].first, "out_of_gamut_fraction");
  EXPECT_EQ(fields[1].second, 0.25);
}

}  // namespace
}  // namespace wardtone
