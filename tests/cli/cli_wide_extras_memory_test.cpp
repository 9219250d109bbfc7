// SPDX-License-Identifier: MIT
// The extras on a very wide picture (issue #18): --falsecolor, --visibility
// and --html together on a 2^22 x 1 picture run under an address-space limit
// that a few rows' worth of buffers per extra fits and the old copies did
// not (a row-sized PNG batch per thread, a 48-byte visibility state per
// pixel, a filtered copy of every PNG row).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/address_space_limit.hpp"
#include "support/command.hpp"

namespace wardtone {
namespace {

using testing::run_wardtone;
using testing::TemporaryDirectory;

constexpr std::int64_t width = std::int64_t{1} << 22;

// Measured with --threads 2 (address space, MiB): the plain conversion
// needs 184, all three extras 535; before they needed 901. The limit leaves
// 170 MiB of room and is 200 MiB short of the old need.
constexpr std::uint64_t limit_kib = 704 * 1024;

// A little-endian PFM, one row: a gradient over four decades, so that the
// false colour has every band, the visibility map every step size.
void write_wide_pfm(const std::filesystem::path& path) {
  std::ofstream file(path, std::ios::binary);
  const std::string header = fmt::format("PF\n{} 1\n-1.0\n", width);
  file.write(header.data(), static_cast<std::streamsize>(header.size()));
  std::vector<float> chunk;
  constexpr std::int64_t chunk_pixels = 1 << 16;
  for (std::int64_t first = 0; first < width; first += chunk_pixels) {
    chunk.clear();
    for (std::int64_t x = first; x < first + chunk_pixels; ++x) {
      const auto level = static_cast<float>(std::pow(10.0, -1.0 + 4.0 * static_cast<double>(x) / (width - 1)));
      chunk.insert(chunk.end(), {0.9f * level, level, 1.1f * level});
    }
    file.write(reinterpret_cast<const char*>(chunk.data()), static_cast<std::streamsize>(chunk.size() * sizeof(float)));
  }
  if (!file) throw std::runtime_error("cannot write " + path.string());
}

// Width and height from a PNG's IHDR, without decoding megabytes of rows.
std::array<std::uint32_t, 2> png_size(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::array<unsigned char, 24> start{};
  file.read(reinterpret_cast<char*>(start.data()), start.size());
  auto number = [&](std::size_t at) {
    return std::uint32_t{start[at]} << 24 | std::uint32_t{start[at + 1]} << 16 | std::uint32_t{start[at + 2]} << 8 |
           std::uint32_t{start[at + 3]};
  };
  return {number(16), number(20)};
}

TEST(WideExtrasMemory, FalseColourVisibilityAndPageStayWithinAFewRows) {
  if (testing::address_space_sanitizer)
    GTEST_SKIP() << "ulimit -v cannot work under a sanitizer: its shadow memory alone is far beyond any limit";
  TemporaryDirectory directory;
  const auto picture = directory / "wide.pfm";
  write_wide_pfm(picture);
  const auto path = [&](const std::string& name) { return (directory / name).string(); };
  const auto result = run_wardtone({picture.string(), "--scale", "179", "-o", path("out.png"), "--falsecolor",
                                    path("false.png"), "--visibility", path("visibility.png"), "--html",
                                    path("page.html"), "--threads", "2", "-q"},
                                   "", testing::address_space_prelude(limit_kib));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  // The outputs are the whole picture's, each with its legend below it.
  for (const char* name : {"out.png", "false.png", "visibility.png"}) {
    const auto [png_width, png_height] = png_size(directory / name);
    EXPECT_EQ(png_width, static_cast<std::uint32_t>(width)) << name;
    EXPECT_EQ(png_height == 1, std::string(name) == "out.png") << name << ": " << png_height << " rows";
  }
  EXPECT_GT(std::filesystem::file_size(directory / "page.html"), std::uintmax_t{1} << 20);
}

}  // namespace
}  // namespace wardtone
