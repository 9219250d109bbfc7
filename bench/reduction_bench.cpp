// SPDX-License-Identifier: MIT
// Reduction before mapping (--downsample, --crop): the reducing reader over
// the picture in memory, so that the box filter's own cost shows without a
// decoder. Pixels counted are the input's, the work a reduction does.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "wardtone/formats/memory_image.hpp"
#include "wardtone/formats/reduction.hpp"
#include "workload.hpp"

namespace wardtone::bench {
namespace {

void reduce_in_memory(benchmark::State& state, std::int64_t factor) {
  const Workload& workload = Workload::get();
  Reduction reduction;
  reduction.downsample = factor;
  // A crop of the whole picture: the reducing reader's copy alone.
  if (factor == 1) reduction.crop = Region{0, 0, workload.size.width, workload.size.height};
  auto reader = reduce(std::make_unique<MemoryImageReader>(workload.info, workload.stored()), reduction);
  std::vector<float> row(static_cast<std::size_t>(reader->info().width) * 3);
  for (auto _ : state) {
    for (std::int64_t y = 0; y < reader->info().height; ++y) reader->read_row(row);
    benchmark::DoNotOptimize(row.data());
    reader->restart();
  }
  count_pixels(state, workload.size.pixels());
}

BENCHMARK_CAPTURE(reduce_in_memory, downsample_1_crop_only, 1)->Apply(timed_in_milliseconds);
BENCHMARK_CAPTURE(reduce_in_memory, downsample_2, 2)->Apply(timed_in_milliseconds);
BENCHMARK_CAPTURE(reduce_in_memory, downsample_4, 4)->Apply(timed_in_milliseconds);

}  // namespace
}  // namespace wardtone::bench
