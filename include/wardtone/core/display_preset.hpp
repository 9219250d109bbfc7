// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The displays a picture can be made for (--display NAME): primaries,
/// transfer function and the display luminances Ward's factor aims at, each
/// written once here. Any of them can be overruled by its own option.

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "wardtone/core/color.hpp"
#include "wardtone/core/display.hpp"

namespace wardtone {

struct DisplayPreset {
  std::string_view name;  ///< "bt2100-pq": the --display value and the report's display
  std::string_view help;  ///< one line for --help
  Primaries primaries;
  TransferFunction::Kind transfer = TransferFunction::Kind::srgb;
  double ldmax = 100.0;  ///< cd/m²; PQ and HLG are written for it
  std::optional<double> lda;  ///< cd/m²; unset: Ldmax / 2, the method's default, whatever Ldmax becomes
  int bits = 8;          ///< the depth its codes need unless --bits says otherwise
};

/// Every preset, srgb (the library's defaults) first.
std::span<const DisplayPreset> display_presets();
/// The preset of that name, or nullptr.
const DisplayPreset* find_display_preset(std::string_view name);
/// "srgb, display-p3, bt2100-pq, bt2100-hlg or bt2020-linear".
std::string display_preset_names();

}  // namespace wardtone
