// SPDX-License-Identifier: MIT
// Internal: the loss of acuity of --acuity (METHOD.md §10.4) as a reader
// over the picture, so that the rendering pass maps the blurred rows as it
// maps any other and the picture still streams: a pyramid of 2×2 box means
// is kept for three strips of rows at a time, and each pixel is read from
// it at the level its foveal cell's adaptation resolves, interpolated
// between levels and between blocks (the mip-map lookup of Ward Larson et
// al. 1997, §5.3, done strip by strip rather than on a whole picture).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "wardtone/formats/image.hpp"
#include "wardtone/pipeline/data_mask.hpp"
#include "wardtone/pipeline/mapping.hpp"

namespace wardtone::detail {

class AcuityFilter final : public ImageReader {
 public:
  /// The coarsest level: blocks of 2^6 = 64 pixels, what 0.0001 cd/m²
  /// leaves of a picture at 240 pixels per degree.
  static constexpr int max_level = 6;

  /// `mapping` must hold its foveal samples (analyse() gathers them under
  /// --acuity); throws InvalidSetting("--acuity") otherwise.
  AcuityFilter(ImageReader& inner, const Mapping& mapping);

  const ImageInfo& info() const override { return inner_.info(); }
  void read_row(std::span<float> row) override { read_rows(row); }
  void read_rows(std::span<float> rows) override;
  void restart() override;

  /// The picture's resolution the blur is judged by, pixels per degree.
  double resolution() const { return pixels_per_degree_; }

 private:
  struct Strip {
    std::int64_t first = 0, rows = 0;
    std::vector<float> pixels;  // rows × width × 3, as read
    std::vector<float> valid;   // rows × width: 1 where the pixel holds data and is finite
    // Per level 1..max_level: each block's mean of its valid pixels (3 a
    // block; sums while the levels are built) and how many there were.
    std::array<std::vector<float>, max_level> means, counts;
  };
  // One level's two block rows about an output row, and where between them
  // it lies: what every pixel of the row shares.
  struct LevelRows {
    const float *means[2] = {nullptr, nullptr}, *counts[2] = {nullptr, nullptr};
    double below = 0.0;  // the share of the lower block row
    std::int64_t columns = 0;
  };

  void load(std::int64_t strip);
  const Strip& strip_of_row(std::int64_t y) const { return strips_[static_cast<std::size_t>((y / strip_rows_) % 3)]; }
  LevelRows level_rows(int level, std::int64_t y) const;
  // The mean of a level at column x of the row, bilinear between the block
  // centres that hold data; false where none does.
  static bool sample(const LevelRows& rows, int level, std::int64_t x, float* out);
  void filter_row(std::int64_t y, std::span<float> out) const;

  ImageReader& inner_;
  std::int64_t width_ = 0, height_ = 0;
  std::int64_t strip_rows_ = 0;  // 2^max_level, or the picture's height if less
  const FovealImage* foveal_ = nullptr;
  std::vector<double> cell_levels_;  // the blur level of each foveal cell
  DataMask mask_;
  double pixels_per_degree_ = 0.0;
  std::array<Strip, 3> strips_{};
  std::int64_t loaded_ = -1;  // the last strip read
  std::int64_t next_row_ = 0;
};

}  // namespace wardtone::detail
