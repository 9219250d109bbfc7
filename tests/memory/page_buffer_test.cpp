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

namespace wardtone::memory {
namespace {

// Under AddressSanitizer every buffer comes from operator new (page_buffer.cpp).
#if defined(__SANITIZE_ADDRESS__)
constexpr bool own_mappings = false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool own_mappings = false;
#else
constexpr bool own_mappings = true;
#endif
#else
constexpr bool own_mappings = true;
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
// mapping is the kernel's zeroed pages.
TEST(PageBuffer, AReleasedMappingServesTheNextBufferOfItsLengthOnly) {
  if (!own_mappings) GTEST_SKIP() << "buffers come from operator new under AddressSanitizer";
  {
    PageBuffer<std::byte> released(5 * mib);
    std::fill(released.begin(), released.end(), std::byte{0x5a});
  }
  const PageBuffer<std::byte> longer(7 * mib);  // a mapping of 8 MiB, not the released 6
  EXPECT_EQ(longer[12345], std::byte{0});
  const PageBuffer<std::byte> same(5 * mib + 1);
  EXPECT_EQ(same[12345], std::byte{0x5a});
  EXPECT_EQ(same[5 * mib - 1], std::byte{0x5a});
}

// What is kept is bounded (32 MiB): of twelve 6 MiB mappings released, the
// five released last are kept, and served newest first.
TEST(PageBuffer, KeepsTheNewestReleasedMappingsWithinItsBound) {
  if (!own_mappings) GTEST_SKIP() << "buffers come from operator new under AddressSanitizer";
  {
    std::vector<PageBuffer<std::uint8_t>> released;
    for (std::uint8_t i = 1; i <= 12; ++i) {
      released.emplace_back(6 * mib);
      std::fill(released.back().begin(), released.back().end(), i);
    }
  }  // released in order, first to last
  std::vector<PageBuffer<std::uint8_t>> again;
  for (int i = 0; i < 12; ++i) {
    again.emplace_back(6 * mib);
    const int expected = i < 5 ? 12 - i : 0;
    EXPECT_EQ(again.back()[777], expected) << "buffer " << i;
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
