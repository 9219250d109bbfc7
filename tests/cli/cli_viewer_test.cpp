// SPDX-License-Identifier: MIT
// `wardtone view` and --viewer on the command line: what is written, and
// how a bad input or a bad request ends (one line, a non-zero status and
// no page). The page itself is tested in tests/viewer.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "support/command.hpp"

namespace wardtone {
namespace {

using testing::run_wardtone;
using testing::TemporaryDirectory;

const std::string sample = (std::filesystem::path(WARDTONE_SOURCE_DIR) / "sample" / "daylit_room.hdr").string();

std::size_t lines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

TEST(CliViewer, ViewWritesThePageAloneAndConversionsWriteItBeside) {
  TemporaryDirectory folder;
  const auto alone = run_wardtone({"view", sample, "-o", (folder / "page.html").string()});
  ASSERT_EQ(alone.exit_code, 0) << alone.err;
  EXPECT_EQ(folder.entries(), std::vector<std::string>{"page.html"});
  const auto beside = run_wardtone({sample, "-o", (folder / "out.png").string(), "--viewer",
                                    (folder / "beside.html").string(), "--viewer-size", "full"});
  ASSERT_EQ(beside.exit_code, 0) << beside.err;
  EXPECT_EQ(folder.entries(), (std::vector<std::string>{"beside.html", "out.png", "page.html"}));
  // The same picture at the same (full) resolution: the same page.
  EXPECT_EQ(testing::read_file(folder / "page.html"), testing::read_file(folder / "beside.html"));
}

TEST(CliViewer, ViewWithoutOutputNamesThePageAfterThePicture) {
  TemporaryDirectory folder;
  // In the folder (the prelude's cd), as a user runs it: daylit_room.html there, nothing beside the input.
  const auto result = run_wardtone({"view", sample}, "", "cd '" + folder.path().string() + "'");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(folder.entries(), std::vector<std::string>{"daylit_room.html"});
  EXPECT_NE(testing::read_file(folder / "daylit_room.html").find("<title>daylit_room.hdr"), std::string::npos);
}

TEST(CliViewer, ABrokenInputIsOneLineAndLeavesNoPage) {
  TemporaryDirectory folder;
  const std::string bytes = testing::read_file(sample);
  testing::write_file(folder / "broken.hdr", bytes.substr(0, bytes.size() / 3));
  const auto result = run_wardtone({"view", (folder / "broken.hdr").string(), "-o", (folder / "page.html").string()});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.err.rfind("wardtone: error: " + (folder / "broken.hdr").string() + ": ", 0), 0u) << result.err;
  EXPECT_EQ(lines(result.err), 1u) << result.err;
  EXPECT_EQ(folder.entries(), std::vector<std::string>{"broken.hdr"});
}

TEST(CliViewer, RequestsThatCannotWorkAreUsageErrors) {
  TemporaryDirectory folder;
  const std::string page = (folder / "page.html").string();
  const std::vector<std::vector<std::string>> requests{
      {"view", sample, "-o", sample},                                         // the page would replace the input
      {"view", sample, "-O", folder.path().string()},                         // one page, not a folder of them
      {"view", sample, "-o", page, "--viewer", page},                         // the page is -o
      {"view", "-"},                                                          // standard input needs -o
      {sample, "-o", (folder / "out.png").string(), "--viewer-size", "big"},  // not a size
      {sample, "-O", folder.path().string(), "--viewer", page},               // one page per run
      {"view", sample, "-o", page, "--glare"},                                // the page maps no veil
  };
  for (const auto& arguments : requests) {
    const auto result = run_wardtone(arguments);
    EXPECT_EQ(result.exit_code, 2) << arguments[arguments.size() - 1] << ": " << result.err;
    EXPECT_EQ(result.err.rfind("wardtone: error: ", 0), 0u) << result.err;
    EXPECT_EQ(lines(result.err), 1u) << result.err;
  }
  EXPECT_TRUE(folder.entries().empty());
}

}  // namespace
}  // namespace wardtone
