// SPDX-License-Identifier: MIT
// The adaptation statistic on luminances already computed: LuminanceStatistics
// alone, without the decoder or the RGB-to-luminance step (pipeline_bench
// has those). The median counts each pixel once though it makes two passes.
#include <benchmark/benchmark.h>

#include "wardtone/core/adaptation.hpp"
#include "workload.hpp"

namespace wardtone::bench {
namespace {

void adaptation_statistic(benchmark::State& state, AdaptationKind kind) {
  const Workload& workload = Workload::get();
  const auto [width, height] = workload.size;
  AdaptationSettings settings;
  settings.kind = kind;
  for (auto _ : state) {
    LuminanceStatistics statistics(settings, width, height);
    for (std::int64_t y = 0; y < height; ++y) statistics.add_row(y, workload.luminance_row(y));
    if (statistics.needs_second_pass()) {
      statistics.begin_second_pass();
      for (std::int64_t y = 0; y < height; ++y) statistics.add_row_second_pass(y, workload.luminance_row(y));
    }
    benchmark::DoNotOptimize(statistics.summary());
  }
  count_pixels(state, workload.size.pixels());
}

// The first pass as the pipeline runs it: rows two at a time, their totals
// added in row order.
void adaptation_statistic_two_rows(benchmark::State& state) {
  const Workload& workload = Workload::get();
  const auto [width, height] = workload.size;
  for (auto _ : state) {
    LuminanceStatistics statistics(AdaptationSettings{}, width, height);
    RowTotals first, second;
    std::int64_t y = 0;
    for (; y + 1 < height; y += 2) {
      statistics.add_two_rows(y, workload.luminance_row(y), workload.luminance_row(y + 1), first, second);
      statistics.add_totals(first);
      statistics.add_totals(second);
    }
    if (y < height) statistics.add_row(y, workload.luminance_row(y));
    benchmark::DoNotOptimize(statistics.summary());
  }
  count_pixels(state, workload.size.pixels());
}

BENCHMARK_CAPTURE(adaptation_statistic, mean, AdaptationKind::mean)->Apply(timed_in_milliseconds);
BENCHMARK(adaptation_statistic_two_rows)->Name("adaptation_statistic/mean_two_rows")->Apply(timed_in_milliseconds);
BENCHMARK_CAPTURE(adaptation_statistic, median, AdaptationKind::median)->Apply(timed_in_milliseconds);

}  // namespace
}  // namespace wardtone::bench
