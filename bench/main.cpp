// SPDX-License-Identifier: MIT
// Google Benchmark's main, with the thread pool bounded by
// WARDTONE_BENCH_THREADS (as `wardtone --threads` bounds it), so that one
// binary measures every stage on 1 thread and on N.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <cstdio>
#include <cstdlib>
#include <memory>

int main(int argc, char** argv) {
  std::unique_ptr<tbb::global_control> thread_limit;
  if (const char* text = std::getenv("WARDTONE_BENCH_THREADS"); text != nullptr && *text != '\0') {
    const long threads = std::strtol(text, nullptr, 10);
    if (threads < 1) {
      std::fprintf(stderr, "wardtone_bench: WARDTONE_BENCH_THREADS=%s: expected a positive whole number\n", text);
      return 2;
    }
    thread_limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                         static_cast<std::size_t>(threads));
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
