// SPDX-License-Identifier: MIT
#include "wardtone/core/display_preset.hpp"

#include <array>

namespace wardtone {
namespace {

using Kind = TransferFunction::Kind;

// HDR displays adapt the viewer to BT.2408's reference white of 203 cd/m²
// rather than to half the peak; Lda is half of it, as the SDR default is
// half of a 100 cd/m² white, so that a 100 cd/m² scene is shown at its own
// luminance (m = 1), and it stays there when --ldmax changes the peak. SDR
// displays keep the method's Ldmax / 2. 16 bits where PQ, HLG or linear
// codes would band at 8.
constexpr std::array<DisplayPreset, 5> presets{{
    {"srgb", "sRGB / BT.709 primaries, the sRGB curve, 100 cd/m2", srgb_primaries, Kind::srgb, 100.0, std::nullopt, 8},
    {"display-p3", "Display P3 (P3 primaries, D65), the sRGB curve, 100 cd/m2", display_p3_primaries, Kind::srgb,
     100.0, std::nullopt, 8},
    {"bt2100-pq", "BT.2100 PQ: BT.2020 primaries, absolute PQ codes, peak 1000 cd/m2", bt2020_primaries, Kind::pq,
     1000.0, 101.5, 16},
    {"bt2100-hlg", "BT.2100 HLG: BT.2020 primaries, HLG for a nominal peak of 1000 cd/m2", bt2020_primaries,
     Kind::hlg, 1000.0, 101.5, 16},
    {"bt2020-linear", "BT.2020 primaries, linear codes (1 = Ldmax), 100 cd/m2", bt2020_primaries, Kind::linear, 100.0,
     std::nullopt, 16},
}};

}  // namespace

std::span<const DisplayPreset> display_presets() { return presets; }

const DisplayPreset* find_display_preset(std::string_view name) {
  for (const DisplayPreset& preset : presets)
    if (preset.name == name) return &preset;
  return nullptr;
}

std::string display_preset_names() {
  std::string text;
  for (std::size_t i = 0; i < presets.size(); ++i) {
    if (i > 0) text += i + 1 == presets.size() ? " or " : ", ";
    text += presets[i].name;
  }
  return text;
}

}  // namespace wardtone
