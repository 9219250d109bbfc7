// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// Pictures in memory: a reader over float RGB rows that are already there
/// (a renderer's buffer, a numpy array) and a writer that keeps the display
/// codes, so that mapping a buffer needs no file and no subclass:
///
///     wardtone::MemoryImageReader reader(info, pixels);   // cd/m² with info.to_absolute
///     wardtone::Mapping mapping = wardtone::analyse(reader, {});
///     wardtone::MemoryImageWriter codes(SampleType::uint8, info.width, info.height);
///     wardtone::render(reader, mapping, codes);
///     // codes.bytes(): width × height × 3 sRGB codes, rows top to bottom

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "wardtone/formats/image.hpp"

namespace wardtone {

/// An ImageReader over interleaved RGB floats held by the caller, rows top
/// to bottom, in the units and primaries that `info` states (to_absolute
/// takes them to absolute values; 1 for a buffer in cd/m² with sRGB/Rec. 709
/// primaries). A span is borrowed (it must outlive the reader); a vector is
/// kept.
class MemoryImageReader final : public ImageReader {
 public:
  /// Throws std::invalid_argument unless pixels.size() == width × height × 3
  /// and the size is positive.
  MemoryImageReader(ImageInfo info, std::span<const float> pixels);
  MemoryImageReader(ImageInfo info, std::vector<float> pixels);
  MemoryImageReader(const MemoryImageReader&) = delete;
  MemoryImageReader& operator=(const MemoryImageReader&) = delete;
  MemoryImageReader(MemoryImageReader&&) noexcept = default;

  const ImageInfo& info() const override { return info_; }
  void read_row(std::span<float> row) override;
  void read_rows(std::span<float> rows) override;
  void restart() override;
  /// Passes begun, counting the first: analyse() makes one or two, render() one.
  int passes_started() const { return passes_; }

 private:
  void check_size() const;

  ImageInfo info_;
  std::vector<float> owned_;
  std::span<const float> pixels_;
  std::size_t next_row_ = 0;
  int passes_ = 1;
};

/// An ImageWriter that keeps every row: display codes (uint8 or uint16, host
/// byte order) or linear display floats, as `samples` asks.
class MemoryImageWriter final : public ImageWriter {
 public:
  MemoryImageWriter(SampleType samples, std::int64_t width, std::int64_t height);

  SampleType sample_type() const override { return samples_; }
  /// Throws std::invalid_argument for a row of the wrong size,
  /// std::logic_error past the last row or after finish().
  void write_row(std::span<const std::byte> row) override;
  void write_rows(std::span<const std::byte> rows, std::size_t count) override;
  void finish() override;

  bool finished() const { return finished_; }
  std::int64_t rows_written() const { return rows_; }
  /// Everything written, rows one after another.
  std::span<const std::byte> bytes() const { return bytes_; }
  /// Sample `index` (row-major, channel-interleaved) as a number.
  double sample(std::size_t index) const;

 private:
  SampleType samples_;
  std::int64_t width_, height_;
  std::int64_t rows_ = 0;
  bool finished_ = false;
  std::vector<std::byte> bytes_;
};

/// Bytes per sample of a SampleType.
std::size_t sample_size(SampleType samples);

}  // namespace wardtone
