// SPDX-License-Identifier: MIT
#pragma once

#include <memory>

#include "wardtone/formats/format_table.hpp"

namespace wardtone {

/// `reader` as ReaderOptions adjust it: reduced (reduce()), then with the
/// declared view and units in its ImageInfo. open_image's last step, and
/// the same for a reader opened otherwise (a picture in memory). Throws InvalidSetting (subject
/// the option) for a --view that Radiance's view options do not describe.
std::unique_ptr<ImageReader> adjust_reader(std::unique_ptr<ImageReader> reader, const ReaderOptions& options);

}  // namespace wardtone
