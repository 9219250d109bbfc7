// SPDX-License-Identifier: MIT
#include "viewer/picture_encoding.hpp"

#include <zlib.h>

#include <bit>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "wardtone/formats/radiance.hpp"

namespace wardtone::detail {
namespace {

// Sample bytes in little-endian order whatever the machine, so that the
// page can read them back with a DataView.
std::vector<std::uint8_t> sample_bytes(std::span<const float> pixels, PictureEncoding encoding) {
  std::vector<std::uint8_t> bytes;
  if (encoding == PictureEncoding::rgbe) {
    bytes.reserve(pixels.size() / 3 * 4);
    for (std::size_t i = 0; i + 2 < pixels.size(); i += 3) {
      const radiance::Rgbe pixel = radiance::encode_rgbe(pixels[i], pixels[i + 1], pixels[i + 2]);
      bytes.insert(bytes.end(), {pixel.r, pixel.g, pixel.b, pixel.e});
    }
    return bytes;
  }
  bytes.reserve(pixels.size() * 4);
  for (float value : pixels) {
    const auto bits = std::bit_cast<std::uint32_t>(value);
    for (int shift = 0; shift < 32; shift += 8) bytes.push_back(static_cast<std::uint8_t>(bits >> shift));
  }
  return bytes;
}

}  // namespace

std::string encode_viewer_picture(std::span<const float> pixels, PictureEncoding encoding) {
  const std::vector<std::uint8_t> bytes = sample_bytes(pixels, encoding);
  // Four bytes a sample in both encodings (an RGBE pixel is one sample).
  const std::size_t samples = bytes.size() / 4;
  std::vector<std::uint8_t> planes(bytes.size());
  for (std::size_t i = 0; i < samples; ++i)
    for (std::size_t plane = 0; plane < 4; ++plane) planes[plane * samples + i] = bytes[i * 4 + plane];
  uLongf size = compressBound(static_cast<uLong>(planes.size()));
  std::string compressed(size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(compressed.data()), &size, planes.data(), static_cast<uLong>(planes.size()),
                Z_DEFAULT_COMPRESSION) != Z_OK)
    throw std::runtime_error("zlib could not compress the viewer's picture");
  compressed.resize(size);
  return compressed;
}

}  // namespace wardtone::detail
