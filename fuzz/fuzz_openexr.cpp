// SPDX-License-Identifier: MIT
#include <cstddef>
#include <cstdint>

#include "fuzz_harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  wardtone::fuzz::fuzz_target("openexr", data, size);
  return 0;
}
