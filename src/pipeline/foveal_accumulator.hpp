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
  /// visual angles; `with_pixel_luminances`: whether add_pixel_luminances
  /// will be called (its slots are made for it).
  FovealAccumulator(const ImageInfo& info, const View& view, std::int64_t rows_per_band, const char* option,
                    bool with_pixel_luminances);

  /// Row y's world luminances; called from any thread, one row at a time each.
  void add_row(std::int64_t y, std::span<const double> luminance);
  /// After a band's rows, on the calling thread: adds them in order.
  void band_done(std::int64_t first, std::int64_t rows);
  /// The means, with every cell's direction and weight 1.
  FovealImage finish() const;

  /// Row y's luminances as the statistics see them (veiled under --glare),
  /// counted in each cell by SamplePixels' bins; from any thread, as
  /// add_row. The same pass as add_row, or (--glare) the one after it.
  void add_pixel_luminances(std::int64_t y, std::span<const double> luminance);
  /// After a band's rows of add_pixel_luminances, on the calling thread, in
  /// row order.
  void pixel_luminances_done(std::int64_t first, std::int64_t rows);
  /// Every cell's counts, once their pass is over.
  SamplePixels pixels();

 private:
  FovealImage image_;
  DataMask mask_;
  View view_;
  std::int64_t rows_per_band_;
  std::vector<std::size_t> column_start_;  // the first pixel of each column, and the width
  std::vector<double> slots_;              // rows_per_band x columns x (sum, count)
  std::vector<double> sums_, counts_;      // per cell
  // Each pixel's bin (no_bin: no data), rows_per_band x width, or none.
  std::vector<std::uint16_t> pixel_bins_;
  // The counts of the cell row whose rows are being added: columns x bins.
  std::vector<std::uint32_t> cell_row_counts_;
  std::vector<std::uint64_t> cell_row_used_;  // per column, a bit for each bin counted
  std::int64_t cell_row_ = 0;
  SamplePixels pixels_;  // the cell rows before it
  void finish_cell_row();
};

}  // namespace wardtone::detail
