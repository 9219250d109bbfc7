// SPDX-License-Identifier: MIT
#pragma once

#include "wardtone/operators/tone_operator.hpp"

namespace wardtone::operators {

// Ferwerda, Pattanaik, Shirley & Greenberg 1996: cones matched as Ward does
// with their own threshold curve, plus an achromatic rod term weighted by
// the mesopic factor k (docs/METHOD.md §1).
const ToneOperator& ferwerda();

}  // namespace wardtone::operators
