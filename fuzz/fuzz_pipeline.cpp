// SPDX-License-Identifier: MIT
// The whole conversion; its PNG stays in memory (fuzz_harness.hpp).
#include <cstddef>
#include <cstdint>

#include "fuzz_harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  wardtone::fuzz::fuzz_target("pipeline", data, size);
  return 0;
}
