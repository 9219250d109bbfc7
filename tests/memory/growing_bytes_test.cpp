// SPDX-License-Identifier: MIT
#include "../../src/memory/growing_bytes.hpp"

#include <gtest/gtest.h>

#include <cstddef>

namespace wardtone::memory {
namespace {

// Growing keeps every byte held so far; asking for less changes nothing.
TEST(GrowingBytes, GrowingKeepsWhatItHolds) {
  GrowingBytes bytes;
  EXPECT_EQ(bytes.size(), 0u);
  bytes.grow_to(16);
  ASSERT_EQ(bytes.size(), 16u);
  for (std::size_t i = 0; i < 16; ++i) bytes.data()[i] = static_cast<unsigned char>(i * 3);
  bytes.grow_to(100'000);
  ASSERT_EQ(bytes.size(), 100'000u);
  for (std::size_t i = 0; i < 100'000; ++i) bytes.data()[i] = static_cast<unsigned char>(i % 253);
  const unsigned char* before = bytes.data();
  bytes.grow_to(50);
  EXPECT_EQ(bytes.size(), 100'000u);
  EXPECT_EQ(bytes.data(), before);
  bytes.grow_to(300'000);
  ASSERT_EQ(bytes.size(), 300'000u);
  for (std::size_t i = 0; i < 100'000; ++i) ASSERT_EQ(bytes.data()[i], static_cast<unsigned char>(i % 253)) << i;
}

}  // namespace
}  // namespace wardtone::memory
