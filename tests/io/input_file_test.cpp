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
