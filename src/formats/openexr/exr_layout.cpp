// SPDX-License-Identifier: MIT
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfHeader.h>
#include <fmt/format.h>

#include <algorithm>
#include <string>
#include <vector>

#include "formats/openexr/exr_detail.hpp"

namespace wardtone::openexr::detail {
namespace {

const char* type_name(Imf::PixelType type) {
  switch (type) {
    case Imf::UINT: return "uint";
    case Imf::HALF: return "half";
    case Imf::FLOAT: return "float";
    default: return "?";
  }
}

}  // namespace

std::vector<std::string> describe_layout(const FileHeaders& headers, int part_read, const ChannelChoice& choice) {
  std::vector<std::string> lines;
  for (std::size_t i = 0; i < headers.parts.size(); ++i) {
    const Imf::Header& header = headers.parts[i];
    const bool read = static_cast<int>(i) == part_read;
    // fmt, not operator+: GCC 12 warns (-Wrestrict) on "literal" + std::string.
    std::string line = fmt::format("part {}", i);
    if (header.hasName()) line += fmt::format(" \"{}\"", header.name());
    if (header.hasType()) line += fmt::format(" ({})", header.type());
    const Imath::Box2i& data = header.dataWindow();
    line += fmt::format(", data window {}:", describe_box(data.min.x, data.min.y, data.max.x, data.max.y));
    for (auto channel = header.channels().begin(); channel != header.channels().end(); ++channel) {
      const std::string name = channel.name();
      const Imf::Channel& sampling = channel.channel();
      line += fmt::format(" {} {}", name, type_name(sampling.type));
      if (sampling.xSampling != 1 || sampling.ySampling != 1)
        line += fmt::format(" {}x{}", sampling.xSampling, sampling.ySampling);
      const bool chosen = std::find(choice.names.begin(), choice.names.end(), name) != choice.names.end();
      if (read && chosen) line += " (read)";
    }
    if (read) line += choice.mode == ColourMode::luminance_chroma ? "; read as Y RY BY" : "; the part read";
    lines.push_back(std::move(line));
  }
  return lines;
}

}  // namespace wardtone::openexr::detail
