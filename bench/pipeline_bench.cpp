// SPDX-License-Identifier: MIT
// The library's two passes as the command line runs them on the usual job
// (Radiance new-style RLE in, 8-bit sRGB PNG out), so that the stages above
// can be weighed against their sum: analyse from a file and from memory (the
// decoder's share), and the whole tone mapping into a PNG file.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "decoder_inputs.hpp"
#include "wardtone/formats/registry.hpp"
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
  MemoryReader reader(Workload::get());
  for (auto _ : state) {
    reader.restart();
    benchmark::DoNotOptimize(analyse(reader, ToneMapSettings{}));
  }
  count_pixels(state, picture_size().pixels());
}

void tone_map_radiance_to_png(benchmark::State& state) {
  const auto input = decoder_input(DecoderInput::radiance_new_rle).string();
  const std::string output_path = (scratch_directory() / "tone_mapped.png").string();
  const PictureSize size = picture_size();
  const ToneMapSettings settings;
  WriterOptions options;
  options.width = size.width;
  options.height = size.height;
  options.encoding = settings.encoding;
  for (auto _ : state) {
    auto reader = open_image(InputFile::open(input));
    const Analysis analysis = analyse(*reader, settings);
    OutputFile output(output_path, output_access(OutputFormat::png));
    auto writer = make_image_writer(output, OutputFormat::png, options);
    benchmark::DoNotOptimize(render(*reader, analysis, settings.encoding, *writer));
    output.commit();
    std::filesystem::remove(output_path);  // see encode_bench.cpp: no rename over a file
  }
  count_pixels(state, size.pixels());
}

BENCHMARK(analyse_radiance_file)->Apply(timed_in_milliseconds);
BENCHMARK(analyse_memory)->Apply(timed_in_milliseconds);
BENCHMARK(tone_map_radiance_to_png)->Apply(timed_in_milliseconds);

}  // namespace
}  // namespace wardtone::bench
