// SPDX-License-Identifier: MIT
#include "operators/histogram_operator.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "wardtone/core/errors.hpp"
#include "wardtone/core/ward.hpp"
#include "wardtone/pipeline/foveal_image.hpp"

namespace wardtone::operators {
namespace {

class HistogramOperator final : public ToneOperator {
 public:
  std::string_view name() const override { return "histogram"; }
  std::string_view title() const override { return "Ward Larson et al. 1997 visibility-matching histogram adjustment"; }
  std::string_view subtitle() const override {
    return "Ward Larson, Rushmeier and Piatko's histogram adjustment: the brightness histogram of one-degree foveal "
           "samples becomes the tone curve, never steeper than the eye's thresholds allow.";
  }
  std::string_view help() const override {
    return "Ward Larson et al. 1997 histogram adjustment with a visibility ceiling (--ceiling, --ldmin)";
  }
  std::string_view credit() const override { return "Ward Larson et al.'s"; }
  bool needs_foveal_samples() const override { return true; }
  OperatorFactors factors(const OperatorInput& input) const override {
    if (input.foveal == nullptr)
      throw InvalidSetting("--method",
                           "histogram needs the whole picture's foveal samples, which this path does not "
                           "gather (statistics merged from blocks take ward, mean or ferwerda)");
    const std::vector<double> seen = input.foveal->seen();
    const ToneCurve curve =
        histogram_tone_curve(seen, input.foveal->weights, {input.ldmin, input.ldmax, input.ceiling},
                             input.foveal->pixels);
    const double samples = static_cast<double>(
        std::count_if(seen.begin(), seen.end(), [](double l) { return l > 0.0 && std::isfinite(l); }));
    if (!curve.compressed) {
      // The range fits the display: the linear mapping, which here is Ward's.
      const double m = ward_multiplier(input.lwa, input.lda);
      return {m,
              0.0,
              {{"m", m}, {"n", m / input.ldmax}, {"Ldmin", input.ldmin}, {"samples", samples}, {"compressed", 0.0}},
              std::nullopt};
    }
    // m names the curve's level at the adaptation luminance, for the
    // metadata and the Radiance EXPOSURE; the pixels take the curve.
    const double lwa = input.lwa > 0.0 ? input.lwa : curve.world_luminance(0);
    const double m = curve.display_luminance(lwa) / lwa;
    return {m,
            0.0,
            {{"m", m},
             {"n", m / input.ldmax},
             {"Ldmin", input.ldmin},
             {"samples", samples},
             {"compressed", 1.0},
             {"ceiling_passes", static_cast<double>(curve.passes)},
             {"ceiling_at_cells", curve.ceiling_at_cells ? 1.0 : 0.0}},
            curve,
            // The curve puts every luminance at or below Ldmax, so a
            // saturated colour fits the display at its own luminance once
            // desaturated; clamping its brightest channel instead would take
            // away the luminance, and with it the visible steps, that the
            // curve gave it (docs/METHOD.md §10.3).
            ClipMode::desaturate};
  }
};

}  // namespace

const ToneOperator& histogram() {
  static const HistogramOperator instance;
  return instance;
}

}  // namespace wardtone::operators
