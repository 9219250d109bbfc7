// SPDX-License-Identifier: MIT
// The display curves and special values the display tests share.
#pragma once

#include <limits>

#include "wardtone/core/color.hpp"
#include "wardtone/core/display.hpp"

namespace wardtone::test {

inline constexpr double nan = std::numeric_limits<double>::quiet_NaN();
inline constexpr double inf = std::numeric_limits<double>::infinity();
inline constexpr float nan_f = std::numeric_limits<float>::quiet_NaN();
inline constexpr float inf_f = std::numeric_limits<float>::infinity();

inline const TransferFunction srgb{TransferFunction::Kind::srgb, 2.2};
inline const TransferFunction gamma22{TransferFunction::Kind::gamma, 2.2};
inline const TransferFunction gamma18{TransferFunction::Kind::gamma, 1.8};
inline const TransferFunction linear{TransferFunction::Kind::linear, 2.2};

inline const Mat3 identity{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};

}  // namespace wardtone::test
