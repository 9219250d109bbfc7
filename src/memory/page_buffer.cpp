// SPDX-License-Identifier: MIT
#include "memory/page_buffer.hpp"

#include <cstdint>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

// AddressSanitizer guards what operator new returns, not mappings of our own.
#if defined(__SANITIZE_ADDRESS__)
#define WARDTONE_OWN_MAPPINGS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define WARDTONE_OWN_MAPPINGS 0
#endif
#endif
#if !defined(WARDTONE_OWN_MAPPINGS) && defined(__linux__) && defined(MADV_HUGEPAGE)
#define WARDTONE_OWN_MAPPINGS 1
#elif !defined(WARDTONE_OWN_MAPPINGS)
#define WARDTONE_OWN_MAPPINGS 0
#endif

namespace wardtone::memory::detail {
namespace {

// From here on a huge page (the kernel zeroes 2 MiB in one fault) costs
// less than the 64 or more faults of 4 KiB pages; below it the
// allocator's own pages are as good.
constexpr std::size_t own_mapping_bytes = std::size_t{256} << 10;
constexpr std::size_t huge_page_bytes = std::size_t{2} << 20;

}  // namespace

void* allocate_pages(std::size_t bytes, std::size_t& mapped_bytes) {
#if WARDTONE_OWN_MAPPINGS
  if (bytes >= own_mapping_bytes) {
    if (bytes > SIZE_MAX - 2 * huge_page_bytes) throw std::bad_alloc();
    // Whole huge pages from a 2 MiB boundary, so that none is left to 4 KiB
    // faults: kernels before 6.7 do not align anonymous mappings to one, so
    // the mapping takes a huge page more and gives back what lies outside.
    const std::size_t length = (bytes + huge_page_bytes - 1) / huge_page_bytes * huge_page_bytes;
    void* mapped = mmap(nullptr, length + huge_page_bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (mapped == MAP_FAILED) throw std::bad_alloc();
    const auto start = reinterpret_cast<std::uintptr_t>(mapped);
    const std::uintptr_t aligned = (start + huge_page_bytes - 1) / huge_page_bytes * huge_page_bytes;
    if (aligned > start) munmap(mapped, aligned - start);
    const std::uintptr_t end = start + length + huge_page_bytes;
    if (end > aligned + length) munmap(reinterpret_cast<void*>(aligned + length), end - (aligned + length));
    void* memory = reinterpret_cast<void*>(aligned);
    // Advice only: where transparent huge pages are off, 4 KiB pages it is.
    madvise(memory, length, MADV_HUGEPAGE);
    mapped_bytes = length;
    return memory;
  }
#endif
  mapped_bytes = 0;
  return ::operator new(bytes);
}

void release_pages(void* memory, std::size_t mapped_bytes) noexcept {
  if (!memory) return;
#if WARDTONE_OWN_MAPPINGS
  if (mapped_bytes > 0) {
    munmap(memory, mapped_bytes);
    return;
  }
#endif
  ::operator delete(memory);
}

}  // namespace wardtone::memory::detail
