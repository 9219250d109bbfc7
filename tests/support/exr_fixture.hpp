// SPDX-License-Identifier: MIT
// OpenEXR pictures for tests, written in memory with the OpenEXR library
// itself, and a reference decode through the library's RGBA interface, so
// that the reader under test is checked against code it does not share.
#pragma once

#include <OpenEXR/ImfCompression.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfLineOrder.h>
#include <OpenEXR/ImfPixelType.h>
#include <OpenEXR/ImfTileDescription.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "wardtone/formats/image.hpp"
#include "wardtone/io/input_file.hpp"

namespace wardtone::testing {

struct ExrChannel {
  std::string name;
  Imf::PixelType type = Imf::HALF;
};

struct ExrPart {
  std::string name;  // multi-part files only
  Imath::Box2i display{Imath::V2i(0, 0), Imath::V2i(7, 5)};
  std::optional<Imath::Box2i> data;  // unset: the display window
  std::vector<ExrChannel> channels{{"R"}, {"G"}, {"B"}};
  Imf::Compression compression = Imf::ZIP_COMPRESSION;
  Imf::LineOrder line_order = Imf::INCREASING_Y;
  std::optional<Imf::TileDescription> tiles;
  // Value of channel `c` (index into channels) at file pixel (x, y) of a
  // resolution level: lx + 100 * ly, so 0 for the full resolution (levels
  // above 0 exist in tiled mip- and rip-map parts).
  std::function<float(int x, int y, std::size_t c, int level)> value = [](int x, int y, std::size_t c, int) {
    return static_cast<float>(x) + 16.0f * static_cast<float>(y) + 0.25f * static_cast<float>(c);
  };
  std::function<void(Imf::Header&)> edit_header;  // extra attributes
};

// One part: a single-part file; several: a multi-part file.
std::vector<std::uint8_t> exr_file(const std::vector<ExrPart>& parts);

// A luminance/chroma picture (Y, RY, BY with 2x2-subsampled chroma) written by
// Imf::RgbaOutputFile from the RGB given by `rgb(x, y, c)`.
std::vector<std::uint8_t> exr_yc_file(int width, int height, const std::function<float(int, int, int)>& rgb,
                                      Imf::Compression compression = Imf::PIZ_COMPRESSION);

// The bytes must outlive the InputFile.
InputFile exr_memory_input(const std::vector<std::uint8_t>& bytes, std::string name = "memory.exr");

std::vector<std::uint8_t> file_bytes(const std::filesystem::path& path);

// Pictures in display order, 3 floats a pixel.
struct RgbPicture {
  std::int64_t width = 0;
  std::int64_t height = 0;
  std::vector<float> rgb;
  const float* at(std::int64_t x, std::int64_t y) const { return &rgb[static_cast<std::size_t>((y * width + x) * 3)]; }
};

RgbPicture read_picture(ImageReader& reader);

// Whole-picture decode of a file with Imf::RgbaInputFile (which rebuilds
// luminance/chroma and grey pictures itself), laid out on the display
// window with black outside the data window. Header of the file in `header`.
RgbPicture rgba_reference(const std::filesystem::path& path, Imf::Header* header = nullptr);

// shared/data/exr/NAME (or shared/data/malformed/NAME), nullopt without the data folder.
std::optional<std::filesystem::path> exr_data(const std::string& name);
std::optional<std::filesystem::path> malformed_data(const std::string& name);

// Replaces the 16 bytes of the named box2i attribute (dataWindow, ...) in a
// file written by exr_file; false if the attribute is not found.
bool patch_box(std::vector<std::uint8_t>& bytes, const std::string& attribute, int x0, int y0, int x1, int y1);

// Replaces the tile size in the tiledesc attribute "tiles"; false if absent.
// (The reader sets the library's process-wide maximum tile size, so huge
// tiles cannot be written once a reader has run.)
bool patch_tile_size(std::vector<std::uint8_t>& bytes, std::uint32_t x_size, std::uint32_t y_size);

}  // namespace wardtone::testing
