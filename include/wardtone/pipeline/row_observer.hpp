// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <span>

namespace wardtone {

/// One row of the rendering pass, as extra outputs need it: what the world
/// shows (luminance) next to what the display shows (codes).
struct RenderedRow {
  std::int64_t y = 0;
  std::span<const float> stored;            ///< width * 3 file values (file primaries, file units)
  std::span<const double> luminance;        ///< width world luminances, cd/m²
  std::span<const float> display_linear;    ///< width * 3 linear display values in the display primaries, unclipped (1 = Ldmax)
  std::span<const std::uint16_t> codes;     ///< width * 3 display codes as quantised (0 .. 2^bits - 1)
};

/// Extra outputs that ride along the rendering pass (visibility map, false
/// colour, report figures): each sees every row once, top to bottom, so none
/// needs the picture in memory.
class RowObserver {
 public:
  virtual ~RowObserver() = default;
  virtual void observe(const RenderedRow& row) = 0;
  /// False for an observer that reads only `stored`: when no observer needs
  /// more, the pass maps rows as it does without observers (no luminance,
  /// linear or 16-bit rows) and hands over rows holding `stored` alone.
  virtual bool needs_display_rows() const { return true; }
  /// False for an observer that reads `stored` and `luminance` alone: when
  /// no observer needs more, `display_linear` and `codes` stay empty and
  /// the pass keeps no rows of them (on a very wide picture, 18 bytes a
  /// pixel of a band that is one row).
  virtual bool needs_display_codes() const { return true; }
  /// After the last row; outputs complete themselves here.
  virtual void finish() = 0;
};

}  // namespace wardtone
