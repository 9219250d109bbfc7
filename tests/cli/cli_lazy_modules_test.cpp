// SPDX-License-Identifier: MIT
// Start-up (issue #19): a shared build opens libavif, libjxl and cairo only
// when a run writes AVIF or JPEG XL or draws a legend's text; a module that
// cannot be loaded fails that run alone, in one line.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "support/command.hpp"
#include "wardtone/config.hpp"

namespace wardtone {
namespace {

using testing::run_wardtone;
using testing::TemporaryDirectory;

const std::string room = std::string(WARDTONE_SOURCE_DIR) + "/sample/daylit_room.hdr";

// The dynamic loader's own account of what it opened (LD_DEBUG=libs), into
// a file so that the program's standard error stays its own.
std::string libraries_loaded(const TemporaryDirectory& folder, const std::vector<std::string>& arguments) {
  const auto log = folder / "ld";
  const auto result = run_wardtone(arguments, "", "export LD_DEBUG=libs LD_DEBUG_OUTPUT=" + log.string());
  EXPECT_EQ(result.exit_code, 0) << result.err;
  std::string text;
  for (const auto& entry : std::filesystem::directory_iterator(folder.path()))
    if (entry.path().filename().string().rfind("ld.", 0) == 0) {
      text += testing::read_file(entry.path());
      std::filesystem::remove(entry.path());
    }
  return text;
}

TEST(LazyModules, PlainRunsLoadNoneOfTheCodecLibraries) {
  if (!WARDTONE_CODEC_MODULES) GTEST_SKIP() << "a static build links the codecs in";
  TemporaryDirectory folder;
  for (const auto& arguments :
       {std::vector<std::string>{"--version"}, std::vector<std::string>{room, "-o", (folder / "out.png").string()}}) {
    const std::string loaded = libraries_loaded(folder, arguments);
    EXPECT_NE(loaded.find("libpng16"), std::string::npos) << "LD_DEBUG gave no account";
    for (const char* library : {"libavif", "libjxl", "libcairo", "libX11", "libfontconfig", "libaom"})
      EXPECT_EQ(loaded.find(library), std::string::npos) << library << " loaded by " << arguments.back();
  }
}

TEST(LazyModules, EachModuleIsOpenedWhenItsOutputIsAsked) {
  if (!WARDTONE_CODEC_MODULES) GTEST_SKIP() << "a static build links the codecs in";
  TemporaryDirectory folder;
  struct Case {
    std::vector<std::string> arguments;
    const char* library;
  };
  for (const Case& c : {Case{{room, "-o", (folder / "out.avif").string()}, "libavif"},
                        Case{{room, "-o", (folder / "out.jxl").string()}, "libjxl"},
                        Case{{room, "-o", (folder / "out.png").string(), "--falsecolor",
                              (folder / "false.png").string()},
                             "libcairo"}}) {
    const std::string loaded = libraries_loaded(folder, c.arguments);
    EXPECT_NE(loaded.find(c.library), std::string::npos) << c.library;
  }
}

TEST(LazyModules, AMissingModuleFailsOnlyTheRunThatNeedsIt) {
  if (!WARDTONE_CODEC_MODULES) GTEST_SKIP() << "a static build links the codecs in";
  TemporaryDirectory folder;
  std::filesystem::create_directory(folder / "no_modules");
  const std::string prelude = "export WARDTONE_MODULE_DIR=" + (folder / "no_modules").string();

  const auto avif = run_wardtone({room, "-o", (folder / "out.avif").string()}, "", prelude);
  EXPECT_EQ(avif.exit_code, 1);
  const std::string expected = "wardtone: error: " + (folder / "out.avif").string() +
                               ": AVIF output needs libavif, which could not be loaded: " +
                               (folder / "no_modules").string() + "/libwardtone_avif-";
  EXPECT_EQ(avif.err.rfind(expected, 0), 0u) << avif.err;
  EXPECT_EQ(std::count(avif.err.begin(), avif.err.end(), '\n'), 1) << avif.err;
  EXPECT_FALSE(std::filesystem::exists(folder / "out.avif"));

  const auto legend =
      run_wardtone({room, "-o", (folder / "a.png").string(), "--falsecolor", (folder / "f.png").string()}, "", prelude);
  EXPECT_EQ(legend.exit_code, 1);
  EXPECT_NE(legend.err.find("false-colour legend: its text needs cairo, which could not be loaded: "),
            std::string::npos)
      << legend.err;
  EXPECT_EQ(std::count(legend.err.begin(), legend.err.end(), '\n'), 1) << legend.err;

  const auto plain = run_wardtone({room, "-o", (folder / "out.png").string(), "--quiet"}, "", prelude);
  EXPECT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_EQ(plain.err, "");
  EXPECT_TRUE(std::filesystem::exists(folder / "out.png"));
}

}  // namespace
}  // namespace wardtone
