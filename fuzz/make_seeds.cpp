// SPDX-License-Identifier: MIT
// Writes seed corpora for the fuzz targets: make_seeds DIR fills
// DIR/radiance, DIR/pfm, DIR/openexr, DIR/tiff with small valid files of
// every layout the readers handle, and DIR/pipeline with all of them.
// Written with the test suite's fixtures (and so with OpenEXR and libtiff
// themselves), so that the fuzzer starts from files the readers accept and
// mutates its way from every code path the tests reach.
#include <OpenEXR/ImfChromaticities.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfTileDescription.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/exr_fixture.hpp"
#include "support/radiance_fixture.hpp"
#include "support/tiff_files.hpp"
#include "wardtone/formats/format_table.hpp"
#include "wardtone/io/input_file.hpp"

namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;
using wardtone::radiance::Order;
using wardtone::radiance::ScanlineEncoding;

fs::path root;
int written = 0;

// A seed the readers refuse would start the fuzzer at an error path, so
// every seed is read back whole before it is kept.
void check_readable(const std::string& name, const Bytes& bytes) {
  try {
    auto reader = wardtone::open_image(wardtone::InputFile::from_memory(name, bytes.data(), bytes.size()));
    std::vector<float> row(static_cast<std::size_t>(reader->info().width) * 3);
    for (std::int64_t y = 0; y < reader->info().height; ++y) reader->read_row(row);
  } catch (const std::exception& error) {
    throw std::runtime_error("seed " + name + " does not read back: " + error.what());
  }
}

void put(const std::string& target, const std::string& name, const Bytes& bytes) {
  check_readable(target + "_" + name, bytes);
  for (const std::string& folder : {target, std::string("pipeline")}) {
    const fs::path path = root / folder / (target + "_" + name);
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!out) throw std::runtime_error("cannot write " + path.string());
  }
  ++written;
}

// --- Radiance ---

// Runs (for both RLE schemes) beside varied pixels, a black pixel and a
// bright one, so that every decoder branch has something to do.
wardtone::testing::FloatImage radiance_picture(std::int64_t width, std::int64_t height) {
  wardtone::testing::FloatImage image(width, height);
  for (std::int64_t y = 0; y < height; ++y)
    for (std::int64_t x = 0; x < width; ++x) {
      float* p = image.at(x, y);
      const bool run = x >= width / 2;
      const float v = run ? 0.5f : 0.01f * static_cast<float>(1 + x + 7 * y);
      p[0] = v;
      p[1] = run ? v : v * 2.0f;
      p[2] = run ? v : v * 0.25f;
    }
  image.at(0, 0)[0] = image.at(0, 0)[1] = image.at(0, 0)[2] = 0.0f;
  image.at(width - 1, height - 1)[0] = 5000.0f;
  return image;
}

const char* order_name(Order order) {
  switch (order) {
    case Order::minus_y_plus_x:
      return "-Y+X";
    case Order::minus_y_minus_x:
      return "-Y-X";
    case Order::plus_y_plus_x:
      return "+Y+X";
    case Order::plus_y_minus_x:
      return "+Y-X";
    case Order::plus_x_plus_y:
      return "+X+Y";
    case Order::plus_x_minus_y:
      return "+X-Y";
    case Order::minus_x_plus_y:
      return "-X+Y";
    case Order::minus_x_minus_y:
      return "-X-Y";
  }
  return "?";
}

void radiance_seeds() {
  using wardtone::testing::radiance_file;
  using wardtone::testing::RadianceFileOptions;
  const Order orders[] = {Order::minus_y_plus_x, Order::minus_y_minus_x, Order::plus_y_plus_x,  Order::plus_y_minus_x,
                          Order::plus_x_plus_y,  Order::plus_x_minus_y,  Order::minus_x_plus_y, Order::minus_x_minus_y};
  struct Encoding {
    const char* name;
    std::vector<ScanlineEncoding> encodings;
  };
  const Encoding encodings[] = {
      {"newrle", {ScanlineEncoding::new_rle}},
      {"oldrle", {ScanlineEncoding::old_rle}},
      {"flat", {ScanlineEncoding::flat}},
      {"mixed", {ScanlineEncoding::new_rle, ScanlineEncoding::old_rle, ScanlineEncoding::flat}}};
  // 10 x 9: both sides allow new RLE, so the X-major orders can use it too.
  const auto picture = radiance_picture(10, 9);
  for (Order order : orders)
    for (const Encoding& encoding : encodings) {
      RadianceFileOptions options;
      options.order = order;
      options.encodings = encoding.encodings;
      put("radiance", std::string(order_name(order)) + "_" + encoding.name + ".hdr", radiance_file(picture, options));
    }

  RadianceFileOptions xyze;
  xyze.header_lines = {"FORMAT=32-bit_rle_xyze", "EXPOSURE=0.5"};
  put("radiance", "xyze.hdr", radiance_file(picture, xyze));

  RadianceFileOptions rich;
  rich.signature = "#?RGBE";
  rich.header_lines = {"FORMAT=32-bit_rle_rgbe",
                       "EXPOSURE=2.5\r",
                       "EXPOSURE=0.8",
                       "COLORCORR=1 0.9 1.1",
                       "PRIMARIES=0.640 0.330 0.300 0.600 0.150 0.060 0.3127 0.3290",
                       "PIXASPECT=1.25",
                       "VIEW= -vtv -vp 0 0 0 -vd 0 1 0 -vh 45 -vv 40",
                       "VIEW= -vta -vh 180",
                       "SOFTWARE=make_seeds",
                       "\tEXPOSURE=99",
                       "pfilt -x /2 -y /2"};
  put("radiance", "header_lines.hdr", radiance_file(picture, rich));

  RadianceFileOptions unsigned_file;
  unsigned_file.signature = "";
  put("radiance", "no_signature.hdr", radiance_file(picture, unsigned_file));

  RadianceFileOptions blanks;
  blanks.resolution_line = "  -Y   9\t+X 10  ";
  put("radiance", "blank_resolution.hdr", radiance_file(picture, blanks));

  // Too narrow for new RLE: flat lines whatever is asked.
  put("radiance", "1x1.hdr", radiance_file(radiance_picture(1, 1)));
  put("radiance", "3x2.hdr", radiance_file(radiance_picture(3, 2)));
  RadianceFileOptions narrow_old;
  narrow_old.encodings = {ScanlineEncoding::old_rle};
  put("radiance", "5x3_oldrle.hdr", radiance_file(radiance_picture(5, 3), narrow_old));

  // Long runs: new RLE splits them at 127, old RLE chains markers (the shift).
  wardtone::testing::FloatImage flat(300, 2);
  for (float& v : flat.rgb) v = 3.0f;
  put("radiance", "runs_newrle.hdr", radiance_file(flat));
  RadianceFileOptions old;
  old.encodings = {ScanlineEncoding::old_rle};
  put("radiance", "runs_oldrle.hdr", radiance_file(flat, old));
  RadianceFileOptions columns;
  columns.order = Order::plus_x_minus_y;
  columns.encodings = {ScanlineEncoding::old_rle};
  put("radiance", "runs_columns_oldrle.hdr", radiance_file(flat, columns));
}

// --- PFM ---

void append_float(Bytes& out, float value, bool little_endian) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  for (int i = 0; i < 4; ++i) {
    const int shift = little_endian ? 8 * i : 8 * (3 - i);
    out.push_back(static_cast<std::uint8_t>(bits >> shift));
  }
}

Bytes pfm_file(const std::string& header, int width, int height, int channels, bool little_endian) {
  Bytes bytes(header.begin(), header.end());
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      for (int c = 0; c < channels; ++c) {
        float v = 0.125f * static_cast<float>(1 + x + 5 * y + c);
        if (x == 1 && y == 0 && c == 0) v = std::numeric_limits<float>::quiet_NaN();
        if (x == 2 && y == 1) v = -1.0f;
        append_float(bytes, v, little_endian);
      }
  return bytes;
}

void pfm_seeds() {
  put("pfm", "rgb_le.pfm", pfm_file("PF\n5 4\n-1.0\n", 5, 4, 3, true));
  put("pfm", "rgb_be.pfm", pfm_file("PF\n5 4\n1.0\n", 5, 4, 3, false));
  put("pfm", "grey_le.pfm", pfm_file("Pf\n5 4\n-1\n", 5, 4, 1, true));
  put("pfm", "grey_be.pfm", pfm_file("Pf 5 4 1 ", 5, 4, 1, false));
  put("pfm", "scale.pfm", pfm_file("PF\n3 3\n+2.5\n", 3, 3, 3, false));
  put("pfm", "crlf.pfm", pfm_file("PF\r\n3 2\r\n-1.000000\r\n", 3, 2, 3, true));
  put("pfm", "1x1.pfm", pfm_file("PF\t1\t1\t-1\n", 1, 1, 3, true));
  Bytes trailing = pfm_file("Pf\n2 2\n-1\n", 2, 2, 1, true);
  trailing.insert(trailing.end(), {'e', 'x', 't', 'r', 'a'});
  put("pfm", "trailing_bytes.pfm", trailing);
}

// --- OpenEXR ---

void openexr_seeds() {
  using wardtone::testing::exr_file;
  using wardtone::testing::ExrPart;
  const struct {
    const char* name;
    Imf::Compression compression;
  } compressions[] = {{"none", Imf::NO_COMPRESSION},   {"rle", Imf::RLE_COMPRESSION},
                      {"zips", Imf::ZIPS_COMPRESSION}, {"zip", Imf::ZIP_COMPRESSION},
                      {"piz", Imf::PIZ_COMPRESSION},   {"pxr24", Imf::PXR24_COMPRESSION},
                      {"b44", Imf::B44_COMPRESSION},   {"b44a", Imf::B44A_COMPRESSION},
                      {"dwaa", Imf::DWAA_COMPRESSION}, {"dwab", Imf::DWAB_COMPRESSION}};
  for (const auto& c : compressions) {
    ExrPart part;
    part.compression = c.compression;
    put("openexr", std::string("scanline_") + c.name + ".exr", exr_file({part}));
    ExrPart tiled = part;
    tiled.tiles = Imf::TileDescription(4, 3, Imf::ONE_LEVEL);
    put("openexr", std::string("tiled_") + c.name + ".exr", exr_file({tiled}));
    ExrPart floats = part;
    floats.channels = {{"R", Imf::FLOAT}, {"G", Imf::FLOAT}, {"B", Imf::FLOAT}};
    put("openexr", std::string("float_") + c.name + ".exr", exr_file({floats}));
  }

  // More lines than one chunk holds, for every chunk height (1, 16, 32, 256).
  for (Imf::Compression compression : {Imf::RLE_COMPRESSION, Imf::ZIP_COMPRESSION, Imf::PIZ_COMPRESSION}) {
    ExrPart part;
    part.display = Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(20, 40));
    part.compression = compression;
    put("openexr", "tall_" + std::to_string(static_cast<int>(compression)) + ".exr", exr_file({part}));
  }

  ExrPart decreasing;
  decreasing.line_order = Imf::DECREASING_Y;
  put("openexr", "decreasing_y.exr", exr_file({decreasing}));

  for (Imf::LevelMode mode : {Imf::MIPMAP_LEVELS, Imf::RIPMAP_LEVELS}) {
    ExrPart part;
    part.tiles = Imf::TileDescription(4, 4, mode, Imf::ROUND_UP);
    put("openexr", std::string(mode == Imf::MIPMAP_LEVELS ? "mipmap" : "ripmap") + ".exr", exr_file({part}));
  }
  ExrPart random_tiles;
  random_tiles.tiles = Imf::TileDescription(3, 2, Imf::ONE_LEVEL);
  random_tiles.line_order = Imf::RANDOM_Y;
  put("openexr", "tiled_random_y.exr", exr_file({random_tiles}));

  // Data window inside, across and outside the display window.
  ExrPart inside;
  inside.data = Imath::Box2i(Imath::V2i(2, 1), Imath::V2i(5, 4));
  put("openexr", "data_inside.exr", exr_file({inside}));
  ExrPart across;
  across.data = Imath::Box2i(Imath::V2i(-3, -2), Imath::V2i(4, 9));
  put("openexr", "data_across.exr", exr_file({across}));
  ExrPart outside;
  outside.data = Imath::Box2i(Imath::V2i(20, 20), Imath::V2i(23, 22));
  put("openexr", "data_outside.exr", exr_file({outside}));
  ExrPart negative;
  negative.display = Imath::Box2i(Imath::V2i(-4, -3), Imath::V2i(3, 2));
  negative.tiles = Imf::TileDescription(4, 4, Imf::ONE_LEVEL);
  put("openexr", "negative_origin_tiled.exr", exr_file({negative}));

  // Channel sets: luminance, a lone colour, two of three, extra channels.
  ExrPart y_only;
  y_only.channels = {{"Y"}};
  put("openexr", "y.exr", exr_file({y_only}));
  ExrPart lone_g;
  lone_g.channels = {{"G", Imf::FLOAT}};
  put("openexr", "lone_g.exr", exr_file({lone_g}));
  ExrPart two;
  two.channels = {{"R"}, {"B"}};
  put("openexr", "r_b.exr", exr_file({two}));
  ExrPart extra;
  extra.channels = {{"A"}, {"B"}, {"G"}, {"R"}, {"Z", Imf::FLOAT}, {"id", Imf::UINT}};
  put("openexr", "rgba_z_id.exr", exr_file({extra}));
  ExrPart views;
  views.channels = {{"left.R"}, {"left.G"}, {"left.B"}, {"right.R"}, {"right.G"}, {"right.B"}};
  views.edit_header = [](Imf::Header& header) { Imf::addMultiView(header, Imf::StringVector{"left", "right"}); };
  put("openexr", "multiview.exr", exr_file({views}));

  // Units and colour: whiteLuminance and chromaticities.
  ExrPart absolute;
  absolute.edit_header = [](Imf::Header& header) {
    Imf::addWhiteLuminance(header, 179.0f);
    Imf::addChromaticities(header, Imf::Chromaticities(Imath::V2f(0.7347f, 0.2653f), Imath::V2f(0.1596f, 0.8404f),
                                                       Imath::V2f(0.0366f, 0.0001f), Imath::V2f(0.3457f, 0.3585f)));
    header.insert("software", Imf::StringAttribute("make_seeds"));
  };
  put("openexr", "white_luminance_chromaticities.exr", exr_file({absolute}));

  ExrPart depth, beauty, other;
  depth.name = "depth";
  depth.channels = {{"Z", Imf::FLOAT}};
  beauty.name = "beauty";
  other.name = "other";
  other.tiles = Imf::TileDescription(4, 4, Imf::ONE_LEVEL);
  put("openexr", "multipart.exr", exr_file({depth, beauty, other}));

  const auto rgb = [](int x, int y, int c) { return 0.1f * static_cast<float>(x + 2 * y + 3 * c); };
  put("openexr", "yc_piz.exr", wardtone::testing::exr_yc_file(16, 12, rgb));
  put("openexr", "yc_zip.exr", wardtone::testing::exr_yc_file(10, 8, rgb, Imf::ZIP_COMPRESSION));
}

// --- TIFF ---

void tiff_seeds() {
  using wardtone::testing::make_tiff;
  using wardtone::testing::StoredTiff;
  // Integers, so that half files (which store integers 0..2048 exactly) get
  // the same picture.
  const auto value = [](std::uint32_t column, std::uint32_t row, int sample) {
    return static_cast<float>((column + 3 * row + 5 * static_cast<std::uint32_t>(sample)) % 60);
  };
  const auto logluv_value = [](std::uint32_t column, std::uint32_t row, int sample) {
    return 0.5f + static_cast<float>(column + 2 * row) + 0.25f * static_cast<float>(sample);
  };
  auto seed = [&](const std::string& name, StoredTiff spec) {
    spec.width = spec.width == 0 ? 7 : spec.width;
    spec.height = spec.height == 0 ? 5 : spec.height;
    const bool logluv = spec.photometric == PHOTOMETRIC_LOGLUV || spec.photometric == PHOTOMETRIC_LOGL;
    put("tiff", name + ".tif", logluv ? make_tiff(spec, logluv_value) : make_tiff(spec, value));
  };

  const struct {
    const char* name;
    std::uint16_t compression;
  } compressions[] = {{"none", COMPRESSION_NONE},
                      {"lzw", COMPRESSION_LZW},
                      {"deflate", COMPRESSION_ADOBE_DEFLATE},
                      {"packbits", COMPRESSION_PACKBITS}};
  for (const auto& c : compressions) {
    StoredTiff spec;
    spec.compression = c.compression;
    seed(std::string("float_strips_") + c.name, spec);
    StoredTiff half = spec;
    half.bits = 16;
    seed(std::string("half_strips_") + c.name, half);
    StoredTiff tiles = spec;
    tiles.tiled = true;
    tiles.width = 20;
    tiles.height = 18;
    seed(std::string("float_tiles_") + c.name, tiles);
  }
  for (std::uint16_t compression : {COMPRESSION_LZW, COMPRESSION_ADOBE_DEFLATE}) {
    StoredTiff spec;
    spec.compression = compression;
    spec.predictor = PREDICTOR_FLOATINGPOINT;
    seed("float_predictor3_" + std::to_string(compression), spec);
  }

  for (std::uint16_t orientation = ORIENTATION_TOPLEFT; orientation <= ORIENTATION_LEFTBOT; ++orientation) {
    StoredTiff spec;
    spec.orientation = orientation;
    seed("orientation" + std::to_string(orientation), spec);
    StoredTiff tiles = spec;
    tiles.tiled = true;
    tiles.width = 20;
    tiles.height = 18;
    seed("orientation" + std::to_string(orientation) + "_tiles", tiles);
  }

  StoredTiff grey;
  grey.samples = 1;
  grey.photometric = PHOTOMETRIC_MINISBLACK;
  seed("grey", grey);
  StoredTiff grey_alpha = grey;
  grey_alpha.samples = 2;
  seed("grey_alpha", grey_alpha);
  StoredTiff rgba;
  rgba.samples = 4;
  seed("rgba", rgba);
  StoredTiff separate;
  separate.separate = true;
  seed("separate_strips", separate);
  StoredTiff separate_tiles = separate;
  separate_tiles.tiled = true;
  separate_tiles.width = 20;
  separate_tiles.height = 18;
  seed("separate_tiles", separate_tiles);
  StoredTiff separate_grey = grey;
  separate_grey.separate = true;
  separate_grey.orientation = ORIENTATION_RIGHTBOT;
  seed("separate_grey_rightbot", separate_grey);
  StoredTiff one_strip;
  one_strip.rows_per_strip = 100;
  seed("one_strip", one_strip);
  StoredTiff big_endian;
  big_endian.mode = "wb";
  big_endian.bits = 16;
  seed("big_endian_half", big_endian);
  StoredTiff bigtiff;
  bigtiff.mode = "w8";
  bigtiff.software = "make_seeds";
  seed("bigtiff", bigtiff);

  for (std::uint16_t photometric : {PHOTOMETRIC_LOGLUV, PHOTOMETRIC_LOGL})
    for (std::uint16_t compression : {COMPRESSION_SGILOG, COMPRESSION_SGILOG24}) {
      if (photometric == PHOTOMETRIC_LOGL && compression == COMPRESSION_SGILOG24) continue;
      const std::string name = std::string(photometric == PHOTOMETRIC_LOGLUV ? "logluv" : "logl") +
                               (compression == COMPRESSION_SGILOG24 ? "24" : "");
      StoredTiff spec;
      spec.photometric = photometric;
      spec.samples = photometric == PHOTOMETRIC_LOGLUV ? 3 : 1;
      spec.compression = compression;
      spec.stonits = 179.0;
      seed(name, spec);
      StoredTiff tiles = spec;
      tiles.tiled = true;
      tiles.width = 20;
      tiles.height = 18;
      tiles.stonits.reset();
      seed(name + "_tiles_relative", tiles);
      StoredTiff turned = spec;
      turned.orientation = ORIENTATION_LEFTBOT;
      seed(name + "_leftbot", turned);
    }

  // A file libtiff would not write: no PhotometricInterpretation tag.
  const Bytes samples(3 * 2 * 4, 0x3f);
  put("tiff", "raw_no_photometric.tif",
      wardtone::testing::raw_tiff({{256, 4, {2}},
                                   {257, 4, {1}},
                                   {258, 3, {32, 32, 32}},
                                   {259, 3, {COMPRESSION_NONE}},
                                   {273, 4, {0}, true},
                                   {277, 3, {3}},
                                   {278, 4, {1}},
                                   {279, 4, {static_cast<std::uint32_t>(samples.size())}},
                                   {339, 3, {3, 3, 3}}},
                                  samples));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds DIR\n");
    return 2;
  }
  try {
    root = argv[1];
    for (const char* target : {"radiance", "pfm", "openexr", "tiff", "pipeline"}) fs::create_directories(root / target);
    radiance_seeds();
    pfm_seeds();
    openexr_seeds();
    tiff_seeds();
  } catch (const std::exception& error) {
    std::fprintf(stderr, "make_seeds: %s\n", error.what());
    return 1;
  }
  std::printf("make_seeds: %d seeds in %s\n", written, root.string().c_str());
  return 0;
}
