// SPDX-License-Identifier: MIT
// Formats as the command line meets them: every output, relative inputs,
// calibration, and the malformed public files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/command.hpp"
#include "support/picture_bytes.hpp"
#include "support/shared_data.hpp"
#include "wardtone/core/color.hpp"
#include "wardtone/formats/openexr.hpp"
#include "wardtone/formats/radiance.hpp"
#include "wardtone/io/input_file.hpp"

namespace wardtone {
namespace {

using testing::read_file;
using testing::run_wardtone;
using testing::TemporaryDirectory;
using testing::write_file;

// 8x2 grey Radiance picture of flat lines: pixel (128,128,128,129+x-row)
// decodes to (128.5/128) * 2^(x - row), a ramp of eight octaves.
std::string radiance_ramp() {
  std::string bytes = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 8\n";
  for (int row = 0; row < 2; ++row)
    for (int x = 0; x < 8; ++x) {
      int exponent = 129 + x - row;
      bytes += std::string{'\x80', '\x80', '\x80', static_cast<char>(exponent)};
    }
  return bytes;
}

// A grey PFM of 2x2 pixels, values 1, 2 (top row), 3, 4 (bottom row, stored first).
std::string pfm_square() { return testing::grey_pfm({3.0f, 4.0f, 1.0f, 2.0f}, 2, 2); }

class CommandLineFormats : public ::testing::Test {
 protected:
  TemporaryDirectory directory;
  std::string path(const std::string& name) const { return (directory / name).string(); }
};

TEST_F(CommandLineFormats, EveryOutputFormatIsWrittenWithItsSignature) {
  const std::string input = path("ramp.hdr");
  write_file(input, radiance_ramp());
  const std::vector<std::pair<std::string, std::string>> outputs{
      {"out.png", std::string("\x89PNG", 4)}, {"out.jpg", std::string("\xff\xd8\xff", 3)},
      {"out.tif", std::string("II*\0", 4)},   {"out.ppm", "P6\n"},
      {"out.pgm", "P5\n"},                     {"out.exr", std::string("v/1\x01", 4)},
      {"out.hdr", "#?RADIANCE\n"},           {"out.jxl", std::string("\xff\x0a", 2)},
      {"out.avif", std::string("ftypavif", 8)}};
  for (const auto& [name, magic] : outputs) {
    auto result = run_wardtone({input, "-o", path(name)});
    ASSERT_EQ(result.exit_code, 0) << name << ": " << result.err;
    std::string bytes = read_file(directory / name);
    bool tiff_big_endian = name == "out.tif" && bytes.substr(0, 4) == std::string("MM\0*", 4);
    // An ISO base media file opens with its first box's size, then "ftyp" and the brand.
    const std::size_t at = name == "out.avif" ? 4 : 0;
    EXPECT_TRUE(bytes.substr(at, magic.size()) == magic || tiff_big_endian) << name;
  }
  auto forced = run_wardtone({input, "-o", path("picture.bin"), "--format", "png"});
  EXPECT_EQ(forced.exit_code, 0) << forced.err;
  auto unknown = run_wardtone({input, "-o", path("picture.bin")});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("--format"), std::string::npos);
  EXPECT_NE(unknown.err.find("use --format (hdr, exr, tiff, png, jpeg, avif, jxl, ppm, pgm)"), std::string::npos) << unknown.err;
}

TEST_F(CommandLineFormats, FormatAndDepthMistakesNameTheFormatsThatFit) {
  const std::string input = path("ramp.hdr");
  write_file(input, radiance_ramp());
  // The formats written, in the format table's order.
  auto unknown = run_wardtone({input, "-o", path("picture.png"), "--format", "x"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_EQ(unknown.err, "wardtone: error: --format: 'x' is not one of hdr, exr, tiff, png, jpeg, avif, jxl, ppm, pgm\n");
  // The integer formats that hold 16 bits.
  auto deep = run_wardtone({input, "-o", path("picture.jpg"), "--bits", "16"});
  EXPECT_EQ(deep.exit_code, 2);
  EXPECT_EQ(deep.err, "wardtone: error: --bits: jpeg holds 8 bits per sample; use tiff, png, jxl, ppm or pgm for 16\n");
  EXPECT_EQ(directory.entries(), std::vector<std::string>{"ramp.hdr"});
}

TEST_F(CommandLineFormats, RadianceOutputKeepsAbsoluteLuminanceThroughExposure) {
  const std::string input = path("ramp.hdr");
  write_file(input, radiance_ramp());
  auto result = run_wardtone({input, "-o", path("scaled.hdr"), "--report", path("report.json")});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  auto report = nlohmann::json::parse(read_file(directory / "report.json"));
  const double n = report["n"].get<double>();

  auto original = radiance::open_reader(InputFile::open(input));
  auto scaled = radiance::open_reader(InputFile::open(path("scaled.hdr")));
  EXPECT_NEAR(scaled->info().exposure, 179.0 * n, 1e-6 * 179.0 * n);
  const Vec3 weights_in = *luminance_weights(original->info().primaries);
  const Vec3 weights_out = *luminance_weights(scaled->info().primaries);
  std::vector<float> a(24), b(24);
  for (int row = 0; row < 2; ++row) {
    original->read_row(a);
    scaled->read_row(b);
    for (int x = 0; x < 8; ++x) {
      double l_in = 0.0, l_out = 0.0;
      for (int c = 0; c < 3; ++c) {
        l_in += weights_in[c] * a[3 * x + c] * original->info().to_absolute[c];
        l_out += weights_out[c] * b[3 * x + c] * scaled->info().to_absolute[c];
      }
      // Unclipped: even the brightest pixel (far above 1 on the display) keeps its value.
      EXPECT_NEAR(l_out, l_in, 0.01 * l_in) << "row " << row << " x " << x;
    }
  }
}

TEST_F(CommandLineFormats, OpenExrOutputHoldsLinearDisplayValues) {
  const std::string input = path("ramp.hdr");
  write_file(input, radiance_ramp());
  auto result = run_wardtone({input, "-o", path("display.exr"), "--report", path("report.json")});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  auto report = nlohmann::json::parse(read_file(directory / "report.json"));
  EXPECT_EQ(report["encode"], "linear");
  const double n = report["n"].get<double>();
  auto reader = openexr::open_reader(InputFile::open(path("display.exr")));
  std::vector<float> row(24);
  reader->read_row(row);
  for (int x = 0; x < 8; ++x) {
    double expected = n * 179.0 * 128.5 / 128.0 * std::ldexp(1.0, x);  // grey: every channel
    EXPECT_NEAR(row[3 * x + 1], expected, 2e-3 * expected) << x;     // half precision
  }
}

TEST_F(CommandLineFormats, RelativeInputsWarnAndCalibrationSetsTheScale) {
  const std::string input = path("square.pfm");
  write_file(input, pfm_square());
  auto plain = run_wardtone({input, "-o", path("a.png"), "--report", "-"});
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_NE(plain.err.find("relative"), std::string::npos) << plain.err;
  EXPECT_NE(plain.err.find("--calibrate"), std::string::npos) << plain.err;
  auto report = nlohmann::json::parse(plain.out);
  EXPECT_EQ(report["units"], "relative");
  EXPECT_EQ(report["format"], "pfm");
  EXPECT_NEAR(report["Lwa"].get<double>(), 2.5, 1e-9);

  auto scaled = run_wardtone({input, "-o", path("b.png"), "--scale", "10", "--report", "-"});
  ASSERT_EQ(scaled.exit_code, 0) << scaled.err;
  EXPECT_EQ(scaled.err.find("relative"), std::string::npos) << scaled.err;
  EXPECT_NEAR(nlohmann::json::parse(scaled.out)["Lwa"].get<double>(), 25.0, 1e-9);

  // The top-left pixel (value 1) was measured at 300 cd/m².
  auto calibrated = run_wardtone({input, "-o", path("c.png"), "--calibrate", "0,0,1,1=300", "--report", "-"});
  ASSERT_EQ(calibrated.exit_code, 0) << calibrated.err;
  auto calibrated_report = nlohmann::json::parse(calibrated.out);
  EXPECT_NEAR(calibrated_report["scale"].get<double>(), 300.0, 1e-9);
  EXPECT_NEAR(calibrated_report["Lwa"].get<double>(), 750.0, 1e-6);
  EXPECT_EQ(calibrated_report["calibrate"]["luminance"], 300.0);

  auto both = run_wardtone({input, "-o", path("d.png"), "--calibrate", "0,0,1,1=300", "--scale", "2"});
  EXPECT_EQ(both.exit_code, 2);
  auto outside = run_wardtone({input, "-o", path("e.png"), "--calibrate", "1,1,5,5=300"});
  EXPECT_EQ(outside.exit_code, 1);
  EXPECT_NE(outside.err.find("--calibrate 1,1,5,5 does not lie inside the 2x2 picture"), std::string::npos)
      << outside.err;
}

TEST_F(CommandLineFormats, MaxPixelsRefusesLargerPictures) {
  const std::string input = path("ramp.hdr");
  write_file(input, radiance_ramp());
  auto refused = run_wardtone({input, "-o", path("a.png"), "--max-pixels", "15"});
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.err.find("the picture is 8x2, more than --max-pixels 15 allows"), std::string::npos)
      << refused.err;
  EXPECT_EQ(run_wardtone({input, "-o", path("b.png"), "--max-pixels", "16"}).exit_code, 0);
  EXPECT_EQ(run_wardtone({input, "-o", path("c.png"), "--max-pixels", "0"}).exit_code, 2);
}

TEST_F(CommandLineFormats, UnsupportedInputsListWhatIsRead) {
  const std::string input = path("photo.png");
  write_file(input, std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16));
  auto result = run_wardtone({input, "-o", path("out.png")});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find("Radiance RGBE/XYZE (.hdr, .pic), OpenEXR"), std::string::npos) << result.err;
  EXPECT_EQ(directory.entries(), std::vector<std::string>{"photo.png"});
}

TEST_F(CommandLineFormats, EveryMalformedPublicFileFailsCleanly) {
  auto data = testing::shared_data_dir();
  if (!data) GTEST_SKIP() << "../shared/data is absent";
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(*data / "malformed")) {
    SCOPED_TRACE(entry.path().filename().string());
    TemporaryDirectory output;
    auto result = run_wardtone({entry.path().string(), "-o", (output / "out.png").string()});
    EXPECT_EQ(result.exit_code, 1) << result.err;
    EXPECT_EQ(result.err.rfind("wardtone: error: " + entry.path().string() + ": ", 0), 0u) << result.err;
    EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
    EXPECT_TRUE(output.entries().empty());
    ++files;
  }
  EXPECT_EQ(files, 6);
}

TEST_F(CommandLineFormats, EveryPublicPictureConverts) {
  auto data = testing::shared_data_dir();
  if (!data) GTEST_SKIP() << "../shared/data is absent";
  for (const char* folder : {"radiance_absolute", "radiance_format", "exr", "pfm", "logluv_tiff"}) {
    for (const auto& entry : std::filesystem::directory_iterator(*data / folder)) {
      SCOPED_TRACE(entry.path().string());
      auto result = run_wardtone({entry.path().string(), "-o", path("out.png"), "--report", "-"});
      ASSERT_EQ(result.exit_code, 0) << result.err;
      auto report = nlohmann::json::parse(result.out);
      EXPECT_GT(report["width"].get<int>(), 0);
      bool absolute_folder = std::string(folder) == "radiance_absolute";
      if (absolute_folder) {
        EXPECT_EQ(report["units"], "absolute");
      }
      if (std::string(folder) == "pfm") {
        EXPECT_EQ(report["units"], "relative");
      }
      EXPECT_TRUE(std::isfinite(report["Lwa"].get<double>()));
    }
  }
}

}  // namespace
}  // namespace wardtone
