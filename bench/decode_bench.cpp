// SPDX-License-Identifier: MIT
// Decoders: open (header and validation) and every row, from a file the
// page cache holds, so that the number is the decoder's and not the disk's.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <span>
#include <vector>

#include "decoder_inputs.hpp"
#include "wardtone/formats/format_table.hpp"
#include "wardtone/io/input_file.hpp"
#include "workload.hpp"

namespace wardtone::bench {
namespace {

void decode(benchmark::State& state, DecoderInput input) {
  const auto path = decoder_input(input).string();
  const PictureSize size = picture_size();
  std::vector<float> row(static_cast<std::size_t>(size.width) * 3);
  for (auto _ : state) {
    auto reader = open_image(InputFile::open(path));
    for (std::int64_t y = 0; y < size.height; ++y) reader->read_row(row);
    benchmark::DoNotOptimize(row.data());
    benchmark::ClobberMemory();
  }
  count_pixels(state, size.pixels());
}

// As the pipeline reads: bands of about 2^18 pixels through read_rows,
// which readers may spread over the threads (WARDTONE_BENCH_THREADS).
void decode_bands(benchmark::State& state, DecoderInput input) {
  const auto path = decoder_input(input).string();
  const PictureSize size = picture_size();
  const std::int64_t band_rows = std::clamp<std::int64_t>((std::int64_t{1} << 18) / size.width, 1, size.height);
  std::vector<float> band(static_cast<std::size_t>(band_rows * size.width) * 3);
  for (auto _ : state) {
    auto reader = open_image(InputFile::open(path));
    for (std::int64_t y = 0; y < size.height; y += band_rows) {
      const std::int64_t rows = std::min(band_rows, size.height - y);
      reader->read_rows(std::span(band).first(static_cast<std::size_t>(rows * size.width) * 3));
    }
    benchmark::DoNotOptimize(band.data());
    benchmark::ClobberMemory();
  }
  count_pixels(state, size.pixels());
}

// Both passes of the pipeline (statistics, then mapping), row by row: for
// orders other than top-down rows the cost must stay that of the file order
// (one decode, then reading back), not grow with the picture.
void decode_two_passes(benchmark::State& state, DecoderInput input) {
  const auto path = decoder_input(input).string();
  const PictureSize size = picture_size();
  std::vector<float> row(static_cast<std::size_t>(size.width) * 3);
  for (auto _ : state) {
    auto reader = open_image(InputFile::open(path));
    for (int pass = 0; pass < 2; ++pass) {
      if (pass == 1) reader->restart();
      for (std::int64_t y = 0; y < size.height; ++y) reader->read_row(row);
    }
    benchmark::DoNotOptimize(row.data());
    benchmark::ClobberMemory();
  }
  count_pixels(state, 2 * size.pixels());
}

BENCHMARK_CAPTURE(decode, radiance_new_rle, DecoderInput::radiance_new_rle)->Apply(timed_in_milliseconds);
BENCHMARK_CAPTURE(decode_bands, radiance_new_rle, DecoderInput::radiance_new_rle)->Apply(timed_in_milliseconds);
BENCHMARK_CAPTURE(decode, radiance_old_rle, DecoderInput::radiance_old_rle)->Apply(timed_in_milliseconds);
BENCHMARK_CAPTURE(decode, radiance_flat, DecoderInput::radiance_flat)->Apply(timed_in_milliseconds);
BENCHMARK_CAPTURE(decode, openexr_zip, DecoderInput::openexr_zip)->Apply(timed_in_milliseconds);
BENCHMARK_CAPTURE(decode, openexr_piz, DecoderInput::openexr_piz)->Apply(timed_in_milliseconds);
BENCHMARK_CAPTURE(decode, openexr_none, DecoderInput::openexr_none)->Apply(timed_in_milliseconds);
BENCHMARK_CAPTURE(decode, tiff_float, DecoderInput::tiff_float)->Apply(timed_in_milliseconds);
BENCHMARK_CAPTURE(decode, tiff_logluv, DecoderInput::tiff_logluv)->Apply(timed_in_milliseconds);
BENCHMARK_CAPTURE(decode_bands, tiff_float, DecoderInput::tiff_float)->Apply(timed_in_milliseconds);
BENCHMARK_CAPTURE(decode_bands, tiff_logluv, DecoderInput::tiff_logluv)->Apply(timed_in_milliseconds);
BENCHMARK_CAPTURE(decode, pfm, DecoderInput::pfm)->Apply(timed_in_milliseconds);
// Two passes, as the pipeline reads: the second is served by the spool.
BENCHMARK_CAPTURE(decode_two_passes, radiance_new_rle, DecoderInput::radiance_new_rle)->Apply(timed_in_milliseconds);
BENCHMARK_CAPTURE(decode_two_passes, radiance_x_major, DecoderInput::radiance_x_major)->Apply(timed_in_milliseconds);
BENCHMARK_CAPTURE(decode_two_passes, tiff_float, DecoderInput::tiff_float)->Apply(timed_in_milliseconds);
BENCHMARK_CAPTURE(decode_two_passes, tiff_float_orientation6, DecoderInput::tiff_float_orientation6)
    ->Apply(timed_in_milliseconds);
BENCHMARK_CAPTURE(decode_two_passes, tiff_float_orientation6_separate, DecoderInput::tiff_float_orientation6_separate)
    ->Apply(timed_in_milliseconds);

}  // namespace
}  // namespace wardtone::bench
