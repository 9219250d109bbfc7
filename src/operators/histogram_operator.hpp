// SPDX-License-Identifier: MIT
#pragma once

#include "wardtone/operators/tone_operator.hpp"

namespace wardtone::operators {

// Ward Larson, Rushmeier & Piatko 1997: histogram adjustment of the foveal
// samples with a ceiling on the curve's slope, Ward's factor where the
// picture's range needs no compression (docs/METHOD.md §10).
const ToneOperator& histogram();

}  // namespace wardtone::operators
