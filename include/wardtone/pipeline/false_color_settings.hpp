// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// What a false-colour output is asked for (ConvertRequest::falsecolor).

#include <optional>
#include <utility>

namespace wardtone {

struct FalseColorSettings {
  /// cd/m², 0 < min < max; from the picture when unset (docs/METHOD.md §6).
  std::optional<std::pair<double, double>> range;
  int contours = 0;  ///< iso-luminance lines, 0 .. max_contours
};

inline constexpr int max_contours = 100;

}  // namespace wardtone
