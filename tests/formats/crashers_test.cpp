// SPDX-License-Identifier: MIT
// Inputs on which a fuzz target (or a sanitizer run) once crashed, kept
// under tests/data/crashers/TARGET/. Each is replayed through the exact
// path its target took (fuzz/fuzz_harness.hpp, the code the target runs)
// and through the program's whole conversion. A broken file must be
// refused with a wardtone::Error; one named NAME.valid.EXT is a good
// picture that crashed, and must convert. A crash, a sanitizer report or
// any other exception fails the test, so the suite under .ci/sanitizers
// checks the fixes too.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "../../fuzz/fuzz_harness.hpp"
#include "support/exr_fixture.hpp"
#include "wardtone/core/errors.hpp"

namespace {

namespace fs = std::filesystem;

struct Crasher {
  std::string target;  // the folder: radiance, pfm, openexr, tiff, pipeline
  fs::path path;
};

// gtest's name for a parameter in its messages.
[[maybe_unused]] void PrintTo(const Crasher& crasher, std::ostream* out) { *out << crasher.path.string(); }

fs::path crashers_folder() { return fs::path(WARDTONE_SOURCE_DIR) / "tests" / "data" / "crashers"; }

std::vector<Crasher> kept_crashers() {
  std::vector<Crasher> crashers;
  std::error_code error;
  if (!fs::is_directory(crashers_folder(), error)) return crashers;
  for (const auto& folder : fs::directory_iterator(crashers_folder()))
    if (folder.is_directory())
      for (const auto& file : fs::directory_iterator(folder.path()))
        if (file.is_regular_file()) crashers.push_back({folder.path().filename().string(), file.path()});
  std::sort(crashers.begin(), crashers.end(), [](const Crasher& a, const Crasher& b) { return a.path < b.path; });
  return crashers;
}

std::string test_name(const ::testing::TestParamInfo<Crasher>& info) {
  std::string name = info.param.target + "_" + info.param.path.filename().string();
  for (char& c : name)
    if (std::isalnum(static_cast<unsigned char>(c)) == 0) c = '_';
  return name;
}

class Crashers : public ::testing::TestWithParam<Crasher> {};

TEST_P(Crashers, AreRefusedWithAnErrorOrConvert) {
  const Crasher& crasher = GetParam();
  const std::vector<std::uint8_t> bytes = wardtone::testing::file_bytes(crasher.path);
  if (crasher.path.filename().string().find(".valid.") != std::string::npos) {
    EXPECT_NO_THROW(wardtone::fuzz::run_target(crasher.target, bytes.data(), bytes.size()));
    EXPECT_NO_THROW(wardtone::fuzz::convert(bytes.data(), bytes.size()));
  } else {
    EXPECT_THROW(wardtone::fuzz::run_target(crasher.target, bytes.data(), bytes.size()), wardtone::Error);
    EXPECT_THROW(wardtone::fuzz::convert(bytes.data(), bytes.size()), wardtone::Error);
  }
}

INSTANTIATE_TEST_SUITE_P(Kept, Crashers, ::testing::ValuesIn(kept_crashers()), test_name);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(Crashers);

TEST(CrasherFolder, HoldsOnlySmallInputsOfKnownTargets) {
  for (const Crasher& crasher : kept_crashers()) {
    SCOPED_TRACE(crasher.path.string());
    EXPECT_TRUE(crasher.target == "radiance" || crasher.target == "pfm" || crasher.target == "openexr" ||
                crasher.target == "tiff" || crasher.target == "pipeline");
    // Minimised inputs are tiny; a large one belongs in ../shared/data.
    EXPECT_LE(fs::file_size(crasher.path), 64u * 1024u);
  }
}

}  // namespace
