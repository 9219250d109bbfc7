// SPDX-License-Identifier: MIT
#include "support/exr_fixture.hpp"

#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfMultiPartOutputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfOutputPart.h>
#include <OpenEXR/ImfPartType.h>
#include <OpenEXR/ImfRgbaFile.h>
#include <OpenEXR/ImfTiledOutputFile.h>
#include <OpenEXR/ImfTiledOutputPart.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <span>
#include <stdexcept>

#include "support/shared_data.hpp"

namespace wardtone::testing {
namespace {

class MemoryStream final : public Imf::OStream {
 public:
  MemoryStream() : Imf::OStream("memory.exr") {}
  void write(const char c[], int n) override {
    const auto count = static_cast<std::size_t>(n);
    if (position_ + count > bytes.size()) bytes.resize(position_ + count);
    std::memcpy(bytes.data() + position_, c, count);
    position_ += count;
  }
  std::uint64_t tellp() override { return position_; }
  void seekp(std::uint64_t position) override { position_ = static_cast<std::size_t>(position); }
  std::vector<std::uint8_t> bytes;

 private:
  std::size_t position_ = 0;
};

Imath::Box2i data_window(const ExrPart& part) { return part.data ? *part.data : part.display; }

Imf::Header header_for(const ExrPart& part, bool multi_part) {
  Imf::Header header(part.display, data_window(part));
  header.compression() = part.compression;
  header.lineOrder() = part.line_order;
  for (const ExrChannel& channel : part.channels) header.channels().insert(channel.name, Imf::Channel(channel.type));
  if (part.tiles) header.setTileDescription(*part.tiles);
  if (multi_part) {
    header.setName(part.name);
    header.setType(part.tiles ? Imf::TILEDIMAGE : Imf::SCANLINEIMAGE);
  }
  if (part.edit_header) part.edit_header(header);
  return header;
}

// One buffer per channel over `box`, stored as the channel's own type so that
// UINT and FLOAT values reach the file unrounded.
struct Planes {
  std::vector<std::vector<std::uint32_t>> storage;  // 4 bytes a sample whatever the type
  Imf::FrameBuffer frame;
};

void fill_planes(Planes& planes, const ExrPart& part, const Imath::Box2i& box, int level, bool tile_coords) {
  const std::int64_t width = box.max.x - box.min.x + 1, height = box.max.y - box.min.y + 1;
  planes.storage.assign(part.channels.size(), std::vector<std::uint32_t>(static_cast<std::size_t>(width * height)));
  planes.frame = Imf::FrameBuffer();
  for (std::size_t c = 0; c < part.channels.size(); ++c) {
    std::vector<std::uint32_t>& plane = planes.storage[c];
    for (std::int64_t y = 0; y < height; ++y)
      for (std::int64_t x = 0; x < width; ++x) {
        const float v = part.value(static_cast<int>(box.min.x + x), static_cast<int>(box.min.y + y), c, level);
        std::uint32_t& sample = plane[static_cast<std::size_t>(y * width + x)];
        switch (part.channels[c].type) {
          case Imf::HALF: {
            const Imath::half h(v);
            const std::uint16_t bits = h.bits();
            std::memcpy(&sample, &bits, sizeof bits);
            break;
          }
          case Imf::FLOAT:
            std::memcpy(&sample, &v, sizeof v);
            break;
          default:
            sample = static_cast<std::uint32_t>(v);
            break;
        }
      }
    const std::size_t x_stride = sizeof(std::uint32_t);
    planes.frame.insert(
        part.channels[c].name,
        Imf::Slice::Make(part.channels[c].type, plane.data(), box.min, std::int64_t{width}, std::int64_t{height},
                         x_stride, x_stride * static_cast<std::size_t>(width), 1, 1, 0.0, tile_coords, tile_coords));
  }
}

template <class Output>
void write_scanlines(Output& output, const ExrPart& part) {
  Planes planes;
  fill_planes(planes, part, data_window(part), 0, false);
  output.setFrameBuffer(planes.frame);
  const Imath::Box2i box = data_window(part);
  output.writePixels(box.max.y - box.min.y + 1);
}

template <class Output>
void write_tiles(Output& output, const ExrPart& part) {
  for (int ly = 0; ly < output.numYLevels(); ++ly)
    for (int lx = 0; lx < output.numXLevels(); ++lx) {
      if (part.tiles->mode == Imf::MIPMAP_LEVELS && lx != ly) continue;
      if (part.tiles->mode == Imf::ONE_LEVEL && (lx != 0 || ly != 0)) continue;
      const Imath::Box2i box = output.dataWindowForLevel(lx, ly);
      Planes planes;
      fill_planes(planes, part, box, lx + 100 * ly, false);
      output.setFrameBuffer(planes.frame);
      output.writeTiles(0, output.numXTiles(lx) - 1, 0, output.numYTiles(ly) - 1, lx, ly);
    }
}

}  // namespace

std::vector<std::uint8_t> exr_file(const std::vector<ExrPart>& parts) {
  if (parts.empty()) throw std::invalid_argument("exr_file: no part");
  MemoryStream stream;
  if (parts.size() == 1) {
    const ExrPart& part = parts.front();
    const Imf::Header header = header_for(part, false);
    if (part.tiles) {
      Imf::TiledOutputFile file(stream, header);
      write_tiles(file, part);
    } else {
      Imf::OutputFile file(stream, header);
      write_scanlines(file, part);
    }
    return std::move(stream.bytes);
  }
  std::vector<Imf::Header> headers;
  for (const ExrPart& part : parts) headers.push_back(header_for(part, true));
  {
    Imf::MultiPartOutputFile file(stream, headers.data(), static_cast<int>(headers.size()));
    for (std::size_t i = 0; i < parts.size(); ++i) {
      if (parts[i].tiles) {
        Imf::TiledOutputPart output(file, static_cast<int>(i));
        write_tiles(output, parts[i]);
      } else {
        Imf::OutputPart output(file, static_cast<int>(i));
        write_scanlines(output, parts[i]);
      }
    }
  }
  return std::move(stream.bytes);
}

std::vector<std::uint8_t> exr_yc_file(int width, int height, const std::function<float(int, int, int)>& rgb,
                                      Imf::Compression compression) {
  MemoryStream stream;
  Imf::Header header(width, height);
  header.compression() = compression;
  std::vector<Imf::Rgba> pixels(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      Imf::Rgba& p =
          pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)];
      p = Imf::Rgba(rgb(x, y, 0), rgb(x, y, 1), rgb(x, y, 2), 1.0f);
    }
  {
    Imf::RgbaOutputFile file(stream, header, Imf::WRITE_YC);
    file.setFrameBuffer(pixels.data(), 1, static_cast<std::size_t>(width));
    file.writePixels(height);
  }
  return std::move(stream.bytes);
}

InputFile exr_memory_input(const std::vector<std::uint8_t>& bytes, std::string name) {
  return InputFile::from_memory(std::move(name), bytes.data(), bytes.size());
}

std::vector<std::uint8_t> file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

RgbPicture read_picture(ImageReader& reader) {
  RgbPicture picture;
  picture.width = reader.info().width;
  picture.height = reader.info().height;
  picture.rgb.resize(static_cast<std::size_t>(picture.width * picture.height * 3));
  const auto row_floats = static_cast<std::size_t>(picture.width * 3);
  for (std::int64_t y = 0; y < picture.height; ++y)
    reader.read_row(std::span<float>(picture.rgb.data() + static_cast<std::size_t>(y) * row_floats, row_floats));
  return picture;
}

RgbPicture rgba_reference(const std::filesystem::path& path, Imf::Header* header) {
  Imf::RgbaInputFile file(path.c_str());
  if (header) *header = file.header();
  const Imath::Box2i data = file.dataWindow(), display = file.displayWindow();
  const std::int64_t data_width = data.max.x - data.min.x + 1, data_height = data.max.y - data.min.y + 1;
  std::vector<Imf::Rgba> pixels(static_cast<std::size_t>(data_width * data_height));
  // Pixel (x, y) lives at base + x + y * width; the base lies outside the
  // buffer, so it is formed as an integer.
  const auto offset =
      static_cast<std::intptr_t>(data.min.x + data.min.y * data_width) * static_cast<std::intptr_t>(sizeof(Imf::Rgba));
  file.setFrameBuffer(reinterpret_cast<Imf::Rgba*>(reinterpret_cast<std::intptr_t>(pixels.data()) - offset), 1,
                      static_cast<std::size_t>(data_width));
  file.readPixels(data.min.y, data.max.y);

  RgbPicture picture;
  picture.width = display.max.x - display.min.x + 1;
  picture.height = display.max.y - display.min.y + 1;
  picture.rgb.assign(static_cast<std::size_t>(picture.width * picture.height * 3), 0.0f);
  for (std::int64_t y = std::max(data.min.y, display.min.y); y <= std::min(data.max.y, display.max.y); ++y)
    for (std::int64_t x = std::max(data.min.x, display.min.x); x <= std::min(data.max.x, display.max.x); ++x) {
      const Imf::Rgba& p = pixels[static_cast<std::size_t>((y - data.min.y) * data_width + (x - data.min.x))];
      float* out =
          &picture.rgb[static_cast<std::size_t>(((y - display.min.y) * picture.width + (x - display.min.x)) * 3)];
      out[0] = p.r;
      out[1] = p.g;
      out[2] = p.b;
    }
  return picture;
}

std::optional<std::filesystem::path> exr_data(const std::string& name) {
  const auto folder = shared_data_dir();
  if (!folder) return std::nullopt;
  return *folder / "exr" / name;
}

std::optional<std::filesystem::path> malformed_data(const std::string& name) {
  const auto folder = shared_data_dir();
  if (!folder) return std::nullopt;
  return *folder / "malformed" / name;
}

namespace {

// Offset of the value of attribute NAME of type TYPE, or 0 when absent.
std::size_t attribute_value(const std::vector<std::uint8_t>& bytes, const std::string& name, const std::string& type,
                            std::size_t size) {
  std::string key = name;
  key.push_back('\0');
  key += type;
  key.push_back('\0');
  const auto found = std::search(bytes.begin(), bytes.end(), key.begin(), key.end());
  if (found == bytes.end()) return 0;
  const auto at = static_cast<std::size_t>(found - bytes.begin()) + key.size() + 4;  // after the size field
  return at + size > bytes.size() ? 0 : at;
}

void put_le32(std::vector<std::uint8_t>& bytes, std::size_t& at, std::uint32_t value) {
  for (int b = 0; b < 4; ++b) bytes[at++] = static_cast<std::uint8_t>(value >> (8 * b));
}

}  // namespace

bool patch_box(std::vector<std::uint8_t>& bytes, const std::string& attribute, int x0, int y0, int x1, int y1) {
  std::size_t at = attribute_value(bytes, attribute, "box2i", 16);
  if (at == 0) return false;
  for (int value : {x0, y0, x1, y1}) put_le32(bytes, at, static_cast<std::uint32_t>(value));
  return true;
}

bool patch_tile_size(std::vector<std::uint8_t>& bytes, std::uint32_t x_size, std::uint32_t y_size) {
  std::size_t at = attribute_value(bytes, "tiles", "tiledesc", 9);
  if (at == 0) return false;
  put_le32(bytes, at, x_size);
  put_le32(bytes, at, y_size);
  return true;
}

}  // namespace wardtone::testing
