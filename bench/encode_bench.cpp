// SPDX-License-Identifier: MIT
// Encoders through the format table, as the command line uses them, into a file
// in the scratch folder (page cache, no sync): display codes for the integer
// formats, the stored floats for Radiance and OpenEXR.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "wardtone/formats/format_table.hpp"
#include "wardtone/io/output_file.hpp"
#include "workload.hpp"

namespace wardtone::bench {
namespace {

struct Encoder {
  const char* format = "png";
  int bits = 8;
  std::optional<int> png_level = std::nullopt;  // the row's default when unset
};

void encode(benchmark::State& state, Encoder encoder) {
  const Workload& workload = Workload::get();
  const auto [width, height] = workload.size;
  const FormatRow& format = *find_format(encoder.format);
  WriterRequest request;
  request.width = width;
  request.height = height;
  request.encoding.bits = encoder.bits;
  if (encoder.png_level) request.options["png-level"] = *encoder.png_level;
  request.software = "wardtone_bench";
  const std::string path = (scratch_directory() / ("output." + std::string(format.name))).string();
  std::uintmax_t file_bytes = 0;
  for (auto _ : state) {
    OutputFile output(path, format.needs_seekable_output ? OutputAccess::seekable : OutputAccess::sequential);
    auto writer = make_image_writer(output, format, request);
    for (std::int64_t y = 0; y < height; ++y) {
      switch (writer->sample_type()) {
        case SampleType::uint8: writer->write_row(workload.codes8_row(y)); break;
        case SampleType::uint16: writer->write_row(workload.codes16_row(y)); break;
        case SampleType::float32: writer->write_row(std::as_bytes(workload.stored_row(y))); break;
      }
    }
    writer->finish();
    output.commit();
    // A rename over an existing file makes ext4 (auto_da_alloc) write it to
    // disk, a wait that the command line's users rarely have and that would
    // swamp the encoder's time.
    file_bytes = std::filesystem::file_size(path);
    std::filesystem::remove(path);
  }
  count_pixels(state, workload.size.pixels());
  // What the time buys: bytes a pixel of the file written.
  state.counters["bytes/px"] = static_cast<double>(file_bytes) / static_cast<double>(workload.size.pixels());
}

BENCHMARK_CAPTURE(encode, png8_level1_default, Encoder{"png", 8, 1})->Apply(timed_in_milliseconds);
BENCHMARK_CAPTURE(encode, png8_level2, Encoder{"png", 8, 2})->Apply(timed_in_milliseconds);
BENCHMARK_CAPTURE(encode, png8_level6, Encoder{"png", 8, 6})->Apply(timed_in_milliseconds);
BENCHMARK_CAPTURE(encode, png8_level9, Encoder{"png", 8, 9})->Apply(timed_in_milliseconds);
BENCHMARK_CAPTURE(encode, png16_level1, Encoder{"png", 16, 1})->Apply(timed_in_milliseconds);
BENCHMARK_CAPTURE(encode, jpeg_q92, Encoder{"jpeg"})->Apply(timed_in_milliseconds);
BENCHMARK_CAPTURE(encode, tiff8, Encoder{"tiff"})->Apply(timed_in_milliseconds);
BENCHMARK_CAPTURE(encode, ppm8, Encoder{"ppm"})->Apply(timed_in_milliseconds);
BENCHMARK_CAPTURE(encode, radiance, Encoder{"hdr"})->Apply(timed_in_milliseconds);
BENCHMARK_CAPTURE(encode, openexr, Encoder{"exr"})->Apply(timed_in_milliseconds);

}  // namespace
}  // namespace wardtone::bench
