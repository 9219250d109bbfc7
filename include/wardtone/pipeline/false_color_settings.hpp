// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// What a false-colour output is asked for (ConvertRequest::falsecolor).

#include <cstdint>
#include <optional>
#include <utility>

namespace wardtone {

/// How luminance runs along the colour scale (Radiance falsecolor: -log or linear).
enum class FalseColorScale { logarithmic, linear };

/// Where the legend goes (Radiance falsecolor puts it at the left; a report
/// page wants it under or beside the picture).
enum class LegendPlacement { bottom, right, none };

inline constexpr int default_legend_steps = 8;  ///< Radiance falsecolor's -n default
inline constexpr int max_legend_steps = 100;
inline constexpr int max_contours = 100;

struct FalseColorSettings {
  /// cd/m², 0 < min < max (0 <= min for a linear scale); from the picture
  /// when unset (docs/METHOD.md §6).
  std::optional<std::pair<double, double>> range;
  /// Contour lines on the legend's inner values, 0 .. max_contours: without
  /// `steps`, the legend then has at most contours + 1 intervals.
  int contours = 0;
  /// The most legend intervals, 1 .. max_legend_steps; unset:
  /// default_legend_steps, or contours + 1 with contours.
  std::optional<int> steps;
  FalseColorScale scale = FalseColorScale::logarithmic;
  LegendPlacement legend = LegendPlacement::bottom;
  /// The legend's height (bottom) or width (right) in pixels; unset: it
  /// grows with the picture.
  std::optional<std::int64_t> legend_size;
};

}  // namespace wardtone
