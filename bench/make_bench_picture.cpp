// SPDX-License-Identifier: MIT
// Writes a benchmark picture of any size: the tiled sample room as a Radiance
// RGBE file (new-style RLE, absolute units), one row at a time, so that a
// 16384 x 8192 picture costs the memory of a row and the sample, not 1.5 GiB.
// An OUTPUT ending in .exr gets an OpenEXR frame instead (openexr_frame.hpp).
#include <cstdint>
#include <cstdio>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "openexr_frame.hpp"
#include "tiled_scene.hpp"
#include "wardtone/formats/radiance.hpp"
#include "wardtone/io/output_file.hpp"
#include "wardtone/version.hpp"

int main(int argc, char** argv) {
  if (argc != 4 && argc != 5) {
    std::fprintf(stderr, "usage: wardtone_make_bench_picture OUTPUT.hdr|OUTPUT.exr WIDTH HEIGHT [SAMPLE.hdr]\n");
    return 2;
  }
  // 8..32767 columns keep the file new-style RLE (the format's limit); rows
  // are bounded only by what the reader accepts.
  const std::int64_t width = wardtone::bench::whole_argument(argv[2], 8, 32767);
  const std::int64_t height = wardtone::bench::whole_argument(argv[3], 1, std::int64_t{1} << 20);
  if (width < 0 || height < 0) {
    std::fprintf(stderr, "wardtone_make_bench_picture: WIDTH must be 8..32767 and HEIGHT 1..1048576\n");
    return 2;
  }
  try {
    const wardtone::bench::TiledScene scene(argc == 5 ? argv[4] : wardtone::bench::default_sample_path());
    if (std::string_view(argv[1]).ends_with(".exr")) {
      wardtone::bench::write_openexr_frame(argv[1], scene, width, height);
      return 0;
    }
    wardtone::OutputFile output(argv[1]);
    wardtone::radiance::WriterSettings settings;
    settings.width = width;
    settings.height = height;
    settings.header_lines = {fmt::format("SOFTWARE=wardtone_make_bench_picture {}", wardtone::version_string)};
    auto writer = wardtone::radiance::make_writer(output, settings);
    std::vector<float> row(static_cast<std::size_t>(width) * 3);
    for (std::int64_t y = 0; y < height; ++y) {
      scene.fill_row(y, row);
      writer->write_row(std::as_bytes(std::span(row)));
    }
    writer->finish();
    output.commit();
  } catch (const std::exception& error) {
    std::fprintf(stderr, "wardtone_make_bench_picture: error: %s\n", error.what());
    return 1;
  }
  return 0;
}
