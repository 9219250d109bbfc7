// SPDX-License-Identifier: MIT
#pragma once

// Memory tests run the program under `ulimit -v`, which caps its address
// space rather than what it touches: the limits hold on any machine without
// depending on how the kernel counts resident pages.

#include <fmt/format.h>

#include <cstdint>
#include <string>

namespace wardtone::testing {

// ulimit -v caps the address space, and the sanitizers reserve terabytes of
// shadow memory up front: the program could not even start.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool address_space_sanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
inline constexpr bool address_space_sanitizer = true;
#else
inline constexpr bool address_space_sanitizer = false;
#endif
#else
inline constexpr bool address_space_sanitizer = false;
#endif

// A prelude for run_wardtone(): the address-space limit, and
// MALLOC_ARENA_MAX, since glibc reserves 64 MiB of address space for each
// thread's malloc arena (128 MiB while aligning it); two arenas bound that.
// Runs under it should also pass --threads 2: each worker thread reserves a
// stack, and the default thread count is the machine's core count.
inline std::string address_space_prelude(std::uint64_t limit_kib) {
  return fmt::format("ulimit -v {} && export MALLOC_ARENA_MAX=2", limit_kib);
}

}  // namespace wardtone::testing
