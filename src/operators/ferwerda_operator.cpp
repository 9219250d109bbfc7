// SPDX-License-Identifier: MIT
#include "operators/ferwerda_operator.hpp"

#include <stdexcept>

#include "wardtone/core/ferwerda.hpp"

namespace wardtone::operators {
namespace {

class FerwerdaOperator final : public ToneOperator {
 public:
  std::string_view name() const override { return "ferwerda"; }
  std::string_view title() const override { return "Ferwerda et al. 1996 visual adaptation model"; }
  std::string_view subtitle() const override {
    return "Ferwerda et al.'s model of visual adaptation: cone and rod thresholds in the world are matched on the "
           "display.";
  }
  std::string_view help() const override { return "Ferwerda et al. 1996, cones and rods"; }
  std::string_view credit() const override { return "Ferwerda et al.'s"; }
  bool needs_scotopic() const override { return true; }
  OperatorFactors factors(const OperatorInput& input) const override {
    if (!input.lwa_scotopic) throw std::logic_error("ferwerda: the statistics pass measured no scotopic adaptation");
    const FerwerdaFactors f = ferwerda_factors(input.lwa, *input.lwa_scotopic, input.lda);
    const double rod_m = f.k > 0.0 ? f.k * f.ms : 0.0;
    return {f.mp,
            rod_m,
            {{"mp", f.mp},
             {"ms", f.ms},
             {"k", f.k},
             {"Lwa_scotopic", f.lwa_scotopic},
             {"n_cones", f.mp / input.ldmax},
             {"n_rods", f.k * f.ms / input.ldmax}}};
  }
};

}  // namespace

const ToneOperator& ferwerda() {
  static const FerwerdaOperator instance;
  return instance;
}

}  // namespace wardtone::operators
