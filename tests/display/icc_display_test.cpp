// SPDX-License-Identifier: MIT
// A measured display (--icc): a profile made here with Little CMS (Adobe RGB
// (1998) primaries, D65, gamma 563/256, a luminance tag), the codes wardtone
// makes for it against the same profile's colorimetry computed by hand.
#include <gtest/gtest.h>
#include <lcms2.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "support/command.hpp"
#include "support/icc_profile.hpp"
#include "wardtone/core/color.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/core/icc_display.hpp"
#include "wardtone/formats/memory_image.hpp"
#include "wardtone/option_text.hpp"
#include "wardtone/pipeline/tone_map.hpp"

namespace wardtone {
namespace {

constexpr Primaries adobe_rgb{{0.64, 0.33}, {0.21, 0.71}, {0.15, 0.06}, {0.3127, 0.3290}};
constexpr double adobe_gamma = 563.0 / 256.0;

std::string make_profile(double luminance) { return testing::rgb_icc_profile(adobe_rgb, adobe_gamma, luminance); }

TEST(IccDisplay, ReadsTheWhiteAndTheLuminanceTag) {
  const std::string bytes = make_profile(160.0);
  const IccDisplay display =
      describe_icc_profile(std::span(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), "p.icc");
  EXPECT_NEAR(display.white.x, 0.3127, 2e-4);
  EXPECT_NEAR(display.white.y, 0.3290, 2e-4);
  ASSERT_TRUE(display.luminance);
  EXPECT_NEAR(*display.luminance, 160.0, 1e-3);
}

TEST(IccDisplay, NotAProfileIsAnErrorNamingIt) {
  const std::vector<std::uint8_t> junk(200, 7);
  EXPECT_THROW(describe_icc_profile(junk, "junk.icc"), CorruptInput);
}

TEST(IccDisplay, CodesMatchTheProfilesColorimetryWithinOneCode) {
  testing::TemporaryDirectory directory;
  const std::string bytes = make_profile(160.0);
  testing::write_file(directory / "adobe.icc", bytes);
  ToneMapSettings settings;
  option_text::icc((directory / "adobe.icc").string(), "relative", settings);
  EXPECT_EQ(settings.ldmax, 160.0);  // from the luminance tag
  option_text::adaptation("80", settings.adaptation);  // Lwa = Lda: m = 1, n = 1/160

  // sRGB pixels in cd/m²: greys, colours inside Adobe RGB, one too bright
  // (clipped by the device, channel by channel, as --clip channel does).
  const std::vector<float> pixels{10, 10, 10, 80, 80, 80, 120, 40, 20, 20, 90, 30, 5, 15, 60, 400, 100, 50};
  ImageInfo info;
  info.width = 6;
  info.height = 1;
  info.primaries = srgb_primaries;
  MemoryImageReader reader(info, pixels);
  const Mapping mapping = analyse(reader, settings);
  ASSERT_NEAR(mapping.n, 1.0 / 160.0, 1e-12);
  MemoryImageWriter codes(SampleType::uint8, info.width, info.height);
  reader.restart();
  render(reader, mapping, codes);

  const Mat3 to_adobe = rgb_to_rgb(srgb_primaries, adobe_rgb).value();
  for (std::size_t p = 0; p < 6; ++p) {
    const Vec3 srgb{pixels[3 * p] / 160.0, pixels[3 * p + 1] / 160.0, pixels[3 * p + 2] / 160.0};
    const Vec3 linear = multiply(to_adobe, srgb);
    for (int c = 0; c < 3; ++c) {
      const double clipped = std::clamp(linear[c], 0.0, 1.0);
      const double expected = 255.0 * std::pow(clipped, 1.0 / adobe_gamma);
      EXPECT_NEAR(static_cast<double>(codes.bytes()[3 * p + c]), expected, 1.0) << "pixel " << p << " channel " << c;
    }
  }
}

TEST(IccDisplay, TheCommandLineEmbedsTheProfileAndNamesTheDisplay) {
  testing::TemporaryDirectory directory;
  const std::string bytes = make_profile(0.0);  // no luminance tag: Ldmax stays 100
  testing::write_file(directory / "adobe.icc", bytes);
  const auto run = testing::run_wardtone({std::string(WARDTONE_SOURCE_DIR) + "/sample/daylit_room.hdr", "--icc",
                                          (directory / "adobe.icc").string(), "--intent", "absolute", "-o",
                                          (directory / "x.jpg").string(), "--report", "-"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto report = nlohmann::json::parse(run.out);
  EXPECT_EQ(report["display"], "icc");
  EXPECT_EQ(report["Ldmax"], 100.0);
  // The JPEG carries the profile itself in its APP2 ICC_PROFILE marker.
  const std::string jpeg = testing::read_file(directory / "x.jpg");
  const std::size_t marker = jpeg.find("ICC_PROFILE");
  ASSERT_NE(marker, std::string::npos);
  EXPECT_EQ(jpeg.substr(marker + 14, bytes.size()), bytes);
}

TEST(IccDisplay, AMissingProfileIsAnErrorNamingTheFile) {
  testing::TemporaryDirectory directory;
  const auto run = testing::run_wardtone({std::string(WARDTONE_SOURCE_DIR) + "/sample/daylit_room.hdr", "--icc",
                                          (directory / "none.icc").string(), "-o", (directory / "x.png").string()});
  EXPECT_NE(run.exit_code, 0);
  EXPECT_EQ(run.err.rfind("wardtone: error: " + (directory / "none.icc").string() + ": ", 0), 0u) << run.err;
  EXPECT_TRUE(directory.entries().empty());
}

}  // namespace
}  // namespace wardtone
