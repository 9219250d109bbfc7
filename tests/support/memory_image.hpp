// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <vector>

#include "wardtone/formats/image.hpp"

namespace wardtone::testing {

// An ImageReader over rows held in memory, counting the passes made over it.
class MemoryImageReader : public ImageReader {
 public:
  MemoryImageReader(ImageInfo info, std::vector<float> pixels);
  const ImageInfo& info() const override { return info_; }
  void read_row(std::span<float> row) override;
  void restart() override;
  int passes_started() const { return passes_; }

 private:
  ImageInfo info_;
  std::vector<float> pixels_;
  std::int64_t next_row_ = 0;
  int passes_ = 1;
};

// An ImageWriter that keeps every row it is given.
class CapturingWriter : public ImageWriter {
 public:
  explicit CapturingWriter(SampleType type) : type_(type) {}
  SampleType sample_type() const override { return type_; }
  void write_row(std::span<const std::byte> row) override { rows.emplace_back(row.begin(), row.end()); }
  void finish() override { finished = true; }

  std::vector<std::uint16_t> codes(std::size_t row) const;  // the row's samples as numbers

  std::vector<std::vector<std::byte>> rows;
  bool finished = false;

 private:
  SampleType type_;
};

// Radiance-like picture info: default primaries, 179 lm/W, no exposure.
ImageInfo radiance_like_info(std::int64_t width, std::int64_t height);

}  // namespace wardtone::testing
