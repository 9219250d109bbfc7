// SPDX-License-Identifier: MIT
#include "wardtone/io/input_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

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

std::string numbered_bytes(std::size_t count) {
  std::string bytes(count, '\0');
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>((i * 131 + i / 7) % 256);
  return bytes;
}

// Reads of a buffer or more go past the buffer, straight into the
// destination; the buffered calls around them carry on from there.
TEST(InputFile, LargeReadsPastTheBufferKeepThePosition) {
  constexpr std::size_t buffer = InputFile::buffer_bytes;
  TemporaryDirectory directory;
  const std::string bytes = numbered_bytes(6 * buffer);
  write_file(directory / "data", bytes);
  InputFile input = InputFile::open((directory / "data").string());
  std::string piece(buffer - 1, '\0');
  ASSERT_EQ(input.get(), static_cast<unsigned char>(bytes[0]));
  ASSERT_EQ(input.read(piece.data(), piece.size()), piece.size());  // the rest of the first buffer
  EXPECT_EQ(piece, bytes.substr(1, piece.size()));
  std::string large(2 * buffer + 77, '\0');
  ASSERT_EQ(input.read(large.data(), large.size()), large.size());
  EXPECT_EQ(large, bytes.substr(buffer, large.size()));
  const std::size_t after = 3 * buffer + 77;
  EXPECT_EQ(input.position(), after);
  EXPECT_EQ(input.get(), static_cast<unsigned char>(bytes[after]));
  EXPECT_EQ(input.peek(4).size(), 4u);
  EXPECT_EQ(input.peek(4)[0], static_cast<unsigned char>(bytes[after + 1]));
  input.seek(4 * buffer);
  ASSERT_EQ(input.read(large.data(), large.size()), 2 * buffer);  // short at the end
  EXPECT_EQ(large.substr(0, 2 * buffer), bytes.substr(4 * buffer));
  EXPECT_TRUE(input.at_end());
  EXPECT_EQ(input.get(), -1);
  input.seek(3);
  EXPECT_EQ(input.get(), static_cast<unsigned char>(bytes[3]));
}

// A duplicate reads the same bytes with a position of its own, for files
// and memory alike, and outlives nothing it needs: the original may close.
TEST(InputFile, DuplicatesReadTheSameBytesAtTheirOwnPositions) {
  TemporaryDirectory directory;
  const std::string bytes = numbered_bytes(3 * InputFile::buffer_bytes);
  write_file(directory / "data", bytes);
  for (const bool in_memory : {false, true}) {
    SCOPED_TRACE(in_memory ? "memory" : "a file");
    auto original = std::make_unique<InputFile>(in_memory ? InputFile::from_memory("data", bytes.data(), bytes.size())
                                                          : InputFile::open((directory / "data").string()));
    original->seek(1000);
    InputFile copy = original->duplicate();
    EXPECT_EQ(copy.name(), original->name());
    EXPECT_EQ(copy.size(), bytes.size());
    EXPECT_EQ(copy.position(), 0u);
    EXPECT_EQ(copy.get(), static_cast<unsigned char>(bytes[0]));
    EXPECT_EQ(original->get(), static_cast<unsigned char>(bytes[1000]));
    if (!in_memory) {
      EXPECT_EQ(copy.inode(), original->inode());
      original.reset();  // its descriptor closed; the copy's stays open
    }
    std::string tail(2 * InputFile::buffer_bytes, '\0');
    copy.seek(InputFile::buffer_bytes);
    ASSERT_EQ(copy.read(tail.data(), tail.size()), tail.size());
    EXPECT_EQ(tail, bytes.substr(InputFile::buffer_bytes));
  }
}

// A file cut short after it was opened is an error naming it, whether the
// bytes were to come through the buffer or straight past it.
TEST(InputFile, AFileCutShortWhileReadIsAnError) {
  TemporaryDirectory directory;
  const std::string bytes = numbered_bytes(3 * InputFile::buffer_bytes);
  write_file(directory / "data", bytes);
  for (const bool large : {false, true}) {
    SCOPED_TRACE(large ? "a read past the buffer" : "a byte through the buffer");
    InputFile input = InputFile::open((directory / "data").string());
    std::filesystem::resize_file(directory / "data", 1000);
    std::string out(2 * InputFile::buffer_bytes, '\0');
    try {
      input.seek(2000);
      if (large) {
        input.read(out.data(), out.size());
      } else {
        input.get();
      }
      ADD_FAILURE() << "the missing bytes were read";
    } catch (const IoError& error) {
      EXPECT_EQ(error.subject(), (directory / "data").string());
      EXPECT_NE(std::string(error.what()).find("the file became shorter while it was read"), std::string::npos)
          << error.what();
    }
    write_file(directory / "data", bytes);
  }
}

// read_range reads where it is told, short only at the end, and leaves the
// position and the buffer alone: parts read on several threads at once hold
// the file's bytes, for files and memory inputs alike.
TEST(InputFile, RangesReadOnSeveralThreadsHoldTheFilesBytesAndLeaveThePosition) {
  TemporaryDirectory directory;
  const std::string bytes = numbered_bytes(3 * InputFile::buffer_bytes + 17);
  write_file(directory / "data", bytes);
  InputFile file = InputFile::open((directory / "data").string());
  InputFile memory = InputFile::from_memory("memory", bytes.data(), bytes.size());
  for (InputFile* input : {&file, &memory}) {
    SCOPED_TRACE(input == &file ? "file" : "memory");
    input->seek(5);
    ASSERT_EQ(input->get(), static_cast<unsigned char>(bytes[5]));
    constexpr std::size_t parts = 8;
    std::string out(bytes.size(), '\0');
    std::vector<std::thread> threads;
    for (std::size_t part = 0; part < parts; ++part)
      threads.emplace_back([&, part] {
        const std::size_t begin = bytes.size() * part / parts, end = bytes.size() * (part + 1) / parts;
        EXPECT_EQ(input->read_range(out.data() + begin, end - begin, begin), end - begin);
      });
    for (std::thread& thread : threads) thread.join();
    EXPECT_EQ(out, bytes);
    EXPECT_EQ(input->position(), 6u);
    EXPECT_EQ(input->get(), static_cast<unsigned char>(bytes[6]));
    char tail[40] = {};
    EXPECT_EQ(input->read_range(tail, sizeof tail, bytes.size() - 10), 10u);
    EXPECT_EQ(std::string(tail, 10), bytes.substr(bytes.size() - 10));
    EXPECT_EQ(input->read_range(tail, sizeof tail, bytes.size()), 0u);
  }
  std::filesystem::resize_file(directory / "data", 1000);
  char out[100];
  try {
    file.read_range(out, sizeof out, 2000);
    ADD_FAILURE() << "the missing bytes were read";
  } catch (const IoError& error) {
    EXPECT_EQ(error.subject(), (directory / "data").string());
    EXPECT_NE(std::string(error.what()).find("the file became shorter while it was read"), std::string::npos)
        << error.what();
  }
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
