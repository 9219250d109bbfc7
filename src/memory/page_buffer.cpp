// SPDX-License-Identifier: MIT
#include "memory/page_buffer.hpp"

#include <array>
#include <cstdint>
#include <mutex>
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

#if WARDTONE_OWN_MAPPINGS
// Released mappings kept for the next buffer of the same length: a
// sequence's frames, and a run's two passes, ask for the same lengths again,
// and a fresh mapping costs the kernel's zeroing of every page and a fault
// for each (with the 4 KiB faults they were a fifth of a sequence's CPU
// time, perf). Only exact lengths are taken, so a kept mapping never serves
// a smaller buffer with pages it does not need; what is kept is bounded, the
// oldest given back first, and all of it when a mapping cannot be made.
class KeptMappings {
 public:
  void* take(std::size_t length) noexcept {
    const std::scoped_lock lock(mutex_);
    for (std::size_t i = count_; i-- > 0;) {
      if (kept_[i].length != length) continue;
      void* memory = kept_[i].memory;
      remove(i);
      return memory;
    }
    return nullptr;
  }

  void keep(void* memory, std::size_t length) noexcept {
    std::array<Mapping, slots + 1> released;
    std::size_t released_count = 0;
    {
      const std::scoped_lock lock(mutex_);
      if (length > bytes_limit) {
        released[released_count++] = {memory, length};
      } else {
        while (count_ > 0 && (count_ == slots || bytes_ + length > bytes_limit)) {
          released[released_count++] = kept_[0];
          remove(0);
        }
        kept_[count_++] = {memory, length};
        bytes_ += length;
      }
    }
    for (std::size_t i = 0; i < released_count; ++i) munmap(released[i].memory, released[i].length);
  }

  void release_all() noexcept {
    for (;;) {
      Mapping oldest;
      {
        const std::scoped_lock lock(mutex_);
        if (count_ == 0) return;
        oldest = kept_[0];
        remove(0);
      }
      munmap(oldest.memory, oldest.length);
    }
  }

 private:
  struct Mapping {
    void* memory = nullptr;
    std::size_t length = 0;
  };
  // A 1080p frame's decoded halves and its passes' bands with room to spare,
  // a small share of any run that makes them.
  static constexpr std::size_t bytes_limit = std::size_t{32} << 20;
  static constexpr std::size_t slots = 16;

  void remove(std::size_t i) noexcept {
    bytes_ -= kept_[i].length;
    for (; i + 1 < count_; ++i) kept_[i] = kept_[i + 1];
    --count_;
  }

  std::mutex mutex_;
  std::array<Mapping, slots> kept_;  // oldest first
  std::size_t count_ = 0;
  std::size_t bytes_ = 0;
};

// Never destroyed: buffers may be released by static destructors.
KeptMappings& kept_mappings() {
  static auto* kept = new KeptMappings;
  return *kept;
}

void* map_aligned(std::size_t length) {
  // Kernels before 6.7 do not align anonymous mappings to a huge page, so
  // the mapping takes a huge page more and gives back what lies outside.
  void* mapped = mmap(nullptr, length + huge_page_bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (mapped == MAP_FAILED) return nullptr;
  const auto start = reinterpret_cast<std::uintptr_t>(mapped);
  const std::uintptr_t aligned = (start + huge_page_bytes - 1) / huge_page_bytes * huge_page_bytes;
  if (aligned > start) munmap(mapped, aligned - start);
  const std::uintptr_t end = start + length + huge_page_bytes;
  if (end > aligned + length) munmap(reinterpret_cast<void*>(aligned + length), end - (aligned + length));
  void* memory = reinterpret_cast<void*>(aligned);
  // Advice only: where transparent huge pages are off, 4 KiB pages it is.
  madvise(memory, length, MADV_HUGEPAGE);
  return memory;
}
#endif

}  // namespace

void* allocate_pages(std::size_t bytes, std::size_t& mapped_bytes) {
#if WARDTONE_OWN_MAPPINGS
  if (bytes >= own_mapping_bytes) {
    if (bytes > SIZE_MAX - 2 * huge_page_bytes) throw std::bad_alloc();
    // Whole huge pages from a 2 MiB boundary, so that none is left to 4 KiB faults.
    const std::size_t length = (bytes + huge_page_bytes - 1) / huge_page_bytes * huge_page_bytes;
    void* memory = kept_mappings().take(length);
    if (!memory) memory = map_aligned(length);
    if (!memory) {
      kept_mappings().release_all();
      memory = map_aligned(length);
    }
    if (!memory) throw std::bad_alloc();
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
    kept_mappings().keep(memory, mapped_bytes);
    return;
  }
#endif
  ::operator delete(memory);
}

}  // namespace wardtone::memory::detail
