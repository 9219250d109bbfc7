// SPDX-License-Identifier: MIT
#pragma once

// Display codes for writer round trips: a sawtooth over every code of the
// depth, different in each channel, so that a swapped or shifted channel or
// a dropped low bit shows.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace wardtone::test {

inline std::vector<std::uint16_t> code_pattern(int width, int height, int bits, std::size_t step,
                                               std::size_t channel_offset) {
  const std::size_t codes_in_depth = std::size_t{1} << bits;
  std::vector<std::uint16_t> codes(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
  for (std::size_t i = 0; i < codes.size(); ++i)
    codes[i] = static_cast<std::uint16_t>((i * step + (i % 3) * channel_offset) % codes_in_depth);
  return codes;
}

}  // namespace wardtone::test
