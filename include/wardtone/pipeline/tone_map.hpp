// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The two passes over a picture: analyse() measures it and returns its
/// Mapping; render() maps every row with that Mapping into a writer.

#include <cstdint>
#include <span>

#include "wardtone/formats/image.hpp"
#include "wardtone/pipeline/mapping.hpp"
#include "wardtone/pipeline/row_observer.hpp"

namespace wardtone {

/// The first pass: statistics, adaptation and the operator's factors.
/// Reads the picture once (twice for the median, once more for a
/// calibration) and restarts the reader. Throws InvalidSetting for settings
/// that cannot apply (an unknown method, a region outside the picture),
/// CorruptInput when no pixel can be adapted to, and the reader's errors.
Mapping analyse(ImageReader& reader, const ToneMapSettings& settings);

struct RenderResult {
  std::int64_t clipped_pixels = 0;  ///< shown darker than asked: above the peak (clipped_high)
};

/// The second pass: maps every row and hands it to the writer, then finishes
/// it. Integer writers get display codes in mapping.encoding; float writers
/// get linear display values in sRGB primaries (1 = Ldmax), unclipped.
/// Observers see each row after the writer.
RenderResult render(ImageReader& reader, const Mapping& mapping, ImageWriter& writer,
                    std::span<RowObserver* const> observers = {});

}  // namespace wardtone
