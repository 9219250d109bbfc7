// SPDX-License-Identifier: MIT
// Internal: the OpenEXR reader's opening with a chosen band size, apart from
// exr_detail.hpp so that the shared library's loader (openexr_loader.cpp)
// declares it without OpenEXR's headers; not public API.
#pragma once

#include <cstddef>
#include <memory>

#include "wardtone/formats/openexr.hpp"

namespace wardtone::openexr::detail {

inline constexpr std::size_t default_band_bytes = std::size_t{4} << 20;

// open_reader with a chosen band size (tests use tiny ones).
std::unique_ptr<ImageReader> open_reader(InputFile input, const ReaderSettings& settings, std::size_t band_bytes);

}  // namespace wardtone::openexr::detail
