// SPDX-License-Identifier: MIT
#include "../../src/memory/page_buffer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <new>
#include <numeric>
#include <span>
#include <utility>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace wardtone::memory {
namespace {

// Mappings of the buffers' own as page_buffer.cpp makes them: on Linux with
// huge-page advice, not under AddressSanitizer (operator new's memory then).
#if defined(__SANITIZE_ADDRESS__)
#define WARDTONE_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define WARDTONE_TEST_SANITIZED 1
#endif
#endif
#if defined(__linux__) && defined(MADV_HUGEPAGE) && !defined(WARDTONE_TEST_SANITIZED)
constexpr bool own_mappings = true;
#else
constexpr bool own_mappings = false;
#endif

constexpr std::size_t mib = std::size_t{1} << 20;

// Small buffers come from operator new, large ones (3 MiB here) from a
// mapping of their own: both must hold every element written.
TEST(PageBuffer, SmallAndLargeBuffersHoldWhatIsWritten) {
  for (std::size_t count : {std::size_t{1}, std::size_t{1000}, std::size_t{3} << 18}) {
    PageBuffer<std::uint32_t> buffer(count);
    ASSERT_EQ(buffer.size(), count);
    std::iota(buffer.begin(), buffer.end(), 7u);
    const std::span<const std::uint32_t> view(buffer);
    ASSERT_EQ(view.size(), count);
    for (std::size_t i = 0; i < count; ++i) ASSERT_EQ(view[i], 7u + i) << count;
  }
}

TEST(PageBuffer, ResetKeepsItsMemoryForSmallerSizesAndGrowsForLarger) {
  PageBuffer<float> buffer(std::size_t{1} << 20);
  float* const first = buffer.data();
  buffer.reset(1000);
  EXPECT_EQ(buffer.data(), first);
  EXPECT_EQ(buffer.size(), 1000u);
  buffer.reset(std::size_t{1} << 20);
  EXPECT_EQ(buffer.data(), first);
  buffer.reset(std::size_t{1} << 21);
  EXPECT_EQ(buffer.size(), std::size_t{1} << 21);
  buffer[(std::size_t{1} << 21) - 1] = 2.5f;
  EXPECT_EQ(buffer[(std::size_t{1} << 21) - 1], 2.5f);
  buffer.reset(0);
  EXPECT_EQ(buffer.size(), 0u);
}

TEST(PageBuffer, MovingHandsTheMemoryOver) {
  PageBuffer<std::byte> source(std::size_t{1} << 19);
  std::byte* const memory = source.data();
  source[0] = std::byte{42};
  PageBuffer<std::byte> target(std::move(source));
  EXPECT_EQ(target.data(), memory);
  EXPECT_EQ(target[0], std::byte{42});
  EXPECT_EQ(source.size(), 0u);  // NOLINT(bugprone-use-after-move): moved-from state is specified
  EXPECT_EQ(source.data(), nullptr);
  PageBuffer<std::byte> other(16);
  other = std::move(target);
  EXPECT_EQ(other.data(), memory);
  EXPECT_EQ(other.size(), std::size_t{1} << 19);
}

TEST(PageBuffer, AFailedResetLeavesItEmpty) {
  PageBuffer<double> buffer(1000);
  EXPECT_THROW(buffer.reset(std::numeric_limits<std::size_t>::max() / 4), std::bad_alloc);
  EXPECT_EQ(buffer.size(), 0u);
  EXPECT_EQ(buffer.data(), nullptr);
  buffer.reset(10);
  buffer[9] = 1.5;
  EXPECT_EQ(buffer[9], 1.5);
}

// A released mapping serves the next buffer of its length as it was left
// (its pages already faulted in), never one of another length: a fresh
// mapping is the kernel's zeroed pages. The lengths (10 and 12 MiB, 6 MiB
// below) are none that another test here releases.
TEST(PageBuffer, AReleasedMappingServesTheNextBufferOfItsLengthOnly) {
  if (!own_mappings) GTEST_SKIP() << "buffers come from operator new here";
  {
    PageBuffer<std::byte> released(19 * mib / 2);
    std::fill(released.begin(), released.end(), std::byte{0x5a});
  }
  const PageBuffer<std::byte> longer(11 * mib);  // a mapping of 12 MiB, not the released 10
  EXPECT_EQ(longer[12345], std::byte{0});
  const PageBuffer<std::byte> same(9 * mib + 1);
  EXPECT_EQ(same[12345], std::byte{0x5a});
  EXPECT_EQ(same[9 * mib], std::byte{0x5a});
}

// What is kept is bounded (32 MiB): of twelve 6 MiB mappings released one
// after another, the five released last are kept, and served newest first.
TEST(PageBuffer, KeepsTheNewestReleasedMappingsWithinItsBound) {
  if (!own_mappings) GTEST_SKIP() << "buffers come from operator new here";
  std::vector<PageBuffer<std::uint8_t>> buffers(12);
  for (std::uint8_t i = 0; i < 12; ++i) {
    buffers[i].reset(6 * mib);
    std::fill(buffers[i].begin(), buffers[i].end(), static_cast<std::uint8_t>(i + 1));
  }
  for (auto& buffer : buffers) buffer = PageBuffer<std::uint8_t>();  // released, first to last
  for (int i = 0; i < 12; ++i) {
    buffers[static_cast<std::size_t>(i)].reset(6 * mib);
    const int expected = i < 5 ? 12 - i : 0;
    EXPECT_EQ(buffers[static_cast<std::size_t>(i)][777], expected) << "buffer " << i;
  }
}

TEST(PageBuffer, AnEmptyBufferHasNoMemory) {
  PageBuffer<double> buffer;
  EXPECT_EQ(buffer.size(), 0u);
  EXPECT_EQ(buffer.data(), nullptr);
  PageBuffer<double> zero(0);
  EXPECT_EQ(zero.data(), nullptr);
}

}  // namespace
}  // namespace wardtone::memory
