// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace wardtone::detail {

// How the viewer page holds its picture. At full resolution the stored
// floats themselves (lossless); reduced, Radiance's RGBE (a third of the
// size; the box filter has already replaced the values, and RGBE keeps 8
// significant bits per channel, as Radiance pictures do).
enum class PictureEncoding { float32, rgbe };

// The bytes of `pixels` (rgb triples) in that encoding, with the bytes of
// each sample split into planes (every sample's first byte, then every
// second byte...): neighbouring values share their high bytes, so deflate
// finds long runs there. Then compressed as a zlib stream, which the page
// inflates with the browser's DecompressionStream("deflate").
std::string encode_viewer_picture(std::span<const float> pixels, PictureEncoding encoding);

}  // namespace wardtone::detail
