// SPDX-License-Identifier: MIT
// Writes a sequence of benchmark frames as a renderer would
// (openexr_frame.hpp), each frame the tiled sample room moved a few pixels,
// so that no two frames are alike.
#include <fmt/format.h>

#include <cstdint>
#include <cstdio>
#include <exception>
#include <string>
#include <string_view>

#include "openexr_frame.hpp"
#include "tiled_scene.hpp"

namespace {

// How far each frame moves the scene: a slow pan.
constexpr std::int64_t pan_pixels_per_frame = 7;

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5 && argc != 6) {
    std::fprintf(stderr, "usage: wardtone_make_bench_frames PATTERN WIDTH HEIGHT FRAMES [SAMPLE.hdr]\n"
                         "  PATTERN holds one {} for the frame number, as fmt writes it: frames/f_{:04d}.exr\n");
    return 2;
  }
  const std::int64_t width = wardtone::bench::whole_argument(argv[2], 8, 16384);
  const std::int64_t height = wardtone::bench::whole_argument(argv[3], 1, 16384);
  const std::int64_t frames = wardtone::bench::whole_argument(argv[4], 1, 100000);
  if (width < 0 || height < 0 || frames < 0) {
    std::fprintf(stderr, "wardtone_make_bench_frames: WIDTH and HEIGHT must be 8..16384 and 1..16384, FRAMES 1..100000\n");
    return 2;
  }
  try {
    const wardtone::bench::TiledScene scene(argc == 6 ? argv[5] : wardtone::bench::default_sample_path());
    for (std::int64_t frame = 0; frame < frames; ++frame)
      wardtone::bench::write_openexr_frame(fmt::format(fmt::runtime(argv[1]), frame), scene, width, height,
                                           pan_pixels_per_frame * frame);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "wardtone_make_bench_frames: error: %s\n", error.what());
    return 1;
  }
  return 0;
}
