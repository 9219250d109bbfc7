// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// A picture's statistics gathered block by block, wherever the blocks are
/// (threads, Dask workers on other machines), merged in any grouping, and
/// turned into the same Mapping that analyse() makes of the whole picture.
///
/// Exactness: every count and histogram merges in integers; the two
/// floating-point sums (of luminances and of their logarithms) are kept per
/// block row, keyed by (row, first column), and added up only in mapping(),
/// in row order, then column order. Merging is therefore a union, and the
/// result has the same bits whichever way the blocks were grouped. When each
/// block spans whole rows, that order is analyse()'s own, and so the Mapping
/// (and every output byte) equals the command line's.

#include <cstdint>
#include <map>
#include <set>
#include <span>
#include <utility>
#include <vector>

#include "wardtone/core/adaptation.hpp"
#include "wardtone/formats/image.hpp"
#include "wardtone/pipeline/mapping.hpp"

namespace wardtone {

class BlockStatistics {
 public:
  /// Empty statistics of a picture that `info` describes. Throws what
  /// analyse() throws for settings that cannot apply, and Unsupported for
  /// what needs a pass of its own or a statistic per point: --calibrate,
  /// several fixation points, and methods that need the rods' statistic.
  /// --adapt median takes a second pass over the same blocks (second_pass).
  BlockStatistics(const ImageInfo& info, const ToneMapSettings& settings);

  /// Adds the rows [y, y + rows) of the columns [x, x + width), where
  /// `pixels` holds rows × width × 3 stored values, one row after another.
  /// Throws std::invalid_argument for a block outside the picture, of the
  /// wrong size, or over rows already added.
  void add_block(std::int64_t x, std::int64_t y, std::int64_t width, std::span<const float> pixels);

  /// Adds another's blocks. Throws std::invalid_argument when the pictures'
  /// sizes differ or the two share a block row.
  void merge(const BlockStatistics& other);

  /// Whether mapping() needs a second pass first (--adapt median).
  bool needs_second_pass() const;
  /// Empty statistics of the second pass, framed by these (the whole
  /// picture's first pass, merged): add the same blocks to copies of it,
  /// merge those, and take mapping() of the result. Throws std::logic_error
  /// unless the first pass covers the picture.
  BlockStatistics second_pass() const;
  bool in_second_pass() const { return second_; }

  /// Pixels in the blocks so far (of the first pass).
  std::int64_t pixels() const { return pixels_; }
  const ImageInfo& info() const { return info_; }
  const ToneMapSettings& settings() const { return settings_; }

  /// The Mapping, as analyse() would make it. Throws std::logic_error
  /// unless the blocks cover the picture, and what analyse() throws for
  /// statistics that give no mapping.
  Mapping mapping() const;

  /// The state as bytes (host byte order), and statistics rebuilt from them
  /// under the same info and settings; from_bytes throws
  /// std::invalid_argument for bytes that are not such a state.
  std::vector<std::uint8_t> to_bytes() const;
  static BlockStatistics from_bytes(const ImageInfo& info, const ToneMapSettings& settings,
                                    std::span<const std::uint8_t> bytes);

 private:
  void add_second_pass_block(std::int64_t x, std::int64_t y, std::int64_t width, std::int64_t rows,
                             std::span<const float> pixels);

  ImageInfo info_;
  ToneMapSettings settings_;
  Mapping start_;                 ///< what analysis_steps::begin made
  AdaptationSettings area_;       ///< the resolved adaptation area
  Vec3 weights_{};                ///< stored values to cd/m²
  LuminanceStatistics counts_;    ///< the order-free part; its sums stay 0
  std::map<std::pair<std::int64_t, std::int64_t>, RowTotals> totals_;  ///< by (row, first column)
  std::int64_t pixels_ = 0;
  bool second_ = false;         ///< a second pass's statistics
  bool second_counts_ = false;  ///< that pass counts (the area holds pixels)
  std::set<std::pair<std::int64_t, std::int64_t>> second_rows_;  ///< block rows of the second pass, as totals_
  std::int64_t second_pixels_ = 0;
};

}  // namespace wardtone
