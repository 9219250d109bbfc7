// SPDX-License-Identifier: MIT
// The C++ side of the viewer page: the reduction of the picture it embeds,
// the encoding the page decodes, and the page that convert() and view()
// write. The page's behaviour in a browser is tested by tests/viewer/*.test.js.
#include <gtest/gtest.h>
#include <zlib.h>

#include <bit>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/command.hpp"
#include "viewer/picture_encoding.hpp"
#include "viewer/viewer_picture.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/core/histogram.hpp"
#include "wardtone/formats/radiance.hpp"
#include "wardtone/viewer.hpp"

namespace wardtone {
namespace {

using testing::TemporaryDirectory;

const std::filesystem::path sample = std::filesystem::path(WARDTONE_SOURCE_DIR) / "sample" / "daylit_room.hdr";

std::string inflate(const std::string& compressed, std::size_t size) {
  std::string out(size, '\0');
  uLongf length = static_cast<uLongf>(size);
  EXPECT_EQ(uncompress(reinterpret_cast<Bytef*>(out.data()), &length, reinterpret_cast<const Bytef*>(compressed.data()),
                       static_cast<uLong>(compressed.size())),
            Z_OK);
  EXPECT_EQ(length, size);
  return out;
}

// Byte planes back to four-byte samples.
std::vector<std::uint8_t> join_planes(const std::string& planes) {
  const std::size_t samples = planes.size() / 4;
  std::vector<std::uint8_t> bytes(planes.size());
  for (std::size_t i = 0; i < samples; ++i)
    for (std::size_t plane = 0; plane < 4; ++plane)
      bytes[i * 4 + plane] = static_cast<std::uint8_t>(planes[plane * samples + i]);
  return bytes;
}

nlohmann::json page_data(const std::string& page) {
  const std::string open = "<script type=\"application/json\" id=\"wardtone-data\">";
  const std::size_t begin = page.find(open);
  EXPECT_NE(begin, std::string::npos);
  const std::size_t end = page.find("</script>", begin);
  return nlohmann::json::parse(page.substr(begin + open.size(), end - begin - open.size()));
}

TEST(ViewerPicture, ReducesByTheSmallestWholeFactorThatFits) {
  EXPECT_EQ(detail::viewer_reduction(4096, 2048, 2048), 2);
  EXPECT_EQ(detail::viewer_reduction(2048, 4097, 2048), 3);
  EXPECT_EQ(detail::viewer_reduction(384, 256, 2048), 1);
  EXPECT_EQ(detail::viewer_reduction(384, 256, 0), 1);
  EXPECT_EQ(detail::viewer_reduction(384, 256, 100), 4);
}

TEST(ViewerPicture, EachPagePixelIsTheBoxMeanOfItsStoredPixels) {
  // 5 x 4 pixels, value x + 10 y + 100 c; at most 2 pixels a side: factor 3,
  // boxes of 3 x 3, 2 x 3, 3 x 1 and 2 x 1 pixels.
  detail::ViewerPicture picture(5, 4, 2);
  ASSERT_EQ(picture.factor(), 3);
  ASSERT_EQ(picture.width(), 2);
  ASSERT_EQ(picture.height(), 2);
  std::vector<float> row(15);
  for (std::int64_t y = 0; y < 4; ++y) {
    for (std::size_t x = 0; x < 5; ++x)
      for (std::size_t c = 0; c < 3; ++c) row[x * 3 + c] = static_cast<float>(x + 10 * y + 100 * c);
    RenderedRow rendered;
    rendered.y = y;
    rendered.stored = row;
    picture.observe(rendered);
  }
  const double expected_x[] = {1.0, 3.5}, expected_y[] = {10.0, 30.0};
  for (std::size_t py = 0; py < 2; ++py)
    for (std::size_t px = 0; px < 2; ++px)
      for (std::size_t c = 0; c < 3; ++c)
        EXPECT_FLOAT_EQ(picture.pixels()[(py * 2 + px) * 3 + c], expected_x[px] + expected_y[py] + 100.0 * c)
            << px << "," << py << " channel " << c;
}

TEST(ViewerPicture, FloatsAreKeptBitForBitAndRgbeIsRadiancesOwn) {
  const std::vector<float> pixels{1.5F, 0.0F, 3e-20F, 65504.0F, 1e30F, 0.125F};
  const std::string floats = inflate(detail::encode_viewer_picture(pixels, detail::PictureEncoding::float32), 24);
  const std::vector<std::uint8_t> bytes = join_planes(floats);
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    std::uint32_t bits = 0;
    for (int b = 3; b >= 0; --b) bits = (bits << 8) | bytes[i * 4 + static_cast<std::size_t>(b)];  // little-endian
    EXPECT_EQ(bits, std::bit_cast<std::uint32_t>(pixels[i])) << i;
  }
  const std::vector<std::uint8_t> rgbe =
      join_planes(inflate(detail::encode_viewer_picture(pixels, detail::PictureEncoding::rgbe), 8));
  for (std::size_t p = 0; p < 2; ++p) {
    const radiance::Rgbe expected = radiance::encode_rgbe(pixels[p * 3], pixels[p * 3 + 1], pixels[p * 3 + 2]);
    EXPECT_EQ(rgbe[p * 4], expected.r);
    EXPECT_EQ(rgbe[p * 4 + 1], expected.g);
    EXPECT_EQ(rgbe[p * 4 + 2], expected.b);
    EXPECT_EQ(rgbe[p * 4 + 3], expected.e);
  }
}

TEST(ViewerPage, ConvertWritesASelfContainedPageWithTheMappingsSettings) {
  TemporaryDirectory folder;
  ConvertRequest request;
  request.input = sample.string();
  request.output = (folder / "out.png").string();
  request.viewer_path = (folder / "page.html").string();
  request.viewer_size = 0;
  request.settings.gaze.fixations = {{100, 120}};
  request.settings.method = "ferwerda";
  const ConvertResult result = convert(request);
  const std::string page = testing::read_file(folder / "page.html");
  EXPECT_NE(page.find("<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
                      "script-src 'unsafe-inline' data:;"),
            std::string::npos);
  EXPECT_EQ(page.find("http://"), std::string::npos);
  EXPECT_EQ(page.find("https://"), std::string::npos);
  EXPECT_EQ(page.find("<!--wardtone:"), std::string::npos);
  const nlohmann::json data = page_data(page);
  EXPECT_EQ(data["page_width"], 384);
  EXPECT_EQ(data["page_height"], 256);
  EXPECT_EQ(data["factor"], 1);
  EXPECT_EQ(data["encoding"], "float32");
  EXPECT_EQ(data["settings"]["method"], "ferwerda");
  EXPECT_EQ(data["settings"]["fixations"][0][0], 100.0);
  EXPECT_EQ(data["library"]["Lwa"].get<double>(), result.mapping.lwa);
  EXPECT_EQ(data["library"]["n"].get<double>(), result.mapping.n);
  EXPECT_EQ(folder.entries(), (std::vector<std::string>{"out.png", "page.html"}));
}

TEST(ViewerPage, ViewWritesThePageAloneReducedToTheAskedSize) {
  TemporaryDirectory folder;
  ConvertRequest request;
  request.input = sample.string();
  request.viewer_path = (folder / "page.html").string();
  request.viewer_size = 100;
  request.settings.scale = 2.0;
  view(request);
  EXPECT_EQ(folder.entries(), std::vector<std::string>{"page.html"});
  const nlohmann::json data = page_data(testing::read_file(folder / "page.html"));
  EXPECT_EQ(data["page_width"], 96);
  EXPECT_EQ(data["page_height"], 64);
  EXPECT_EQ(data["factor"], 4);
  EXPECT_EQ(data["encoding"], "rgbe");
  EXPECT_EQ(data["kept_arguments"], (nlohmann::json{"--scale", "2"}));
}

TEST(ViewerPage, ListsEveryOperatorWithTheHistogramsSettings) {
  TemporaryDirectory folder;
  ConvertRequest request;
  request.input = sample.string();
  request.viewer_path = (folder / "page.html").string();
  request.settings.visibility.ldmin = 0.5;
  request.settings.visibility.ceiling = Ceiling::linear;
  view(request);
  const nlohmann::json data = page_data(testing::read_file(folder / "page.html"));
  std::vector<std::string> methods;
  for (const auto& method : data["methods"]) methods.push_back(method["name"]);
  EXPECT_EQ(methods, (std::vector<std::string>{"ward", "mean", "ferwerda", "histogram"}));
  EXPECT_EQ(data["settings"]["ldmin"], 0.5);
  EXPECT_EQ(data["settings"]["ceiling"], "linear");
  EXPECT_EQ(data["warnings"], nlohmann::json::array());
}

TEST(ViewerPage, RefusesThePixelAdjustmentsItDoesNotMap) {
  TemporaryDirectory folder;
  for (const char* option : {"--glare", "--mesopic-colour", "--fixation-weight"}) {
    ConvertRequest request;
    request.input = sample.string();
    request.viewer_path = (folder / "page.html").string();
    request.settings.method = "histogram";
    request.settings.gaze.fixations = {{100, 120}};
    if (option == std::string("--glare")) request.settings.visibility.glare = true;
    if (option == std::string("--mesopic-colour")) request.settings.visibility.mesopic_colour = true;
    if (option == std::string("--fixation-weight")) request.settings.visibility.fixation_weight = 0.5;
    try {
      view(request);
      ADD_FAILURE() << option << " was accepted";
    } catch (const UsageError& error) {
      EXPECT_EQ(error.subject(), "--viewer");
      EXPECT_NE(error.message().find(option), std::string::npos) << error.message();
    }
  }
  EXPECT_TRUE(folder.entries().empty());
}

TEST(ViewerPage, ABrokenInputLeavesNoPage) {
  TemporaryDirectory folder;
  const std::string bytes = testing::read_file(sample);
  testing::write_file(folder / "broken.hdr", bytes.substr(0, bytes.size() / 2));
  ConvertRequest request;
  request.input = (folder / "broken.hdr").string();
  request.viewer_path = (folder / "page.html").string();
  EXPECT_THROW(view(request), Error);
  EXPECT_EQ(folder.entries(), std::vector<std::string>{"broken.hdr"});
}

TEST(ViewerPage, SizeOptionTakesPixelsZeroOrFull) {
  EXPECT_EQ(viewer_size_option("full"), 0);
  EXPECT_EQ(viewer_size_option("0"), 0);
  EXPECT_EQ(viewer_size_option("512"), 512);
  EXPECT_THROW(viewer_size_option("-3"), UsageError);
  EXPECT_THROW(viewer_size_option("12px"), UsageError);
  EXPECT_THROW(viewer_size_option(""), UsageError);
}

}  // namespace
}  // namespace wardtone
