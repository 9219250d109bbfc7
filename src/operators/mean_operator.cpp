// SPDX-License-Identifier: MIT
#include "operators/mean_operator.hpp"

#include <fmt/format.h>

#include "wardtone/core/errors.hpp"
#include "wardtone/core/ferwerda.hpp"

namespace wardtone::operators {
namespace {

class MeanValueOperator final : public ToneOperator {
 public:
  std::string_view name() const override { return "mean"; }
  std::string_view title() const override { return "Mean-value mapping"; }
  std::string_view subtitle() const override {
    return "Mean-value mapping: the adaptation luminance lands at half of the display range, whatever its level.";
  }
  std::string_view help() const override { return "mean-value mapping, n = 1/(2 Lav)"; }
  // The same picture at any scale: relative units need no warning.
  std::string_view credit() const override { return ""; }
  OperatorFactors factors(const OperatorInput& input) const override {
    double m = 0.0;
    if (input.lwa > 0.0) {
      m = input.ldmax * mean_value_scale_factor(input.lwa);
    } else if (input.luminance == nullptr || input.luminance->max != 0.0) {
      throw InvalidSetting("--method", fmt::format("mean-value mapping divides by Lwa, and --adapt {} gives {}; "
                                                   "choose another --adapt",
                                                   to_string(input.adaptation), input.lwa));
    }
    // A black picture stays black (m = 0); the analysis warns about it.
    return {m, 0.0, {{"Lav", input.lwa}, {"n", m / input.ldmax}}};
  }
};

}  // namespace

const ToneOperator& mean_value() {
  static const MeanValueOperator instance;
  return instance;
}

}  // namespace wardtone::operators
