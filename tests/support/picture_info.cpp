// SPDX-License-Identifier: MIT
#include "support/picture_info.hpp"

#include <stdexcept>
#include <utility>

namespace wardtone::testing {
namespace {

// Samples per row of what `writer` kept, and the first sample of `row`.
std::pair<std::size_t, std::size_t> row_span(const MemoryImageWriter& writer, std::size_t row) {
  if (row >= static_cast<std::size_t>(writer.rows_written())) throw std::out_of_range("MemoryImageWriter: no such row");
  const std::size_t samples =
      writer.bytes().size() / sample_size(writer.sample_type()) / static_cast<std::size_t>(writer.rows_written());
  return {samples, row * samples};
}

}  // namespace

ImageInfo radiance_like_info(std::int64_t width, std::int64_t height) {
  ImageInfo info;
  info.width = width;
  info.height = height;
  info.format = "radiance-rgbe";
  info.to_absolute = {179.0, 179.0, 179.0};
  return info;
}

std::vector<std::uint16_t> row_codes(const MemoryImageWriter& writer, std::size_t row) {
  if (writer.sample_type() == SampleType::float32)
    throw std::logic_error("row_codes: the writer kept floats; use row_floats");
  const auto [samples, first] = row_span(writer, row);
  std::vector<std::uint16_t> codes(samples);
  for (std::size_t i = 0; i < samples; ++i) codes[i] = static_cast<std::uint16_t>(writer.sample(first + i));
  return codes;
}

std::vector<float> row_floats(const MemoryImageWriter& writer, std::size_t row) {
  if (writer.sample_type() != SampleType::float32)
    throw std::logic_error("row_floats: the writer kept codes; use row_codes");
  const auto [samples, first] = row_span(writer, row);
  std::vector<float> values(samples);
  for (std::size_t i = 0; i < samples; ++i) values[i] = static_cast<float>(writer.sample(first + i));
  return values;
}

std::int64_t inscribed_circle_pixels(std::int64_t side) {
  const double r = static_cast<double>(side) / 2.0;
  std::int64_t count = 0;
  for (std::int64_t y = 0; y < side; ++y)
    for (std::int64_t x = 0; x < side; ++x) {
      const double dx = static_cast<double>(x) + 0.5 - r, dy = static_cast<double>(y) + 0.5 - r;
      count += dx * dx + dy * dy <= r * r ? 1 : 0;
    }
  return count;
}

}  // namespace wardtone::testing
