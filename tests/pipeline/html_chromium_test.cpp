// SPDX-License-Identifier: MIT
// The report as a browser draws it: headless Chromium loads a page of known
// content and the screenshot must show it. Skipped where Chromium is not
// installed (Debian: apt-get install chromium). Set WARDTONE_SCREENSHOT_DIR to
// keep the page and the screenshot for a look.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/chromium.hpp"
#include "support/command.hpp"
#include "support/png_decode.hpp"
#include "pipeline/html_report.hpp"
#include "pipeline/luminance_histogram.hpp"
#include "pipeline/thumbnails.hpp"

namespace wardtone {
namespace {

std::string solid_png(std::int64_t w, std::int64_t h, std::uint16_t r, std::uint16_t g, std::uint16_t b) {
  std::vector<std::uint16_t> samples;
  for (std::int64_t i = 0; i < w * h; ++i) samples.insert(samples.end(), {r, g, b});
  return encode_png_rgb(w, h, 8, TransferFunction{}, samples);
}

struct Box {
  std::int64_t count = 0;
  std::uint32_t x0 = ~0u, y0 = ~0u, x1 = 0, y1 = 0;  // inclusive
  std::uint32_t width() const { return count > 0 ? x1 - x0 + 1 : 0; }
  std::uint32_t height() const { return count > 0 ? y1 - y0 + 1 : 0; }
};

// Pixels within `tolerance` of (r, g, b) in every channel, and where they lie.
Box find_colour(const test::DecodedPng& shot, int r, int g, int b, int tolerance) {
  Box box;
  for (std::uint32_t y = 0; y < shot.height; ++y)
    for (std::uint32_t x = 0; x < shot.width; ++x) {
      if (std::abs(shot.sample(x, y, 0) - r) > tolerance || std::abs(shot.sample(x, y, 1) - g) > tolerance ||
          std::abs(shot.sample(x, y, 2) - b) > tolerance)
        continue;
      ++box.count;
      box.x0 = std::min(box.x0, x);
      box.y0 = std::min(box.y0, y);
      box.x1 = std::max(box.x1, x);
      box.y1 = std::max(box.y1, y);
    }
  return box;
}

// The largest cluster of pixels of one colour, where pixels up to `gap`
// apart count as touching (a 2 px marker line across the bars must not cut
// them in two); a legend's small key of the same colour stays apart.
Box largest_cluster(const test::DecodedPng& shot, int r, int g, int b, int tolerance, int gap) {
  const auto w = static_cast<std::int64_t>(shot.width), h = static_cast<std::int64_t>(shot.height);
  std::vector<char> match(static_cast<std::size_t>(w * h), 0);
  for (std::int64_t y = 0; y < h; ++y)
    for (std::int64_t x = 0; x < w; ++x) {
      const auto px = static_cast<std::uint32_t>(x), py = static_cast<std::uint32_t>(y);
      match[static_cast<std::size_t>(y * w + x)] = std::abs(shot.sample(px, py, 0) - r) <= tolerance &&
                                                   std::abs(shot.sample(px, py, 1) - g) <= tolerance &&
                                                   std::abs(shot.sample(px, py, 2) - b) <= tolerance;
    }
  Box best;
  std::vector<std::int64_t> stack;
  for (std::int64_t start = 0; start < w * h; ++start) {
    if (match[static_cast<std::size_t>(start)] != 1) continue;
    Box box;
    match[static_cast<std::size_t>(start)] = 2;
    stack.push_back(start);
    while (!stack.empty()) {
      const std::int64_t at = stack.back();
      stack.pop_back();
      const std::int64_t x = at % w, y = at / w;
      ++box.count;
      box.x0 = std::min(box.x0, static_cast<std::uint32_t>(x));
      box.y0 = std::min(box.y0, static_cast<std::uint32_t>(y));
      box.x1 = std::max(box.x1, static_cast<std::uint32_t>(x));
      box.y1 = std::max(box.y1, static_cast<std::uint32_t>(y));
      for (std::int64_t ny = std::max<std::int64_t>(0, y - gap); ny <= std::min(h - 1, y + gap); ++ny)
        for (std::int64_t nx = std::max<std::int64_t>(0, x - gap); nx <= std::min(w - 1, x + gap); ++nx) {
          char& m = match[static_cast<std::size_t>(ny * w + nx)];
          if (m != 1) continue;
          m = 2;
          stack.push_back(ny * w + nx);
        }
    }
    if (box.count > best.count) best = box;
  }
  return best;
}

// The most pixels of one colour in a single column: a vertical line's length.
std::int64_t longest_column(const test::DecodedPng& shot, int r, int g, int b, int tolerance) {
  std::int64_t best = 0;
  for (std::uint32_t x = 0; x < shot.width; ++x) {
    std::int64_t count = 0;
    for (std::uint32_t y = 0; y < shot.height; ++y)
      if (std::abs(shot.sample(x, y, 0) - r) <= tolerance && std::abs(shot.sample(x, y, 1) - g) <= tolerance &&
          std::abs(shot.sample(x, y, 2) - b) <= tolerance)
        ++count;
    best = std::max(best, count);
  }
  return best;
}

// Renders `content`; copies the page and the screenshot to
// $WARDTONE_SCREENSHOT_DIR under `name` when that is set.
test::DecodedPng screenshot_of(const std::filesystem::path& chromium, const HtmlReportContent& content,
                               const std::string& name) {
  testing::TemporaryDirectory directory;
  const std::filesystem::path page = directory / "report.html";
  const std::filesystem::path screenshot = directory / "shot.png";
  testing::write_file(page, html_report(content));
  const testing::ScreenshotResult result = testing::chromium_screenshot(chromium, page, screenshot, 1200, 1600);
  if (const char* keep = std::getenv("WARDTONE_SCREENSHOT_DIR")) {
    const auto options = std::filesystem::copy_options::overwrite_existing;
    std::filesystem::copy_file(page, std::filesystem::path(keep) / (name + ".html"), options);
    if (result.ok) std::filesystem::copy_file(screenshot, std::filesystem::path(keep) / (name + ".png"), options);
  }
  if (!result.ok) throw std::runtime_error("chromium exit " + std::to_string(result.exit_code) + ":\n" + result.log);
  return test::decode_png(screenshot);
}

TEST(HtmlChromium, TheScreenshotShowsThePicturesAndTheHistogram) {
  const auto chromium = testing::find_chromium();
  if (!chromium) GTEST_SKIP() << "no chromium (Debian package: chromium)";

  // Luminances spread over 1 .. 10 cd/m², more towards the middle: twenty
  // bars of different heights, each a twentieth of a decade wide.
  LuminanceHistogram histogram;
  for (int bin = 0; bin < 20; ++bin) {
    const double luminance = std::pow(10.0, (bin + 0.5) / 20.0);
    const int count = 40 + 100 * (10 - std::abs(bin - 10));
    for (int i = 0; i < count; ++i) histogram.add(luminance);
  }
  for (int i = 0; i < 500; ++i) histogram.add(0.0);

  HtmlReportContent content;
  content.title = "known <content> & test.hdr";
  content.display_png = solid_png(64, 64, 255, 0, 0);
  content.display_caption = "Display image";
  content.histogram = &histogram;
  content.lwa = 3.0;
  content.lda = 50.0;
  content.displayable = LuminanceRange{0.02, 5.0};
  content.parameters = {{"input", "known <content> & test.hdr"},
                        {"Lwa", "3 cd/m²"},
                        {"Lda", "50 cd/m²"},
                        {"Ldmax", "100 cd/m²"},
                        {"n", "0.2"}};
  content.visibility_figures = {{"visible in both", 0.7, HtmlColour{0x1b, 0x9e, 0x77}},
                                {"lost on the display", 0.3, HtmlColour{0x75, 0x70, 0xb3}}};
  content.renderings = {{"mean, Lwa = 4.1 cd/m²", solid_png(40, 30, 0, 0, 255), false},
                        {"logmean, Lwa = 3 cd/m²", solid_png(40, 30, 0, 255, 0), true}};
  content.warnings = {"a warning to show"};

  const test::DecodedPng shot = screenshot_of(*chromium, content, "known");
  ASSERT_EQ(shot.width, 1200u);
  ASSERT_EQ(shot.height, 1600u);
  ASSERT_GE(shot.channels, 3);

  // Not blank: a page of text, bars and pictures has many colours.
  std::set<std::uint32_t> colours;
  for (std::uint32_t y = 0; y < shot.height; y += 2)
    for (std::uint32_t x = 0; x < shot.width; x += 2)
      colours.insert((std::uint32_t{shot.sample(x, y, 0)} << 16) | (std::uint32_t{shot.sample(x, y, 1)} << 8) |
                     shot.sample(x, y, 2));
  EXPECT_GT(colours.size(), 50u);

  // The display image at its own size, untouched by colour management.
  const Box red = find_colour(shot, 255, 0, 0, 8);
  EXPECT_EQ(red.width(), 64u);
  EXPECT_EQ(red.height(), 64u);
  EXPECT_NEAR(static_cast<double>(red.count), 64.0 * 64.0, 64.0);

  // The histogram's bars, below the picture: 20 bars a twentieth of a
  // decade wide over a four-decade axis of 680 px; the tallest holds
  // 1040 / 11300 of the pixels under a top gridline of 10 % at 200 px.
  const Box bars = largest_cluster(shot, 0x34, 0x65, 0xa4, 6, 6);
  EXPECT_GT(bars.count, 10000);
  EXPECT_GT(bars.y0, red.y1);
  EXPECT_NEAR(bars.width(), 680.0 / 4.0, 12.0);
  EXPECT_NEAR(bars.height(), 200.0 * 1040.0 / 11300.0 / 0.1, 6.0);

  // The Lwa marker: a vertical line in the plot, about its height.
  EXPECT_GT(longest_column(shot, 0xd9, 0x5f, 0x02, 6), 150);
  // The displayable band shows beside the bars.
  EXPECT_GT(find_colour(shot, 0xfb, 0xe7, 0xa1, 4).count, 10000);

  // The renderings side by side, below the histogram.
  const Box blue = find_colour(shot, 0, 0, 255, 8);
  const Box green = find_colour(shot, 0, 255, 0, 8);
  EXPECT_EQ(blue.width(), 40u);
  EXPECT_EQ(blue.height(), 30u);
  EXPECT_EQ(green.width(), 40u);
  EXPECT_EQ(green.height(), 30u);
  EXPECT_GT(blue.y0, bars.y1);
  EXPECT_EQ(blue.y0, green.y0);  // same row
  EXPECT_LT(blue.x1, green.x0);  // in the given order
}

TEST(HtmlChromium, ALargeDisplayImageKeepsItsRealSizeAndScrollsInItsFigure) {
  const auto chromium = testing::find_chromium();
  if (!chromium) GTEST_SKIP() << "no chromium (Debian package: chromium)";
  HtmlReportContent content;
  content.title = std::string(300, 'x') + ".hdr";  // a long name must wrap, not widen the page
  content.display_png = solid_png(2000, 500, 255, 0, 0);
  content.falsecolor_png = solid_png(300, 200, 0, 255, 0);
  const test::DecodedPng shot = screenshot_of(*chromium, content, "large");

  // The display image is shown pixel for pixel (500 rows tall, not shrunk
  // to the 1180 px page); its figure scrolls sideways, the page does not.
  const Box red = find_colour(shot, 255, 0, 0, 8);
  EXPECT_EQ(red.height(), 500u);
  EXPECT_GT(red.width(), 1000u);
  EXPECT_LT(red.x1, 1200u - 20u);
  // No room beside it: the false colour goes below, at its own size.
  const Box green = find_colour(shot, 0, 255, 0, 8);
  EXPECT_EQ(green.width(), 300u);
  EXPECT_EQ(green.height(), 200u);
  EXPECT_GT(green.y0, red.y1);
}

}  // namespace
}  // namespace wardtone
