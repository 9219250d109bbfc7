// SPDX-License-Identifier: MIT
// Many files in one call, and outputs that stay whole whatever happens.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "support/command.hpp"
#include "support/interrupted_run.hpp"
#include "support/picture_bytes.hpp"

namespace wardtone {
namespace {

using testing::read_file;
using testing::run_wardtone;
using testing::TemporaryDirectory;
using testing::write_file;

std::string grey_picture(int width, int height, int mantissa, int exponent) {
  return testing::grey_radiance(width, height, mantissa, exponent);
}

TEST(Batch, ConvertsEveryGoodFileAndNamesTheBadOne) {
  TemporaryDirectory in, out;
  write_file(in / "a.hdr", grey_picture(4, 3, 128, 129));
  write_file(in / "b.hdr", grey_picture(5, 2, 100, 130));
  write_file(in / "broken.hdr", "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 9 +X 9\n\x01\x02");
  write_file(in / "c.hdr", grey_picture(2, 2, 200, 131));
  auto result = run_wardtone({(in / "a.hdr").string(), (in / "b.hdr").string(), (in / "broken.hdr").string(),
                              (in / "c.hdr").string(), "-O", out.path().string(), "--report",
                              (out / "reports.json").string()});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find("wardtone: error: " + (in / "broken.hdr").string() + ": "), std::string::npos)
      << result.err;
  EXPECT_NE(result.err.find("wardtone: 3 of 4 converted, 1 failed"), std::string::npos) << result.err;
  EXPECT_EQ(result.err.find('\r'), std::string::npos) << "no progress bar when standard error is not a terminal";
  EXPECT_EQ(out.entries(), (std::vector<std::string>{"a.png", "b.png", "c.png", "reports.json"}));
  auto reports = nlohmann::json::parse(read_file(out / "reports.json"));
  ASSERT_EQ(reports.size(), 4u);
  EXPECT_EQ(reports[0]["width"], 4);
  EXPECT_EQ(reports[1]["width"], 5);
  EXPECT_EQ(reports[2]["input"], (in / "broken.hdr").string());
  EXPECT_TRUE(reports[2].contains("error"));
  EXPECT_EQ(reports[3]["width"], 2);
}

TEST(Batch, QuietFormatAndParallelismGiveTheSameFiles) {
  TemporaryDirectory in, one, two;
  std::vector<std::string> inputs;
  for (int i = 0; i < 6; ++i) {
    std::string name = fmt::format("p{}.hdr", i);
    write_file(in / name, grey_picture(9 + i, 4, 90 + 10 * i, 128 + i));
    inputs.push_back((in / name).string());
  }
  auto serial = inputs, parallel = inputs;
  for (auto* arguments : {&serial, &parallel}) {
    arguments->insert(arguments->end(), {"--format", "ppm", "--quiet"});
  }
  serial.insert(serial.end(), {"-O", one.path().string(), "--jobs", "1"});
  parallel.insert(parallel.end(), {"-O", two.path().string(), "--jobs", "4"});
  auto a = run_wardtone(serial);
  auto b = run_wardtone(parallel);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(a.err, "");  // --quiet: not even the summary
  ASSERT_EQ(one.entries().size(), 6u);
  EXPECT_EQ(one.entries(), two.entries());
  for (const auto& name : one.entries()) EXPECT_EQ(read_file(one / name), read_file(two / name)) << name;
  EXPECT_EQ(one.entries()[0], "p0.ppm");
}

TEST(Batch, MoreJobsThanThreadsPrintNothingUnderQuiet) {
  // oneTBB warns on stderr when an arena asks for more threads than allowed.
  TemporaryDirectory in, out;
  write_file(in / "a.hdr", grey_picture(4, 3, 128, 129));
  write_file(in / "b.hdr", grey_picture(5, 2, 100, 130));
  for (const std::vector<std::string>& threads :
       {std::vector<std::string>{"--jobs", "64"}, std::vector<std::string>{"--jobs", "64", "--threads", "1"}}) {
    std::vector<std::string> arguments{(in / "a.hdr").string(), (in / "b.hdr").string(), "-O", out.path().string(),
                                       "-q"};
    arguments.insert(arguments.end(), threads.begin(), threads.end());
    auto result = run_wardtone(arguments);
    EXPECT_EQ(result.exit_code, 0) << result.err;
    EXPECT_EQ(result.err, "") << threads[1];
    EXPECT_EQ(out.entries(), (std::vector<std::string>{"a.png", "b.png"}));
  }
}

TEST(Batch, ShowsProgressOnATerminal) {
  if (std::system("command -v script > /dev/null") != 0) GTEST_SKIP() << "util-linux script is missing";
  TemporaryDirectory in, out;
  write_file(in / "a.hdr", grey_picture(4, 3, 128, 129));
  write_file(in / "b.hdr", grey_picture(4, 3, 128, 130));
  // script(1) gives the program a pseudo-terminal, as a person's shell would.
  std::string command = fmt::format("script -qec \"'{}' '{}' '{}' -O '{}'\" /dev/null > '{}' 2>&1", WARDTONE_EXECUTABLE,
                                    (in / "a.hdr").string(), (in / "b.hdr").string(), out.path().string(),
                                    (in / "screen").string());
  ASSERT_EQ(std::system(command.c_str()), 0);
  std::string screen = read_file(in / "screen");
  EXPECT_NE(screen.find("[2/2]"), std::string::npos) << screen;
  EXPECT_NE(screen.find("files/s"), std::string::npos) << screen;
  EXPECT_NE(screen.find("2 of 2 converted, 0 failed"), std::string::npos) << screen;
}

TEST(Batch, UsageMistakesExitWithTwo) {
  TemporaryDirectory in;
  write_file(in / "a.hdr", grey_picture(2, 2, 128, 129));
  std::filesystem::create_directory(in / "x");
  write_file(in / "x" / "a.hdr", grey_picture(2, 2, 128, 129));
  const std::string a = (in / "a.hdr").string(), xa = (in / "x" / "a.hdr").string();
  for (const auto& arguments : std::vector<std::vector<std::string>>{
           {a, xa, "-o", (in / "out.png").string()},                 // several inputs need -O
           {a, "-O", a},                                             // a file, not a folder
           {a, xa, "-O", in.path().string()},                        // both would write a.png
           {a, "-o", (in / "o.png").string(), "-O", in.path().string()},
           {"-", "-O", in.path().string()}}) {
    auto result = run_wardtone(arguments);
    EXPECT_EQ(result.exit_code, 2) << arguments.back() << result.err;
  }
}

TEST(OutputSafety, AWriteErrorIsReportedAndLeavesNoTemporary) {
  TemporaryDirectory directory;
  write_file(directory / "big.hdr", grey_picture(300, 300, 128, 129));
  // A file-size limit makes write() fail with EFBIG once SIGXFSZ is ignored,
  // as a full disk would fail it with ENOSPC.
  std::string command = fmt::format("sh -c \"trap '' XFSZ; ulimit -f 8; '{}' '{}' -o '{}' 2> '{}'\"",
                                    WARDTONE_EXECUTABLE, (directory / "big.hdr").string(),
                                    (directory / "out.ppm").string(), (directory / "err").string());
  int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  std::string err = read_file(directory / "err");
  EXPECT_NE(err.find("write failed"), std::string::npos) << err;
  std::filesystem::remove(directory / "err");
  EXPECT_EQ(directory.entries(), std::vector<std::string>{"big.hdr"});
}

TEST(OutputSafety, FullStandardOutputIsAnError) {
  TemporaryDirectory directory;
  write_file(directory / "a.hdr", grey_picture(64, 64, 128, 129));
  std::string command = fmt::format("'{}' '{}' -o - > /dev/full 2> '{}'", WARDTONE_EXECUTABLE,
                                    (directory / "a.hdr").string(), (directory / "err").string());
  int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_NE(read_file(directory / "err").find("wardtone: error: -: write failed"), std::string::npos)
      << read_file(directory / "err");
}

TEST(OutputSafety, AnInterruptRemovesTheTemporary) {
  testing::expect_signal_removes_temporary(SIGTERM);
}

TEST(OutputSafety, TwoWritersOfOneOutputNeverMix) {
  TemporaryDirectory directory;
  write_file(directory / "dim.hdr", grey_picture(400, 300, 128, 120));
  write_file(directory / "bright.hdr", grey_picture(400, 300, 128, 140));
  const std::string out = (directory / "out.ppm").string();
  std::string command = fmt::format("'{0}' '{1}' -o '{3}' --adapt 50 & '{0}' '{2}' -o '{3}' --adapt 50 & wait",
                                    WARDTONE_EXECUTABLE, (directory / "dim.hdr").string(),
                                    (directory / "bright.hdr").string(), out);
  ASSERT_EQ(std::system(command.c_str()), 0);
  auto a = run_wardtone({(directory / "dim.hdr").string(), "-o", (directory / "a.ppm").string(), "--adapt", "50"});
  auto b =
      run_wardtone({(directory / "bright.hdr").string(), "-o", (directory / "b.ppm").string(), "--adapt", "50"});
  ASSERT_EQ(a.exit_code, 0);
  ASSERT_EQ(b.exit_code, 0);
  std::string result = read_file(out);
  EXPECT_TRUE(result == read_file(directory / "a.ppm") || result == read_file(directory / "b.ppm"));
  EXPECT_EQ(directory.entries().size(), 5u);  // no temporaries left
}

}  // namespace
}  // namespace wardtone
