// SPDX-License-Identifier: MIT
// The benchmarks' pictures: the project's sample room (sample/daylit_room.hdr,
// 0.1 to 10^5 cd/m²) repeated to any size. Plain repetition would let
// run-length and deflate coders find every row again one tile to the left,
// which no real picture allows, so each tile gets its own exposure and
// mirroring and every pixel a grain hashed from its absolute position.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "wardtone/formats/image.hpp"

namespace wardtone::bench {

// A whole number of `text` in low..high, or -1: the generators' arguments.
std::int64_t whole_argument(std::string_view text, std::int64_t low, std::int64_t high);

// Where the build found the sample (a compile definition), for the default.
std::string default_sample_path();

class TiledScene {
 public:
  // Reads the whole sample: it is small (384 x 256), unlike what is made from it.
  explicit TiledScene(const std::string& sample_path = default_sample_path());

  // The sample's header facts: Radiance RGBE primaries and units, so that
  // stored value * 179 = cd/m².
  const ImageInfo& info() const { return info_; }

  // Row y of a picture row.size() / 3 pixels wide, as stored values. Rows can
  // be asked for in any order (PFM is written bottom to top).
  void fill_row(std::int64_t y, std::span<float> row) const;

 private:
  ImageInfo info_;
  std::int64_t tile_width_ = 0;
  std::int64_t tile_height_ = 0;
  std::vector<float> tile_;  // tile_height_ rows of tile_width_ * 3 floats
};

}  // namespace wardtone::bench
