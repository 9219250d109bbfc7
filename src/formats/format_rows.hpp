// SPDX-License-Identifier: MIT
#pragma once

// Each format's row, defined in its own folder (src/formats/NAME/NAME_format.cpp).
// A new format adds its line here and its row to format_table.cpp.

#include "wardtone/config.hpp"
#include "wardtone/formats/format_table.hpp"

namespace wardtone::format_rows {

const FormatRow& png();
const FormatRow& ppm();
const FormatRow& pgm();
const FormatRow& radiance();
const FormatRow& pfm();
#if WARDTONE_WITH_JPEG
const FormatRow& jpeg();
#endif
#if WARDTONE_WITH_TIFF
const FormatRow& tiff();
#endif
#if WARDTONE_WITH_OPENEXR
const FormatRow& openexr();
#endif
#if WARDTONE_WITH_AVIF
const FormatRow& avif();
#endif
#if WARDTONE_WITH_JXL
const FormatRow& jxl();
#endif

}  // namespace wardtone::format_rows
