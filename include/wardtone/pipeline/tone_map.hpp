// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "wardtone/core/adaptation.hpp"
#include "wardtone/core/display.hpp"
#include "wardtone/core/view.hpp"
#include "wardtone/formats/image.hpp"
#include "wardtone/pipeline/adaptation_area.hpp"
#include "wardtone/pipeline/row_observer.hpp"

namespace wardtone {

// A luminance-meter reading: the mean luminance of `region` is `luminance`.
struct Calibration {
  Region region;
  double luminance = 0.0;  // cd/m²
};

struct ToneMapSettings {
  double ldmax = 100.0;
  std::optional<double> lda;  // Ldmax / 2 when unset
  AdaptationSettings adaptation;
  double scale = 1.0;         // multiplies file values on their way to cd/m²
  std::optional<Calibration> calibration;  // sets the scale instead (an extra pass)
  Gaze gaze;                  // fixation points narrow the adaptation to the fovea
  DisplayEncoding encoding;
};

// The first pass: statistics, adaptation and Ward's factors.
struct Analysis {
  ImageInfo info;              // with to_absolute including the scale
  double scale = 1.0;          // the scale used: --scale, or the calibration's
  LuminanceSummary luminance;
  double lwa = 0.0;
  double ldmax = 100.0;
  double lda = 50.0;
  double m = 1.0;
  double n = 0.01;
  std::vector<std::string> warnings;  // the reader's and the analysis's
  View view;                          // the view used for visual angles
  std::int64_t fovea_pixels = 0;      // pixels in the foveal discs, with fixation points
  std::vector<double> fixation_lwa;   // with several points, the adaptation of each alone
};

// Reads the picture once (twice for the median) and restarts the reader.
Analysis analyse(ImageReader& reader, const ToneMapSettings& settings);

struct RenderResult {
  std::int64_t clipped_pixels = 0;  // a channel above 1 before clipping
};

// The second pass: maps every row and hands it to the writer, then finishes it.
// Integer writers get display codes; float writers get linear display values
// in sRGB primaries (1 = Ldmax), unclipped.
// Observers see each row after the writer.
RenderResult render(ImageReader& reader, const Analysis& analysis, const DisplayEncoding& encoding,
                    ImageWriter& writer, std::span<RowObserver* const> observers = {});

// The luminance weights that take stored values to cd/m² (weights . stored).
Vec3 absolute_luminance_weights(const ImageInfo& info);

// n * (file primaries -> sRGB, Bradford white) * diag(to_absolute).
Mat3 display_matrix(const ImageInfo& info, double n);

}  // namespace wardtone
