// SPDX-License-Identifier: MIT
// The one list of operators. Adding one: a file pair beside this one and a
// row here (docs/ARCHITECTURE.md).
#include <array>

#include "operators/ferwerda_operator.hpp"
#include "operators/histogram_operator.hpp"
#include "operators/mean_operator.hpp"
#include "operators/ward_operator.hpp"
#include "wardtone/operators/tone_operator.hpp"

namespace wardtone {

std::span<const ToneOperator* const> tone_operators() {
  static const std::array<const ToneOperator*, 4> table{&operators::ward(), &operators::mean_value(),
                                                        &operators::ferwerda(), &operators::histogram()};
  return table;
}

const ToneOperator* find_tone_operator(std::string_view name) {
  for (const ToneOperator* tone_operator : tone_operators())
    if (tone_operator->name() == name) return tone_operator;
  return nullptr;
}

std::string tone_operator_names() {
  const auto table = tone_operators();
  std::string names;
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (i > 0) names += i + 1 == table.size() ? " or " : ", ";
    names += table[i]->name();
  }
  return names;
}

}  // namespace wardtone
