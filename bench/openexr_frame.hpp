// SPDX-License-Identifier: MIT
#pragma once

// The tiled scene as an OpenEXR frame, as renderers and compositors write
// them: HALF R, G, B, PIZ, absolute units (whiteLuminance 179 over the
// scene's stored values, in its primaries) and a frame rate. Rows are written
// one at a time: a frame costs a row's memory.

#include <cstdint>
#include <string>

#include "tiled_scene.hpp"

namespace wardtone::bench {

// `pan` moves the scene that many pixels to the left, so that the frames of
// a sequence differ.
void write_openexr_frame(const std::string& path, const TiledScene& scene, std::int64_t width, std::int64_t height,
                         std::int64_t pan = 0);

}  // namespace wardtone::bench
