// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The mapping: the one value that says how a picture's stored values become
/// display values. analyse() makes it; the rendering pass, thumbnails,
/// visibility, false colour's companions, the HTML page, the report and every
/// writer's metadata take it and nothing else, so none can disagree.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "wardtone/core/adaptation.hpp"
#include "wardtone/core/color.hpp"
#include "wardtone/core/display.hpp"
#include "wardtone/core/histogram.hpp"
#include "wardtone/core/view.hpp"
#include "wardtone/formats/image.hpp"
#include "wardtone/operators/tone_operator.hpp"
#include "wardtone/pipeline/adaptation_area.hpp"
#include "wardtone/pipeline/foveal_image.hpp"

namespace wardtone {

/// A luminance-meter reading: the mean luminance of `region` is `luminance`.
struct Calibration {
  Region region;
  double luminance = 0.0;  ///< cd/m²
};

/// The visibility-matching settings (METHOD.md §10): the histogram
/// operator's and the veiling glare, which every method takes.
struct VisibilitySettings {
  Ceiling ceiling = Ceiling::human;   ///< --ceiling
  std::optional<double> ldmin;        ///< --ldmin, cd/m²; Ldmax / 100 when unset
  bool glare = false;                 ///< --glare: the veil of bright samples, added before the mapping
  std::optional<double> fixation_weight;  ///< --fixation-weight: the histogram's share from the fixation discs
  bool mesopic_colour = false;        ///< --mesopic-colour: colour fades toward the rods' grey in dim light
  bool acuity = false;                ///< --acuity: detail finer than the eye resolves in dim light is blurred
};

/// What the user asks of a mapping. Defaults are the method's own.
struct ToneMapSettings {
  std::string method = "ward";  ///< a ToneOperator's name (tone_operators())
  double ldmax = 100.0;         ///< display maximum luminance, cd/m²
  std::optional<double> lda;    ///< display adaptation, cd/m²; Ldmax / 2 when unset
  AdaptationSettings adaptation;
  std::optional<double> scale;             ///< file value × scale = cd/m²; unset: not given (1)
  std::optional<Calibration> calibration;  ///< sets the scale instead (an extra pass)
  Gaze gaze;                               ///< fixation points narrow the adaptation to the fovea
  DisplayEncoding encoding;                ///< transfer, bits and clipping of the display codes
  VisibilitySettings visibility{};         ///< the histogram operator and glare
  /// The command line without --clip: the operator's mapping chooses the
  /// clipping (OperatorFactors::clip) over encoding.clip.
  bool clip_by_method = false;
};

/// Radiance's luminous efficacy of its RGB radiance, lm/W.
inline constexpr double radiance_efficacy = 179.0;

/// The result of the statistics pass: what was measured and what the
/// operator made of it. Display value of a stored pixel p:
/// to_display · p + scotopic->display_value(p) on every channel, then
/// clipping and the encoding.
struct Mapping {
  ToneMapSettings settings;  ///< as asked; settings.encoding is `encoding`
  const ToneOperator* tone_operator = nullptr;

  /// What was measured.
  ImageInfo info;      ///< with to_absolute including the scale
  double scale = 1.0;  ///< the scale used: --scale, or the calibration's
  LuminanceSummary luminance;                    ///< the adaptation area's photopic statistics
  std::optional<LuminanceSummary> scotopic_luminance;  ///< the same pixels' scotopic ones, when the operator asks
  std::vector<std::string> warnings;             ///< the reader's and the analysis's
  View view;                                     ///< the view used for visual angles
  std::int64_t fovea_pixels = 0;                 ///< pixels in the foveal discs, with fixation points
  std::vector<double> fixation_lwa;              ///< with several points, the adaptation of each alone
  /// The foveal samples, when the operator or --glare needs them (with the
  /// veil under --glare). Shared: every copy of the mapping sees the same.
  std::shared_ptr<const FovealImage> foveal{};

  /// What the operator made of it.
  double lwa = 0.0;     ///< world adaptation, cd/m²
  std::optional<double> lwa_scotopic;  ///< the rods' adaptation, scotopic cd/m², when the operator asks
  double ldmax = 100.0; ///< display maximum, cd/m²
  double lda = 50.0;    ///< display adaptation, cd/m²
  double m = 1.0;       ///< Ld = m · Lw for the colour term
  double n = 0.01;      ///< m / Ldmax: display input per cd/m²
  std::vector<NamedFactor> factors;  ///< the operator's own, for the report
  Mat3 to_display{};                 ///< stored values to linear display RGB (encoding.primaries, 1 = Ldmax)
  std::optional<ScotopicTerm> scotopic;  ///< the rods' achromatic term, when the operator has one
  /// The operator's tone curve on luminance (histogram), when it compressed
  /// the picture's range: a pixel at Lw is scaled by curve(Lw) / (Lw · m)
  /// before to_display, which keeps its colour ratios.
  std::optional<ToneCurve> curve{};
  double ldmin = 1.0;   ///< the display's lowest luminance, for a curve, cd/m²
  DisplayEncoding encoding;  ///< settings.encoding with the transfer's peak set to Ldmax

  /// The operator's name: "ward".
  std::string_view method() const { return tone_operator ? tone_operator->name() : std::string_view{}; }
  /// One of `factors` by name.
  std::optional<double> factor(std::string_view name) const;
  /// EXPOSURE of a Radiance output: its tools divide by EXPOSURE to recover
  /// the radiance, and the output holds n · 179 · radiance.
  double radiance_exposure() const { return radiance_efficacy * n; }
  /// One line that names the mapping, for metadata and reports:
  /// "Ward contrast-based scale factor: Lwa=... (mean), Ldmax=..., ...".
  std::string description() const;
  /// Key/value pairs for formats with named fields (OpenEXR attributes).
  std::vector<std::pair<std::string, std::string>> attributes() const;
  /// The same operator at another world adaptation (the HTML page's other
  /// choices); lwa_scotopic is the rods' one for operators that need it,
  /// else derived from this mapping's ratio of the two. Throws what the
  /// operator throws.
  Mapping with_adaptation(double other_lwa, std::optional<double> other_lwa_scotopic = std::nullopt) const;
};

/// Sets `mapping`'s factors, matrix and scotopic term from its operator at
/// `input` (lwa, ldmax and lda are taken from the input).
void apply_operator(Mapping& mapping, const OperatorInput& input);

/// The luminance weights that take stored values to cd/m² (weights · stored).
Vec3 absolute_luminance_weights(const ImageInfo& info);

/// n · (file primaries → the display's, sRGB by default, Bradford white) · diag(to_absolute).
Mat3 display_matrix(const ImageInfo& info, double n, const Primaries& display = srgb_primaries);

/// (file primaries → CIE XYZ, the file's own white) · diag(to_absolute):
/// stored values to absolute XYZ, Y in cd/m². Not adapted to any white,
/// because scotopic luminance belongs to the light, not to the observer.
Mat3 absolute_xyz_matrix(const ImageInfo& info);

}  // namespace wardtone
