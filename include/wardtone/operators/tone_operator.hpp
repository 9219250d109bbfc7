// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The operator slot: what a tone-mapping operator needs from the statistics
/// pass and how it turns those statistics into display factors. Each operator
/// lives in its own file pair under src/operators/ and is listed once in
/// src/operators/operator_table.cpp; `--method`, the help text, the report
/// and every picture's metadata read their names from here.

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "wardtone/core/adaptation.hpp"
#include "wardtone/core/display.hpp"
#include "wardtone/core/histogram.hpp"

namespace wardtone {

struct FovealImage;

/// What the statistics pass hands an operator.
struct OperatorInput {
  double lwa = 0.0;    ///< photopic world adaptation, cd/m² (the --adapt statistic of the area)
  double ldmax = 100;  ///< display maximum luminance, cd/m²
  double lda = 50;     ///< display adaptation luminance, cd/m²
  AdaptationKind adaptation = AdaptationKind::mean;  ///< which statistic gave lwa (for messages)
  const LuminanceSummary* luminance = nullptr;       ///< the adaptation area's statistics
  /// The same statistic over the scotopic luminance of the same pixels;
  /// present only for operators whose needs_scotopic() is true.
  std::optional<double> lwa_scotopic;
  /// The foveal samples (with the veil under --glare); present only for
  /// operators whose needs_foveal_samples() is true, and only where the
  /// whole picture was read (not from statistics merged from blocks).
  const FovealImage* foveal = nullptr;
  double ldmin = 1.0;               ///< the display's lowest luminance, cd/m² (histogram)
  Ceiling ceiling = Ceiling::human;  ///< how steep a tone curve may be (histogram)
};

/// A named number that the report lists under "method_factors", in order.
using NamedFactor = std::pair<std::string, double>;

/// What an operator makes of its input: display luminance
/// Ld = m · Lw (every channel alike) + rod_m · Lscot (achromatic), in cd/m²,
/// or, with a curve, Ld = curve(Lw) with the pixel's colour ratios kept.
struct OperatorFactors {
  double m = 1.0;
  double rod_m = 0.0;  ///< 0: the operator has no scotopic term
  std::vector<NamedFactor> report;
  std::optional<ToneCurve> curve{};  ///< a tone curve on luminance instead of m (m is its slope Ld/Lw at Lwa)
  /// The clipping where the settings leave it to the method (no --clip):
  /// channel, the 1994 method's own, unless the mapping keeps every
  /// luminance within the display, so that a colour need not lose any.
  ClipMode clip = ClipMode::channel;
};

/// One tone-mapping operator. Implementations are stateless singletons.
class ToneOperator {
 public:
  virtual ~ToneOperator() = default;
  /// The --method value and the report's "method": "ward".
  virtual std::string_view name() const = 0;
  /// What a picture's metadata calls the mapping: "Ward contrast-based scale factor".
  virtual std::string_view title() const = 0;
  /// One sentence for the HTML page under its title.
  virtual std::string_view subtitle() const = 0;
  /// One line for --help.
  virtual std::string_view help() const = 0;
  /// Whose method it is, in the warning for relative pictures ("Ward's");
  /// empty for an operator that gives the same picture at any scale.
  virtual std::string_view credit() const = 0;
  /// Whether the statistics pass must also measure scotopic luminance.
  virtual bool needs_scotopic() const { return false; }
  /// Whether it works on the foveal samples (OperatorInput::foveal).
  virtual bool needs_foveal_samples() const { return false; }
  /// The factors for this input. Throws InvalidSetting (subject "--method")
  /// when the input leaves the operator undefined.
  virtual OperatorFactors factors(const OperatorInput& input) const = 0;
};

/// Every operator, in the order --help lists them; the first is the default.
std::span<const ToneOperator* const> tone_operators();

/// The operator called `name`, or nullptr.
const ToneOperator* find_tone_operator(std::string_view name);

/// "ward, mean or ferwerda": the names in a sentence.
std::string tone_operator_names();

}  // namespace wardtone
