// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// A measured display, described by its ICC profile (--icc): what the
/// mapping takes from it. The codes themselves come from Little CMS.

#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "wardtone/core/color.hpp"

namespace wardtone {

/// How display colours reach the device (--intent).
enum class IccIntent {
  relative,  ///< media-relative colorimetric: the picture's white becomes the display's white
  absolute,  ///< absolute colorimetric: the picture's white stays D65, shown as the display renders D65
};

struct IccDisplay {
  std::string description;               ///< the profile's description tag, or ""
  Chromaticity white;                    ///< the display's own white (before any adaptation to D50)
  std::optional<double> luminance;       ///< the luminance tag ('lumi'), cd/m², when present
};

/// Reads an RGB display profile. Throws CorruptInput naming `subject` when
/// Little CMS cannot read it, Unsupported when it is not an RGB profile that
/// can take colours from the PCS.
IccDisplay describe_icc_profile(std::span<const std::uint8_t> profile, const std::string& subject);

/// The linear space wardtone hands to Little CMS: BT.2020 primaries (wide
/// enough for any monitor) with the display's white for the relative intent,
/// D65 for the absolute one.
Primaries icc_working_primaries(const IccDisplay& display, IccIntent intent);

}  // namespace wardtone
