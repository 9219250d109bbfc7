// SPDX-License-Identifier: MIT
#include "wardtone/formats/memory_image.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace wardtone {

std::size_t sample_size(SampleType samples) {
  switch (samples) {
    case SampleType::uint8: return 1;
    case SampleType::uint16: return 2;
    case SampleType::float32: return 4;
  }
  return 0;
}

MemoryImageReader::MemoryImageReader(ImageInfo info, std::span<const float> pixels)
    : info_(std::move(info)), pixels_(pixels) {
  check_size();
}

MemoryImageReader::MemoryImageReader(ImageInfo info, std::vector<float> pixels)
    : info_(std::move(info)), owned_(std::move(pixels)), pixels_(owned_) {
  check_size();
}

void MemoryImageReader::check_size() const {
  if (info_.width <= 0 || info_.height <= 0)
    throw std::invalid_argument("MemoryImageReader: the picture has no pixels");
  if (pixels_.size() / 3 / static_cast<std::size_t>(info_.width) != static_cast<std::size_t>(info_.height) ||
      pixels_.size() % (3 * static_cast<std::size_t>(info_.width)) != 0)
    throw std::invalid_argument("MemoryImageReader: the buffer does not hold width x height x 3 floats");
}

void MemoryImageReader::read_row(std::span<float> row) { read_rows(row); }

void MemoryImageReader::read_rows(std::span<float> rows) {
  const std::size_t row_samples = static_cast<std::size_t>(info_.width) * 3;
  if (rows.size() % row_samples != 0) throw std::invalid_argument("MemoryImageReader: not a whole number of rows");
  const std::size_t count = rows.size() / row_samples;
  if (next_row_ + count > static_cast<std::size_t>(info_.height))
    throw std::logic_error("MemoryImageReader: read past the last row");
  // A row at a time: one copy of a whole band (megabytes) makes glibc's
  // memmove use non-temporal stores, and the threads that then read the band
  // find none of it in cache (the statistics pass ran a fifth slower).
  for (std::size_t r = 0; r < count; ++r)
    std::copy_n(pixels_.begin() + static_cast<std::ptrdiff_t>((next_row_ + r) * row_samples), row_samples,
                rows.begin() + static_cast<std::ptrdiff_t>(r * row_samples));
  next_row_ += count;
}

void MemoryImageReader::restart() {
  next_row_ = 0;
  ++passes_;
}

MemoryImageWriter::MemoryImageWriter(SampleType samples, std::int64_t width, std::int64_t height)
    : samples_(samples), width_(width), height_(height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("MemoryImageWriter: the picture has no pixels");
}

void MemoryImageWriter::write_row(std::span<const std::byte> row) { write_rows(row, 1); }

void MemoryImageWriter::write_rows(std::span<const std::byte> rows, std::size_t count) {
  if (finished_) throw std::logic_error("MemoryImageWriter: a row after finish()");
  const std::size_t row_bytes = static_cast<std::size_t>(width_) * 3 * sample_size(samples_);
  if (rows.size() != row_bytes * count) throw std::invalid_argument("MemoryImageWriter: rows of the wrong size");
  if (rows_ + static_cast<std::int64_t>(count) > height_)
    throw std::logic_error("MemoryImageWriter: more rows than the picture has");
  bytes_.insert(bytes_.end(), rows.begin(), rows.end());
  rows_ += static_cast<std::int64_t>(count);
}

void MemoryImageWriter::finish() { finished_ = true; }

double MemoryImageWriter::sample(std::size_t index) const {
  const std::size_t size = sample_size(samples_);
  if ((index + 1) * size > bytes_.size()) throw std::out_of_range("MemoryImageWriter: no such sample");
  switch (samples_) {
    case SampleType::uint8: return static_cast<double>(std::to_integer<std::uint8_t>(bytes_[index]));
    case SampleType::uint16: {
      std::uint16_t value = 0;
      std::memcpy(&value, bytes_.data() + index * 2, 2);
      return value;
    }
    case SampleType::float32: {
      float value = 0;
      std::memcpy(&value, bytes_.data() + index * 4, 4);
      return value;
    }
  }
  return 0.0;
}

}  // namespace wardtone
