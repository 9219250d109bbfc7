// SPDX-License-Identifier: MIT
#pragma once

#include "wardtone/operators/tone_operator.hpp"

namespace wardtone::operators {

// Ward 1994: Blackwell thresholds matched, m = ward_multiplier(Lwa, Lda)
// (docs/METHOD.md §1).
const ToneOperator& ward();

}  // namespace wardtone::operators
