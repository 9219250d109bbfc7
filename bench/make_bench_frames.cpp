// SPDX-License-Identifier: MIT
// Writes a sequence of benchmark frames as a renderer would: OpenEXR, half
// floats, PIZ, absolute units (whiteLuminance) and a frame rate, each frame
// the tiled sample room moved a few pixels, so that no two frames are alike.
// Rows are written one at a time: a frame costs a row's memory.
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <fmt/format.h>

#include <Imath/half.h>

#include <cstdint>
#include <cstdio>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

#include "tiled_scene.hpp"

namespace {

// How far each frame moves the scene: a slow pan.
constexpr std::int64_t pan_pixels_per_frame = 7;

void write_frame(const std::string& path, const wardtone::bench::TiledScene& scene, int width, int height,
                 std::int64_t frame) {
  Imf::Header header(width, height);
  header.compression() = Imf::PIZ_COMPRESSION;
  for (const char* name : {"R", "G", "B"}) header.channels().insert(name, Imf::Channel(Imf::HALF));
  // The scene's stored values are Radiance's: 179 times them is cd/m², in its primaries.
  const wardtone::Primaries& p = scene.info().primaries;
  const auto v2 = [](wardtone::Chromaticity c) { return Imath::V2f(static_cast<float>(c.x), static_cast<float>(c.y)); };
  Imf::addChromaticities(header, Imf::Chromaticities(v2(p.red), v2(p.green), v2(p.blue), v2(p.white)));
  Imf::addWhiteLuminance(header, 179.0f);
  Imf::addFramesPerSecond(header, Imf::Rational(24, 1));
  Imf::OutputFile file(path.c_str(), header);

  const std::int64_t pan = pan_pixels_per_frame * frame;
  std::vector<float> scene_row(static_cast<std::size_t>(width + pan) * 3);
  std::vector<half> channels(static_cast<std::size_t>(width) * 3);
  Imf::FrameBuffer buffer;
  // yStride 0: every row of the file is read from the same one-row buffer.
  for (int c = 0; c < 3; ++c)
    buffer.insert(c == 0 ? "R" : c == 1 ? "G" : "B",
                  Imf::Slice(Imf::HALF, reinterpret_cast<char*>(channels.data() + c), 3 * sizeof(half), 0));
  file.setFrameBuffer(buffer);
  for (int y = 0; y < height; ++y) {
    scene.fill_row(y, scene_row);
    for (std::size_t i = 0; i < channels.size(); ++i)
      channels[i] = half(scene_row[static_cast<std::size_t>(pan) * 3 + i]);
    file.writePixels(1);
  }
}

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
      write_frame(fmt::format(fmt::runtime(argv[1]), frame), scene, static_cast<int>(width), static_cast<int>(height),
                  frame);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "wardtone_make_bench_frames: error: %s\n", error.what());
    return 1;
  }
  return 0;
}
