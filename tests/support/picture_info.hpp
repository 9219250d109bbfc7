// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "wardtone/formats/image.hpp"
#include "wardtone/formats/memory_image.hpp"

namespace wardtone::testing {

// Radiance-like picture info: default primaries, 179 lm/W, no exposure.
ImageInfo radiance_like_info(std::int64_t width, std::int64_t height);

// Row `row` of what `writer` kept, its samples as numbers: the codes of an
// 8- or 16-bit writer, the values of a float one.
std::vector<std::uint16_t> row_codes(const MemoryImageWriter& writer, std::size_t row);
std::vector<float> row_floats(const MemoryImageWriter& writer, std::size_t row);

// How many pixel centres of a side x side square lie in its inscribed
// circle: a fisheye's image circle, counted independently of DataMask.
std::int64_t inscribed_circle_pixels(std::int64_t side);

}  // namespace wardtone::testing
