// SPDX-License-Identifier: MIT
#include "pipeline/html_report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "pipeline/luminance_histogram.hpp"
#include "pipeline/thumbnails.hpp"
#include "support/page_images.hpp"
#include "support/picture_info.hpp"
#include "support/png_decode.hpp"
#include "wardtone/core/ward.hpp"
#include "wardtone/formats/memory_image.hpp"
#include "wardtone/operators/tone_operator.hpp"
#include "wardtone/pipeline/tone_map.hpp"
// The lead's CLI includes the page and the outputs it shows in one file:
// their names must not clash (visibility.hpp has an Rgb8 of its own).
#include "pipeline/false_color.hpp"
#include "pipeline/visibility.hpp"

namespace wardtone {
namespace {

using test::decode_png;
using test::DecodedPng;

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// A mapping that only says how to display: the matrix and the encoding
// (no scotopic term), for thumbnails of hand-made rows.
Mapping display_only(const Mat3& to_display, const DisplayEncoding& encoding) {
  Mapping mapping;
  mapping.to_display = to_display;
  mapping.encoding = encoding;
  mapping.settings.encoding = encoding;
  return mapping;
}

DecodedPng decode(const std::string& png) {
  return decode_png(std::span(reinterpret_cast<const std::uint8_t*>(png.data()), png.size()));
}

// A w x h RGB PNG with every pixel (r, g, b), 8-bit sRGB.
std::string solid_png(std::int64_t w, std::int64_t h, std::uint16_t r, std::uint16_t g, std::uint16_t b) {
  std::vector<std::uint16_t> samples;
  for (std::int64_t i = 0; i < w * h; ++i) samples.insert(samples.end(), {r, g, b});
  return encode_png_rgb(w, h, 8, TransferFunction{}, samples);
}

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t count = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++count;
  return count;
}

// -------------------------------------------------------------------------
// LuminanceHistogram

TEST(LuminanceHistogram, CountsBinsAndKeepsTheRestApart) {
  LuminanceHistogram h;  // 0.05 decades, 1e-4 .. 1e8
  ASSERT_EQ(h.bin_count(), 240u);
  for (double v : {0.0, -1.0, nan, std::numeric_limits<double>::infinity(), 5e-5, 1e8, 3e9}) h.add(v);
  for (double v : {1e-4, 1.0, 1.12, 1.13, 999.9, 1000.0, 9.99e7}) h.add(v);
  EXPECT_EQ(h.zero(), 1);
  EXPECT_EQ(h.invalid(), 3);  // negative, NaN, +Inf
  EXPECT_EQ(h.below(), 1);
  EXPECT_EQ(h.above(), 2);
  EXPECT_EQ(h.binned(), 7);
  EXPECT_EQ(h.total(), 14);
  EXPECT_EQ(h.count(0), 1);    // 1e-4 opens the first bin
  EXPECT_EQ(h.count(80), 2);   // 1 and 1.12 (log10 0.049) share [1, 10^0.05)
  EXPECT_EQ(h.count(81), 1);   // 1.13: log10 0.053
  EXPECT_EQ(h.count(139), 1);  // 999.9
  EXPECT_EQ(h.count(140), 1);  // 1000 opens its decade
  EXPECT_EQ(h.count(239), 1);  // 9.99e7, the last bin
  std::int64_t sum = 0;
  for (std::int64_t c : h.counts()) sum += c;
  EXPECT_EQ(sum, 7);
  EXPECT_DOUBLE_EQ(h.bin_lower_log10(80), 0.0);
  EXPECT_DOUBLE_EQ(h.bin_lower_log10(81), 0.05);
  EXPECT_DOUBLE_EQ(h.bin_lower_log10(240), 8.0);
}

TEST(LuminanceHistogram, ObservesTheRowsLuminance) {
  LuminanceHistogram h(0, 2, 1);
  const std::vector<double> luminance{2.0, 20.0, 0.0, 50.0};
  const std::vector<float> stored(12, 0.0f);
  RenderedRow row;
  row.luminance = luminance;
  row.stored = stored;
  h.observe(row);
  h.observe(row);
  h.finish();
  EXPECT_EQ(h.count(0), 2);
  EXPECT_EQ(h.count(1), 4);
  EXPECT_EQ(h.zero(), 2);
}

TEST(LuminanceHistogram, RefusesImpossibleBins) {
  EXPECT_THROW(LuminanceHistogram(2, 2, 20), std::invalid_argument);
  EXPECT_THROW(LuminanceHistogram(3, -1, 20), std::invalid_argument);
  EXPECT_THROW(LuminanceHistogram(-4, 8, 0), std::invalid_argument);
  EXPECT_THROW(LuminanceHistogram(-400, 8, 20), std::invalid_argument);
}

// -------------------------------------------------------------------------
// ThumbnailCollector and the in-memory PNG

// Feeds a w x h picture with stored value (f(x,y), 2 f(x,y), 0.5) and
// luminance 3 f(x,y), f = x + 10 y.
void feed(ThumbnailCollector& collector, std::int64_t w, std::int64_t h) {
  std::vector<float> stored(static_cast<std::size_t>(w) * 3);
  std::vector<double> luminance(static_cast<std::size_t>(w));
  for (std::int64_t y = 0; y < h; ++y) {
    for (std::int64_t x = 0; x < w; ++x) {
      const auto f = static_cast<float>(x + 10 * y);
      const auto i = static_cast<std::size_t>(x);
      stored[3 * i] = f;
      stored[3 * i + 1] = 2 * f;
      stored[3 * i + 2] = 0.5f;
      luminance[i] = 3.0 * f;
    }
    RenderedRow row;
    row.y = y;
    row.stored = stored;
    row.luminance = luminance;
    collector.observe(row);
  }
  collector.finish();
}

TEST(ThumbnailCollector, BoxAveragesIncludingCutBoxesAtTheEdges) {
  // 5 x 3 at most 2 a side: factor 3, a 2 x 1 thumbnail whose second box
  // holds columns 3..4 only.
  ThumbnailCollector collector(5, 3, 2);
  EXPECT_EQ(collector.factor(), 3);
  EXPECT_EQ(collector.width(), 2);
  EXPECT_EQ(collector.height(), 1);
  feed(collector, 5, 3);
  // Mean of x + 10 y over x 0..2, y 0..2: 1 + 10 = 11; over x 3..4: 3.5 + 10.
  const auto stored = collector.stored();
  ASSERT_EQ(stored.size(), 6u);
  EXPECT_FLOAT_EQ(stored[0], 11.0f);
  EXPECT_FLOAT_EQ(stored[1], 22.0f);
  EXPECT_FLOAT_EQ(stored[2], 0.5f);
  EXPECT_FLOAT_EQ(stored[3], 13.5f);
  EXPECT_FLOAT_EQ(stored[4], 27.0f);
  EXPECT_FLOAT_EQ(stored[5], 0.5f);
  ASSERT_EQ(collector.luminance().size(), 2u);
  EXPECT_DOUBLE_EQ(collector.luminance()[0], 33.0);
  EXPECT_DOUBLE_EQ(collector.luminance()[1], 40.5);
}

TEST(ThumbnailCollector, CutRowsOfBoxesAtTheBottom) {
  // 4 x 7 at most 4 a side: factor 2, 2 x 4; the last row of boxes holds y = 6 only.
  ThumbnailCollector collector(4, 7, 4);
  EXPECT_EQ(collector.factor(), 2);
  EXPECT_EQ(collector.width(), 2);
  EXPECT_EQ(collector.height(), 4);
  feed(collector, 4, 7);
  const auto stored = collector.stored();
  ASSERT_EQ(stored.size(), 2u * 4u * 3u);
  for (int by = 0; by < 4; ++by)
    for (int bx = 0; bx < 2; ++bx) {
      const double mean_y = by < 3 ? 2 * by + 0.5 : 6.0;
      const double expected = 2 * bx + 0.5 + 10 * mean_y;
      EXPECT_FLOAT_EQ(stored[static_cast<std::size_t>((by * 2 + bx) * 3)], static_cast<float>(expected))
          << bx << "," << by;
    }
}

TEST(ThumbnailCollector, SmallPictureIsKeptAsIs) {
  ThumbnailCollector collector(3, 2, 320);
  EXPECT_EQ(collector.factor(), 1);
  feed(collector, 3, 2);
  ASSERT_EQ(collector.stored().size(), 18u);
  EXPECT_FLOAT_EQ(collector.stored()[3 * 4], 11.0f);  // x 1, y 1
}

TEST(ThumbnailCollector, NonFinitePixelsAreLeftOutOfTheirBox) {
  ThumbnailCollector collector(2, 1, 1);
  const std::vector<float> stored{std::numeric_limits<float>::quiet_NaN(), 1.0f, 1.0f, 4.0f, 6.0f, 8.0f};
  const std::vector<double> luminance{1.0, 5.0};
  RenderedRow row;
  row.stored = stored;
  row.luminance = luminance;
  collector.observe(row);
  collector.finish();
  ASSERT_EQ(collector.stored().size(), 3u);
  EXPECT_FLOAT_EQ(collector.stored()[0], 4.0f);
  EXPECT_FLOAT_EQ(collector.stored()[1], 6.0f);
  EXPECT_DOUBLE_EQ(collector.luminance()[0], 5.0);
}

TEST(ThumbnailCollector, RefusesMisuse) {
  EXPECT_THROW(ThumbnailCollector(0, 5), std::invalid_argument);
  EXPECT_THROW(ThumbnailCollector(5, 5, 0), std::invalid_argument);
  ThumbnailCollector collector(2, 2, 320);
  const std::vector<float> stored(6, 1.0f);
  const std::vector<double> luminance(2, 1.0);
  RenderedRow row;
  row.stored = stored;
  row.luminance = luminance;
  row.y = 1;
  EXPECT_THROW(collector.observe(row), std::logic_error);  // row 0 first
  row.y = 0;
  const std::vector<float> narrow(3, 1.0f);
  RenderedRow wrong = row;
  wrong.stored = narrow;
  EXPECT_THROW(collector.observe(wrong), std::invalid_argument);
  collector.observe(row);
  EXPECT_THROW(collector.finish(), std::logic_error);  // a row is missing
  EXPECT_THROW((void)collector.render_png(display_only(diagonal({1, 1, 1}), DisplayEncoding{})), std::logic_error);
}

TEST(ThumbnailPng, RenderPngDecodesToTheSizeAndCodesOfTheMapping) {
  ThumbnailCollector collector(4, 4, 2);  // factor 2: 2 x 2
  std::vector<float> stored;
  for (int i = 0; i < 4; ++i) stored.insert(stored.end(), {0.5f, 0.25f, 1.0f});
  const std::vector<double> luminance(4, 1.0);
  for (std::int64_t y = 0; y < 4; ++y) {
    RenderedRow row;
    row.y = y;
    row.stored = stored;
    row.luminance = luminance;
    collector.observe(row);
  }
  collector.finish();

  DisplayEncoding linear;
  linear.transfer.kind = TransferFunction::Kind::linear;
  DecodedPng png = decode(collector.render_png(display_only(diagonal({1, 1, 1}), linear)));
  EXPECT_EQ(png.width, 2u);
  EXPECT_EQ(png.height, 2u);
  EXPECT_EQ(png.bit_depth, 8);
  EXPECT_EQ(png.color_type, 2);
  EXPECT_EQ(png.gamma, 100000);  // linear
  EXPECT_FALSE(png.srgb_intent.has_value());
  for (std::uint32_t y = 0; y < 2; ++y)
    for (std::uint32_t x = 0; x < 2; ++x) {
      EXPECT_EQ(png.sample(x, y, 0), 128);  // round(0.5 * 255)
      EXPECT_EQ(png.sample(x, y, 1), 64);   // round(63.75)
      EXPECT_EQ(png.sample(x, y, 2), 255);
    }

  // The matrix is applied: n = 0.5 halves every channel; sRGB at 16 bits.
  DisplayEncoding srgb16;
  srgb16.bits = 16;
  png = decode(collector.render_png(display_only(diagonal({0.5, 0.5, 0.5}), srgb16)));
  EXPECT_EQ(png.bit_depth, 16);
  EXPECT_TRUE(png.srgb_intent.has_value());
  const TransferFunction srgb;
  EXPECT_EQ(png.sample(1, 1, 0), std::lround(srgb.encode(0.25) * 65535));
  EXPECT_EQ(png.sample(1, 1, 1), std::lround(srgb.encode(0.125) * 65535));
  EXPECT_EQ(png.sample(1, 1, 2), std::lround(srgb.encode(0.5) * 65535));
}

// A 6 x 4 picture over three decades, slightly bluish, in Radiance units
// times `scale`.
MemoryImageReader three_decades(double scale = 1.0) {
  ImageInfo info = testing::radiance_like_info(6, 4);
  std::vector<float> pixels;
  for (int i = 0; i < 24; ++i) {
    const auto v = static_cast<float>(scale * 0.01 * std::pow(10.0, i / 8.0));
    pixels.insert(pixels.end(), {v, 0.8f * v, 1.3f * v});
  }
  return MemoryImageReader(info, std::move(pixels));
}

// The thumbnail's pixels equal the writer's codes, pixel for pixel.
void expect_same_codes(const DecodedPng& png, const MemoryImageWriter& writer) {
  ASSERT_EQ(png.width, 6u);
  ASSERT_EQ(png.height, 4u);
  for (std::uint32_t y = 0; y < 4; ++y) {
    const auto codes = testing::row_codes(writer, y);
    for (std::uint32_t x = 0; x < 6; ++x)
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(png.sample(x, y, c), codes[x * 3 + static_cast<std::size_t>(c)]) << x << "," << y << "," << c;
  }
}

TEST(ThumbnailPng, AtFactorOneTheThumbnailEqualsTheMainOutput) {
  // The thumbnail rendered with the analysis's matrix must give the
  // writer's codes, pixel for pixel.
  MemoryImageReader reader = three_decades();
  ToneMapSettings settings;
  const Mapping analysis = analyse(reader, settings);
  MemoryImageWriter writer(SampleType::uint8, 6, 4);
  ThumbnailCollector thumbnails(6, 4);
  LuminanceHistogram histogram;
  RowObserver* observers[] = {&thumbnails, &histogram};
  render(reader, analysis, writer, observers);

  EXPECT_EQ(histogram.binned(), 24);
  Mapping at_n = analysis;
  at_n.to_display = display_matrix(analysis.info, analysis.n);
  expect_same_codes(decode(thumbnails.render_png(at_n)), writer);
  expect_same_codes(decode(thumbnails.render_png(analysis)), writer);
}

TEST(ThumbnailPng, EveryOperatorsThumbnailEqualsItsMainOutputRodsIncluded) {
  // At a thousandth of the luminances Ferwerda's rods add to every channel;
  // the thumbnails take that term, and every operator's own factor, from
  // the mapping, as the main output does.
  for (const ToneOperator* tone_operator : tone_operators()) {
    SCOPED_TRACE(std::string(tone_operator->name()));
    MemoryImageReader reader = three_decades(1e-3);
    ToneMapSettings settings;
    settings.method = std::string(tone_operator->name());
    const Mapping analysis = analyse(reader, settings);
    EXPECT_EQ(analysis.scotopic.has_value(), tone_operator->name() == "ferwerda");
    MemoryImageWriter writer(SampleType::uint8, 6, 4);
    ThumbnailCollector thumbnails(6, 4);
    RowObserver* observers[] = {&thumbnails};
    render(reader, analysis, writer, observers);
    expect_same_codes(decode(thumbnails.render_png(analysis)), writer);

    // Another adaptation: the thumbnail of with_adaptation() is the main
    // output of the same operator at that (fixed) adaptation.
    const double other = 10.0 * analysis.lwa;
    reader.restart();
    settings.adaptation.kind = AdaptationKind::fixed;
    settings.adaptation.fixed_luminance = other;
    const Mapping fixed = analyse(reader, settings);
    MemoryImageWriter fixed_writer(SampleType::uint8, 6, 4);
    render(reader, fixed, fixed_writer);
    const Mapping moved = analysis.with_adaptation(other);
    EXPECT_DOUBLE_EQ(moved.n, fixed.n);
    EXPECT_NE(moved.n, analysis.n);
    expect_same_codes(decode(thumbnails.render_png(moved)), fixed_writer);
  }
}

TEST(ThumbnailPng, EncodeRefusesBadInput) {
  const std::vector<std::uint16_t> one{1, 2, 3};
  EXPECT_NO_THROW((void)encode_png_rgb(1, 1, 8, TransferFunction{}, one));
  EXPECT_THROW((void)encode_png_rgb(1, 2, 8, TransferFunction{}, one), std::invalid_argument);
  EXPECT_THROW((void)encode_png_rgb(1, 1, 12, TransferFunction{}, one), std::invalid_argument);
  const std::vector<std::uint16_t> big{256, 0, 0};
  EXPECT_THROW((void)encode_png_rgb(1, 1, 8, TransferFunction{}, big), std::invalid_argument);
  EXPECT_NO_THROW((void)encode_png_rgb(1, 1, 16, TransferFunction{}, big));
  TransferFunction gamma{TransferFunction::Kind::gamma, 2.2};
  DecodedPng png = decode(encode_png_rgb(1, 1, 16, gamma, big));
  EXPECT_EQ(png.gamma, 45455);
  EXPECT_EQ(png.sample(0, 0, 0), 256);
}

// -------------------------------------------------------------------------
// Page text

TEST(HtmlEscape, EscapesMarkupCharacters) {
  EXPECT_EQ(html_escape("a<b>&\"c\" 'd' é"), "a&lt;b&gt;&amp;&quot;c&quot; &#39;d&#39; é");
  EXPECT_EQ(html_escape(""), "");
}

TEST(HtmlBase64, MatchesRfc4648Vectors) {
  EXPECT_EQ(base64_encode(""), "");
  EXPECT_EQ(base64_encode("f"), "Zg==");
  EXPECT_EQ(base64_encode("fo"), "Zm8=");
  EXPECT_EQ(base64_encode("foo"), "Zm9v");
  EXPECT_EQ(base64_encode("foob"), "Zm9vYg==");
  EXPECT_EQ(base64_encode("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64_encode("foobar"), "Zm9vYmFy");
  std::string all;
  for (int i = 0; i < 256; ++i) all += static_cast<char>(i);
  EXPECT_EQ(testing::base64_decode(base64_encode(all)), all);
}

TEST(HtmlDisplayableRange, FromTheFirstCodeToFullScale) {
  DisplayEncoding linear;
  linear.transfer.kind = TransferFunction::Kind::linear;
  LuminanceRange range = displayable_world_range(0.01, linear);
  EXPECT_NEAR(range.low, 0.5 / 255 / 0.01, 1e-12);
  EXPECT_DOUBLE_EQ(range.high, 100.0);
  // sRGB's linear toe: code 1 starts at 0.5 / 255 / 12.92.
  range = displayable_world_range(ward_scale_factor(1000, 50, 100), DisplayEncoding{});
  EXPECT_NEAR(range.low, 0.5 / 255 / 12.92 / 7.32932e-4, 1e-3);
  EXPECT_NEAR(range.high, 1.0 / 7.32932e-4, 1e-2);
  DisplayEncoding sixteen;
  sixteen.bits = 16;
  sixteen.transfer.kind = TransferFunction::Kind::linear;
  EXPECT_NEAR(displayable_world_range(1.0, sixteen).low, 0.5 / 65535, 1e-15);
  EXPECT_THROW(displayable_world_range(0.0, linear), std::invalid_argument);
}

HtmlReportContent full_content(const LuminanceHistogram& histogram) {
  HtmlReportContent c;
  c.title = "office.hdr";
  c.display_png = solid_png(8, 6, 255, 0, 0);
  c.display_caption = "Display image (n = 0.000733)";
  c.falsecolor_png = solid_png(10, 12, 0, 255, 0);
  c.visibility_png = solid_png(7, 5, 0, 0, 255);
  c.visibility_figures = {{"visible in both", 0.625, HtmlColour{0x1b, 0x9e, 0x77}},
                          {"lost on the display", 0.00042, HtmlColour{0xd9, 0x5f, 0x02}},
                          {"no swatch", 0.25, std::nullopt}};
  c.parameters = {{"Lwa", "1000 cd/m²"}, {"Ldmax", "100 cd/m²"}, {"n", "0.000732932"}};
  c.histogram = &histogram;
  c.lwa = 1000;
  c.lda = 50;
  c.displayable = LuminanceRange{0.0155, 1364.4};
  c.renderings = {{"mean, Lwa = 1000 cd/m²", solid_png(4, 3, 10, 20, 30), true},
                  {"logmean, Lwa = 120 cd/m²", solid_png(3, 4, 40, 50, 60), false}};
  c.warnings = {"3 pixels are invalid"};
  return c;
}

TEST(HtmlReport, EmbedsEveryPictureAsADataUriThatDecodesToTheSameBytes) {
  LuminanceHistogram histogram;
  for (double v : {10.0, 200.0, 3000.0}) histogram.add(v);
  const HtmlReportContent content = full_content(histogram);
  const std::string page = html_report(content);

  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(page.find("<meta charset=\"utf-8\">"), std::string::npos);
  EXPECT_NE(page.find("</html>"), std::string::npos);
  const std::vector<testing::PageImage> tags = testing::page_images(page);
  // Page order: display, false colour, visibility map, renderings.
  const std::vector<const std::string*> expected{&content.display_png, &content.falsecolor_png, &content.visibility_png,
                                                 &content.renderings[0].png, &content.renderings[1].png};
  ASSERT_EQ(tags.size(), expected.size());
  ASSERT_EQ(occurrences(page, "<img "), expected.size());
  for (std::size_t i = 0; i < tags.size(); ++i) {
    EXPECT_EQ(testing::base64_decode(tags[i].data), *expected[i]) << "image " << i;
    const DecodedPng png = decode(*expected[i]);
    EXPECT_EQ(tags[i].width, static_cast<int>(png.width)) << "image " << i;
    EXPECT_EQ(tags[i].height, static_cast<int>(png.height)) << "image " << i;
  }
  EXPECT_EQ(tags[0].alt, "Display image (n = 0.000733)");
  EXPECT_EQ(tags[1].alt, "False colour");  // the default caption

  // Self-contained: nothing to fetch, nothing to run.
  EXPECT_EQ(page.find("<script"), std::string::npos);
  EXPECT_EQ(page.find("<link"), std::string::npos);
  EXPECT_EQ(page.find("src=\"http"), std::string::npos);
  EXPECT_EQ(page.find("url("), std::string::npos);

  EXPECT_EQ(occurrences(page, "<svg"), 1u);
  EXPECT_EQ(occurrences(page, "<th scope=\"row\">"), 3u);
  EXPECT_NE(page.find("<th scope=\"row\">n</th><td>0.000732932</td>"), std::string::npos);
  EXPECT_NE(page.find("background:#1b9e77"), std::string::npos);
  EXPECT_NE(page.find("background:#d95f02\"></span></td><td>lost on the display</td><td class=\"number\">0.042 %"),
            std::string::npos);
  EXPECT_NE(page.find("<td>visible in both</td><td class=\"number\">62.5 %"), std::string::npos);
  EXPECT_NE(page.find("<td class=\"swatch-cell\"></td><td>no swatch</td>"), std::string::npos);
  EXPECT_EQ(occurrences(page, "class=\"chosen\""), 1u);
  EXPECT_NE(page.find("<li>3 pixels are invalid</li>"), std::string::npos);
  EXPECT_NE(page.find("L<sub>wa</sub> = 1000 cd/m²"), std::string::npos);
  EXPECT_NE(page.find("displayable: 0.0155 to 1364 cd/m²"), std::string::npos);
  EXPECT_EQ(page.find("Pixels not in the bars"), std::string::npos);  // every pixel is in a bar
}

TEST(HtmlReport, EscapesAllText) {
  LuminanceHistogram histogram;
  histogram.add(1.0);
  HtmlReportContent content = full_content(histogram);
  content.title = "<b>a&b</b>.hdr";
  content.parameters = {{"input", "dir/<x>&\"y\".hdr"}};
  content.warnings = {"<script>alert(1)</script>"};
  content.renderings[0].caption = "fix \"1\" <3>";
  content.visibility_figures[0].label = "a<b";
  content.display_caption = "it's <here>";
  const std::string page = html_report(content);
  EXPECT_EQ(page.find("<b>"), std::string::npos);
  EXPECT_EQ(page.find("<script"), std::string::npos);
  EXPECT_EQ(page.find("<x>"), std::string::npos);
  EXPECT_EQ(page.find("<3>"), std::string::npos);
  EXPECT_EQ(page.find("<here>"), std::string::npos);
  EXPECT_NE(page.find("<title>&lt;b&gt;a&amp;b&lt;/b&gt;.hdr"), std::string::npos);
  EXPECT_NE(page.find("<h1>&lt;b&gt;a&amp;b&lt;/b&gt;.hdr</h1>"), std::string::npos);
  EXPECT_NE(page.find("<td>dir/&lt;x&gt;&amp;&quot;y&quot;.hdr</td>"), std::string::npos);
  EXPECT_NE(page.find("<li>&lt;script&gt;alert(1)&lt;/script&gt;</li>"), std::string::npos);
  EXPECT_NE(page.find("alt=\"fix &quot;1&quot; &lt;3&gt;\""), std::string::npos);
  EXPECT_NE(page.find("alt=\"it&#39;s &lt;here&gt;\""), std::string::npos);
  EXPECT_NE(page.find("<td>a&lt;b</td>"), std::string::npos);
}

TEST(HtmlReport, PrintsTheOperatorsSubtitleAsItIs) {
  // The operators' sentences carry no markup, and the page prints them
  // unescaped, apostrophes included.
  const ToneOperator* ferwerda = find_tone_operator("ferwerda");
  ASSERT_NE(ferwerda, nullptr);
  HtmlReportContent content;
  content.title = "t.hdr";
  content.subtitle = std::string(ferwerda->subtitle());
  ASSERT_NE(content.subtitle.find('\''), std::string::npos);
  const std::string page = html_report(content);
  EXPECT_NE(page.find("<p class=\"subtitle\">" + content.subtitle + "</p>"), std::string::npos);
  EXPECT_EQ(occurrences(page, "class=\"subtitle\""), 1u);
}

TEST(HtmlReport, LeavesOutMissingParts) {
  HtmlReportContent content;
  content.title = "t.hdr";
  content.parameters = {{"Lwa", "1 cd/m²"}};
  const std::string page = html_report(content);
  EXPECT_EQ(page.find("<img"), std::string::npos);
  EXPECT_EQ(page.find("<svg"), std::string::npos);
  EXPECT_EQ(page.find("Warnings"), std::string::npos);
  EXPECT_EQ(page.find("Visibility"), std::string::npos);
  EXPECT_EQ(page.find("Other adaptation"), std::string::npos);
  EXPECT_EQ(page.find("Pictures"), std::string::npos);
  EXPECT_NE(page.find("<h2>Parameters</h2>"), std::string::npos);

  // Only the false colour: its section, without an empty display figure.
  content.falsecolor_png = solid_png(2, 2, 1, 2, 3);
  const std::string with_falsecolor = html_report(content);
  EXPECT_EQ(occurrences(with_falsecolor, "<img "), 1u);
  EXPECT_EQ(with_falsecolor.find("class=\"display\""), std::string::npos);
  EXPECT_NE(with_falsecolor.find("class=\"falsecolor\""), std::string::npos);

  // A histogram without markers or band: bars and ticks only.
  LuminanceHistogram histogram;
  histogram.add(5.0);
  content.histogram = &histogram;
  const std::string with_histogram = html_report(content);
  EXPECT_EQ(with_histogram.find("class=\"marker"), std::string::npos);
  EXPECT_EQ(with_histogram.find("class=\"displayable\""), std::string::npos);
  EXPECT_EQ(with_histogram.find("L<sub>wa</sub>"), std::string::npos);
  EXPECT_NE(with_histogram.find("class=\"bars\""), std::string::npos);
}

TEST(HtmlReport, SaysWhichPixelsAreNotInTheBars) {
  LuminanceHistogram histogram;
  for (double v : {0.0, 0.0, 1e-6, -1.0, 5.0}) histogram.add(v);
  HtmlReportContent content;
  content.histogram = &histogram;
  const std::string page = html_report(content);
  EXPECT_NE(page.find("<p class=\"note\">Pixels not in the bars: 2 at 0 cd/m², 1 below 10⁻⁴ cd/m², 1 non-finite or "
                      "negative.</p>"),
            std::string::npos);
}

TEST(HtmlReport, RefusesWhatIsNotPngBytes) {
  HtmlReportContent content;
  content.display_png = "/tmp/out.png";  // a path where the bytes belong
  EXPECT_THROW((void)html_report(content), std::invalid_argument);
  content.display_png.clear();
  content.renderings = {{"mean", "not a png", false}};
  EXPECT_THROW((void)html_report(content), std::invalid_argument);
}

// -------------------------------------------------------------------------
// The histogram's SVG

struct Tick {
  int decade = 0;
  double x = 0.0;
  std::string label;
};

std::vector<Tick> ticks(const std::string& svg) {
  static const std::regex tick(
      R"re(<g class="tick" data-log10="(-?\d+)"><line x1="([-\d.]+)"[^>]*/><text [^>]*>([^<]*)</text></g>)re");
  std::vector<Tick> found;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), tick); it != std::sregex_iterator(); ++it)
    found.push_back({std::stoi((*it)[1]), std::stod((*it)[2]), (*it)[3]});
  return found;
}

std::map<std::string, double> marker_x(const std::string& svg) {
  static const std::regex marker(R"re(<line class="marker marker-(\w+)" x1="([-\d.]+)" [^>]*x2="([-\d.]+)")re");
  std::map<std::string, double> found;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), marker); it != std::sregex_iterator(); ++it) {
    EXPECT_EQ((*it)[2], (*it)[3]) << "a vertical marker";
    found[(*it)[1]] = std::stod((*it)[2]);
  }
  return found;
}

struct Rect {
  double x = 0, y = 0, width = 0, height = 0;
};

std::vector<Rect> bars(const std::string& svg) {
  const std::size_t begin = svg.find("<g class=\"bars\"");
  if (begin == std::string::npos) return {};
  const std::size_t end = svg.find("</g>", begin);
  const std::string group = svg.substr(begin, end - begin);
  static const std::regex rect(R"re(<rect x="([-\d.]+)" y="([-\d.]+)" width="([-\d.]+)" height="([-\d.]+)"/>)re");
  std::vector<Rect> found;
  for (auto it = std::sregex_iterator(group.begin(), group.end(), rect); it != std::sregex_iterator(); ++it)
    found.push_back({std::stod((*it)[1]), std::stod((*it)[2]), std::stod((*it)[3]), std::stod((*it)[4])});
  return found;
}

TEST(HtmlHistogramSvg, TheToneCurveRunsFromItsLowestToItsHighestDisplayLuminance) {
  LuminanceHistogram histogram;
  for (double v : {0.5, 3.0, 200.0}) histogram.add(v);
  // Knots at 1, 10 and 100 cd/m² shown at 1, 30 and 100: on the log display
  // axis from 1 to 100 the middle one lies log 30 / log 100 = 0.7386 of the way up.
  const std::vector<std::pair<double, double>> curve{{1.0, 1.0}, {10.0, 30.0}, {100.0, 100.0}};
  const std::string svg = histogram_svg(histogram, 10.0, 50.0, std::nullopt, curve);
  const std::vector<Tick> found = ticks(svg);
  const auto at = svg.find("class=\"tone-curve\" points=\"");
  ASSERT_NE(at, std::string::npos) << svg;
  std::istringstream points(svg.substr(at + 27, svg.find('"', at + 27) - at - 27));
  std::vector<std::pair<double, double>> xy;
  double x, y;
  char comma;
  while (points >> x >> comma >> y) xy.emplace_back(x, y);
  ASSERT_EQ(xy.size(), 3u);
  EXPECT_NEAR(xy[0].first, found[1].x, 0.01);  // 1 cd/m² on its tick
  EXPECT_NEAR(xy[1].first, found[2].x, 0.01);
  const double bottom = xy[0].second, top = xy[2].second;
  EXPECT_GT(bottom, top);
  EXPECT_NEAR((bottom - xy[1].second) / (bottom - top), std::log10(30.0) / 2.0, 1e-3);
  EXPECT_EQ(histogram_svg(histogram, 10.0, 50.0, std::nullopt).find("tone-curve"), std::string::npos);
}

TEST(HtmlHistogramSvg, OneTickPerDecadeAndMarkersWhereTheLuminancesAre) {
  LuminanceHistogram histogram;
  for (double v : {0.5, 3.0, 200.0}) histogram.add(v);
  // Data from 10^-0.3 to 10^2.35, Lwa 10, Lda 50: the axis runs 0.1 to 1000.
  const std::string svg = histogram_svg(histogram, 10.0, 50.0, std::nullopt);
  const std::vector<Tick> found = ticks(svg);
  ASSERT_EQ(found.size(), 5u);
  const std::vector<std::string> labels{"0.1", "1", "10", "100", "1000"};
  for (std::size_t i = 0; i < found.size(); ++i) {
    EXPECT_EQ(found[i].decade, static_cast<int>(i) - 1);
    EXPECT_EQ(found[i].label, labels[i]);
  }
  const double decade = found[1].x - found[0].x;
  EXPECT_GT(decade, 50.0);
  for (std::size_t i = 1; i < found.size(); ++i) EXPECT_NEAR(found[i].x - found[i - 1].x, decade, 0.02);

  const auto markers = marker_x(svg);
  ASSERT_EQ(markers.size(), 2u);
  EXPECT_NEAR(markers.at("lwa"), found[2].x, 0.01);  // 10 cd/m² sits on its tick
  EXPECT_NEAR(markers.at("lda"), found[0].x + (std::log10(50.0) + 1) * decade, 0.02);
  EXPECT_EQ(svg.find("class=\"displayable\""), std::string::npos);
}

TEST(HtmlHistogramSvg, BarsAreSharesOfAllPixelsAndTheBandIsTheDisplayableRange) {
  LuminanceHistogram histogram;                    // 0.05 decades
  for (int i = 0; i < 3; ++i) histogram.add(1.0);  // bin [10^0, 10^0.05)
  histogram.add(100.0);                            // bin [10^2, 10^2.05)
  histogram.add(0.0);                              // counts in the total, not in a bar
  const std::string svg = histogram_svg(histogram, nan, nan, LuminanceRange{0.1, 10.0});
  const std::vector<Tick> found = ticks(svg);
  // Data 10^0 .. 10^2.05, band 10^-1 .. 10^1: the axis runs 0.1 to 1000.
  ASSERT_EQ(found.size(), 5u);
  EXPECT_EQ(found.front().decade, -1);
  EXPECT_EQ(found.back().decade, 3);
  const double decade = found[1].x - found[0].x;
  EXPECT_TRUE(marker_x(svg).empty());

  const std::vector<Rect> found_bars = bars(svg);
  ASSERT_EQ(found_bars.size(), 2u);
  EXPECT_NEAR(found_bars[0].x, found[1].x, 0.01);
  EXPECT_NEAR(found_bars[1].x, found[3].x, 0.01);
  for (const Rect& bar : found_bars) EXPECT_NEAR(bar.width, decade / 20, 0.02);
  EXPECT_NEAR(found_bars[0].height / found_bars[1].height, 3.0, 0.01);
  // Both stand on the same base line.
  EXPECT_NEAR(found_bars[0].y + found_bars[0].height, found_bars[1].y + found_bars[1].height, 0.01);
  // The tallest is 60 % of the pixels, which is also the top gridline.
  EXPECT_NE(svg.find(">60%</text>"), std::string::npos);

  static const std::regex band(R"re(<rect class="displayable" x="([-\d.]+)" y="[-\d.]+" width="([-\d.]+)")re");
  std::smatch match;
  ASSERT_TRUE(std::regex_search(svg, match, band));
  EXPECT_NEAR(std::stod(match[1]), found[0].x, 0.01);
  EXPECT_NEAR(std::stod(match[2]), 2 * decade, 0.02);
}

TEST(HtmlHistogramSvg, LabelsFarDecadesWithPowersAndKeepsTheAxisInsideTheBins) {
  LuminanceHistogram histogram;
  histogram.add(2e5);
  histogram.add(3e-4);
  // Lwa beyond the histogram's 1e8: the axis stops at 1e8 and draws no marker.
  const std::string svg = histogram_svg(histogram, 1e10, 50.0, std::nullopt);
  const std::vector<Tick> found = ticks(svg);
  ASSERT_EQ(found.size(), 13u);  // 1e-4 .. 1e8
  EXPECT_EQ(found.front().label, "10⁻⁴");
  EXPECT_EQ(found[1].label, "0.001");
  EXPECT_EQ(found[8].label, "10⁴");
  EXPECT_EQ(found.back().label, "10⁸");
  const auto markers = marker_x(svg);
  EXPECT_EQ(markers.count("lwa"), 0u);
  EXPECT_EQ(markers.count("lda"), 1u);
}

TEST(HtmlHistogramSvg, EmptyHistogramStillDrawsAnAxis) {
  LuminanceHistogram histogram;
  histogram.add(0.0);
  const std::string svg = histogram_svg(histogram, nan, nan, std::nullopt);
  EXPECT_GE(ticks(svg).size(), 2u);
  EXPECT_TRUE(bars(svg).empty());
}

}  // namespace
}  // namespace wardtone
