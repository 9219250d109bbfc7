// SPDX-License-Identifier: MIT
// Internals shared by the TIFF sources and their tests; not public API.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

#include "wardtone/formats/tiff.hpp"

namespace wardtone::tiff::detail {

// Largest band of display rows held for the orientations and layouts that
// cannot stream row by row (one row at least). Tests use small bands.
inline constexpr std::size_t default_band_bytes = std::size_t{64} << 20;

std::unique_ptr<ImageReader> open_reader(InputFile input, std::size_t band_bytes,
                                         std::size_t memory_budget = default_memory_budget);

// Whether `reader` keeps its decoded rows for the later passes.
bool keeps_decoded_rows(const ImageReader& reader);

// File rows that `reader` (one open_reader made) has had libtiff decode so
// far, every plane's counted: how tests see that no strip is decoded twice.
std::int64_t decoded_scanlines(const ImageReader& reader);
// Of those, the ones decoded on the threads' own handles (strips in parallel).
std::int64_t scanlines_decoded_in_parallel(const ImageReader& reader);

}  // namespace wardtone::tiff::detail
