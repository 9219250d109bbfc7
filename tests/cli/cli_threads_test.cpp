// SPDX-License-Identifier: MIT
// --threads: the work is cut the same way whatever the thread count, so
// every output and every report figure must be byte for byte the same (a
// PNG: its picture, since igzip may deflate the same pixels otherwise).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/command.hpp"
#include "support/png_decode.hpp"

namespace wardtone {
namespace {

using testing::read_file;
using testing::run_wardtone;
using testing::TemporaryDirectory;
using testing::write_file;

// Flat RGBE of 700x600 pixels: more rows than one band of the pipeline
// (2^18 pixels) and than one PNG strip, varied enough that every sum,
// histogram bin and compressed strip differs, with a few light sources.
std::string varied_picture(int width, int height) {
  std::string bytes = fmt::format("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y {} +X {}\n", height, width);
  bytes.reserve(bytes.size() + static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
  std::uint32_t state = 12345;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      state = state * 1664525u + 1013904223u;
      const int noise = static_cast<int>(state >> 28);
      const bool light = (x * 7 + y * 13) % 997 == 0;
      const int exponent = light ? 145 : 124 + (x * 9 / width) + (y * 3 / height);
      // Mantissas from 32 to 250: never 1,1,1 (an old-RLE marker) or a 2,2 line start.
      bytes += static_cast<char>(64 + (x % 97) + noise);
      bytes += static_cast<char>(32 + (y % 151) + noise);
      bytes += static_cast<char>(100 + ((x + y) % 101));
      bytes += static_cast<char>(exponent);
    }
  }
  return bytes;
}

struct Case {
  std::string name;
  std::vector<std::string> options;
};

TEST(Threads, OutputsAndReportsAreTheSameForOneTwoAndThreeThreads) {
  TemporaryDirectory directory;
  const auto input = directory / "varied.hdr";
  write_file(input, varied_picture(700, 600));
  const std::vector<Case> cases = {
      {"out.png", {}},
      {"out16.png", {"--bits", "16", "--png-level", "6"}},
      {"median.png", {"--adapt", "median", "--clip", "hue"}},
      {"ferwerda.png", {"--method", "ferwerda", "--adapt", "logmean"}},
      {"fixation.png", {"--fixation", "100,100;600,500", "--fov", "60"}},
      {"histogram.png", {"--method", "histogram", "--fov", "60"}},
      {"human.png", {"--human", "--fixation", "100,100", "--fixation-weight", "0.3", "--fov", "60"}},
      {"out.jpg", {}},
      {"out.tif", {}},
      {"out.exr", {}},
      {"out.hdr", {}},
      {"out.ppm", {}},
  };
  for (const Case& each : cases) {
    std::string first_output;
    nlohmann::json first_report;
    for (const char* threads : {"1", "2", "3"}) {
      SCOPED_TRACE(fmt::format("{} with --threads {}", each.name, threads));
      const auto output = directory / fmt::format("{}-{}", threads, each.name);
      const auto report = directory / fmt::format("{}-{}.json", threads, each.name);
      std::vector<std::string> arguments = {input.string(),  "-o",        output.string(), "--report",
                                            report.string(), "--threads", threads};
      arguments.insert(arguments.end(), each.options.begin(), each.options.end());
      const auto result = run_wardtone(arguments);
      ASSERT_EQ(result.exit_code, 0) << result.err;
      nlohmann::json figures = nlohmann::json::parse(read_file(report));
      // Only the timing and the file names may differ.
      for (const char* key : {"seconds", "output", "report"}) figures.erase(key);
      const std::string bytes = read_file(output);
      ASSERT_GT(bytes.size(), 1000u);
      if (first_output.empty()) {
        first_output = bytes;
        first_report = figures;
        continue;
      }
      // A PNG's image data may be deflated otherwise (docs/PERFORMANCE.md):
      // its picture must be the same; every other format, its bytes.
      if (output.extension() == ".png")
        EXPECT_EQ(test::picture_difference(test::decode_png(output),
                                           test::decode_png(directory / fmt::format("1-{}", each.name))),
                  "");
      else
        EXPECT_TRUE(bytes == first_output) << "the output bytes differ from --threads 1";
      EXPECT_EQ(figures, first_report);
    }
  }
}

// An OpenEXR input is decoded once within --memory-budget, on OpenEXR's
// threads, and in every pass at 0: the same bytes every way.
TEST(Threads, AnOpenExrInputGivesTheSameBytesKeptOrDecodedTwice) {
  TemporaryDirectory directory;
  write_file(directory / "varied.hdr", varied_picture(700, 600));
  const auto input = directory / "in.exr";
  ASSERT_EQ(run_wardtone({(directory / "varied.hdr").string(), "-o", input.string(), "--quiet"}).exit_code, 0);
  std::string first;
  for (const char* threads : {"1", "2", "3"})
    for (const char* budget : {"64", "0", "1"}) {
      SCOPED_TRACE(fmt::format("--threads {} --memory-budget {}", threads, budget));
      const auto output = directory / fmt::format("{}-{}.png", threads, budget);
      const auto result = run_wardtone({input.string(), "-o", output.string(), "--threads", threads, "--memory-budget",
                                        budget, "--adapt", "median"});
      ASSERT_EQ(result.exit_code, 0) << result.err;
      const std::string bytes = read_file(output);
      ASSERT_GT(bytes.size(), 1000u);
      if (first.empty()) first = output.string();
      EXPECT_EQ(test::picture_difference(test::decode_png(first), test::decode_png(output)), "");
    }
  EXPECT_NE(run_wardtone({input.string(), "-o", (directory / "x.png").string(), "--memory-budget", "-1"}).exit_code, 0);
}

TEST(Threads, RejectsAThreadCountBelowOne) {
  TemporaryDirectory directory;
  write_file(directory / "in.hdr", varied_picture(8, 2));
  const auto result =
      run_wardtone({(directory / "in.hdr").string(), "-o", (directory / "out.png").string(), "--threads", "0"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("--threads"), std::string::npos) << result.err;
}

}  // namespace
}  // namespace wardtone
