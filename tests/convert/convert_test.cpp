// SPDX-License-Identifier: MIT
// The conversion façade end to end, in memory where it can be: pictures
// written by the library's own Radiance writer into a MemorySink and read
// back through InputFile::from_memory, outputs into sinks or files.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <numeric>
#include <string>
#include <vector>

#include "support/command.hpp"
#include "support/exr_fixture.hpp"
#include "support/page_images.hpp"
#include "support/png_decode.hpp"
#include "wardtone/config.hpp"
#include "wardtone/convert.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/formats/memory_image.hpp"
#include "wardtone/formats/radiance.hpp"

namespace wardtone {
namespace {

using testing::TemporaryDirectory;

// A width x height Radiance picture whose luminance runs from `low` at the
// left to `high` at the right (grey, 179 lm/W, no exposure), as file bytes.
std::string radiance_ramp(std::int64_t width, std::int64_t height, double low, double high) {
  MemorySink file;
  radiance::WriterSettings settings;
  settings.width = width;
  settings.height = height;
  auto writer = radiance::make_writer(file, settings);
  std::vector<float> row(static_cast<std::size_t>(width) * 3);
  for (std::int64_t y = 0; y < height; ++y) {
    for (std::int64_t x = 0; x < width; ++x) {
      const double luminance = low + (high - low) * static_cast<double>(x) / static_cast<double>(width - 1);
      for (int c = 0; c < 3; ++c) row[static_cast<std::size_t>(x * 3 + c)] = static_cast<float>(luminance / 179.0);
    }
    writer->write_row(std::as_bytes(std::span(row)));
  }
  writer->finish();
  return file.bytes();
}

InputFile in_memory(const std::string& bytes) {
  return InputFile::from_memory("ramp.hdr", reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
}

double mean_sample(const test::DecodedPng& png) {
  return std::accumulate(png.samples.begin(), png.samples.end(), 0.0) / static_cast<double>(png.samples.size());
}

test::DecodedPng decode(const std::string& bytes) {
  return test::decode_png(std::span(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
}

// 1.0 gave Ward's name and "m=" to every method's metadata line.
TEST(Convert, MetadataNamesTheOperatorAndItsOwnFactors) {
  const std::string picture = radiance_ramp(32, 8, 1.0, 100.0);
  const std::vector<std::pair<std::string, std::string>> expected{
      {"ward", "Ward contrast-based scale factor: Lwa="},
      {"mean", "Mean-value mapping: Lwa="},
      {"ferwerda", "Ferwerda et al. 1996 visual adaptation model: Lwa="}};
  for (const auto& [method, start] : expected) {
    SCOPED_TRACE(method);
    ConvertRequest request;
    request.input = "ramp.hdr";
    request.output = "ramp.png";
    request.settings.method = method;
    MemorySink png;
    request.output_sink = &png;
    const ConvertResult result = convert(in_memory(picture), request);
    const std::string comment = decode(png.bytes()).text_value("Comment").value();
    EXPECT_EQ(comment.rfind(start, 0), 0u) << comment;
    EXPECT_EQ(comment, result.mapping.description());
    for (const auto& [name, value] : result.mapping.factors)
      EXPECT_NE(comment.find(name + "="), std::string::npos) << name;
    if (method == "ferwerda") {
      EXPECT_EQ(comment.find(" m="), std::string::npos);
      EXPECT_NE(comment.find(" mp="), std::string::npos);
    }
    const auto report = nlohmann::json::parse(result.report_json);
    EXPECT_EQ(report["method"], method);
  }
}

// 1.0's page mapped its display image and thumbnails without the rods: a
// dim scene's page was much darker than the picture it reported on.
TEST(Convert, ThePageShowsTheDisplayImageWithTheRodTerm) {
  TemporaryDirectory folder;
  // Mean luminance 0.065 cd/m²: mesopic, k near 0.63.
  const std::string picture = radiance_ramp(64, 48, 0.03, 0.1);
  ConvertRequest request;
  request.input = "ramp.hdr";
  request.output = (folder / "dim.png").string();
  request.html_path = (folder / "dim.html").string();
  request.settings.method = "ferwerda";
  const ConvertResult result = convert(in_memory(picture), request);
  const double k = result.mapping.factor("k").value();
  EXPECT_GT(k, 0.55);
  EXPECT_LT(k, 0.7);
  ASSERT_TRUE(result.mapping.scotopic.has_value());

  const test::DecodedPng main = test::decode_png(folder / "dim.png");
  const std::string page = testing::read_file(folder / "dim.html");
  EXPECT_NE(page.find("<p class=\"subtitle\">Ferwerda et al.'s model of visual adaptation"), std::string::npos);
  std::optional<test::DecodedPng> display;
  for (const testing::PageImage& image : testing::page_images(page))
    if (image.alt.rfind("The display image", 0) == 0) display = decode(testing::base64_decode(image.data));
  ASSERT_TRUE(display.has_value());
  // The page's copy is the picture itself at this size (no reduction).
  ASSERT_EQ(display->width, main.width);
  EXPECT_EQ(display->samples, main.samples);
  EXPECT_GT(mean_sample(main), 20.0);

  // The cones alone give a far darker picture: the rods matter here.
  Mapping cones_only = result.mapping;
  cones_only.scotopic.reset();
  EXPECT_GT(mean_sample(main), 1.5 * [&] {
    MemoryImageWriter codes(SampleType::uint8, 64, 48);
    auto reader = open_image(in_memory(picture));
    render(*reader, cones_only, codes);
    double sum = 0.0;
    for (std::size_t i = 0; i < codes.bytes().size(); ++i) sum += codes.sample(i);
    return sum / static_cast<double>(codes.bytes().size());
  }());
}

// Two runs' outputs are the same: byte for byte, or for a PNG the same
// picture, since igzip does not always deflate the same pixels alike
// (docs/PERFORMANCE.md).
void expect_same_output(const std::string& name, const std::string& a, const std::string& b) {
  if (!name.ends_with(".png")) {
    EXPECT_TRUE(a == b) << name << ": the bytes differ";
    return;
  }
  auto bytes = [](const std::string& text) {
    return std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
  };
  EXPECT_EQ(test::picture_difference(test::decode_png(bytes(a)), test::decode_png(bytes(b))), "") << name;
}

TEST(Convert, WritesTheSameBytesToASinkAsToAFile) {
  TemporaryDirectory folder;
  const std::string picture = radiance_ramp(40, 10, 5.0, 5000.0);
  for (const FormatRow* row : format_table()) {
    if (!row->writes()) continue;
    const std::string name = "out." + std::string(row->name);
    SCOPED_TRACE(name);
    ConvertRequest request;
    request.input = "ramp.hdr";
    request.output = (folder / name).string();
    convert(in_memory(picture), request);
    MemorySink memory;
    request.output_sink = &memory;
    convert(in_memory(picture), request);
    expect_same_output(name, memory.bytes(), testing::read_file(folder / name));
  }
}

TEST(Convert, AMeasuredPictureConvertsAsTheWholeRun) {
  TemporaryDirectory folder;
  testing::write_file(folder / "ramp.hdr", radiance_ramp(40, 10, 5.0, 5000.0));
  for (const char* name : {"out.png", "out.exr"}) {
    SCOPED_TRACE(name);
    ConvertRequest request;
    request.input = (folder / "ramp.hdr").string();
    request.output = (folder / name).string();
    const ConvertResult whole = convert(request);
    const std::string bytes = testing::read_file(folder / name);
    // Measured first, converted later: the same mapping and the same picture.
    MeasuredPicture picture = measure_picture(request);
    EXPECT_EQ(picture.mapping.n, whole.mapping.n);
    EXPECT_GT(picture.seconds, 0.0);
    EXPECT_EQ(convert(std::move(picture), request).mapping.n, whole.mapping.n);
    expect_same_output(name, testing::read_file(folder / name), bytes);
    // The measured mapping is the one used: a picture measured under other
    // settings is not measured again.
    ConvertRequest darker = request;
    darker.settings.adaptation.kind = AdaptationKind::fixed;
    darker.settings.adaptation.fixed_luminance = 1e5;
    MeasuredPicture dark = measure_picture(darker);
    const double dark_n = dark.mapping.n;
    ASSERT_LT(dark_n, whole.mapping.n);
    EXPECT_EQ(convert(std::move(dark), request).mapping.n, dark_n);
    EXPECT_NE(testing::read_file(folder / name), bytes);
  }
}

TEST(Convert, AMeasuredOpenExrPictureIsNotDecodedAgain) {
  TemporaryDirectory folder;
  testing::ExrPart part;
  part.display = Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(63, 31));
  part.compression = Imf::PIZ_COMPRESSION;
  const std::vector<std::uint8_t> exr = testing::exr_file({part});
  testing::write_file(folder / "frame.exr", std::string(exr.begin(), exr.end()));
  ConvertRequest request;
  request.input = (folder / "frame.exr").string();
  request.output = (folder / "out.png").string();
  convert(request);
  const std::string bytes = testing::read_file(folder / "out.png");
  // Emptied after the measuring pass, the file has nothing left to give:
  // the rendering pass takes the pixels the first one decoded and kept.
  MeasuredPicture picture = measure_picture(request);
  std::filesystem::resize_file(folder / "frame.exr", 0);
  convert(std::move(picture), request);
  expect_same_output("out.png", testing::read_file(folder / "out.png"), bytes);
  // A Radiance picture is read again (as a check that the emptying bites).
  testing::write_file(folder / "ramp.hdr", radiance_ramp(40, 10, 5.0, 5000.0));
  request.input = (folder / "ramp.hdr").string();
  MeasuredPicture ramp = measure_picture(request);
  std::filesystem::resize_file(folder / "ramp.hdr", 0);
  EXPECT_THROW(convert(std::move(ramp), request), Error);
}

TEST(Convert, RadianceOutputsCarryExposureOf179n) {
  const std::string picture = radiance_ramp(16, 4, 10.0, 1000.0);
  ConvertRequest request;
  request.input = "ramp.hdr";
  request.output = "out.hdr";
  MemorySink hdr;
  request.output_sink = &hdr;
  const ConvertResult result = convert(in_memory(picture), request);
  EXPECT_DOUBLE_EQ(result.mapping.radiance_exposure(), 179.0 * result.mapping.n);
  const auto back = open_image(InputFile::from_memory(
      "out.hdr", reinterpret_cast<const std::uint8_t*>(hdr.bytes().data()), hdr.bytes().size()));
  EXPECT_NEAR(back->info().exposure / (179.0 * result.mapping.n), 1.0, 1e-6);
}

TEST(Convert, FormatOptionsComeFromTheRowsWithTheirDefaults) {
  const std::string picture = radiance_ramp(64, 16, 5.0, 5000.0);
  ConvertRequest request;
  request.input = "ramp.hdr";
  request.output = "out.png";
  MemorySink level1, level9, stored;
  request.output_sink = &level1;
  convert(in_memory(picture), request);
  request.format_options["png-level"] = 9;
  request.output_sink = &level9;
  convert(in_memory(picture), request);
  request.format_options["png-level"] = 0;
  request.output_sink = &stored;
  convert(in_memory(picture), request);
  EXPECT_EQ(decode(level1.bytes()).samples, decode(stored.bytes()).samples);
  EXPECT_EQ(decode(level9.bytes()).samples, decode(stored.bytes()).samples);
  EXPECT_GT(stored.bytes().size(), level1.bytes().size());
  request.format_options["png-level"] = 10;
  try {
    convert(in_memory(picture), request);
    FAIL() << "png-level 10 was accepted";
  } catch (const InvalidSetting& error) {
    EXPECT_EQ(error.subject(), "--png-level");
    EXPECT_STREQ(error.what(), "--png-level: must be 0..9, not 10");
  }
}

TEST(Convert, RefusesRequestsThatCannotBeRight) {
  ConvertRequest request;
  request.input = "in.hdr";
#if WARDTONE_WITH_JPEG
  request.output = "out.jpg";
  request.settings.encoding.bits = 16;
  EXPECT_THROW(check_request(request), UsageError);
#endif
  request.output = "out.webp";
  request.settings.encoding.bits = 8;
  try {
    check_request(request);
    FAIL();
  } catch (const UsageError& error) {
    EXPECT_EQ(error.subject(), "out.webp");
    EXPECT_NE(std::string(error.what()).find(output_format_names()), std::string::npos);
  }
  request.output = "in.hdr";
  EXPECT_THROW(check_request(request), UsageError);
  request.output = "-";
  request.report_path = "-";
  EXPECT_THROW(check_request(request), UsageError);
  request.output_format = "gif";
  EXPECT_THROW(output_format_of(request), UsageError);
  request.output_format = "pfm";  // read, never written
  EXPECT_THROW(output_format_of(request), UsageError);
  request.output_format = "PGM";
  EXPECT_EQ(output_format_of(request).name, "pgm");
}

TEST(Convert, RefusesAnOutputThatIsTheInputByAnotherName) {
  TemporaryDirectory folder;
  const std::string picture = radiance_ramp(8, 2, 1.0, 10.0);
  testing::write_file(folder / "in.hdr", picture);
  std::filesystem::create_hard_link(folder / "in.hdr", folder / "alias.hdr");
  ConvertRequest request;
  request.input = (folder / "in.hdr").string();
  request.output = (folder / "alias.hdr").string();
  EXPECT_THROW(convert(request), UsageError);
  EXPECT_EQ(testing::read_file(folder / "in.hdr"), picture);
}

TEST(Convert, ErrorsNameTheirSubject) {
  TemporaryDirectory folder;
  ConvertRequest request;
  request.input = (folder / "missing.hdr").string();
  request.output = (folder / "out.png").string();
  try {
    convert(request);
    FAIL();
  } catch (const IoError& error) {
    EXPECT_EQ(error.subject(), request.input);
    EXPECT_EQ(std::string(error.what()), request.input + ": " + error.message());
  }
  testing::write_file(folder / "broken.hdr", "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 4 +X 4\n\x02");
  request.input = (folder / "broken.hdr").string();
  try {
    convert(request);
    FAIL();
  } catch (const Error& error) {
    EXPECT_EQ(error.subject(), request.input);
  }
  EXPECT_FALSE(std::filesystem::exists(folder / "out.png"));
}

TEST(Convert, WarningsReachTheCallbackAndTheReport) {
  ConvertRequest request;
  request.input = "ramp.hdr";
  request.output = "out.png";
  MemorySink png;
  request.output_sink = &png;
  request.settings.adaptation.exclude_above = 1e9;
  request.settings.method = "ward";
  std::vector<std::string> warnings;
  request.on_warning = [&](const std::string& subject, const std::string& warning) {
    EXPECT_EQ(subject, "ramp.hdr");
    warnings.push_back(warning);
  };
  // A black picture: one warning.
  const ConvertResult result = convert(in_memory(radiance_ramp(4, 2, 0.0, 0.0)), request);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("black"), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(result.report_json)["warnings"][0], warnings[0]);
}

}  // namespace
}  // namespace wardtone
