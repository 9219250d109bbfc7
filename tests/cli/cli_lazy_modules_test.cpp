// SPDX-License-Identifier: MIT
// Start-up (issue #19): a shared build opens libtiff, OpenEXR, libavif,
// libjxl and cairo only when a run reads or writes TIFF or OpenEXR, writes
// AVIF or JPEG XL or draws a legend's text; a module that cannot be loaded
// fails that run alone, in one line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "support/command.hpp"
#include "support/tiff_files.hpp"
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
    for (const char* library : {"libtiff", "libwebp", "libzstd", "libLerc", "libOpenEXR", "libImath", "libIex",
                                "libavif", "libjxl", "libcairo", "libX11", "libfontconfig", "libaom"})
      EXPECT_EQ(loaded.find(library), std::string::npos) << library << " loaded by " << arguments.back();
  }
}

TEST(LazyModules, EachModuleIsOpenedWhenARunNeedsIt) {
  if (!WARDTONE_CODEC_MODULES) GTEST_SKIP() << "a static build links the codecs in";
  TemporaryDirectory folder;
  struct Case {
    std::vector<std::string> arguments;
    const char* library;
  };
  // An OpenEXR file written, then read: each run opens the module anew. A
  // float TIFF made with libtiff itself, read.
  const std::string exr = (folder / "room.exr").string();
  testing::StoredTiff spec;
  spec.width = 8;
  spec.height = 6;
  const std::string tiff = (folder / "float.tif").string();
  const std::vector<std::uint8_t> tiff_bytes =
      testing::make_tiff(spec, [](std::uint32_t column, std::uint32_t row, int sample) {
        return static_cast<float>(1 + column + row + static_cast<std::uint32_t>(sample));
      });
  testing::write_file(tiff, std::string(tiff_bytes.begin(), tiff_bytes.end()));
  for (const Case& c : {Case{{room, "-o", (folder / "out.tif").string()}, "libtiff"},
                        Case{{tiff, "-o", (folder / "from_tiff.png").string(), "--scale", "100"}, "libtiff"},
                        Case{{room, "-o", exr}, "libOpenEXR"},
                        Case{{exr, "-o", (folder / "from_exr.png").string()}, "libOpenEXR"},
                        Case{{room, "-o", (folder / "out.avif").string()}, "libavif"},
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

  const auto tiff = run_wardtone({room, "-o", (folder / "out.tif").string()}, "", prelude);
  EXPECT_EQ(tiff.exit_code, 1);
  EXPECT_NE(tiff.err.find(": TIFF output needs libtiff, which could not be loaded: "), std::string::npos) << tiff.err;
  EXPECT_EQ(std::count(tiff.err.begin(), tiff.err.end(), '\n'), 1) << tiff.err;
  EXPECT_FALSE(std::filesystem::exists(folder / "out.tif"));

  // An OpenEXR input, made with the modules, read without them.
  const std::string exr = (folder / "room.exr").string();
  ASSERT_EQ(run_wardtone({room, "-o", exr, "--quiet"}).exit_code, 0);
  const auto read = run_wardtone({exr, "-o", (folder / "from_exr.png").string()}, "", prelude);
  EXPECT_EQ(read.exit_code, 1);
  EXPECT_EQ(read.err.rfind("wardtone: error: " + exr + ": OpenEXR input needs OpenEXR, which could not be loaded: ", 0),
            0u)
      << read.err;
  EXPECT_EQ(std::count(read.err.begin(), read.err.end(), '\n'), 1) << read.err;
  EXPECT_FALSE(std::filesystem::exists(folder / "from_exr.png"));

  const auto plain = run_wardtone({room, "-o", (folder / "out.png").string(), "--quiet"}, "", prelude);
  EXPECT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_EQ(plain.err, "");
  EXPECT_TRUE(std::filesystem::exists(folder / "out.png"));
}

}  // namespace
}  // namespace wardtone
