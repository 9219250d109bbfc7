// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The foveal image (METHOD.md §10.1): the picture reduced to cells about
/// one degree of visual angle across, each the mean luminance of the pixels
/// in it that hold data. The histogram operator's curve and the veiling
/// glare are computed on it, never on the full picture.

#include <cstdint>
#include <span>
#include <vector>

#include "wardtone/core/color.hpp"
#include "wardtone/core/fovea.hpp"
#include "wardtone/core/histogram.hpp"
#include "wardtone/core/view.hpp"

namespace wardtone {

struct FovealImage {
  std::int64_t width = 0, height = 0;    ///< the picture's size, pixels
  std::int64_t columns = 0, rows = 0;    ///< the cells'
  std::vector<double> luminance{};       ///< per cell, row by row, cd/m²; NaN where no pixel holds data
  std::vector<Vec3> directions{};        ///< each cell centre's unit ray; zero where it has none
  std::vector<double> weights{};         ///< each cell's weight in the histogram (--fixation-weight)
  std::vector<double> veil{};            ///< per cell with --glare, cd/m²; empty without
  /// Where each cell's pixels lie, as the statistics see them (veiled
  /// under --glare), for the histogram's ceiling; empty where the operator
  /// takes no curve.
  SamplePixels pixels{};

  /// What the eye sees of each cell: 0.92 of its own luminance plus the
  /// veil with --glare, the luminance itself without.
  std::vector<double> seen() const;
  /// The veil at display pixel (x, y), bilinear between the centres of the
  /// cells that have a direction; 0 without --glare.
  double veil_at(double x, double y) const;
  /// One value per cell (`per_cell`) at display pixel (x, y), bilinear
  /// between the centres of the cells that have a direction and a value
  /// (not NaN); 0 where none.
  double interpolate(std::span<const double> per_cell, double x, double y) const;
  /// The veil along row y, one value per pixel.
  void veil_row(std::int64_t y, std::span<double> out) const;
  /// The cell holding pixel (x, y).
  std::size_t cell_of(std::int64_t x, std::int64_t y) const;
};

/// The cells a view is cut into: its angles over foveal_sample_degrees,
/// each at least 1 and at most the pixels. Throws InvalidSetting (subject
/// `option`) for a parallel view, which has no visual angles.
std::pair<std::int64_t, std::int64_t> foveal_grid(const View& view, std::int64_t width, std::int64_t height,
                                                  const char* option);

/// The weights of --fixation-weight: the cells whose centre lies within
/// fovea_degrees / 2 of a fixation point, or that hold one, share `weight`
/// of the total, the others the rest; all 1 without points.
void weight_fixations(FovealImage& image, const View& view, const std::vector<FixationPoint>& points,
                      double fovea_degrees, double weight);

/// The veil of every cell (glare_veil); keeps the image's luminance as it is.
void add_glare(FovealImage& image);

}  // namespace wardtone
