// SPDX-License-Identifier: MIT
// DisplayMapper::map_row for the HDR displays: PQ (a per-channel curve,
// the same code tables as sRGB) and HLG (the inverse OOTF per pixel, then
// the curve), 16-bit codes on BT.2020 primaries, beside mapping_bench's sRGB.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "wardtone/core/display.hpp"
#include "workload.hpp"

namespace wardtone::bench {
namespace {

void map_to_hdr_display(benchmark::State& state, TransferFunction::Kind kind) {
  const Workload& workload = Workload::get();
  const auto [width, height] = workload.size;
  DisplayEncoding encoding;
  encoding.transfer.kind = kind;
  encoding.transfer.peak = 1000.0;
  encoding.bits = 16;
  encoding.primaries = bt2020_primaries;
  const DisplayMapper mapper(workload.display, encoding);
  std::vector<std::uint16_t> codes(static_cast<std::size_t>(width) * 3);
  for (auto _ : state) {
    for (std::int64_t y = 0; y < height; ++y) mapper.map_row(workload.stored_row(y), codes);
    benchmark::DoNotOptimize(codes.data());
    benchmark::ClobberMemory();
  }
  count_pixels(state, workload.size.pixels());
}

BENCHMARK_CAPTURE(map_to_hdr_display, pq16, TransferFunction::Kind::pq)->Apply(timed_in_milliseconds);
BENCHMARK_CAPTURE(map_to_hdr_display, hlg16, TransferFunction::Kind::hlg)->Apply(timed_in_milliseconds);

}  // namespace
}  // namespace wardtone::bench
