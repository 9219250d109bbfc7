// SPDX-License-Identifier: MIT
#include "wardtone/io/output_file.hpp"

#include <gtest/gtest.h>

#include "support/command.hpp"
#include "wardtone/core/errors.hpp"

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

}  // namespace
}  // namespace wardtone
