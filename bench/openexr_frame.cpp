// SPDX-License-Identifier: MIT
#include "openexr_frame.hpp"

#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStandardAttributes.h>

#include <vector>

namespace wardtone::bench {

void write_openexr_frame(const std::string& path, const TiledScene& scene, std::int64_t width, std::int64_t height,
                         std::int64_t pan) {
  Imf::Header header(static_cast<int>(width), static_cast<int>(height));
  header.compression() = Imf::PIZ_COMPRESSION;
  for (const char* name : {"R", "G", "B"}) header.channels().insert(name, Imf::Channel(Imf::HALF));
  const Primaries& p = scene.info().primaries;
  const auto v2 = [](Chromaticity c) { return Imath::V2f(static_cast<float>(c.x), static_cast<float>(c.y)); };
  Imf::addChromaticities(header, Imf::Chromaticities(v2(p.red), v2(p.green), v2(p.blue), v2(p.white)));
  Imf::addWhiteLuminance(header, 179.0f);
  Imf::addFramesPerSecond(header, Imf::Rational(24, 1));
  Imf::OutputFile file(path.c_str(), header);

  std::vector<float> scene_row(static_cast<std::size_t>(width + pan) * 3);
  std::vector<half> halves(static_cast<std::size_t>(width) * 3);
  Imf::FrameBuffer buffer;
  // A y stride of 0: every scanline comes from the one row buffer.
  char* base = reinterpret_cast<char*>(halves.data());
  for (int c = 0; c < 3; ++c)
    buffer.insert(std::string(1, "RGB"[c]), Imf::Slice(Imf::HALF, base + c * sizeof(half), 3 * sizeof(half), 0));
  file.setFrameBuffer(buffer);
  for (std::int64_t y = 0; y < height; ++y) {
    scene.fill_row(y, scene_row);
    for (std::size_t i = 0; i < halves.size(); ++i) halves[i] = half(scene_row[static_cast<std::size_t>(pan) * 3 + i]);
    file.writePixels(1);
  }
}

}  // namespace wardtone::bench
