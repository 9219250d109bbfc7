// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// What a picture holds, without mapping it (`wardtone info`): its header as
/// Radiance's getinfo and OpenEXR's exrheader show one, and its luminance
/// statistics as pextrem and the statistics pass see them, over the pixels
/// that carry data (DataMask) and after whatever ReaderOptions declare or
/// reduce.

#include <cstdint>
#include <string>
#include <vector>

#include "wardtone/core/adaptation.hpp"
#include "wardtone/core/view.hpp"
#include "wardtone/formats/format_table.hpp"
#include "wardtone/formats/image.hpp"
#include "wardtone/io/input_file.hpp"

namespace wardtone {

struct PictureDescription {
  std::string input;
  std::string format_title;  ///< the format row's description: "Radiance RGBE/XYZE"
  ImageInfo info;            ///< as ReaderOptions leave it
  View view;                 ///< the view the statistics take (the VIEW line, else pcond's default)
  /// cd/m² for absolute pictures, file units times to_absolute otherwise;
  /// the median included.
  LuminanceSummary luminance;
  std::vector<std::string> warnings;  ///< the reader's and the statistics pass's
};

/// Reads the picture once for the statistics (twice: the median). Throws
/// what open_image and analyse throw, the subject the input where it names
/// nothing else.
PictureDescription describe(InputFile input, const ReaderOptions& options = {});
/// The same from a path ("-" reads standard input).
PictureDescription describe(const std::string& path, const ReaderOptions& options = {});

/// "  key: value" lines under a line with the input's name, each value made
/// safe for a terminal (terminal_text).
std::string description_text(const PictureDescription& description);
/// A JSON object, or for several pictures an array of them, as indented
/// text ending in a newline. The keys are the report's where they say the
/// same (width, units, lum_mean, ...); the README lists them.
std::string description_json(const std::vector<PictureDescription>& descriptions);

}  // namespace wardtone
