// SPDX-License-Identifier: MIT
#include "wardtone/io/output_file.hpp"

#include <gtest/gtest.h>

#include <string>

#include "support/command.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/io/byte_sink.hpp"

namespace wardtone {
namespace {

using testing::read_file;
using testing::TemporaryDirectory;
using testing::write_file;

TEST(OutputFile, AppearsOnlyOnCommit) {
  TemporaryDirectory directory;
  const auto destination = directory / "picture.png";
  {
    OutputFile output(destination.string());
    output.write("abc", 3);
    EXPECT_FALSE(std::filesystem::exists(destination));
    ASSERT_EQ(directory.entries().size(), 1u);  // the temporary, beside the destination
    EXPECT_EQ(directory.entries()[0].rfind("picture.png.wardtone-", 0), 0u);
    output.commit();
  }
  EXPECT_EQ(read_file(destination), "abc");
  EXPECT_EQ(directory.entries(), std::vector<std::string>{"picture.png"});
}

TEST(OutputFile, AbandonedOutputLeavesTheOldFileAndNoTemporary) {
  TemporaryDirectory directory;
  const auto destination = directory / "picture.png";
  write_file(destination, "old");
  {
    OutputFile output(destination.string());
    output.write("new bytes", 9);
  }
  EXPECT_EQ(read_file(destination), "old");
  EXPECT_EQ(directory.entries(), std::vector<std::string>{"picture.png"});
}

TEST(OutputFile, UnwritableDirectoryIsAnIoError) {
  EXPECT_THROW(OutputFile("/nonexistent-directory/picture.png"), IoError);
}

TEST(OutputFile, LargeWritesArriveWhole) {
  TemporaryDirectory directory;
  std::string bytes(3'000'001, 'x');
  for (std::size_t i = 0; i < bytes.size(); i += 7) bytes[i] = static_cast<char>(i % 251);
  {
    OutputFile output((directory / "big").string());
    for (std::size_t i = 0; i < bytes.size(); i += 100'000)
      output.write(bytes.data() + i, std::min<std::size_t>(100'000, bytes.size() - i));
    output.commit();
  }
  EXPECT_EQ(read_file(directory / "big"), bytes);
}

// Pieces of every size, small ones buffered and large ones written as they
// are, arrive in order, and tell() counts them all.
TEST(OutputFile, SmallAndLargePiecesArriveInOrder) {
  TemporaryDirectory directory;
  const std::size_t sizes[] = {1, 16'383, 16'384, 5, 70'000, 200'000, 3, 16'385, 262'143, 2, 262'144, 1'000'000, 7};
  std::string expected;
  {
    OutputFile output((directory / "pieces").string());
    for (const std::size_t size : sizes) {
      std::string piece(size, '\0');
      for (std::size_t i = 0; i < size; ++i) piece[i] = static_cast<char>((expected.size() + i) * 13 % 251);
      output.write(piece.data(), piece.size());
      expected += piece;
      ASSERT_EQ(output.tell(), expected.size());
    }
    output.commit();
  }
  EXPECT_EQ(read_file(directory / "pieces"), expected);
}

TEST(OutputFile, SeekableOutputsRewriteEarlierBytes) {
  TemporaryDirectory directory;
  {
    OutputFile output((directory / "seek").string(), OutputAccess::seekable);
    output.write("0123456789", 10);
    EXPECT_EQ(output.tell(), 10u);
    output.seek(2);
    output.write("ab", 2);
    EXPECT_EQ(output.tell(), 4u);
    output.seek(10);
    output.write("!", 1);
    output.commit();
  }
  EXPECT_EQ(read_file(directory / "seek"), "01ab456789!");
}

TEST(OutputFile, SequentialOutputsRefuseToSeek) {
  TemporaryDirectory directory;
  OutputFile output((directory / "plain").string());
  EXPECT_THROW(output.seek(0), std::logic_error);
}

TEST(OutputFile, IsASeekableByteSinkOnlyWhenOpenedSeekable) {
  TemporaryDirectory directory;
  OutputFile sequential((directory / "plain").string());
  OutputFile seekable((directory / "seek").string(), OutputAccess::seekable);
  const ByteSink& plain_sink = sequential;
  const ByteSink& seek_sink = seekable;
  EXPECT_FALSE(plain_sink.seekable());
  EXPECT_TRUE(seek_sink.seekable());
  EXPECT_EQ(plain_sink.name(), (directory / "plain").string());
  // tell() works on both; only seek() needs seekable access.
  sequential.write("abc", 3);
  EXPECT_EQ(plain_sink.tell(), 3u);
  EXPECT_FALSE(OutputFile("-").seekable());
  EXPECT_TRUE(OutputFile("-", OutputAccess::seekable).seekable());  // spooled
}

// The same writes and seeks through ByteSink&, into a file and into memory,
// leave the same bytes: past the file's 256 KiB buffer, back into flushed
// bytes, across the end, and past it (a gap of zeros in both).
void scribble(ByteSink& sink) {
  std::string block(100'000, 'x');
  for (std::size_t i = 0; i < block.size(); ++i) block[i] = static_cast<char>(i * 7 % 253);
  for (int i = 0; i < 4; ++i) sink.write(block.data(), block.size());
  EXPECT_EQ(sink.tell(), 400'000u);
  sink.seek(10);
  sink.write("header", 6);
  EXPECT_EQ(sink.tell(), 16u);
  sink.seek(399'998);
  sink.write("across", 6);
  sink.seek(400'010);
  sink.write("after a gap", 11);
  sink.seek(300'000);
  sink.write(block.data(), 10);
  EXPECT_EQ(sink.tell(), 300'010u);
}

TEST(OutputFile, WritesAndSeeksLeaveTheBytesAMemorySinkHolds) {
  TemporaryDirectory directory;
  {
    OutputFile output((directory / "scribble").string(), OutputAccess::seekable);
    scribble(output);
    output.commit();
  }
  MemorySink memory;
  scribble(memory);
  ASSERT_EQ(memory.bytes().size(), 400'021u);
  EXPECT_EQ(memory.bytes().substr(400'004, 6), std::string(6, '\0'));
  EXPECT_EQ(read_file(directory / "scribble"), memory.bytes());
}

}  // namespace
}  // namespace wardtone
