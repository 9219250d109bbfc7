// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "wardtone/core/adaptation.hpp"
#include "wardtone/core/display.hpp"
#include "wardtone/core/ferwerda.hpp"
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

// The operator that sets the scale factor (METHOD.md §1).
enum class Method {
  ward,      // Ward 1994: Blackwell thresholds matched, n = m / Ldmax
  mean,      // mean-value mapping: n = 1 / (2 Lwa), the adaptation at half range
  ferwerda,  // Ferwerda et al. 1996: cones as Ward with their own TVI, plus an achromatic rod term
};

std::string to_string(Method method);                    // "ward", "mean", "ferwerda"
std::optional<Method> parse_method(std::string_view name);  // the inverse; nullopt for anything else

struct ToneMapSettings {
  Method method = Method::ward;
  double ldmax = 100.0;
  std::optional<double> lda;  // Ldmax / 2 when unset
  AdaptationSettings adaptation;
  double scale = 1.0;         // multiplies file values on their way to cd/m²
  std::optional<Calibration> calibration;  // sets the scale instead (an extra pass)
  Gaze gaze;                  // fixation points narrow the adaptation to the fovea
  DisplayEncoding encoding;
};

// The first pass: statistics, adaptation and the method's factors.
// Whatever the method, Ld = m * Lw for the colour term and n = m / Ldmax:
// Ward's m, Ldmax / (2 Lwa) for mean, mp for ferwerda (whose rods add
// ferwerda->k * ferwerda->ms * Lscot / Ldmax to every channel on top).
struct Analysis {
  Method method = Method::ward;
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
  // Method ferwerda only. lwa_scotopic is the statistic that --adapt chose,
  // taken over the same pixels of the scotopic luminance (rods adapt to what
  // they see); for a fixed Lwa it is Lwa times the area's scotopic-to-
  // photopic ratio of means (1 when that is undefined).
  std::optional<FerwerdaFactors> ferwerda;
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

// (file primaries -> CIE XYZ, the file's own white) * diag(to_absolute):
// stored values to absolute XYZ, Y in cd/m². Not adapted to any white,
// because scotopic luminance belongs to the light, not to the observer.
Mat3 absolute_xyz_matrix(const ImageInfo& info);

// The rods' display term of the analysis (k * ms / Ldmax times the
// pixel's scotopic luminance); nullopt unless the method is ferwerda with
// k > 0, so that the other methods keep the plain display path.
std::optional<ScotopicTerm> scotopic_term(const Analysis& analysis);

}  // namespace wardtone
