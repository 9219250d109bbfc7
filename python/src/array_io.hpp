// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// numpy buffers as the library's readers and writers: the library streams
/// rows, so an array is read in place row by row and the display codes are
/// written straight into the result array, with no copy of either whole.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "wardtone/formats/image.hpp"

namespace wardtone::python {

/// Rows of a C-contiguous H×W×3 float64 buffer, rounded to float as every
/// reader delivers them (float32 buffers go through MemoryImageReader).
class Float64RowsReader final : public ImageReader {
 public:
  Float64RowsReader(ImageInfo info, const double* pixels) : info_(std::move(info)), pixels_(pixels) {}
  const ImageInfo& info() const override { return info_; }
  void read_row(std::span<float> row) override;
  void restart() override { next_row_ = 0; }

 private:
  ImageInfo info_;
  const double* pixels_;
  std::int64_t next_row_ = 0;
};

/// Writes the rows into a buffer of height × width × 3 samples that the
/// caller owns (the result array).
class BufferWriter final : public ImageWriter {
 public:
  BufferWriter(SampleType samples, void* buffer, std::size_t row_bytes, std::int64_t height)
      : samples_(samples), buffer_(static_cast<std::byte*>(buffer)), row_bytes_(row_bytes), height_(height) {}
  SampleType sample_type() const override { return samples_; }
  void write_row(std::span<const std::byte> row) override;
  void finish() override {}

 private:
  SampleType samples_;
  std::byte* buffer_;
  std::size_t row_bytes_;
  std::int64_t height_;
  std::int64_t rows_ = 0;
};

}  // namespace wardtone::python
