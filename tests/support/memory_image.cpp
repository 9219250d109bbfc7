// SPDX-License-Identifier: MIT
#include "support/memory_image.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace wardtone::testing {

MemoryImageReader::MemoryImageReader(ImageInfo info, std::vector<float> pixels)
    : info_(std::move(info)), pixels_(std::move(pixels)) {
  if (pixels_.size() != static_cast<std::size_t>(info_.width * info_.height * 3))
    throw std::invalid_argument("MemoryImageReader: pixel count does not match the size");
}

void MemoryImageReader::read_row(std::span<float> row) {
  if (next_row_ >= info_.height) throw std::logic_error("MemoryImageReader: read past the last row");
  const auto width = static_cast<std::size_t>(info_.width);
  std::copy_n(pixels_.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(next_row_) * width * 3),
              width * 3, row.begin());
  ++next_row_;
}

void MemoryImageReader::restart() {
  next_row_ = 0;
  ++passes_;
}

std::vector<std::uint16_t> CapturingWriter::codes(std::size_t row) const {
  const auto& bytes = rows.at(row);
  std::vector<std::uint16_t> values;
  if (type_ == SampleType::uint8) {
    for (std::byte b : bytes) values.push_back(static_cast<std::uint16_t>(b));
  } else {
    values.resize(bytes.size() / 2);
    std::memcpy(values.data(), bytes.data(), values.size() * 2);
  }
  return values;
}

ImageInfo radiance_like_info(std::int64_t width, std::int64_t height) {
  ImageInfo info;
  info.width = width;
  info.height = height;
  info.format = "radiance-rgbe";
  info.to_absolute = {179.0, 179.0, 179.0};
  return info;
}

}  // namespace wardtone::testing
