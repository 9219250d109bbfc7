// SPDX-License-Identifier: MIT
#include "support/radiance_fixture.hpp"

#include <cmath>
#include <span>

namespace wardtone::testing {

using radiance::Order;
using radiance::Rgbe;
using radiance::ScanlineEncoding;

namespace {

bool y_major(Order order) {
  return order == Order::minus_y_plus_x || order == Order::minus_y_minus_x || order == Order::plus_y_plus_x ||
         order == Order::plus_y_minus_x;
}
bool minus_x(Order order) {
  return order == Order::minus_y_minus_x || order == Order::plus_y_minus_x || order == Order::minus_x_plus_y ||
         order == Order::minus_x_minus_y;
}
bool minus_y(Order order) {
  return order == Order::minus_y_plus_x || order == Order::minus_y_minus_x || order == Order::plus_x_minus_y ||
         order == Order::minus_x_minus_y;
}

}  // namespace

std::string resolution_line(Order order, std::int64_t width, std::int64_t height) {
  const std::string x = std::string(minus_x(order) ? "-X " : "+X ") + std::to_string(width);
  const std::string y = std::string(minus_y(order) ? "-Y " : "+Y ") + std::to_string(height);
  return y_major(order) ? y + ' ' + x : x + ' ' + y;
}

std::pair<std::int64_t, std::int64_t> display_pixel(Order order, std::int64_t width, std::int64_t height,
                                                    std::int64_t scanline, std::int64_t position) {
  // A decreasing axis starts at its far end.
  auto coordinate = [](bool decreasing, std::int64_t size, std::int64_t index) {
    return decreasing ? size - 1 - index : index;
  };
  std::int64_t x = 0, y = 0;  // Radiance's: x to the right, y upwards
  if (y_major(order)) {
    y = coordinate(minus_y(order), height, scanline);
    x = coordinate(minus_x(order), width, position);
  } else {
    x = coordinate(minus_x(order), width, scanline);
    y = coordinate(minus_y(order), height, position);
  }
  return {x, height - 1 - y};
}

std::vector<std::uint8_t> radiance_file(const RgbeImage& image, const RadianceFileOptions& options) {
  std::vector<std::uint8_t> bytes;
  if (!options.signature.empty()) append(bytes, options.signature + '\n');
  for (const std::string& line : options.header_lines) append(bytes, line + '\n');
  append(bytes, "\n");
  append(bytes, options.resolution_line.value_or(resolution_line(options.order, image.width, image.height)) + '\n');

  const bool by_rows = y_major(options.order);
  const std::int64_t scanlines = by_rows ? image.height : image.width;
  const std::int64_t length = by_rows ? image.width : image.height;
  std::vector<Rgbe> scanline(static_cast<std::size_t>(length));
  for (std::int64_t s = 0; s < scanlines; ++s) {
    for (std::int64_t p = 0; p < length; ++p) {
      auto [column, row] = display_pixel(options.order, image.width, image.height, s, p);
      scanline[static_cast<std::size_t>(p)] = image.at(column, row);
    }
    ScanlineEncoding encoding = length >= 8 && length <= 32767 ? ScanlineEncoding::new_rle : ScanlineEncoding::flat;
    if (!options.encodings.empty())
      encoding = options.encodings[static_cast<std::size_t>(s) % options.encodings.size()];
    radiance::encode_scanline(scanline, encoding, bytes);
  }
  return bytes;
}

std::vector<std::uint8_t> radiance_file(const FloatImage& image, const RadianceFileOptions& options) {
  RgbeImage encoded(image.width, image.height);
  for (std::int64_t row = 0; row < image.height; ++row)
    for (std::int64_t column = 0; column < image.width; ++column) {
      const float* rgb = image.at(column, row);
      encoded.at(column, row) = radiance::encode_rgbe(rgb[0], rgb[1], rgb[2]);
    }
  return radiance_file(encoded, options);
}

std::vector<std::uint8_t> bytes_of(std::string_view text) {
  std::vector<std::uint8_t> bytes;
  append(bytes, text);
  return bytes;
}

void append(std::vector<std::uint8_t>& bytes, std::string_view text) {
  bytes.insert(bytes.end(), text.begin(), text.end());
}

InputFile memory_input(const std::vector<std::uint8_t>& bytes, std::string name) {
  return InputFile::from_memory(std::move(name), bytes.data(), bytes.size());
}

FloatImage read_all(ImageReader& reader) {
  const ImageInfo& info = reader.info();
  FloatImage image(info.width, info.height);
  for (std::int64_t row = 0; row < info.height; ++row)
    reader.read_row(std::span<float>(image.at(0, row), static_cast<std::size_t>(info.width * 3)));
  return image;
}

double reference_decode(std::uint8_t mantissa, std::uint8_t exponent) {
  if (exponent == 0) return 0.0;
  return (mantissa + 0.5) * std::pow(2.0, exponent - 136.0);
}

}  // namespace wardtone::testing
