// SPDX-License-Identifier: MIT
#include "workload.hpp"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

#include <fmt/format.h>
#include <unistd.h>

#include "wardtone/core/display.hpp"

namespace wardtone::bench {

namespace {

std::int64_t size_from_environment(const char* name, std::int64_t fallback, std::int64_t low, std::int64_t high) {
  const char* text = std::getenv(name);
  if (text == nullptr || *text == '\0') return fallback;
  const std::string_view view(text);
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(view.data(), view.data() + view.size(), value);
  if (error != std::errc{} || end != view.data() + view.size() || value < low || value > high)
    throw std::invalid_argument(fmt::format("{}={}: expected a whole number from {} to {}", name, view, low, high));
  return value;
}

class ScratchDirectory {
 public:
  ScratchDirectory() {
    std::string pattern = (std::filesystem::temp_directory_path() / "wardtone_bench.XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr)
      throw std::system_error(errno, std::generic_category(), fmt::format("mkdtemp {}", pattern));
    path_ = pattern;
  }
  ScratchDirectory(const ScratchDirectory&) = delete;
  ScratchDirectory& operator=(const ScratchDirectory&) = delete;
  ~ScratchDirectory() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace

PictureSize picture_size() {
  static const PictureSize size = [] {
    PictureSize result;
    result.width = size_from_environment("WARDTONE_BENCH_WIDTH", result.width, 8, 32767);
    result.height = size_from_environment("WARDTONE_BENCH_HEIGHT", result.height, 1, 65536);
    return result;
  }();
  return size;
}

const Workload& Workload::get() {
  static const Workload workload;
  return workload;
}

Workload::Workload() : size(picture_size()), info(scene.info()) {
  info.width = size.width;
  info.height = size.height;
  const auto pixels = static_cast<std::size_t>(size.pixels());
  stored_.resize(pixels * 3);
  for (std::int64_t y = 0; y < size.height; ++y)
    scene.fill_row(y, std::span(stored_).subspan(static_cast<std::size_t>(y * size.width * 3),
                                                 static_cast<std::size_t>(size.width * 3)));

  const Vec3 weights = absolute_luminance_weights(info);
  luminance_.resize(pixels);
  for (std::size_t i = 0; i < pixels; ++i)
    luminance_[i] = weights[0] * stored_[3 * i] + weights[1] * stored_[3 * i + 1] + weights[2] * stored_[3 * i + 2];

  MemoryImageReader reader(info, stored());
  analysis = analyse(reader, ToneMapSettings{});
  display = analysis.to_display;

  codes8_.resize(pixels * 3);
  codes16_.resize(pixels * 3);
  DisplayEncoding encoding;
  const DisplayMapper mapper8(display, encoding);
  encoding.bits = 16;
  const DisplayMapper mapper16(display, encoding);
  const auto row_length = static_cast<std::size_t>(size.width * 3);
  for (std::int64_t y = 0; y < size.height; ++y) {
    const auto start = static_cast<std::size_t>(y) * row_length;
    mapper8.map_row(stored_row(y), std::span(codes8_).subspan(start, row_length));
    mapper16.map_row(stored_row(y), std::span(codes16_).subspan(start, row_length));
  }
}

const std::filesystem::path& scratch_directory() {
  static const ScratchDirectory directory;
  return directory.path();
}

void count_pixels(benchmark::State& state, std::int64_t pixels_per_iteration) {
  const auto pixels = static_cast<double>(state.iterations()) * static_cast<double>(pixels_per_iteration);
  state.counters["Mpx/s"] =
      benchmark::Counter(pixels / 1e6, benchmark::Counter::kIsRate | benchmark::Counter::kAvgThreads);
}

void timed_in_milliseconds(benchmark::internal::Benchmark* benchmark) {
  benchmark->UseRealTime()->Unit(benchmark::kMillisecond);
}

}  // namespace wardtone::bench
