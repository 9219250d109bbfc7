// SPDX-License-Identifier: MIT
#include "operators/ward_operator.hpp"

#include "wardtone/core/ward.hpp"

namespace wardtone::operators {
namespace {

class WardOperator final : public ToneOperator {
 public:
  std::string_view name() const override { return "ward"; }
  std::string_view title() const override { return "Ward contrast-based scale factor"; }
  std::string_view subtitle() const override {
    return "Ward's contrast-based scale factor: a contrast just visible in the world is just visible on the display.";
  }
  std::string_view help() const override { return "Ward's contrast-based scale factor (default)"; }
  std::string_view credit() const override { return "Ward's"; }
  OperatorFactors factors(const OperatorInput& input) const override {
    const double m = ward_multiplier(input.lwa, input.lda);
    return {m, 0.0, {{"m", m}, {"n", m / input.ldmax}}};
  }
};

}  // namespace

const ToneOperator& ward() {
  static const WardOperator instance;
  return instance;
}

}  // namespace wardtone::operators
