// SPDX-License-Identifier: MIT
#include "wardtone/io/input_file.hpp"

#include <gtest/gtest.h>

#include "support/command.hpp"
#include "wardtone/core/errors.hpp"

namespace wardtone {
namespace {

using testing::TemporaryDirectory;
using testing::write_file;

TEST(InputFile, ReadsSeeksAndReportsTheEnd) {
  TemporaryDirectory directory;
  std::string bytes(700'000, '\0');
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>((i * 31) % 256);
  write_file(directory / "data", bytes);
  InputFile input = InputFile::open((directory / "data").string());
  EXPECT_EQ(input.size(), bytes.size());
  EXPECT_EQ(input.get(), 0);
  std::string chunk(300'000, '\0');
  EXPECT_EQ(input.read(chunk.data(), chunk.size()), chunk.size());
  EXPECT_EQ(chunk, bytes.substr(1, 300'000));
  input.seek(699'999);
  EXPECT_EQ(input.get(), static_cast<unsigned char>(bytes[699'999]));
  EXPECT_EQ(input.get(), -1);
  EXPECT_TRUE(input.at_end());
  input.seek(5);
  EXPECT_EQ(input.position(), 5u);
  EXPECT_EQ(input.get(), static_cast<unsigned char>(bytes[5]));
  EXPECT_NE(input.inode(), 0u);
}

// Reads of a buffer (256 KiB) or more go past the buffer, straight into
// the destination; the buffered calls around them carry on from there.
TEST(InputFile, LargeReadsPastTheBufferKeepThePosition) {
  TemporaryDirectory directory;
  std::string bytes(1'500'000, '\0');
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>((i * 131 + i / 7) % 256);
  write_file(directory / "data", bytes);
  InputFile input = InputFile::open((directory / "data").string());
  std::string piece(262'143, '\0');
  ASSERT_EQ(input.get(), static_cast<unsigned char>(bytes[0]));
  ASSERT_EQ(input.read(piece.data(), piece.size()), piece.size());  // the rest of the first buffer
  EXPECT_EQ(piece, bytes.substr(1, piece.size()));
  std::string large(600'000, '\0');
  ASSERT_EQ(input.read(large.data(), large.size()), large.size());
  EXPECT_EQ(large, bytes.substr(262'144, large.size()));
  EXPECT_EQ(input.position(), 862'144u);
  EXPECT_EQ(input.get(), static_cast<unsigned char>(bytes[862'144]));
  EXPECT_EQ(input.peek(4).size(), 4u);
  EXPECT_EQ(input.peek(4)[0], static_cast<unsigned char>(bytes[862'145]));
  input.seek(1'000'000);
  ASSERT_EQ(input.read(large.data(), large.size()), 500'000u);  // short at the end
  EXPECT_EQ(large.substr(0, 500'000), bytes.substr(1'000'000));
  EXPECT_TRUE(input.at_end());
  EXPECT_EQ(input.get(), -1);
  input.seek(3);
  EXPECT_EQ(input.get(), static_cast<unsigned char>(bytes[3]));
}

TEST(InputFile, MemoryInputsBehaveLikeFiles) {
  const std::string bytes = "hello";
  InputFile input = InputFile::from_memory("memory", bytes.data(), bytes.size());
  char out[8] = {};
  EXPECT_EQ(input.read(out, 8), 5u);
  EXPECT_EQ(std::string(out), "hello");
  EXPECT_EQ(input.get(), -1);
  input.seek(1);
  EXPECT_EQ(input.get(), 'e');
}

TEST(InputFile, MissingFilesAndDirectoriesAreIoErrors) {
  TemporaryDirectory directory;
  EXPECT_THROW(InputFile::open((directory / "missing").string()), IoError);
  EXPECT_THROW(InputFile::open(directory.path().string()), IoError);
}

}  // namespace
}  // namespace wardtone
