// SPDX-License-Identifier: MIT
// The library's two passes as the command line runs them on the usual job
// (Radiance new-style RLE in, 8-bit sRGB PNG out), so that the stages above
// can be weighed against their sum: analyse from a file and from memory (the
// decoder's share), and the whole conversion into a PNG file (convert(), as
// the command line calls it).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "decoder_inputs.hpp"
#include "wardtone/convert.hpp"
#include "wardtone/formats/format_table.hpp"
#include "wardtone/formats/memory_image.hpp"
#include "wardtone/io/input_file.hpp"
#include "wardtone/io/output_file.hpp"
#include "wardtone/pipeline/tone_map.hpp"
#include "workload.hpp"

namespace wardtone::bench {
namespace {

void analyse_radiance_file(benchmark::State& state) {
  const auto path = decoder_input(DecoderInput::radiance_new_rle).string();
  for (auto _ : state) {
    auto reader = open_image(InputFile::open(path));
    benchmark::DoNotOptimize(analyse(*reader, ToneMapSettings{}));
  }
  count_pixels(state, picture_size().pixels());
}

void analyse_memory(benchmark::State& state) {
  MemoryImageReader reader(Workload::get().info, Workload::get().stored());
  for (auto _ : state) {
    reader.restart();
    benchmark::DoNotOptimize(analyse(reader, ToneMapSettings{}));
  }
  count_pixels(state, picture_size().pixels());
}

void tone_map_radiance_to_png(benchmark::State& state) {
  ConvertRequest request;
  request.input = decoder_input(DecoderInput::radiance_new_rle).string();
  request.output = (scratch_directory() / "tone_mapped.png").string();
  for (auto _ : state) {
    benchmark::DoNotOptimize(convert(request));
    std::filesystem::remove(request.output);  // see encode_bench.cpp: no rename over a file
  }
  count_pixels(state, picture_size().pixels());
}

BENCHMARK(analyse_radiance_file)->Apply(timed_in_milliseconds);
BENCHMARK(analyse_memory)->Apply(timed_in_milliseconds);
BENCHMARK(tone_map_radiance_to_png)->Apply(timed_in_milliseconds);

}  // namespace
}  // namespace wardtone::bench
