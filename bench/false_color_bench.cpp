// SPDX-License-Identifier: MIT
// The false-colour writer on the benchmark picture's luminances, into
// memory: the palette and PNG alone, and with contour lines (the 5x5
// binomial filter of METHOD.md §6 on top).
#include <benchmark/benchmark.h>

#include <cstdint>

#include "pipeline/false_color.hpp"
#include "wardtone/io/byte_sink.hpp"
#include "workload.hpp"

namespace wardtone::bench {
namespace {

void false_colour(benchmark::State& state) {
  const Workload& workload = Workload::get();
  const int contours = static_cast<int>(state.range(0));
  FalseColorSettings settings;
  settings.contours = contours;
  const FalseColorMap map = false_color_map(settings, workload.analysis.luminance);
  FalseColorStyle style;
  style.contours = contours;
  for (auto _ : state) {
    MemorySink sink;
    FalseColorWriter writer(sink, workload.size.width, workload.size.height, map, style);
    for (std::int64_t y = 0; y < workload.size.height; ++y)
      writer.observe(RenderedRow{y, workload.stored_row(y), workload.luminance_row(y), {}, {}});
    writer.finish();
    benchmark::DoNotOptimize(sink.bytes().size());
  }
  count_pixels(state, workload.size.pixels());
}

BENCHMARK(false_colour)->Arg(0)->Arg(4)->Apply(timed_in_milliseconds);

}  // namespace
}  // namespace wardtone::bench
