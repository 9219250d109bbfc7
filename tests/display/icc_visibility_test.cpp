// SPDX-License-Identifier: MIT
// The visibility map of a measured monitor (--icc) sees the light the
// monitor makes from its codes, through the profile's own curves: for a
// monitor whose curves are linear, the map's figures are those of the
// linear encoding on the same primaries, not of the sRGB curve.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "icc/icc_transform.hpp"
#include "support/command.hpp"
#include "support/icc_profile.hpp"
#include "wardtone/core/color.hpp"

namespace wardtone {
namespace {

std::string profile_with_gamma(double gamma) { return testing::rgb_icc_profile(srgb_primaries, gamma); }

TEST(IccVisibility, TheMonitorsCurvesGiveTheLightOfEachCode) {
  const std::string bytes = profile_with_gamma(2.4);
  const detail::IccTransform transform({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()},
                                       srgb_primaries, IccIntent::relative, 8);
  const std::vector<std::uint16_t> codes{0, 0, 0, 17, 17, 17, 128, 128, 128, 255, 255, 255, 255, 0, 0};
  std::vector<float> linear(codes.size());
  transform.emitted(codes.data(), linear.data(), codes.size() / 3);
  for (std::size_t i = 0; i < 12; ++i)
    EXPECT_NEAR(linear[i], std::pow(codes[i] / 255.0, 2.4), 2e-4) << i;
  // Pure red stays pure red in the monitor's own primaries.
  EXPECT_NEAR(linear[12], 1.0, 2e-4);
  EXPECT_NEAR(linear[13], 0.0, 2e-4);
  EXPECT_NEAR(linear[14], 0.0, 2e-4);
}

nlohmann::json visibility_report(const std::vector<std::string>& display) {
  testing::TemporaryDirectory directory;
  std::vector<std::string> arguments{std::string(WARDTONE_SOURCE_DIR) + "/sample/daylit_room.hdr", "-o",
                                     (directory / "x.png").string(), "--visibility", (directory / "v.png").string(),
                                     "--report", "-"};
  arguments.insert(arguments.end(), display.begin(), display.end());
  const auto run = testing::run_wardtone(arguments);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return nlohmann::json::parse(run.out);
}

TEST(IccVisibility, ALinearMonitorLosesWhatTheLinearEncodingLoses) {
  testing::TemporaryDirectory directory;
  const std::string profile = (directory / "linear.icc").string();
  testing::write_file(profile, profile_with_gamma(1.0));
  const auto monitor = visibility_report({"--icc", profile});
  const auto linear = visibility_report({"--encode", "linear"});
  const auto srgb = visibility_report({});
  const char* quantisation = "visib_lost_quantisation";
  // Linear 8-bit codes lose dark contrasts that the sRGB curve keeps (on
  // the sample, 0.17 % of the pixels against 0.03 %).
  ASSERT_GT(linear[quantisation].get<double>(), 3.0 * srgb[quantisation].get<double>());
  // Two pixels in 98304 of leeway: Little CMS's float pipeline against the
  // encoding's exact codes.
  for (const char* key : {"visib_lost_quantisation", "visib_visible_both", "visib_lost_crushed_low",
                          "visib_lost_clipped_high"})
    EXPECT_NEAR(monitor[key].get<double>(), linear[key].get<double>(), 2.0 / 98304.0) << key;
}

}  // namespace
}  // namespace wardtone
