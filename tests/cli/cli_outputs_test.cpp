// SPDX-License-Identifier: MIT
// A run's outputs: none may name the input or another output, standard
// output takes one at most, a run that fails leaves none of them, and names
// with any bytes never break the report or reach the terminal raw.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/command.hpp"
#include "support/picture_bytes.hpp"

namespace wardtone {
namespace {

using testing::read_file;
using testing::run_wardtone;
using testing::TemporaryDirectory;
using testing::write_file;
namespace fs = std::filesystem;

class CommandLineOutputs : public ::testing::Test {
 protected:
  void SetUp() override {
    picture_ = testing::grey_radiance(16, 8, 128, 136);
    write_file(input(), picture_);
  }
  std::string input() const { return (folder_ / "in.hdr").string(); }
  std::string path(const std::string& name) const { return (folder_ / name).string(); }
  void expect_input_intact() const { EXPECT_EQ(read_file(input()), picture_); }

  TemporaryDirectory folder_;
  std::string picture_;
};

TEST_F(CommandLineOutputs, NoExtraMayOverwriteTheInput) {
  for (const char* option : {"--html", "--falsecolor", "--visibility", "--report"}) {
    SCOPED_TRACE(option);
    const auto result = run_wardtone({input(), "-o", path("out.png"), option, input()});
    EXPECT_EQ(result.exit_code, 2);
    EXPECT_NE(result.err.find("is the input picture"), std::string::npos) << result.err;
    expect_input_intact();
    EXPECT_FALSE(fs::exists(path("out.png")));
  }
  // A hard link is the same file under another name.
  fs::create_hard_link(input(), path("alias.hdr"));
  EXPECT_EQ(run_wardtone({input(), "-o", path("out.png"), "--html", path("alias.hdr")}).exit_code, 2);
  expect_input_intact();
}

TEST_F(CommandLineOutputs, NoTwoOutputsMayNameTheSameFile) {
  const std::vector<std::vector<std::string>> clashes{
      {"-o", path("x.png"), "--falsecolor", path("x.png")},
      {"-o", path("out.png"), "--html", path("h"), "--visibility", path("h")},
      {"-o", path("out.png"), "--report", path("./sub/../out.png")},
  };
  fs::create_directory(path("sub"));
  for (std::vector<std::string> arguments : clashes) {
    arguments.insert(arguments.begin(), input());
    const auto result = run_wardtone(arguments);
    EXPECT_EQ(result.exit_code, 2) << result.err;
    EXPECT_NE(result.err.find("both name this file"), std::string::npos) << result.err;
  }
  EXPECT_FALSE(fs::exists(path("x.png")));
  EXPECT_FALSE(fs::exists(path("out.png")));
}

TEST_F(CommandLineOutputs, StandardOutputTakesOneOutputAtMost) {
  const auto two = run_wardtone({input(), "-o", "-", "--falsecolor", "-"});
  EXPECT_EQ(two.exit_code, 2);
  EXPECT_TRUE(two.out.empty());
  EXPECT_NE(two.err.find("both name standard output"), std::string::npos) << two.err;
  EXPECT_EQ(run_wardtone({input(), "-o", path("o.png"), "--report", "-", "--html", "-"}).exit_code, 2);
  // Standard output opened onto the input (1<>in.hdr) is the input.
  const auto onto_input =
      run_wardtone({input(), "-o", "-"}, "", "exec 1<>'" + input() + "'");
  EXPECT_EQ(onto_input.exit_code, 2);
  expect_input_intact();
}

TEST_F(CommandLineOutputs, ARunThatFailsLeavesNoneOfItsOutputs) {
  fs::create_directory(path("folder"));
  const auto folder = run_wardtone({input(), "-o", path("o.png"), "--falsecolor", path("f.png"), "--html",
                                    path("folder") + "/"});
  EXPECT_EQ(folder.exit_code, 2);
  EXPECT_NE(folder.err.find("is a folder"), std::string::npos) << folder.err;
  // A report that cannot reach standard output is an error, and nothing is left.
  const auto full = run_wardtone({input(), "-o", path("o.png"), "--falsecolor", path("f.png"), "--report", "-"}, "",
                                 "exec 1>/dev/full");
  EXPECT_EQ(full.exit_code, 1);
  EXPECT_NE(full.err.find("cannot write the report to standard output"), std::string::npos) << full.err;
  EXPECT_FALSE(fs::exists(path("o.png")));
  EXPECT_FALSE(fs::exists(path("f.png")));
  EXPECT_EQ(folder_.entries(), (std::vector<std::string>{"folder", "in.hdr"}));
}

TEST_F(CommandLineOutputs, NamesWithAnyBytesNeitherBreakTheReportNorReachTheTerminal) {
  const std::string hostile = path("bad\xFF\x1B]0;pwned\x07.hdr");
  write_file(hostile, picture_);
  const auto result = run_wardtone({hostile, "-o", path("out\xFE.png"), "--report", "-", "--html", path("p.html")});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto report = nlohmann::json::parse(result.out);
  EXPECT_NE(report["input"].get<std::string>().find("bad\xEF\xBF\xBD\x1B]0;pwned\x07.hdr"), std::string::npos);
  EXPECT_NE(report["output"].get<std::string>().find("out\xEF\xBF\xBD.png"), std::string::npos);
  EXPECT_NE(read_file(path("p.html")).find("bad\xEF\xBF\xBD"), std::string::npos);
  // A missing file of that name: the error line escapes the controls.
  fs::remove(hostile);
  const auto missing = run_wardtone({hostile, "-o", path("o2.png")});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_EQ(missing.err.find('\x1B'), std::string::npos) << missing.err;
  EXPECT_EQ(missing.err.find('\x07'), std::string::npos);
  EXPECT_NE(missing.err.find("\\x1b]0;pwned\\x07"), std::string::npos) << missing.err;
}

TEST_F(CommandLineOutputs, ABatchReportMayNotNameAnOutputOrAnInput) {
  fs::create_directory(path("out"));
  write_file(path("b.hdr"), picture_);
  const auto onto_output =
      run_wardtone({input(), path("b.hdr"), "-O", path("out"), "--report", path("out/b.png")});
  EXPECT_EQ(onto_output.exit_code, 2) << onto_output.err;
  EXPECT_TRUE(fs::is_empty(path("out")));
  EXPECT_EQ(run_wardtone({input(), path("b.hdr"), "-O", path("out"), "--report", path("b.hdr")}).exit_code, 2);
  EXPECT_EQ(read_file(path("b.hdr")), picture_);
  // Names with any bytes in a batch report: an array, and a summary line.
  const std::string hostile = path("c\xFF.hdr");
  write_file(hostile, "not a picture");
  const auto batch = run_wardtone({input(), hostile, "-O", path("out"), "--report", path("all.json")});
  EXPECT_EQ(batch.exit_code, 1);
  EXPECT_NE(batch.err.find("1 of 2 converted"), std::string::npos) << batch.err;
  const auto array = nlohmann::json::parse(read_file(path("all.json")));
  ASSERT_EQ(array.size(), 2u);
  EXPECT_NE(array[1]["input"].get<std::string>().find("c\xEF\xBF\xBD.hdr"), std::string::npos);
}

}  // namespace
}  // namespace wardtone
