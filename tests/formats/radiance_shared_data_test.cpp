// SPDX-License-Identifier: MIT
// The real pictures of shared/data (see its SOURCES.md), skipped when absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "support/shared_data.hpp"
#include "wardtone/core/color.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/formats/radiance.hpp"

namespace wardtone::radiance {
namespace {

namespace fs = std::filesystem;

fs::path shared_file(const std::string& relative) {
  const std::optional<fs::path> folder = testing::shared_data_dir();
  return folder ? *folder / relative : fs::path();
}

#define REQUIRE_SHARED_DATA()                                                        \
  do {                                                                               \
    if (!testing::shared_data_dir()) GTEST_SKIP() << "shared/data is not available"; \
  } while (false)

std::vector<fs::path> pictures_in(const std::string& folder) {
  std::vector<fs::path> paths;
  for (const auto& entry : fs::directory_iterator(*testing::shared_data_dir() / folder))
    if (entry.is_regular_file()) paths.push_back(entry.path());
  std::sort(paths.begin(), paths.end());
  return paths;
}

struct Size {
  std::int64_t width, height;
};

// Display sizes from SOURCES.md (width x height).
const std::map<std::string, Size> sizes = {
    {"evalglare_testimage.hdr", {786, 786}},
    {"ku_sample230lx.hdr", {1296, 864}},
    {"hdrgen_d700_sunset_fisheye.hdr", {544, 544}},
    {"render_inst_def.hdr", {128, 128}},
    {"render_trans2_win.hdr", {128, 128}},
    {"render_dielectric_fish.hdr", {128, 128}},
    {"render_mesh_cyl.hdr", {128, 26}},
    {"render_wgmdf_def.hdr", {128, 128}},
    {"render_spectra_fish.hdr", {128, 106}},
    {"lib_summercab.hdr", {213, 143}},
    {"lib_cabin_oldrle.hdr", {150, 124}},
    {"lib_tulips_oldrle.hdr", {150, 150}},
    {"lib_podlife.hdr", {150, 150}},
    {"pcompos_1098.hdr", {1098, 1098}},
    {"flower_canon5d.hdr", {525, 525}},
    {"earth128_pixaspect.pic", {128, 128}},
    {"v_gradient_noformat.hdr", {128, 128}},
    {"lib_pinebark_flat.hdr", {111, 169}},
    {"gegl_flat_test.hdr", {499, 289}},
    {"vips_sample.hdr", {141, 980}},
    {"polyhaven_venice_sunset_1k.hdr", {1024, 512}},
    {"threejs_spot1Lux.hdr", {1024, 512}},
    {"imagers_old-rle.hdr", {551, 276}},
    {"imagers_scale.hdr", {256, 8}},
    {"imagers_rgbr4x4.hdr", {4, 4}},
};

std::vector<float> decode_all(const fs::path& path, ImageInfo* info = nullptr) {
  std::unique_ptr<ImageReader> reader = open_reader(InputFile::open(path.string()));
  if (info) *info = reader->info();
  const auto row_floats = static_cast<std::size_t>(reader->info().width * 3);
  std::vector<float> pixels(row_floats * static_cast<std::size_t>(reader->info().height));
  for (std::int64_t row = 0; row < reader->info().height; ++row)
    reader->read_row(std::span<float>(pixels).subspan(static_cast<std::size_t>(row) * row_floats, row_floats));
  return pixels;
}

void check_every_file_decodes(const std::string& folder) {
  REQUIRE_SHARED_DATA();
  const std::vector<fs::path> paths = pictures_in(folder);
  EXPECT_GE(paths.size(), 12u);
  for (const fs::path& path : paths) {
    SCOPED_TRACE(path.filename().string());
    // Scanline by scanline, to see that decoding uses every byte (SOURCES.md:
    // no file has trailing bytes), then through the reader.
    InputFile input = InputFile::open(path.string());
    const Header header = read_header(input);
    ASSERT_EQ(header.order, Order::minus_y_plus_x);
    std::vector<Rgbe> scanline(static_cast<std::size_t>(header.width));
    for (std::int64_t line = 0; line < header.height; ++line) decode_scanline(input, scanline);
    EXPECT_EQ(input.position(), input.size());

    ImageInfo info;
    const std::vector<float> pixels = decode_all(path, &info);
    const auto size = sizes.find(path.filename().string());
    ASSERT_NE(size, sizes.end()) << "no size on record";
    EXPECT_EQ(info.width, size->second.width);
    EXPECT_EQ(info.height, size->second.height);
    EXPECT_TRUE(std::all_of(pixels.begin(), pixels.end(), [](float v) { return std::isfinite(v) && v >= 0.0f; }));
  }
}

TEST(RadianceSharedData, EveryAbsolutePictureDecodes) { check_every_file_decodes("radiance_absolute"); }
TEST(RadianceSharedData, EveryFormatPictureDecodes) { check_every_file_decodes("radiance_format"); }

// A figure quoted in SOURCES.md and how many significant digits it has.
struct Quoted {
  double value;
  int digits;
};

struct Luminance {
  std::string file;
  Quoted median, max;
};

// SOURCES.md statistics in cd/m², computed with the plain m * 2^(e-136)
// decode. Ours adds half a mantissa step, which raises a neutral pixel by
// 0.5 / m (0.2 % to 0.4 % for m of 128 to 255) and a saturated colour more.
// So a figure passes if it lies between the quoted one less half its last
// digit (and 0.1 % for the rounded weights 0.265, 0.670, 0.065) and the
// quoted one plus half its last digit, then plus 1 % (all these files come
// out 0.15 % to 0.4 % above the rounding interval).
const Luminance luminance_figures[] = {
    {"evalglare_testimage.hdr", {1029, 4}, {37050, 4}},
    {"ku_sample230lx.hdr", {3.6, 2}, {16150, 4}},
    {"hdrgen_d700_sunset_fisheye.hdr", {8.7, 2}, {1.0e5, 2}},
    {"render_inst_def.hdr", {8.2, 2}, {1428, 4}},
    {"render_trans2_win.hdr", {3.0, 2}, {386000, 3}},
    {"render_dielectric_fish.hdr", {11, 2}, {1081, 4}},
    {"render_mesh_cyl.hdr", {9.1, 2}, {148, 3}},
    {"render_wgmdf_def.hdr", {0.53, 2}, {14.6, 3}},
    {"render_spectra_fish.hdr", {7.4, 2}, {1915, 4}},
    {"lib_summercab.hdr", {419, 3}, {2570, 3}},
    {"lib_cabin_oldrle.hdr", {335, 3}, {1005, 4}},
    {"lib_tulips_oldrle.hdr", {19.5, 3}, {180, 2}},
    {"lib_podlife.hdr", {57, 2}, {7748, 4}},
};

void expect_quoted(double computed, const Quoted& quoted, const char* what) {
  const double half_digit = 0.5 * std::pow(10.0, std::floor(std::log10(quoted.value)) - (quoted.digits - 1));
  const double low = (quoted.value - half_digit) * 0.999;
  const double high = (quoted.value + half_digit) * 1.01;
  EXPECT_GE(computed, low) << what << " quoted as " << quoted.value;
  EXPECT_LE(computed, high) << what << " quoted as " << quoted.value;
}

TEST(RadianceSharedData, LuminanceMatchesTheRecordedFigures) {
  REQUIRE_SHARED_DATA();
  for (const Luminance& figures : luminance_figures) {
    SCOPED_TRACE(figures.file);
    ImageInfo info;
    const std::vector<float> pixels = decode_all(shared_file("radiance_absolute/" + figures.file), &info);
    const std::optional<Vec3> weights = luminance_weights(info.primaries);
    ASSERT_TRUE(weights);
    std::vector<double> luminances;
    for (std::size_t i = 0; i < pixels.size(); i += 3) {
      double luminance = 0.0;
      for (std::size_t c = 0; c < 3; ++c) luminance += (*weights)[c] * info.to_absolute[c] * pixels[i + c];
      if (luminance > 0.0) luminances.push_back(luminance);
    }
    ASSERT_FALSE(luminances.empty());
    auto middle = luminances.begin() + static_cast<std::ptrdiff_t>(luminances.size() / 2);
    std::nth_element(luminances.begin(), middle, luminances.end());
    expect_quoted(*middle, figures.median, "median");
    expect_quoted(*std::max_element(luminances.begin(), luminances.end()), figures.max, "max");
  }
}

TEST(RadianceSharedData, EvalglareMaximumMatchesItsRegressionTest) {
  REQUIRE_SHARED_DATA();
  // Radiance's test_evalglare.cmake expects band_lum_max 37142.5 from this
  // picture: the (m + 0.5) decode times 179 with the default primaries.
  ImageInfo info;
  const std::vector<float> pixels = decode_all(shared_file("radiance_absolute/evalglare_testimage.hdr"), &info);
  const Vec3 weights = *luminance_weights(info.primaries);
  double largest = 0.0;
  for (std::size_t i = 0; i < pixels.size(); i += 3)
    largest = std::max(largest, weights[0] * info.to_absolute[0] * pixels[i] +
                                    weights[1] * info.to_absolute[1] * pixels[i + 1] +
                                    weights[2] * info.to_absolute[2] * pixels[i + 2]);
  EXPECT_NEAR(largest, 37142.5, 0.05);
}

// --- Header facts of particular files ----------------------------------------

ImageInfo info_of(const std::string& relative) {
  InputFile input = InputFile::open(shared_file(relative).string());
  return read_header(input).info;
}

bool same(const Primaries& a, const Primaries& b) {
  return a.red.x == b.red.x && a.red.y == b.red.y && a.green.x == b.green.x && a.green.y == b.green.y &&
         a.blue.x == b.blue.x && a.blue.y == b.blue.y && a.white.x == b.white.x && a.white.y == b.white.y;
}

TEST(RadianceSharedData, NestedHeadersOfPcomposAreIgnored) {
  REQUIRE_SHARED_DATA();
  const ImageInfo info = info_of("radiance_format/pcompos_1098.hdr");
  EXPECT_EQ(info.exposure, 1.0);
  EXPECT_TRUE(same(info.primaries, radiance_primaries));
  EXPECT_TRUE(info.view.empty());
  EXPECT_TRUE(info.warnings.empty());
  EXPECT_EQ(info.to_absolute[0], 179.0);
}

TEST(RadianceSharedData, CumulativeExposures) {
  REQUIRE_SHARED_DATA();
  const ImageInfo d700 = info_of("radiance_absolute/hdrgen_d700_sunset_fisheye.hdr");
  EXPECT_NEAR(d700.exposure, 2.720623e-02 * 4.676974e+01, 1e-12);
  EXPECT_NEAR(d700.exposure, 1.27243, 1e-5);
  EXPECT_EQ(d700.view, "-vta -vh 180 -vv 180");
  EXPECT_DOUBLE_EQ(info_of("radiance_absolute/lib_summercab.hdr").exposure, 0.117);
  const ImageInfo earth = info_of("radiance_format/earth128_pixaspect.pic");
  EXPECT_DOUBLE_EQ(earth.exposure, 4.926198 * 0.2 * 2.571646);
  EXPECT_DOUBLE_EQ(earth.pixel_aspect, 0.5);
  EXPECT_DOUBLE_EQ(info_of("radiance_format/lib_pinebark_flat.hdr").exposure, 1.337 * 2.196105);
  EXPECT_DOUBLE_EQ(info_of("radiance_format/v_gradient_noformat.hdr").exposure, 1.624838e-01);
  // pfilt appends EXPOSURE after FORMAT.
  const ImageInfo render = info_of("radiance_absolute/render_wgmdf_def.hdr");
  EXPECT_EQ(render.exposure, 16.0);
  EXPECT_DOUBLE_EQ(render.to_absolute[1], 179.0 / 16.0);
  EXPECT_EQ(render.software.rfind("RADIANCE 6.0a", 0), 0u) << render.software;
}

TEST(RadianceSharedData, PrimariesLines) {
  REQUIRE_SHARED_DATA();
  const ImageInfo venice = info_of("radiance_format/polyhaven_venice_sunset_1k.hdr");
  EXPECT_TRUE(same(venice.primaries, radiance_primaries));
  ASSERT_EQ(venice.warnings.size(), 1u);
  EXPECT_NE(venice.warnings[0].find("PRIMARIES=0 0 0 0 0 0 0 0"), std::string::npos);
  const ImageInfo flower = info_of("radiance_format/flower_canon5d.hdr");
  EXPECT_TRUE(same(flower.primaries, srgb_primaries));
  EXPECT_TRUE(flower.warnings.empty());
  const ImageInfo vips = info_of("radiance_format/vips_sample.hdr");
  // Radiance's defaults written with 4 digits: used as written, white 0.3333.
  EXPECT_EQ(vips.primaries.green.x, 0.29);
  EXPECT_EQ(vips.primaries.white.x, 0.3333);
  EXPECT_EQ(vips.software, "vips 8.19.0");
  EXPECT_EQ(vips.colorcorr[2], 1.0);
}

TEST(RadianceSharedData, PictureContents) {
  REQUIRE_SHARED_DATA();
  // Exactly one pixel is not black.
  const std::vector<float> spot = decode_all(shared_file("radiance_format/threejs_spot1Lux.hdr"));
  std::size_t lit = 0;
  for (std::size_t i = 0; i < spot.size(); i += 3) lit += spot[i] + spot[i + 1] + spot[i + 2] > 0.0f ? 1 : 0;
  EXPECT_EQ(lit, 1u);
  // Exponent bytes from 0 to 255: denormal floats up to 255.5 * 2^119.
  const std::vector<float> scale = decode_all(shared_file("radiance_format/imagers_scale.hdr"));
  float smallest = INFINITY, largest = 0.0f;
  std::size_t black = 0;
  for (std::size_t i = 0; i < scale.size(); i += 3) {
    if (scale[i] + scale[i + 1] + scale[i + 2] == 0.0f) ++black;
    for (std::size_t c = 0; c < 3; ++c) {
      if (scale[i + c] > 0.0f) smallest = std::min(smallest, scale[i + c]);
      largest = std::max(largest, scale[i + c]);
    }
  }
  EXPECT_EQ(black, 8u);
  EXPECT_EQ(largest, 255.5f * std::ldexp(1.0f, 119));
  EXPECT_LT(smallest, 1e-40f);
  EXPECT_GT(smallest, 0.0f);
  // GIMP's LDR test picture: values at most 1 before the half step.
  const std::vector<float> gegl = decode_all(shared_file("radiance_format/gegl_flat_test.hdr"));
  EXPECT_LE(*std::max_element(gegl.begin(), gegl.end()), 1.0f + 0.5f / 128);
}

TEST(RadianceSharedData, MalformedFilesFailBeforeAllocating) {
  REQUIRE_SHARED_DATA();
  // read_header refuses them, so no reader (and no pixel buffer) ever exists.
  const std::string bomb = shared_file("malformed/oiio_bomb-40000.hdr").string();
  InputFile bomb_input = InputFile::open(bomb);
  try {
    read_header(bomb_input);
    ADD_FAILURE() << "no error";
  } catch (const CorruptInput& error) {
    EXPECT_EQ(error.subject(), bomb);
    EXPECT_NE(std::string(error.what()).find("40000 x 40000"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("53 bytes"), std::string::npos) << error.what();
  }
  EXPECT_THROW(open_reader(InputFile::open(bomb)), CorruptInput);

  // Its header ends at the empty first line, so its "resolution line" is the FORMAT line.
  const std::string crash = shared_file("malformed/oiio_crash-res.hdr").string();
  try {
    open_reader(InputFile::open(crash));
    ADD_FAILURE() << "no error";
  } catch (const CorruptInput& error) {
    EXPECT_EQ(error.subject(), crash);
    EXPECT_NE(std::string(error.what()).find("bad resolution line"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace wardtone::radiance
