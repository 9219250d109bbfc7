// SPDX-License-Identifier: MIT
#pragma once

#include "wardtone/operators/tone_operator.hpp"

namespace wardtone::operators {

// The mean-value mapping of the same thesis chapter, n = 1 / (2 Lav): the
// adaptation luminance lands at half of the display range whatever its
// level, so absolute brightness is lost (docs/METHOD.md §1).
const ToneOperator& mean_value();

}  // namespace wardtone::operators
