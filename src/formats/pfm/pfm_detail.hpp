// SPDX-License-Identifier: MIT
// Internals shared by the PFM sources and their tests; not public API.
#pragma once

#include <cstddef>
#include <memory>

#include "wardtone/formats/pfm.hpp"

namespace wardtone::pfm::detail {

// Rows are read in bands of at most band_bytes of file data (one row at
// least), bottom band of the display last, by seeking: the file is never
// held whole. The default suits any picture; tests use small bands.
inline constexpr std::size_t default_band_bytes = std::size_t{1} << 20;

std::unique_ptr<ImageReader> open_reader(InputFile input, std::size_t band_bytes);

}  // namespace wardtone::pfm::detail
