// SPDX-License-Identifier: MIT
// Internal: the foveal image gathered while a pass streams the rows. Each
// row's sums go to its own slot of the band (threads write different
// slots), and the band's slots are added in row order, so the cells come
// out the same for any thread count.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "wardtone/formats/image.hpp"
#include "wardtone/pipeline/data_mask.hpp"
#include "wardtone/pipeline/foveal_image.hpp"

namespace wardtone::detail {

class FovealAccumulator {
 public:
  /// `rows_per_band`: the pass's band height (the slots it keeps);
  /// `option`: what asked for the samples, the subject of a view without
  /// visual angles.
  FovealAccumulator(const ImageInfo& info, const View& view, std::int64_t rows_per_band, const char* option);

  /// Row y's world luminances; called from any thread, one row at a time each.
  void add_row(std::int64_t y, std::span<const double> luminance);
  /// After a band's rows, on the calling thread: adds them in order.
  void band_done(std::int64_t first, std::int64_t rows);
  /// The means, with every cell's direction and weight 1.
  FovealImage finish() const;

 private:
  FovealImage image_;
  DataMask mask_;
  View view_;
  std::int64_t rows_per_band_;
  std::vector<std::size_t> column_start_;  // the first pixel of each column, and the width
  std::vector<double> slots_;              // rows_per_band x columns x (sum, count)
  std::vector<double> sums_, counts_;      // per cell
};

}  // namespace wardtone::detail
