// SPDX-License-Identifier: MIT
// DisplayMapper::map_row with the analysis's n on the stored values: the
// matrix, clipping, sRGB transfer and quantisation of the second pass.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "wardtone/core/display.hpp"
#include "workload.hpp"

namespace wardtone::bench {
namespace {

template <typename Code>
void map_rows(benchmark::State& state, const DisplayEncoding& encoding) {
  const Workload& workload = Workload::get();
  const auto [width, height] = workload.size;
  const DisplayMapper mapper(workload.display, encoding);
  std::vector<Code> codes(static_cast<std::size_t>(width) * 3);
  std::int64_t clipped = 0;
  for (auto _ : state) {
    for (std::int64_t y = 0; y < height; ++y) clipped += mapper.map_row(workload.stored_row(y), codes);
    benchmark::DoNotOptimize(codes.data());
    benchmark::ClobberMemory();
  }
  count_pixels(state, workload.size.pixels());
  // The share of clipped pixels says how much of the picture takes the clipping branch.
  state.counters["clipped"] =
      static_cast<double>(clipped) / (static_cast<double>(state.iterations()) * static_cast<double>(width * height));
}

void map_to_display(benchmark::State& state, int bits, ClipMode clip) {
  DisplayEncoding encoding;  // sRGB
  encoding.bits = bits;
  encoding.clip = clip;
  if (bits > 8) {
    map_rows<std::uint16_t>(state, encoding);
  } else {
    map_rows<std::uint8_t>(state, encoding);
  }
}

BENCHMARK_CAPTURE(map_to_display, srgb8_channel_clip, 8, ClipMode::channel)->Apply(timed_in_milliseconds);
BENCHMARK_CAPTURE(map_to_display, srgb16_channel_clip, 16, ClipMode::channel)->Apply(timed_in_milliseconds);
BENCHMARK_CAPTURE(map_to_display, srgb8_hue_clip, 8, ClipMode::hue)->Apply(timed_in_milliseconds);

}  // namespace
}  // namespace wardtone::bench
