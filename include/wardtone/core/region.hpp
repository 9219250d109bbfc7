// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>

namespace wardtone {

/// A rectangle in display pixels, origin at the top-left of the picture.
struct Region {
  std::int64_t x = 0, y = 0, width = 0, height = 0;
};

}  // namespace wardtone
